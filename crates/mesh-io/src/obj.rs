//! Wavefront OBJ reader and writer (geometry, colours, normals, texture
//! coordinates).
//!
//! # Why not `tobj`
//! `tobj` (even with `single_index = false`) renumbers vertices in order of
//! first use by a face and drops unreferenced ones, which silently breaks
//! every ground-truth correspondence indexed by the file's `v` order. This
//! reader keeps the `v` order exactly (vertex `i` is the `i`-th `v` line);
//! `tobj` is used in the tests as an oracle for the face geometry.
//!
//! # Accepted dialect
//! - `v x y z [w]` (w ignored) and `v x y z r g b` (float colors in `[0,1]`,
//!   kept only if every vertex has them).
//! - `f` with corners `a`, `a/b`, `a//c`, `a/b/c`; 1-based or negative
//!   (relative: `-1` is the latest `v`) indices; polygons fan-triangulated.
//!   Faces may reference vertices defined later in the file.
//! - `#` comments, blank lines, CRLF, `\` line continuations; every other
//!   statement (`o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, …) is ignored.
//!   Normals (`vn`) are per-corner in OBJ; they are kept as per-vertex
//!   [`TriMesh::normals`] only when there are exactly as many `vn` as `v`
//!   lines and every corner that names a normal names its own vertex index
//!   (`a//a`, as this crate's writer produces).
//! - Texture coordinates (`vt u v [w]`, w ignored) are per-corner too; they
//!   are kept as per-vertex [`TriMesh::uvs`] when there are as many `vt` as
//!   `v` lines and every corner names its own vertex index (`a/a`, this
//!   crate's writer), or else when every vertex is used by at least one
//!   corner naming a `vt` and all corners of a vertex name the same `(u, v)`
//!   — i.e. the file has no UV seams. Meshes with seams load without
//!   `uvs` (split the seam vertices first to keep them).

use std::io::{Read, Write};
use std::path::Path;

use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_f64, parse_i64, show, tokens, Lines};
use crate::TriMesh;

