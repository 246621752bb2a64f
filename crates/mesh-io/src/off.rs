//! OFF (Object File Format) reader and writer.
//!
//! # Accepted dialect
//! - Keyword `[ST][C][N]OFF` (`OFF`, `COFF`, `NOFF`, `CNOFF`, `STOFF`, …; also
//!   lower-case `off`), or no keyword at all (file starts with the counts).
//!   `4OFF`, `nOFF` and `OFF BINARY` are rejected as [`MeshIoError::Unsupported`].
//! - Counts `nV nF [nE]` on the keyword line or the next non-empty line;
//!   `nE` is read and ignored.
//! - `#` comments anywhere, blank lines, CRLF line endings, extra whitespace.
//! - One vertex per line: `x y z [nx ny nz] [r g b [a]] [s t]` following the
//!   keyword flags. `C` colors are integers 0–255 or floats in `[0, 1]`;
//!   they are stored in [`TriMesh::colors`]. `N` normals go to
//!   [`TriMesh::normals`]. Extra tokens on plain-`OFF` vertex lines are ignored.
//! - One face per line: `k i₁ … i_k [color…]`, 0-based indices, `k ≥ 3`;
//!   polygons are fan-triangulated `(i₁, i_j, i_{j+1})`, per-face colors ignored.
//!
//! Before allocating, the counts are checked against the bytes left
//! (a vertex line needs ≥ 6 bytes, a face line ≥ 8), so hostile headers fail
//! fast with [`MeshIoError::HostileCount`].

use std::io::{Read, Write};
use std::path::Path;

use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_f64, parse_i64, parse_u64, show, TokenLines};
use crate::TriMesh;

#[derive(Default, Clone, Copy)]
struct Flags {
    texcoords: bool,
    colors: bool,
    normals: bool,
}

fn parse_keyword(tok: &[u8]) -> Option<std::result::Result<Flags, String>> {
    if tok.eq_ignore_ascii_case(b"off") {
        return Some(Ok(Flags::default()));
    }
    let prefix = tok.strip_suffix(b"OFF")?;
    let mut f = Flags::default();
    let mut p = prefix;
    if let Some(r) = p.strip_prefix(b"ST") {
        f.texcoords = true;
        p = r;
    }
    if let Some(r) = p.strip_prefix(b"C") {
        f.colors = true;
        p = r;
    }
    if let Some(r) = p.strip_prefix(b"N") {
        f.normals = true;
        p = r;
    }
    if p.is_empty() {
        Some(Ok(f))
    } else if p == b"4" || p == b"4n" || p == b"n" || p.ends_with(b"4") || p.ends_with(b"n") {
        Some(Err(format!(
            "OFF variant `{}` (4-D or n-D vertices)",
            show(tok)
        )))
    } else {
        None
    }
}

