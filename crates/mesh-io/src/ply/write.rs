//! The PLY writer (ASCII and binary, doubles: bit-exact round trips).

use std::io::Write;
use std::path::Path;

use super::PlyEncoding;
use crate::error::{MeshIoError, Result};
use crate::TriMesh;

/// Writes `mesh` as PLY: `double x y z`, `double nx ny nz` if normals are
/// present, `uchar red green blue` if colors are present, `double u v` if
/// texture coordinates are present, and faces as
/// `list uchar int vertex_indices` (`uint` beyond 2³¹−1 vertices). Doubles
/// make the round trip bit-exact.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] for inconsistent meshes, [`MeshIoError::Io`].
pub fn write_ply_to(
    w: impl Write,
    mesh: &TriMesh,
    encoding: PlyEncoding,
    name: impl AsRef<Path>,
) -> Result<()> {
    let file = name.as_ref();
    crate::write::check_mesh(mesh, file)?;
    write_ply_inner(w, mesh, encoding).map_err(|e| MeshIoError::io(file, e))
}

fn write_ply_inner(mut w: impl Write, mesh: &TriMesh, enc: PlyEncoding) -> std::io::Result<()> {
    let fmt = match enc {
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::BinaryBigEndian => "binary_big_endian",
        PlyEncoding::Ascii => "ascii",
    };
    let idx_ty = if mesh.n_vertices() > i32::MAX as usize {
        "uint"
    } else {
        "int"
    };
    let mut head = format!(
        "ply\nformat {fmt} 1.0\ncomment written by mesh-io\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        mesh.n_vertices()
    );
    if mesh.normals.is_some() {
        head.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    if mesh.colors.is_some() {
        head.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    if mesh.uvs.is_some() {
        head.push_str("property double u\nproperty double v\n");
    }
    head.push_str(&format!(
        "element face {}\nproperty list uchar {idx_ty} vertex_indices\nend_header\n",
        mesh.n_faces()
    ));
    w.write_all(head.as_bytes())?;
    let be = enc == PlyEncoding::BinaryBigEndian;
    let f64b = |x: f64| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let u32b = |x: u32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let mut buf: Vec<u8> = Vec::with_capacity(1 << 16);
    for (i, p) in mesh.positions.iter().enumerate() {
        if enc == PlyEncoding::Ascii {
            use std::fmt::Write as _;
            let mut s = format!("{} {} {}", p[0], p[1], p[2]);
            if let Some(n) = &mesh.normals {
                let _ = write!(s, " {} {} {}", n[i][0], n[i][1], n[i][2]);
            }
            if let Some(c) = &mesh.colors {
                let _ = write!(s, " {} {} {}", c[i][0], c[i][1], c[i][2]);
            }
            if let Some(t) = &mesh.uvs {
                let _ = write!(s, " {} {}", t[i][0], t[i][1]);
            }
            s.push('\n');
            buf.extend_from_slice(s.as_bytes());
        } else {
            for x in p {
                buf.extend_from_slice(&f64b(*x));
            }
            if let Some(n) = &mesh.normals {
                for x in n[i] {
                    buf.extend_from_slice(&f64b(x));
                }
            }
            if let Some(c) = &mesh.colors {
                buf.extend_from_slice(&c[i]);
            }
            if let Some(t) = &mesh.uvs {
                for x in t[i] {
                    buf.extend_from_slice(&f64b(x));
                }
            }
        }
        if buf.len() > (1 << 16) - 128 {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    for f in &mesh.faces {
        if enc == PlyEncoding::Ascii {
            buf.extend_from_slice(format!("3 {} {} {}\n", f[0], f[1], f[2]).as_bytes());
        } else {
            buf.push(3);
            for &v in f {
                buf.extend_from_slice(&u32b(v));
            }
        }
        if buf.len() > (1 << 16) - 128 {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)?;
    w.flush()
}
