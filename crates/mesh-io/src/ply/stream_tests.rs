//! The streaming reader must agree with `parse_ply` on every input.
use super::*;
use proptest::prelude::*;

/// A binary PLY with positions of type `pos` (`float`/`double`), an
/// optional `uchar flags` before and `float quality` after them, optional
/// normals and colors, and faces (`count` = polygon sizes) as
/// `list uchar <idx>`.
#[allow(clippy::too_many_arguments)]
fn ply_bytes(
    be: bool,
    pos: Scalar,
    extra: bool,
    normals: bool,
    colors: bool,
    idx: Scalar,
    verts: &[[f64; 3]],
    polys: &[Vec<u32>],
) -> Vec<u8> {
    let ty = |s: Scalar| if s == Scalar::F32 { "float" } else { "double" };
    let mut h = format!(
        "ply\nformat {} 1.0\nelement vertex {}\n",
        if be {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        },
        verts.len()
    );
    if extra {
        h.push_str("property uchar flags\n");
    }
    for c in ["x", "y", "z"] {
        h.push_str(&format!("property {} {c}\n", ty(pos)));
    }
    if extra {
        h.push_str("property float quality\n");
    }
    if normals {
        h.push_str("property float nx\nproperty float ny\nproperty float nz\n");
    }
    if colors {
        h.push_str("property uchar red\nproperty uchar green\nproperty uchar blue\n");
    }
    h.push_str(&format!(
        "element face {}\nproperty list uchar {} vertex_indices\nend_header\n",
        polys.len(),
        if idx == Scalar::I32 { "int" } else { "uint" }
    ));
    let mut b = h.into_bytes();
    let f32b = |x: f32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    for (i, v) in verts.iter().enumerate() {
        if extra {
            b.push(i as u8);
        }
        for &x in v {
            if pos == Scalar::F32 {
                b.extend_from_slice(&f32b(x as f32));
            } else {
                b.extend_from_slice(&if be { x.to_be_bytes() } else { x.to_le_bytes() });
            }
        }
        if extra {
            b.extend_from_slice(&f32b(0.5));
        }
        if normals {
            for x in v {
                b.extend_from_slice(&f32b(-*x as f32));
            }
        }
        if colors {
            b.extend_from_slice(&[i as u8, 7, 255]);
        }
    }
    for p in polys {
        b.push(p.len() as u8);
        for &v in p {
            b.extend_from_slice(&if be { v.to_be_bytes() } else { v.to_le_bytes() });
        }
    }
    b
}

/// `read_ply_path` on the bytes written to a file, `parse_ply` on the
/// same bytes: both succeed with equal meshes or fail with the same
/// message. Returns whether the streaming path itself produced a mesh.
fn agree(bytes: &[u8]) -> std::result::Result<bool, TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.ply");
    std::fs::write(&p, bytes).unwrap();
    let streamed = stream_ply(&p);
    let via_path = read_ply_path(&p);
    let in_mem = parse_ply(bytes, &p);
    match (&via_path, &in_mem) {
        (Ok(a), Ok(b)) => {
            // Bit-exact positions (NaN-aware through to_bits).
            let bits = |m: &TriMesh| {
                m.positions
                    .iter()
                    .flatten()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            };
            prop_assert_eq!(bits(a), bits(b));
            prop_assert_eq!(&a.faces, &b.faces);
            prop_assert_eq!(&a.colors, &b.colors);
            prop_assert_eq!(
                a.normals.as_ref().map(|n| n.len()),
                b.normals.as_ref().map(|n| n.len())
            );
        }
        (Err(a), Err(b)) => prop_assert_eq!(a.to_string(), b.to_string()),
        (a, b) => prop_assert!(false, "path {:?} vs memory {:?}", a.is_ok(), b.is_ok()),
    }
    if let Some(m) = &streamed {
        prop_assert!(in_mem.as_ref().is_ok_and(|b| b.faces == m.faces));
    }
    Ok(streamed.is_some())
}