/// Parses OFF text from memory. `name` is used in error messages.
///
/// # Errors
/// [`MeshIoError::Parse`], [`MeshIoError::Truncated`],
/// [`MeshIoError::HostileCount`], [`MeshIoError::IndexOutOfRange`],
/// [`MeshIoError::Unsupported`].
///
/// # Performance
/// One pass, O(file size); allocates only the output.
pub fn parse_off(data: &[u8], name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let mut lines = TokenLines::new(data);
    let mut first: Vec<&[u8]> = Vec::with_capacity(8);
    if !lines.next_into(&mut first) {
        return Err(MeshIoError::truncated(
            file,
            Location::Line(0),
            "empty OFF file",
        ));
    }
    let l1 = lines.line();
    let head = first[0];
    let mut flags = Flags::default();
    let mut count_toks: Vec<&[u8]> = Vec::new();
    let mut count_line = l1;
    match parse_keyword(head) {
        Some(Ok(f)) => {
            flags = f;
            count_toks.extend(&first[1..]);
            if count_toks
                .first()
                .is_some_and(|t| t.eq_ignore_ascii_case(b"binary"))
            {
                return Err(MeshIoError::unsupported(file, "binary OFF"));
            }
            if count_toks.is_empty() {
                if !lines.next_into(&mut count_toks) {
                    return Err(MeshIoError::truncated(
                        file,
                        Location::Line(l1 + 1),
                        "missing vertex/face counts",
                    ));
                }
                count_line = lines.line();
            }
        }
        Some(Err(msg)) => return Err(MeshIoError::unsupported(file, msg)),
        None if parse_u64(head).is_some() => count_toks.extend(&first),
        None => {
            return Err(MeshIoError::parse(
                file,
                Location::Line(l1),
                format!("expected `OFF` keyword or counts, found `{}`", show(head)),
            ))
        }
    }
    let at = Location::Line(count_line);
    if count_toks.len() < 2 || count_toks.len() > 3 {
        return Err(MeshIoError::parse(
            file,
            at,
            format!("expected `nV nF [nE]`, found {} tokens", count_toks.len()),
        ));
    }
    let mut counts = [0u64; 3];
    for (c, t) in counts.iter_mut().zip(&count_toks) {
        *c = parse_u64(t)
            .ok_or_else(|| MeshIoError::parse(file, at, format!("bad count `{}`", show(t))))?;
    }
    let (nv, nf) = (counts[0], counts[1]);
    let remaining = lines.remaining() as u64;
    // A vertex line is at least "0 0 0\n" (6 bytes), a face "3 0 1 2\n" (8).
    for (what, claimed, each, other) in [
        ("vertices", nv, 6u64, 0u64),
        ("faces", nf, 8, nv.saturating_mul(6)),
    ] {
        let need = (claimed as u128) * (each as u128) + other as u128;
        if need > remaining as u128 + 1 {
            return Err(MeshIoError::HostileCount {
                file: file.to_path_buf(),
                at,
                what: what.into(),
                claimed,
                available: remaining,
                min_bytes_each: each,
            });
        }
    }
    if nv > u32::MAX as u64 {
        return Err(MeshIoError::unsupported(file, "more than 2^32-1 vertices"));
    }
    let nv = nv as usize;
    let nf = nf as usize;

    let mut positions = Vec::with_capacity(nv);
    let mut normals = flags.normals.then(|| Vec::with_capacity(nv));
    let mut colors = flags.colors.then(|| Vec::with_capacity(nv));
    let mut buf: Vec<&[u8]> = Vec::with_capacity(16);
    for i in 0..nv {
        if !lines.next_into(&mut buf) {
            return Err(MeshIoError::truncated(
                file,
                Location::Line(lines.line() + 1),
                format!("expected {nv} vertices, found {i}"),
            ));
        }
        let at = Location::Line(lines.line());
        let need = 3 + if flags.normals { 3 } else { 0 } + if flags.texcoords { 2 } else { 0 };
        if buf.len() < need + if flags.colors { 3 } else { 0 } {
            return Err(MeshIoError::parse(
                file,
                at,
                format!(
                    "vertex {i}: expected at least {need} numbers, found {}",
                    buf.len()
                ),
            ));
        }
        let num = |t: &[u8]| {
            parse_f64(t).ok_or_else(|| {
                MeshIoError::parse(file, at, format!("vertex {i}: not a number: `{}`", show(t)))
            })
        };
        positions.push([num(buf[0])?, num(buf[1])?, num(buf[2])?]);
        let mut k = 3;
        if let Some(n) = normals.as_mut() {
            n.push([num(buf[3])?, num(buf[4])?, num(buf[5])?]);
            k = 6;
        }
        if let Some(c) = colors.as_mut() {
            let end = if flags.texcoords {
                buf.len() - 2
            } else {
                buf.len()
            };
            let ctoks = &buf[k..end];
            if ctoks.len() != 3 && ctoks.len() != 4 {
                return Err(MeshIoError::parse(
                    file,
                    at,
                    format!(
                        "vertex {i}: expected 3 or 4 color components, found {}",
                        ctoks.len()
                    ),
                ));
            }
            c.push(
                parse_color(&ctoks[..3]).ok_or_else(|| {
                    MeshIoError::parse(file, at, format!("vertex {i}: bad color"))
                })?,
            );
        }
    }

    let mut faces = Vec::with_capacity(nf);
    for f in 0..nf {
        if !lines.next_into(&mut buf) {
            return Err(MeshIoError::truncated(
                file,
                Location::Line(lines.line() + 1),
                format!("expected {nf} faces, found {f}"),
            ));
        }
        let at = Location::Line(lines.line());
        let mut it = buf.iter().copied();
        let kt = it.next().unwrap_or(b"");
        let k = parse_u64(kt).ok_or_else(|| {
            MeshIoError::parse(
                file,
                at,
                format!("face {f}: bad vertex count `{}`", show(kt)),
            )
        })?;
        if k < 3 {
            return Err(MeshIoError::parse(
                file,
                at,
                format!("face {f}: {k} vertices (need at least 3)"),
            ));
        }
        let idx = |t: Option<&[u8]>| -> Result<u32> {
            let t = t.ok_or_else(|| {
                MeshIoError::parse(file, at, format!("face {f}: fewer than {k} indices"))
            })?;
            let v = parse_i64(t).ok_or_else(|| {
                MeshIoError::parse(file, at, format!("face {f}: bad index `{}`", show(t)))
            })?;
            if v < 0 || v as u64 >= nv as u64 {
                return Err(MeshIoError::IndexOutOfRange {
                    file: file.to_path_buf(),
                    at,
                    index: v,
                    n: nv,
                });
            }
            Ok(v as u32)
        };
        let a = idx(it.next())?;
        let mut b = idx(it.next())?;
        for _ in 2..k {
            let c = idx(it.next())?;
            faces.push([a, b, c]);
            b = c;
        }
    }
    Ok(TriMesh {
        positions,
        faces,
        normals,
        colors,
    })
}