/// Parses OBJ text from memory. `name` is used in error messages.
///
/// # Errors
/// [`MeshIoError::Parse`] (bad number, index 0, face with < 3 corners),
/// [`MeshIoError::IndexOutOfRange`] (index beyond the number of `v` lines).
///
/// # Performance
/// One pass, O(file size).
pub fn parse_obj(data: &[u8], name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let joined;
    let data = if data.windows(2).any(|w| w == b"\\\n") || data.windows(3).any(|w| w == b"\\\r\n") {
        joined = join_continuations(data);
        &joined[..]
    } else {
        data
    };
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut colors: Vec<[u8; 3]> = Vec::new();
    let mut all_colored = true;
    let mut faces: Vec<[u32; 3]> = Vec::new();
    // (face index, corner, 0-based index, line) of corners pointing past the
    // vertices seen so far; checked at the end.
    let mut forward: Vec<(usize, usize, i64, usize)> = Vec::new();
    let mut corners: Vec<i64> = Vec::with_capacity(8);
    let mut vnormals: Vec<[f64; 3]> = Vec::new();
    // Largest normal index named by a face corner (0-based) and its line.
    let mut max_vn: Option<(i64, usize)> = None;
    let mut normals_match = true;
    let mut vts: Vec<[f64; 2]> = Vec::new();
    // (vertex, vt index, line) of every corner naming a texture coordinate.
    let mut uv_corners: Vec<(i64, i64, usize)> = Vec::new();
    let mut uv_usable = true;
    for (ln, line) in Lines::new(data, Some(b'#')) {
        let at = Location::Line(ln);
        let mut it = tokens(line);
        let kw = it.next().unwrap_or(b"");
        match kw {
            b"v" => {
                let mut vals = [0.0f64; 7];
                let mut n = 0;
                for t in it {
                    if n == 7 {
                        return Err(MeshIoError::parse(file, at, "`v` with more than 7 numbers"));
                    }
                    vals[n] = parse_f64(t).ok_or_else(|| {
                        MeshIoError::parse(file, at, format!("not a number: `{}`", show(t)))
                    })?;
                    n += 1;
                }
                if n < 3 {
                    return Err(MeshIoError::parse(
                        file,
                        at,
                        format!("`v` needs 3 coordinates, found {n}"),
                    ));
                }
                if positions.len() >= u32::MAX as usize {
                    return Err(MeshIoError::unsupported(file, "more than 2^32-1 vertices"));
                }
                positions.push([vals[0], vals[1], vals[2]]);
                if n >= 6 && all_colored {
                    colors.push([3, 4, 5].map(|k| (vals[k].clamp(0.0, 1.0) * 255.0).round() as u8));
                } else {
                    all_colored = false;
                }
            }
            b"vn" => {
                let mut vals = [0.0f64; 3];
                let mut n = 0;
                for t in it.take(3) {
                    vals[n] = parse_f64(t).ok_or_else(|| {
                        MeshIoError::parse(file, at, format!("not a number: `{}`", show(t)))
                    })?;
                    n += 1;
                }
                if n < 3 {
                    return Err(MeshIoError::parse(file, at, "`vn` needs 3 numbers"));
                }
                vnormals.push(vals);
            }
            b"vt" => {
                let mut vals = [0.0f64; 2];
                let mut n = 0;
                for t in it.take(2) {
                    vals[n] = parse_f64(t).ok_or_else(|| {
                        MeshIoError::parse(file, at, format!("not a number: `{}`", show(t)))
                    })?;
                    n += 1;
                }
                if n < 1 {
                    return Err(MeshIoError::parse(file, at, "`vt` needs at least 1 number"));
                }
                vts.push(vals);
            }
            b"f" => {
                corners.clear();
                let nv = positions.len() as i64;
                for t in it {
                    let mut parts = t.split(|&b| b == b'/');
                    let vtok = parts.next().unwrap_or(b"");
                    let ttok = parts.next().unwrap_or(b"");
                    let ntok = parts.next().unwrap_or(b"");
                    let v = parse_i64(vtok).ok_or_else(|| {
                        MeshIoError::parse(file, at, format!("bad face corner `{}`", show(t)))
                    })?;
                    let idx = match v {
                        0 => {
                            return Err(MeshIoError::parse(
                                file,
                                at,
                                "face index 0 (OBJ indices are 1-based)",
                            ))
                        }
                        v if v > 0 => v - 1,
                        v => nv + v,
                    };
                    if idx < 0 {
                        return Err(MeshIoError::IndexOutOfRange {
                            file: file.to_path_buf(),
                            at,
                            index: idx,
                            n: positions.len(),
                        });
                    }
                    if !ntok.is_empty() {
                        let ni = parse_i64(ntok).ok_or_else(|| {
                            MeshIoError::parse(file, at, format!("bad face corner `{}`", show(t)))
                        })?;
                        let ni = match ni {
                            0 => {
                                return Err(MeshIoError::parse(
                                    file,
                                    at,
                                    "normal index 0 (OBJ indices are 1-based)",
                                ))
                            }
                            ni if ni < 0 => vnormals.len() as i64 + ni,
                            ni => ni - 1,
                        };
                        if ni < 0 {
                            return Err(MeshIoError::parse(
                                file,
                                at,
                                format!(
                                    "normal index {} out of range: only {} `vn` lines so far",
                                    show(ntok),
                                    vnormals.len()
                                ),
                            ));
                        }
                        if max_vn.is_none_or(|(m, _)| ni > m) {
                            max_vn = Some((ni, ln));
                        }
                        normals_match = normals_match && ni == idx;
                    }
                    if uv_usable {
                        if ttok.is_empty() {
                            uv_usable = false;
                        } else {
                            let ti = parse_i64(ttok).ok_or_else(|| {
                                MeshIoError::parse(
                                    file,
                                    at,
                                    format!("bad face corner `{}`", show(t)),
                                )
                            })?;
                            let ti = if ti < 0 {
                                vts.len() as i64 + ti
                            } else {
                                ti - 1
                            };
                            uv_corners.push((idx, ti, ln));
                        }
                    }
                    corners.push(idx);
                }
                if corners.len() < 3 {
                    return Err(MeshIoError::parse(
                        file,
                        at,
                        format!("face with {} corners (need at least 3)", corners.len()),
                    ));
                }
                for j in 1..corners.len() - 1 {
                    let tri = [corners[0], corners[j], corners[j + 1]];
                    let mut out = [0u32; 3];
                    for (c, (&i, o)) in tri.iter().zip(out.iter_mut()).enumerate() {
                        if i >= nv {
                            forward.push((faces.len(), c, i, ln));
                        }
                        *o = i.min(u32::MAX as i64) as u32;
                    }
                    faces.push(out);
                }
            }
            _ => {}
        }
    }
    let n = positions.len();
    if let Some((ni, ln)) = max_vn.filter(|&(ni, _)| ni >= vnormals.len() as i64) {
        return Err(MeshIoError::parse(
            file,
            Location::Line(ln),
            format!(
                "normal index {} out of range: the file has {} `vn` lines",
                ni + 1,
                vnormals.len()
            ),
        ));
    }
    if let Some(&(_, _, i, ln)) = forward.iter().find(|f| f.2 >= n as i64) {
        return Err(MeshIoError::IndexOutOfRange {
            file: file.to_path_buf(),
            at: Location::Line(ln),
            index: i,
            n,
        });
    }
    let normals = (normals_match && n > 0 && vnormals.len() == n).then_some(vnormals);
    let colors = (all_colored && n > 0 && colors.len() == n).then_some(colors);
    // `vt` indexed like `v` (this crate's writer): take the `vt` list as is,
    // unreferenced vertices included; otherwise assign per corner.
    let uv_identity = uv_usable && n > 0 && vts.len() == n && uv_corners.iter().all(|c| c.0 == c.1);
    let uvs = if uv_identity {
        Some(vts)
    } else if uv_usable && n > 0 && !uv_corners.is_empty() {
        per_vertex_uvs(file, n, &vts, &uv_corners)?
    } else {
        None
    };
    Ok(TriMesh {
        positions,
        faces,
        normals,
        colors,
        uvs,
    })
}

