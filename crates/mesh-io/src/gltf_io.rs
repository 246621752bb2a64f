//! glTF 2.0 (`.gltf` JSON and `.glb` binary) reader and writer.
//!
//! # Reading
//! All triangle primitives (`TRIANGLES`, `TRIANGLE_STRIP`, `TRIANGLE_FAN`) of
//! all meshes reachable from the default scene (else scene 0; with no scene,
//! every mesh once with the identity transform) are concatenated, with node
//! transforms applied (in f64; normals by the inverse transpose; winding
//! flipped under mirror transforms so orientation is kept). Vertices of
//! different primitives are **not** merged. `POINTS` primitives contribute
//! vertices without faces; line primitives are skipped.
//! `COLOR_0` (float, normalized u8/u16; VEC3/VEC4), `NORMAL` and
//! `TEXCOORD_0` (float, normalized u8/u16; VEC2) are kept when every
//! contributing primitive has them. glTF's texture `v` points down the image;
//! [`TriMesh::uvs`] use `v` up, so `v ↦ 1 − v` on read and on write.
//!
//! Buffers come from the GLB `BIN` chunk, `data:` URIs (base64), or files
//! relative to the glTF file (no absolute paths, no `..`, no other schemes; no
//! network). Accessor ranges are checked against the buffer before reading;
//! sparse accessors are [`MeshIoError::Unsupported`]. The GLB container is
//! parsed here (the `gltf` crate parses and validates the JSON).
//!
//! # Writing
//! Positions are stored as `f32` (the only float type glTF allows), so a
//! round trip rounds coordinates to `f32`; colors are written as normalized
//! `u8` `COLOR_0` (VEC4, alpha 255), normals and `TEXCOORD_0` as `f32`,
//! indices as `u32` (no material: attach textures in your DCC tool, or use
//! OBJ + MTL).
//! `.gltf` embeds the buffer as a base64 data URI (single self-contained file).

use std::path::{Component, Path};

use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use crate::error::{MeshIoError, Result};
use crate::TriMesh;

fn gerr(file: &Path, msg: impl Into<String>) -> MeshIoError {
    MeshIoError::Gltf {
        file: file.to_path_buf(),
        msg: msg.into(),
    }
}

/// Splits a GLB container into (JSON chunk, optional BIN chunk).
fn split_glb<'a>(data: &'a [u8], file: &Path) -> Result<(&'a [u8], Option<&'a [u8]>)> {
    let u32_at = |o: usize| -> Option<u32> {
        data.get(o..o + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    let version = u32_at(4).ok_or_else(|| gerr(file, "GLB header truncated"))?;
    if version != 2 {
        return Err(gerr(
            file,
            format!("GLB version {version} (only 2 is supported)"),
        ));
    }
    let total = u32_at(8).ok_or_else(|| gerr(file, "GLB header truncated"))? as usize;
    if total < 12 || total > data.len() {
        return Err(gerr(
            file,
            format!("GLB length field {total} but file has {} bytes", data.len()),
        ));
    }
    let data = &data[..total];
    let mut pos = 12usize;
    let mut json = None;
    let mut bin = None;
    while pos + 8 <= data.len() {
        let len = u32_at(pos).unwrap_or(0) as usize;
        let ty = u32_at(pos + 4).unwrap_or(0);
        let start = pos + 8;
        let end = start
            .checked_add(len)
            .filter(|&e| e <= data.len())
            .ok_or_else(|| gerr(file, format!("GLB chunk at byte {pos} overruns the file")))?;
        match ty {
            0x4E4F_534A if json.is_none() => json = Some(&data[start..end]),
            0x004E_4942 if bin.is_none() && json.is_some() => bin = Some(&data[start..end]),
            _ => {}
        }
        pos = end;
    }
    let json = json.ok_or_else(|| gerr(file, "GLB without a JSON chunk"))?;
    Ok((json, bin))
}

fn base64_decode(s: &[u8]) -> Option<Vec<u8>> {
    fn val(c: u8) -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            _ => return None,
        } as u32)
    }
    let s: Vec<u8> = s
        .iter()
        .copied()
        .filter(|c| !c.is_ascii_whitespace())
        .collect();
    let s = match s.iter().position(|&c| c == b'=') {
        Some(p) if s[p..].iter().all(|&c| c == b'=') => &s[..p],
        Some(_) => return None,
        None => &s[..],
    };
    if s.len() % 4 == 1 {
        return None;
    }
    let mut out = Vec::with_capacity(s.len() / 4 * 3 + 3);
    for chunk in s.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            acc |= val(c)? << (18 - 6 * i);
        }
        let bytes = acc.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Some(out)
}