fn parse_color(t: &[&[u8]]) -> Option<[u8; 3]> {
    let ints: Option<Vec<i64>> = t.iter().map(|x| parse_i64(x)).collect();
    let mut out = [0u8; 3];
    match ints {
        Some(v) => {
            for (o, x) in out.iter_mut().zip(v) {
                *o = x.clamp(0, 255) as u8;
            }
        }
        None => {
            for (o, x) in out.iter_mut().zip(t) {
                let f = parse_f64(x)?;
                *o = (f.clamp(0.0, 1.0) * 255.0).round() as u8;
            }
        }
    }
    Some(out)
}

/// Reads OFF from any reader (read fully into memory first).
///
/// # Errors
/// As [`parse_off`], plus [`MeshIoError::Io`].
pub fn read_off_from(mut reader: impl Read, name: impl AsRef<Path>) -> Result<TriMesh> {
    let mut data = Vec::new();
    reader
        .read_to_end(&mut data)
        .map_err(|e| MeshIoError::io(name.as_ref(), e))?;
    parse_off(&data, name)
}

/// Writes `mesh` as OFF text (`OFF`, `NOFF`, `COFF` or `CNOFF` depending on
/// which attributes are present). Floats use Rust's shortest round-trip
/// formatting, so reading the file back gives bit-identical positions.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if attribute lengths or face indices are
/// inconsistent, [`MeshIoError::Io`] on write failure.
pub fn write_off_to(mut w: impl Write, mesh: &TriMesh, name: impl AsRef<Path>) -> Result<()> {
    let file = name.as_ref();
    crate::write::check_mesh(mesh, file)?;
    let io = |e| MeshIoError::io(file, e);
    let kw = match (mesh.colors.is_some(), mesh.normals.is_some()) {
        (false, false) => "OFF",
        (false, true) => "NOFF",
        (true, false) => "COFF",
        (true, true) => "CNOFF",
    };
    writeln!(w, "{kw}\n{} {} 0", mesh.n_vertices(), mesh.n_faces()).map_err(io)?;
    for (i, p) in mesh.positions.iter().enumerate() {
        write!(w, "{} {} {}", p[0], p[1], p[2]).map_err(io)?;
        if let Some(n) = &mesh.normals {
            let n = n[i];
            write!(w, " {} {} {}", n[0], n[1], n[2]).map_err(io)?;
        }
        if let Some(c) = &mesh.colors {
            let c = c[i];
            write!(w, " {} {} {} 255", c[0], c[1], c[2]).map_err(io)?;
        }
        w.write_all(b"\n").map_err(io)?;
    }
    for f in &mesh.faces {
        writeln!(w, "3 {} {} {}", f[0], f[1], f[2]).map_err(io)?;
    }
    w.flush().map_err(io)
}