/// Per-vertex UVs from per-corner `vt` references, if every vertex has one
/// consistent `(u, v)`; `None` when a vertex is unreferenced or on a seam.
///
/// # Errors
/// [`MeshIoError::IndexOutOfRange`] for a `vt` index past the `vt` lines.
fn per_vertex_uvs(
    file: &Path,
    n: usize,
    vts: &[[f64; 2]],
    corners: &[(i64, i64, usize)],
) -> Result<Option<Vec<[f64; 2]>>> {
    let mut uv: Vec<Option<[f64; 2]>> = vec![None; n];
    let mut seam = false;
    for &(v, t, ln) in corners {
        if t < 0 || t as usize >= vts.len() {
            return Err(MeshIoError::IndexOutOfRange {
                file: file.to_path_buf(),
                at: Location::Line(ln),
                index: t,
                n: vts.len(),
            });
        }
        let val = vts[t as usize];
        match &uv[v as usize] {
            None => uv[v as usize] = Some(val),
            Some(old) if *old != val => seam = true,
            Some(_) => {}
        }
    }
    if seam {
        return Ok(None);
    }
    Ok(uv.into_iter().collect())
}

fn join_continuations(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len());
    let mut i = 0;
    while i < data.len() {
        if data[i] == b'\\' {
            if data.get(i + 1) == Some(&b'\n') {
                out.push(b' ');
                i += 2;
                continue;
            }
            if data.get(i + 1) == Some(&b'\r') && data.get(i + 2) == Some(&b'\n') {
                out.push(b' ');
                i += 3;
                continue;
            }
        }
        out.push(data[i]);
        i += 1;
    }
    out
}