fn base64_encode(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let mut b = [0u8; 3];
        b[..chunk.len()].copy_from_slice(chunk);
        let n = u32::from_be_bytes([0, b[0], b[1], b[2]]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(T[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let h = std::str::from_utf8(b.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(h, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

fn load_buffers(
    doc: &gltf::Document,
    blob: Option<&[u8]>,
    base: Option<&Path>,
    file: &Path,
) -> Result<Vec<Vec<u8>>> {
    let mut out = Vec::new();
    for buf in doc.buffers() {
        let data = match buf.source() {
            gltf::buffer::Source::Bin => blob
                .ok_or_else(|| {
                    gerr(
                        file,
                        format!("buffer {} refers to a missing GLB BIN chunk", buf.index()),
                    )
                })?
                .to_vec(),
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let (meta, payload) = rest
                        .split_once(',')
                        .ok_or_else(|| gerr(file, "malformed data URI"))?;
                    if !meta.ends_with(";base64") {
                        return Err(MeshIoError::unsupported(file, "non-base64 data URI"));
                    }
                    base64_decode(payload.as_bytes()).ok_or_else(|| {
                        gerr(file, format!("buffer {}: invalid base64", buf.index()))
                    })?
                } else if uri.contains(':') {
                    return Err(MeshIoError::unsupported(
                        file,
                        format!("buffer URI `{uri}` (only relative files and data: URIs)"),
                    ));
                } else {
                    let rel = percent_decode(uri)
                        .ok_or_else(|| gerr(file, format!("bad percent-encoding in `{uri}`")))?;
                    let rel = Path::new(&rel);
                    if !rel
                        .components()
                        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
                    {
                        return Err(MeshIoError::unsupported(
                            file,
                            format!("buffer path `{uri}` must be relative without `..`"),
                        ));
                    }
                    let base = base.ok_or_else(|| {
                        MeshIoError::unsupported(
                            file,
                            format!("external buffer `{uri}` but no base directory (read from a path instead)"),
                        )
                    })?;
                    let p = base.join(rel);
                    crate::read_input(&p)?
                }
            }
        };
        if data.len() < buf.length() {
            return Err(gerr(
                file,
                format!(
                    "buffer {} declares {} bytes but holds {}",
                    buf.index(),
                    buf.length(),
                    data.len()
                ),
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// A checked view of an accessor's elements.
struct Acc<'a> {
    data: &'a [u8],
    stride: usize,
    count: usize,
    ty: DataType,
    dims: usize,
    normalized: bool,
}

fn comp_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn dims(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

fn accessor<'a>(a: &gltf::Accessor, buffers: &'a [Vec<u8>], file: &Path) -> Result<Acc<'a>> {
    let what = format!("accessor {}", a.index());
    if a.sparse().is_some() {
        return Err(MeshIoError::unsupported(
            file,
            format!("{what}: sparse accessors"),
        ));
    }
    let view = a
        .view()
        .ok_or_else(|| MeshIoError::unsupported(file, format!("{what}: no bufferView")))?;
    let buf = buffers
        .get(view.buffer().index())
        .ok_or_else(|| gerr(file, format!("{what}: missing buffer")))?;
    let vstart = view.offset();
    let vend = vstart
        .checked_add(view.length())
        .filter(|&e| e <= buf.len())
        .ok_or_else(|| {
            gerr(
                file,
                format!("{what}: bufferView {} exceeds its buffer", view.index()),
            )
        })?;
    let vdata = &buf[vstart..vend];
    let ty = a.data_type();
    let d = dims(a.dimensions());
    let elem = comp_size(ty) * d;
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(gerr(
            file,
            format!("{what}: byteStride {stride} < element size {elem}"),
        ));
    }
    let count = a.count();
    let start = a.offset();
    let need = if count == 0 {
        Some(start)
    } else {
        (count - 1)
            .checked_mul(stride)
            .and_then(|x| x.checked_add(elem))
            .and_then(|x| x.checked_add(start))
    };
    match need {
        Some(n) if n <= vdata.len() => {}
        _ => {
            return Err(gerr(
                file,
                format!(
                    "{what}: {count} elements do not fit in bufferView {} ({} bytes)",
                    view.index(),
                    vdata.len()
                ),
            ))
        }
    }
    Ok(Acc {
        data: &vdata[start..],
        stride,
        count,
        ty,
        dims: d,
        normalized: a.normalized(),
    })
}

impl Acc<'_> {
    /// Component `c` of element `i` as f64 (normalized integers mapped to [0,1]/[-1,1]).
    #[inline]
    fn get(&self, i: usize, c: usize) -> f64 {
        let o = i * self.stride + c * comp_size(self.ty);
        let d = &self.data[o..];
        let (v, scale) = match self.ty {
            DataType::I8 => (d[0] as i8 as f64, 127.0),
            DataType::U8 => (d[0] as f64, 255.0),
            DataType::I16 => (i16::from_le_bytes([d[0], d[1]]) as f64, 32767.0),
            DataType::U16 => (u16::from_le_bytes([d[0], d[1]]) as f64, 65535.0),
            DataType::U32 => (
                u32::from_le_bytes([d[0], d[1], d[2], d[3]]) as f64,
                4294967295.0,
            ),
            DataType::F32 => (f32::from_le_bytes([d[0], d[1], d[2], d[3]]) as f64, 1.0),
        };
        if self.normalized && self.ty != DataType::F32 {
            (v / scale).max(-1.0)
        } else {
            v
        }
    }
    #[inline]
    fn index(&self, i: usize) -> u64 {
        let o = i * self.stride;
        let d = &self.data[o..];
        match self.ty {
            DataType::U8 => d[0] as u64,
            DataType::U16 => u16::from_le_bytes([d[0], d[1]]) as u64,
            _ => u32::from_le_bytes([d[0], d[1], d[2], d[3]]) as u64,
        }
    }
}

type Mat4 = [[f64; 4]; 4]; // column-major, m[col][row]

fn mat_mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut r = [[0.0; 4]; 4];
    for (c, rc) in r.iter_mut().enumerate() {
        for (row, v) in rc.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[k][row] * b[c][k]).sum();
        }
    }
    r
}

const IDENTITY: Mat4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// Parses `.gltf` JSON or `.glb` bytes. External buffer files are resolved
/// against `base_dir` (`None`: external buffers are an error).
///
/// # Errors
/// [`MeshIoError::Gltf`] for documents the `gltf` crate rejects or whose
/// accessors/buffers/nodes are inconsistent, [`MeshIoError::Unsupported`],
/// [`MeshIoError::IndexOutOfRange`], [`MeshIoError::Io`] for buffer files.
pub fn parse_gltf(data: &[u8], name: impl AsRef<Path>, base_dir: Option<&Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let (json, blob) = if data.starts_with(b"glTF") {
        split_glb(data, file)?
    } else {
        (data, None)
    };
    if json.starts_with(b"glTF") {
        return Err(gerr(file, "nested GLB container"));
    }
    let root: gltf::json::Root =
        gltf::json::deserialize::from_slice(json).map_err(|e| gerr(file, e.to_string()))?;
    // gltf-json 1.4.1's validation indexes `accessors[POSITION]` before
    // checking the index (a panic on hostile input): check it first.
    for (mi, m) in root.meshes.iter().enumerate() {
        for p in &m.primitives {
            for (sem, idx) in &p.attributes {
                if idx.value() >= root.accessors.len() {
                    return Err(gerr(
                        file,
                        format!(
                            "mesh {mi}: attribute {sem:?} refers to missing accessor {}",
                            idx.value()
                        ),
                    ));
                }
            }
        }
    }
    let document = gltf::Document::from_json(root).map_err(|e| gerr(file, e.to_string()))?;
    let doc = &document;
    let buffers = load_buffers(doc, blob, base_dir, file)?;

    // (mesh index, world matrix) instances.
    let mut instances: Vec<(usize, Mat4)> = Vec::new();
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    match scene {
        Some(scene) => {
            let n_nodes = doc.nodes().len();
            let mut seen = vec![false; n_nodes];
            let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, IDENTITY)).collect();
            while let Some((node, parent)) = stack.pop() {
                if std::mem::replace(&mut seen[node.index()], true) {
                    return Err(gerr(
                        file,
                        format!(
                            "node {} reached twice (node graph is not a forest)",
                            node.index()
                        ),
                    ));
                }
                let m32 = node.transform().matrix();
                let local: Mat4 = m32.map(|c| c.map(|x| x as f64));
                let world = mat_mul(&parent, &local);
                if let Some(mesh) = node.mesh() {
                    instances.push((mesh.index(), world));
                }
                for ch in node.children() {
                    stack.push((ch, world));
                }
            }
        }
        None => instances.extend(doc.meshes().map(|m| (m.index(), IDENTITY))),
    }
    instances.sort_by_key(|(m, _)| *m);

    let mut out = TriMesh::default();
    let mut normals: Option<Vec<[f64; 3]>> = Some(Vec::new());
    let mut colors: Option<Vec<[u8; 3]>> = Some(Vec::new());
    let mut uvs: Option<Vec<[f64; 2]>> = Some(Vec::new());
    let meshes: Vec<gltf::Mesh> = doc.meshes().collect();
    for (mi, world) in &instances {
        let Some(mesh) = meshes.get(*mi) else {
            continue;
        };
        for prim in mesh.primitives() {
            let mode = prim.mode();
            if !matches!(
                mode,
                Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan | Mode::Points
            ) {
                continue;
            }
            let pos_acc = prim
                .get(&gltf::Semantic::Positions)
                .ok_or_else(|| gerr(file, format!("mesh {mi}: primitive without POSITION")))?;
            let pos = accessor(&pos_acc, &buffers, file)?;
            if pos.dims != 3 || pos.ty != DataType::F32 {
                return Err(MeshIoError::unsupported(
                    file,
                    format!("mesh {mi}: POSITION must be float VEC3"),
                ));
            }
            let base = out.positions.len();
            let n = pos.count;
            if base + n > u32::MAX as usize {
                return Err(MeshIoError::unsupported(file, "more than 2^32-1 vertices"));
            }
            let ident = *world == IDENTITY;
            out.positions.reserve(n);
            for i in 0..n {
                let p = [pos.get(i, 0), pos.get(i, 1), pos.get(i, 2)];
                out.positions
                    .push(if ident { p } else { transform_point(world, p) });
            }
            match (normals.as_mut(), prim.get(&gltf::Semantic::Normals)) {
                (Some(nv), Some(a)) => {
                    let acc = accessor(&a, &buffers, file)?;
                    if acc.dims != 3 || acc.count != n {
                        return Err(gerr(
                            file,
                            format!("mesh {mi}: NORMAL must be VEC3 with {n} elements"),
                        ));
                    }
                    let nm = normal_matrix(world);
                    for i in 0..n {
                        let v = [acc.get(i, 0), acc.get(i, 1), acc.get(i, 2)];
                        nv.push(if ident { v } else { transform_normal(&nm, v) });
                    }
                }
                _ => normals = None,
            }
            match (colors.as_mut(), prim.get(&gltf::Semantic::Colors(0))) {
                (Some(cv), Some(a)) => {
                    let acc = accessor(&a, &buffers, file)?;
                    if !(acc.dims == 3 || acc.dims == 4) || acc.count != n {
                        return Err(gerr(
                            file,
                            format!("mesh {mi}: COLOR_0 must be VEC3/VEC4 with {n} elements"),
                        ));
                    }
                    for i in 0..n {
                        cv.push(
                            [0, 1, 2]
                                .map(|c| (acc.get(i, c).clamp(0.0, 1.0) * 255.0).round() as u8),
                        );
                    }
                }
                _ => colors = None,
            }
            match (uvs.as_mut(), prim.get(&gltf::Semantic::TexCoords(0))) {
                (Some(tv), Some(a)) => {
                    let acc = accessor(&a, &buffers, file)?;
                    if acc.dims != 2 || acc.count != n {
                        return Err(gerr(
                            file,
                            format!("mesh {mi}: TEXCOORD_0 must be VEC2 with {n} elements"),
                        ));
                    }
                    for i in 0..n {
                        tv.push([acc.get(i, 0), 1.0 - acc.get(i, 1)]);
                    }
                }
                _ => uvs = None,
            }
            if mode == Mode::Points {
                continue;
            }
            let idx: Vec<u64> = match prim.indices() {
                Some(a) => {
                    let acc = accessor(&a, &buffers, file)?;
                    if acc.dims != 1
                        || !matches!(acc.ty, DataType::U8 | DataType::U16 | DataType::U32)
                    {
                        return Err(gerr(
                            file,
                            format!("mesh {mi}: indices must be unsigned SCALAR"),
                        ));
                    }
                    (0..acc.count).map(|i| acc.index(i)).collect()
                }
                None => (0..n as u64).collect(),
            };
            if let Some(&bad) = idx.iter().find(|&&v| v >= n as u64) {
                return Err(MeshIoError::IndexOutOfRange {
                    file: file.to_path_buf(),
                    at: crate::error::Location::Element(*mi),
                    index: bad as i64,
                    n,
                });
            }
            let flip = det3(world) < 0.0;
            let mut push = |a: u64, b: u64, c: u64| {
                let t = [a, b, c].map(|v| (v as usize + base) as u32);
                out.faces.push(if flip { [t[0], t[2], t[1]] } else { t });
            };
            match mode {
                Mode::Triangles => {
                    if idx.len() % 3 != 0 {
                        return Err(gerr(
                            file,
                            format!(
                                "mesh {mi}: TRIANGLES primitive with {} indices, not a multiple of 3 ({} left over); the index accessor is corrupt",
                                idx.len(),
                                idx.len() % 3
                            ),
                        ));
                    }
                    for t in idx.chunks_exact(3) {
                        push(t[0], t[1], t[2]);
                    }
                }
                Mode::TriangleStrip => {
                    for i in 0..idx.len().saturating_sub(2) {
                        if i % 2 == 0 {
                            push(idx[i], idx[i + 1], idx[i + 2]);
                        } else {
                            push(idx[i + 1], idx[i], idx[i + 2]);
                        }
                    }
                }
                _ => {
                    for i in 1..idx.len().saturating_sub(1) {
                        push(idx[i], idx[i + 1], idx[0]);
                    }
                }
            }
        }
    }
    let nv = out.positions.len();
    out.normals = normals.filter(|v| nv > 0 && v.len() == nv);
    out.colors = colors.filter(|v| nv > 0 && v.len() == nv);
    out.uvs = uvs.filter(|v| nv > 0 && v.len() == nv);
    Ok(out)
}