fn mesh_strategy() -> impl Strategy<Value = (Vec<[f64; 3]>, Vec<Vec<u32>>)> {
    (1usize..60).prop_flat_map(|nv| {
        let v = proptest::collection::vec(
            proptest::array::uniform3(prop_oneof![any::<f64>(), -1e3..1e3f64, Just(f64::NAN)]),
            nv,
        );
        let poly = proptest::collection::vec(0..nv as u32, 3..6);
        let f = proptest::collection::vec(
            prop_oneof![
                4 => proptest::collection::vec(0..nv as u32, 3),
                1 => poly
            ],
            0..80,
        );
        (v, f)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn streaming_equals_in_memory(
        (verts, polys) in mesh_strategy(),
        be: bool, dbl: bool, extra: bool, normals: bool, colors: bool, uint: bool,
        cut in 0usize..40, poke in any::<u64>(),
    ) {
        let pos = if dbl { Scalar::F64 } else { Scalar::F32 };
        let idx = if uint { Scalar::U32 } else { Scalar::I32 };
        let b = ply_bytes(be, pos, extra, normals, colors, idx, &verts, &polys);
        prop_assert!(agree(&b)?, "valid fast-layout file must stream");
        // Truncated body: typed error either way, never the stream.
        if cut > 0 && !polys.is_empty() {
            let t = &b[..b.len() - cut.min(b.len() - 1)];
            prop_assert!(!agree(t)?);
        }
        // One corrupted body byte (bad count / index): same outcome.
        let mut c = b.clone();
        let body = c.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        if c.len() > body {
            let at = body + (poke as usize % (c.len() - body));
            c[at] = (poke >> 32) as u8;
            agree(&c)?;
        }
    }
}

#[test]
fn streaming_crosses_chunk_boundaries() {
    // ~70k vertices × 24 B and ~140k faces × 13 B: several 256 KiB chunks,
    // with records split at every boundary; one quad in the middle.
    let n = 264u32;
    let mut verts = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            verts.push([i as f64 / 3.0, j as f64 * 0.7, (i * j) as f64 * 1e-3]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut polys = Vec::new();
    for j in 0..n {
        for i in 0..n {
            if i == 100 && j == 100 {
                polys.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                polys.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                polys.push(vec![id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    for be in [false, true] {
        let b = ply_bytes(
            be,
            Scalar::F64,
            true,
            false,
            true,
            Scalar::I32,
            &verts,
            &polys,
        );
        assert!(b.len() > 4 * crate::stream::CHUNK);
        assert!(agree(&b).unwrap());
        // Index out of range near the end → the canonical error.
        let mut bad = b.clone();
        let k = bad.len() - 2;
        bad[k] = 0x7f;
        assert!(!agree(&bad).unwrap());
    }
}

#[test]
fn strict_read_rejects_nan_from_the_streamed_body() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nan.ply");
    let verts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0]];
    for (be, pos) in [(false, Scalar::F64), (true, Scalar::F32)] {
        let b = ply_bytes(
            be,
            pos,
            true,
            false,
            false,
            Scalar::U32,
            &verts,
            &[vec![0, 1, 2]],
        );
        std::fs::write(&p, &b).unwrap();
        assert!(stream_ply(&p).is_some());
        assert!(crate::read_mesh(&p).unwrap().positions[2][1].is_nan());
        let e = crate::read_mesh_strict(&p).unwrap_err();
        assert!(matches!(e, MeshIoError::NonFinite { vertex: 2, .. }), "{e}");
        assert!(e.to_string().contains("nan.ply"));
    }
}

#[test]
fn hostile_and_unusual_headers_fall_back() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("h.ply");
    let hostile = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    std::fs::write(&p, hostile).unwrap();
    assert!(stream_ply(&p).is_none());
    assert!(matches!(
        read_ply_path(&p),
        Err(MeshIoError::HostileCount { .. })
    ));
    // ASCII goes through parse_ply.
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    std::fs::write(&p, ascii).unwrap();
    assert!(stream_ply(&p).is_none());
    assert_eq!(read_ply_path(&p).unwrap().faces, vec![[0, 1, 2]]);
}