/// Reads OBJ from any reader (read fully into memory first).
///
/// # Errors
/// As [`parse_obj`], plus [`MeshIoError::Io`].
pub fn read_obj_from(mut reader: impl Read, name: impl AsRef<Path>) -> Result<TriMesh> {
    let mut data = Vec::new();
    reader
        .read_to_end(&mut data)
        .map_err(|e| MeshIoError::io(name.as_ref(), e))?;
    parse_obj(&data, name)
}

/// Writes `mesh` as OBJ: `v x y z [r g b]` (colors as floats `c/255`),
/// `vt` lines if texture coordinates are present, `vn` lines if normals are
/// present, and 1-based faces `f a b c` / `a/a` / `a//a` / `a/a/a` (every
/// attribute indexed like its vertex). Positions and UVs use shortest
/// round-trip formatting (bit-exact re-read); colors survive the `/255`
/// round trip exactly.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] for inconsistent meshes, [`MeshIoError::Io`].
pub fn write_obj_to(w: impl Write, mesh: &TriMesh, name: impl AsRef<Path>) -> Result<()> {
    write_obj_with_material(w, mesh, name, None)
}

/// [`write_obj_to`] plus, when `material` is `Some((mtllib, name))`, the
/// lines `mtllib <mtllib>` and `usemtl <name>` before the faces (for a
/// texture referenced by an `.mtl` file next to the OBJ).
///
/// # Errors
/// As [`write_obj_to`]; [`MeshIoError::InvalidInput`] if a material string
/// contains a line break.
pub fn write_obj_with_material(
    mut w: impl Write,
    mesh: &TriMesh,
    name: impl AsRef<Path>,
    material: Option<(&str, &str)>,
) -> Result<()> {
    let file = name.as_ref();
    if let Some((lib, m)) = material {
        if lib.contains(['\n', '\r']) || m.contains(['\n', '\r']) {
            return Err(MeshIoError::invalid(
                file,
                "material name with a line break",
            ));
        }
    }
    crate::write::check_mesh(mesh, file)?;
    let io = |e| MeshIoError::io(file, e);
    writeln!(
        w,
        "# written by mesh-io: {} vertices, {} triangles",
        mesh.n_vertices(),
        mesh.n_faces()
    )
    .map_err(io)?;
    for (i, p) in mesh.positions.iter().enumerate() {
        write!(w, "v {} {} {}", p[0], p[1], p[2]).map_err(io)?;
        if let Some(c) = &mesh.colors {
            let c = c[i];
            write!(
                w,
                " {} {} {}",
                c[0] as f64 / 255.0,
                c[1] as f64 / 255.0,
                c[2] as f64 / 255.0
            )
            .map_err(io)?;
        }
        w.write_all(b"\n").map_err(io)?;
    }
    if let Some(t) = &mesh.uvs {
        for t in t {
            writeln!(w, "vt {} {}", t[0], t[1]).map_err(io)?;
        }
    }
    if let Some(n) = &mesh.normals {
        for n in n {
            writeln!(w, "vn {} {} {}", n[0], n[1], n[2]).map_err(io)?;
        }
    }
    if let Some((lib, m)) = material {
        writeln!(w, "mtllib {lib}\nusemtl {m}").map_err(io)?;
    }
    let (has_t, has_n) = (mesh.uvs.is_some(), mesh.normals.is_some());
    for f in &mesh.faces {
        let [a, b, c] = f.map(|i| i as u64 + 1);
        match (has_t, has_n) {
            (false, false) => writeln!(w, "f {a} {b} {c}"),
            (false, true) => writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}"),
            (true, false) => writeln!(w, "f {a}/{a} {b}/{b} {c}/{c}"),
            (true, true) => writeln!(w, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}"),
        }
        .map_err(io)?;
    }
    w.flush().map_err(io)
}