fn transform_point(m: &Mat4, p: [f64; 3]) -> [f64; 3] {
    let mut r = [0.0; 3];
    for (row, v) in r.iter_mut().enumerate() {
        *v = m[0][row] * p[0] + m[1][row] * p[1] + m[2][row] * p[2] + m[3][row];
    }
    r
}

fn det3(m: &Mat4) -> f64 {
    let a = |r: usize, c: usize| m[c][r];
    a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1))
        - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0))
}

/// Cofactor matrix of the upper 3×3 (∝ inverse transpose), row-major.
fn normal_matrix(m: &Mat4) -> [[f64; 3]; 3] {
    let a = |r: usize, c: usize| m[c][r];
    let mut n = [[0.0; 3]; 3];
    for (r, row) in n.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
            let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
            *v = a(r1, c1) * a(r2, c2) - a(r1, c2) * a(r2, c1);
        }
    }
    n
}

fn transform_normal(n: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    let r = [0, 1, 2].map(|i| n[i][0] * v[0] + n[i][1] * v[1] + n[i][2] * v[2]);
    let len = crate::mesh::norm(r);
    if len > 0.0 && len.is_finite() {
        r.map(|x| x / len)
    } else {
        r
    }
}

/// Reads `.gltf`/`.glb` bytes from a reader; external buffers are not allowed
/// (use [`crate::read_mesh`] on a path for those).
///
/// # Errors
/// As [`parse_gltf`], plus [`MeshIoError::Io`].
pub fn read_gltf_from(mut reader: impl std::io::Read, name: impl AsRef<Path>) -> Result<TriMesh> {
    let mut data = Vec::new();
    reader
        .read_to_end(&mut data)
        .map_err(|e| MeshIoError::io(name.as_ref(), e))?;
    parse_gltf(&data, name, None)
}

/// Which glTF container to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GltfContainer {
    /// `.gltf`: JSON with the buffer as a base64 data URI.
    Json,
    /// `.glb`: binary container with a `BIN` chunk.
    Binary,
}

/// Writes `mesh` as glTF 2.0 (one mesh, one primitive, one node).
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if the mesh is inconsistent or a position or
/// normal is not finite in `f32`; [`MeshIoError::Io`].
pub fn write_gltf_to(
    mut w: impl std::io::Write,
    mesh: &TriMesh,
    container: GltfContainer,
    name: impl AsRef<Path>,
) -> Result<()> {
    let file = name.as_ref();
    crate::write::check_mesh(mesh, file)?;
    let n = mesh.n_vertices();
    let mut bin: Vec<u8> = Vec::new();
    let mut views: Vec<String> = Vec::new();
    let mut accessors: Vec<String> = Vec::new();
    let mut attrs: Vec<String> = Vec::new();
    let mut add_view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| -> usize {
        let off = bin.len();
        bin.extend_from_slice(bytes);
        views.push(format!(
            r#"{{"buffer":0,"byteOffset":{off},"byteLength":{},"target":{target}}}"#,
            bytes.len()
        ));
        views.len() - 1
    };
    let f32s = |v: &[[f64; 3]], what: &str| -> Result<(Vec<u8>, [f32; 3], [f32; 3])> {
        let mut out = Vec::with_capacity(v.len() * 12);
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for (i, p) in v.iter().enumerate() {
            for k in 0..3 {
                let x = p[k] as f32;
                if !x.is_finite() {
                    return Err(MeshIoError::invalid(
                        file,
                        format!("{what} {i} is not finite in f32 (glTF stores f32)"),
                    ));
                }
                lo[k] = lo[k].min(x);
                hi[k] = hi[k].max(x);
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        Ok((out, lo, hi))
    };
    let mut primitive = String::from("{}");
    if n > 0 {
        let (pb, lo, hi) = f32s(&mesh.positions, "position")?;
        let v = add_view(&mut bin, &pb, 34962);
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        ));
        attrs.push(format!(r#""POSITION":{}"#, accessors.len() - 1));
        if let Some(nr) = &mesh.normals {
            let (nb, _, _) = f32s(nr, "normal")?;
            let v = add_view(&mut bin, &nb, 34962);
            accessors.push(format!(
                r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC3"}}"#
            ));
            attrs.push(format!(r#""NORMAL":{}"#, accessors.len() - 1));
        }
        if let Some(c) = &mesh.colors {
            let cb: Vec<u8> = c.iter().flat_map(|c| [c[0], c[1], c[2], 255]).collect();
            let v = add_view(&mut bin, &cb, 34962);
            accessors.push(format!(
                r#"{{"bufferView":{v},"componentType":5121,"normalized":true,"count":{n},"type":"VEC4"}}"#
            ));
            attrs.push(format!(r#""COLOR_0":{}"#, accessors.len() - 1));
        }
        if let Some(t) = &mesh.uvs {
            let mut tb = Vec::with_capacity(8 * n);
            for (i, t) in t.iter().enumerate() {
                let (u, v) = (t[0] as f32, (1.0 - t[1]) as f32);
                if !(u.is_finite() && v.is_finite()) {
                    return Err(MeshIoError::invalid(
                        file,
                        format!("texture coordinate {i} is not finite in f32"),
                    ));
                }
                tb.extend_from_slice(&u.to_le_bytes());
                tb.extend_from_slice(&v.to_le_bytes());
            }
            let v = add_view(&mut bin, &tb, 34962);
            accessors.push(format!(
                r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC2"}}"#
            ));
            attrs.push(format!(r#""TEXCOORD_0":{}"#, accessors.len() - 1));
        }
        let mode_idx = if mesh.n_faces() > 0 {
            let ib: Vec<u8> = mesh
                .faces
                .iter()
                .flatten()
                .flat_map(|i| i.to_le_bytes())
                .collect();
            let v = add_view(&mut bin, &ib, 34963);
            accessors.push(format!(
                r#"{{"bufferView":{v},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
                mesh.n_faces() * 3
            ));
            format!(r#","indices":{},"mode":4"#, accessors.len() - 1)
        } else {
            r#","mode":0"#.to_string()
        };
        primitive = format!(r#"{{"attributes":{{{}}}{mode_idx}}}"#, attrs.join(","));
    }
    let buffer = match container {
        GltfContainer::Json => format!(
            r#"{{"byteLength":{},"uri":"data:application/octet-stream;base64,{}"}}"#,
            bin.len(),
            base64_encode(&bin)
        ),
        GltfContainer::Binary => format!(r#"{{"byteLength":{}}}"#, bin.len()),
    };
    let json = if n > 0 {
        format!(
            r#"{{"asset":{{"version":"2.0","generator":"mesh-io"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{primitive}]}}],"buffers":[{buffer}],"bufferViews":[{}],"accessors":[{}]}}"#,
            views.join(","),
            accessors.join(",")
        )
    } else {
        r#"{"asset":{"version":"2.0","generator":"mesh-io"},"scene":0,"scenes":[{"nodes":[]}]}"#
            .to_string()
    };
    let io = |e| MeshIoError::io(file, e);
    match container {
        GltfContainer::Json => w.write_all(json.as_bytes()).map_err(io)?,
        GltfContainer::Binary => {
            let mut jb = json.into_bytes();
            while jb.len() % 4 != 0 {
                jb.push(b' ');
            }
            while bin.len() % 4 != 0 {
                bin.push(0);
            }
            let has_bin = n > 0;
            let total = 12 + 8 + jb.len() + if has_bin { 8 + bin.len() } else { 0 };
            let total = u32::try_from(total)
                .map_err(|_| MeshIoError::invalid(file, "mesh too large for a GLB (4 GiB)"))?;
            let mut out = Vec::with_capacity(total as usize);
            out.extend_from_slice(b"glTF");
            out.extend_from_slice(&2u32.to_le_bytes());
            out.extend_from_slice(&total.to_le_bytes());
            out.extend_from_slice(&(jb.len() as u32).to_le_bytes());
            out.extend_from_slice(b"JSON");
            out.extend_from_slice(&jb);
            if has_bin {
                out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
                out.extend_from_slice(b"BIN\0");
                out.extend_from_slice(&bin);
            }
            w.write_all(&out).map_err(io)?;
        }
    }
    w.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn base64_round_trip(v in proptest::collection::vec(any::<u8>(), 0..100)) {
            prop_assert_eq!(base64_decode(base64_encode(&v).as_bytes()), Some(v));
        }
    }

    #[test]
    fn base64_known() {
        assert_eq!(base64_encode(b"Man"), "TWFu");
        assert_eq!(base64_encode(b"Ma"), "TWE=");
        assert_eq!(base64_decode(b"TWE="), Some(b"Ma".to_vec()));
        assert_eq!(base64_decode(b"T"), None);
        assert_eq!(base64_decode(b"TW=E"), None);
    }
}
