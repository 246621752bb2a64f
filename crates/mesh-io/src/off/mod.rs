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
//!
//! # Performance
//! Lines of exactly `x y z` (or `x y z nx ny nz` for `NOFF`) and `3 a b c`
//! are parsed straight from the bytes (SWAR digits, Clinger / Eisel–Lemire
//! floats bit-identical to `str::parse::<f64>`, which remains the fallback
//! for every other spelling); all other lines use the general tokenizer.
//! [`crate::read_mesh`] streams the file through a reused buffer cut at line
//! boundaries (decoded in parallel parts when the rayon pool has several
//! threads) and falls back to [`parse_off`] on the whole file for any
//! error, so results and errors are the same.

use std::io::{Read, Write};
use std::path::Path;

use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_f64, parse_i64, parse_u64, show, TokenLines};
use crate::TriMesh;

mod par;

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
/// One pass, O(file size); allocates only the output. Plain `OFF`/`NOFF`
/// vertex lines of exactly the expected numbers and `3 a b c` face lines
/// are parsed without tokenizing (decimal floats by Clinger / Eisel–Lemire,
/// bit-identical to `str::parse::<f64>`); any other line takes the general
/// tokenizer.
pub fn parse_off(data: &[u8], name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let head = parse_head(data, data.len() as u64, file)?;
    let mut body = Body::new(&head);
    let (done, line) = body.lines(&data[head.body..], head.line, &head, file)?;
    if !done {
        return Err(body.truncated(&head, line, file));
    }
    Ok(body.finish())
}

/// What the keyword and counts lines say.
struct Head {
    flags: Flags,
    nv: usize,
    nf: usize,
    /// Vertices / faces the remaining bytes can hold at the minimal line
    /// lengths (reservation sizes; ≤ `nv`, `nf`).
    cap_v: usize,
    cap_f: usize,
    /// Byte offset of the first body byte (after the counts line).
    body: usize,
    /// Lines consumed by the header.
    line: usize,
}

/// Parses the keyword and counts lines of `data`, a prefix of a file of
/// `total_len` bytes (the whole file for [`parse_off`]); checks the counts
/// against the bytes left so that no reservation exceeds what the file can
/// hold. Cost: O(header length).
fn parse_head(data: &[u8], total_len: u64, file: &Path) -> Result<Head> {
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
    let remaining = total_len.saturating_sub(lines.pos() as u64);
    // A vertex line is at least "0 0 0\n" (6 bytes), a face "3 0 1 2\n" (8).
    // Counts the file cannot hold even at 2 bytes per element ("0\n") are
    // hostile and refused here; counts between the two bounds belong to a
    // malformed body (a 2-vertex face, short vertex lines, a truncated
    // file), which the body parser reports precisely. Reservations are
    // capped at what the remaining bytes justify (`Body::new`).
    for (what, claimed, each, other) in [
        ("vertices", nv, 2u64, 0u64),
        ("faces", nf, 2, nv.saturating_mul(2)),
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
    Ok(Head {
        flags,
        nv: nv as usize,
        nf: nf as usize,
        cap_v: nv.min(remaining / 6 + 1) as usize,
        cap_f: nf.min(remaining.saturating_sub(nv.saturating_mul(6)) / 8 + 1) as usize,
        body: lines.pos(),
        line: lines.line(),
    })
}

/// The body being decoded: output so far and how many vertices (`vi`) and
/// faces (`fi`) have been read.
struct Body {
    positions: Vec<[f64; 3]>,
    normals: Option<Vec<[f64; 3]>>,
    colors: Option<Vec<[u8; 3]>>,
    faces: Vec<[u32; 3]>,
    vi: usize,
    fi: usize,
    /// Use the line fast paths (off only in tests, to compare with the
    /// general path).
    fast: bool,
}

impl Body {
    /// Output vectors sized by the (already bounded) counts.
    fn new(h: &Head) -> Self {
        Body {
            positions: Vec::with_capacity(h.cap_v),
            normals: h.flags.normals.then(|| Vec::with_capacity(h.cap_v)),
            colors: h.flags.colors.then(|| Vec::with_capacity(h.cap_v)),
            faces: Vec::with_capacity(h.cap_f),
            vi: 0,
            fi: 0,
            fast: true,
        }
    }

    fn finish(self) -> TriMesh {
        TriMesh {
            positions: self.positions,
            faces: self.faces,
            normals: self.normals,
            colors: self.colors,
            uvs: None,
        }
    }

    /// The error for a body that ended early; `line` = lines counted.
    fn truncated(&self, h: &Head, line: usize, file: &Path) -> MeshIoError {
        let msg = if self.vi < h.nv {
            format!("expected {} vertices, found {}", h.nv, self.vi)
        } else {
            format!("expected {} faces, found {}", h.nf, self.fi)
        };
        MeshIoError::truncated(file, Location::Line(line + 1), msg)
    }

    /// Decodes the vertex and face lines of `seg`, which starts at a line
    /// boundary after `line0` lines and ends at one (or at the end of the
    /// file). Returns whether all elements are read, and the lines counted
    /// (the rest of `seg` is ignored once done). Cost: O(seg.len()).
    fn lines(&mut self, seg: &[u8], line0: usize, h: &Head, file: &Path) -> Result<(bool, usize)> {
        let mut lines = TokenLines::with_line(seg, line0);
        let mut buf: Vec<&[u8]> = Vec::with_capacity(16);
        let done = self.vertex_lines(&mut lines, &mut buf, h.nv, h, file)?
            && self.face_lines(&mut lines, &mut buf, h.nf, h, file)?;
        Ok((done, lines.line()))
    }

    /// Vertex records while `self.vi < limit` (`limit ≤ h.nv`). `Ok(true)`
    /// once `self.vi == limit`, `Ok(false)` if the input ends first.
    #[inline]
    fn vertex_lines<'a>(
        &mut self,
        lines: &mut TokenLines<'a>,
        buf: &mut Vec<&'a [u8]>,
        limit: usize,
        h: &Head,
        file: &Path,
    ) -> Result<bool> {
        let flags = h.flags;
        let plain = self.fast && !flags.colors && !flags.texcoords;
        while self.vi < limit {
            if plain {
                let fast = if flags.normals {
                    fast_floats::<6>(lines.rest()).map(|(v, n)| {
                        self.normals
                            .get_or_insert_with(Vec::new)
                            .push([v[3], v[4], v[5]]);
                        ([v[0], v[1], v[2]], n)
                    })
                } else {
                    fast_floats::<3>(lines.rest())
                };
                if let Some((p, n)) = fast {
                    self.positions.push(p);
                    lines.skip_line(n);
                    self.vi += 1;
                    continue;
                }
            }
            if !lines.next_into(buf) {
                return Ok(false);
            }
            self.vertex(buf, Location::Line(lines.line()), h, file)?;
            self.vi += 1;
        }
        Ok(true)
    }

    /// Face records while `self.fi < limit` (`limit ≤ h.nf`), indices
    /// checked against `h.nv`. `Ok(true)` once `self.fi == limit`,
    /// `Ok(false)` if the input ends first.
    #[inline]
    fn face_lines<'a>(
        &mut self,
        lines: &mut TokenLines<'a>,
        buf: &mut Vec<&'a [u8]>,
        limit: usize,
        h: &Head,
        file: &Path,
    ) -> Result<bool> {
        while self.fi < limit {
            if let Some((t, n)) = fast_tri(lines.rest(), h.nv).filter(|_| self.fast) {
                self.faces.push(t);
                lines.skip_line(n);
                self.fi += 1;
                continue;
            }
            if !lines.next_into(buf) {
                return Ok(false);
            }
            self.face(buf, Location::Line(lines.line()), h, file)?;
            self.fi += 1;
        }
        Ok(true)
    }

    /// One tokenized vertex line (general path).
    fn vertex(&mut self, buf: &[&[u8]], at: Location, h: &Head, file: &Path) -> Result<()> {
        let (i, flags) = (self.vi, h.flags);
        let need = 3 + if flags.normals { 3 } else { 0 } + if flags.texcoords { 2 } else { 0 };
        let need_all = need + if flags.colors { 3 } else { 0 };
        if buf.len() < need_all {
            let layout = [
                Some("x y z"),
                flags.normals.then_some("nx ny nz"),
                flags.colors.then_some("r g b [a]"),
                flags.texcoords.then_some("u v"),
            ]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join(" ");
            return Err(MeshIoError::parse(
                file,
                at,
                format!(
                    "vertex {i}: expected at least {need_all} numbers ({layout}, as the header keyword announces), found {}",
                    buf.len()
                ),
            ));
        }
        let num = |t: &[u8]| {
            parse_f64(t).ok_or_else(|| {
                MeshIoError::parse(file, at, format!("vertex {i}: not a number: `{}`", show(t)))
            })
        };
        self.positions
            .push([num(buf[0])?, num(buf[1])?, num(buf[2])?]);
        let mut k = 3;
        if let Some(n) = self.normals.as_mut() {
            n.push([num(buf[3])?, num(buf[4])?, num(buf[5])?]);
            k = 6;
        }
        if let Some(c) = self.colors.as_mut() {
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
        Ok(())
    }

    /// One tokenized face line (general path): polygons fan-triangulated.
    fn face(&mut self, buf: &[&[u8]], at: Location, h: &Head, file: &Path) -> Result<()> {
        let (f, nv) = (self.fi, h.nv);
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
            self.faces.push([a, b, c]);
            b = c;
        }
        Ok(())
    }
}

/// Blanks that separate tokens on the fast paths.
#[inline(always)]
fn blanks(r: &[u8], mut i: usize) -> usize {
    // Common case first: one space, then a non-blank.
    if r.get(i) == Some(&b' ') && !matches!(r.get(i + 1), Some(b' ' | b'\t')) {
        return i + 1;
    }
    while let Some(b' ' | b'\t') = r.get(i) {
        i += 1;
    }
    i
}

/// End of a fast-path line at `i`: optional blanks and `\r`, then `\n` or
/// the end of the data. Returns the line length including the `\n`.
#[inline(always)]
fn line_end(r: &[u8], mut i: usize) -> Option<usize> {
    while let Some(b' ' | b'\t' | b'\r') = r.get(i) {
        i += 1;
    }
    match r.get(i) {
        None => Some(i),
        Some(b'\n') => Some(i + 1),
        _ => None,
    }
}

/// Fast path for a line of exactly `K` decimal numbers separated by blanks
/// (no leading blank, no comment). `None` = let the tokenizer handle it;
/// when `Some`, the values are exactly what the tokenizer + [`parse_f64`]
/// would give, since each number is a whole token parsed by the same code.
#[inline]
fn fast_floats<const K: usize>(r: &[u8]) -> Option<([f64; K], usize)> {
    let mut out = [0.0; K];
    let mut i = 0;
    for (k, o) in out.iter_mut().enumerate() {
        if k > 0 {
            let j = blanks(r, i);
            if j == i {
                return None;
            }
            i = j;
        }
        let (v, n) = crate::text::parse_f64_prefix(&r[i..])?;
        *o = v;
        i += n;
    }
    Some((out, line_end(r, i)?))
}

/// Fast path for a `3 a b c` face line with plain decimal indices in
/// `0..nv`. `None` = let the tokenizer handle it (polygons, signs, extra
/// tokens, comments, bad or out-of-range indices: it reports the error).
#[inline]
fn fast_tri(r: &[u8], nv: usize) -> Option<([u32; 3], usize)> {
    if r.first() != Some(&b'3') {
        return None;
    }
    let mut i = 1;
    let mut t = [0u32; 3];
    for o in &mut t {
        let j = blanks(r, i);
        if j == i {
            return None;
        }
        let (v, n) = crate::text::uint_prefix(r, j);
        if n == 0 || v >= nv as u64 {
            return None;
        }
        i = j + n;
        *o = v as u32;
    }
    Some((t, line_end(r, i)?))
}

/// Streaming reader behind [`crate::read_mesh`] for `.off` files: decodes
/// the file through one reused buffer cut at line boundaries (no
/// whole-file buffer), with exactly [`parse_off`]'s line logic. With more
/// than one thread in the current rayon pool, each (1 MiB) buffer is cut
/// into up to `4 × threads` (≤ 8) parts decoded in parallel and merged in
/// file order ([`par`]); with one thread, a 256 KiB buffer decoded in turn.
/// Any error, or a header longer than 64 KiB, re-reads the file and runs
/// [`parse_off`], so results and errors are exactly [`parse_off`]'s.
///
/// # Errors
/// As [`parse_off`], plus [`MeshIoError::Io`].
///
/// # Performance
/// O(file size) work, one pass; allocates the output (capacities bounded by
/// the file size), the buffer (grown only for a line longer than it) and
/// per-part scratch output (≤ part bytes / 5 records, copied once). No
/// threads of its own: parts run as `rayon::join` tasks of the caller's
/// pool.
pub(crate) fn read_off_path(path: &Path) -> Result<TriMesh> {
    if let Some(mesh) = stream_off(path) {
        return Ok(mesh);
    }
    let data = crate::read_input(path)?;
    parse_off(&data, path)
}

/// The streaming path; `None` = "use the general path". With more than one
/// thread in the current rayon pool, each buffer is decoded in parallel parts
/// ([`par`]); the loop itself then runs on a pool thread (`rayon::scope`), so
/// that the parts are stolen by the pool's other threads rather than injected
/// from outside for every buffer.
fn stream_off(path: &Path) -> Option<TriMesh> {
    let threads = rayon::current_num_threads();
    if threads <= 1 {
        return stream_off_with(path, PAR_OFF);
    }
    let split = par::Split {
        pieces: (PIECES_PER_THREAD * threads).min(MAX_PIECES),
        ..PAR_OFF
    };
    rayon::scope(|_| stream_off_with(path, split))
}

/// Parts per buffer are bounded so that the scratch output stays small.
const MAX_PIECES: usize = 8;

/// Several parts per thread: a pool thread that wakes up late steals fewer
/// parts instead of holding up the buffer (rayon work stealing balances).
const PIECES_PER_THREAD: usize = 4;

/// Sequential split (one part) with the production part size.
const PAR_OFF: par::Split = par::Split {
    pieces: 1,
    min_piece: 32 * 1024,
    step: usize::MAX,
    buffer: PAR_BUFFER,
};

/// Read buffer of the parallel path (L2-resident; with 2 threads, 8 parts
/// of ~128 KiB, ~0.1 ms of decoding each). Larger than the sequential
/// [`crate::stream::CHUNK`] so that there are fewer `rayon::join` rounds
/// per file; its first fill costs ~256 page faults per call.
const PAR_BUFFER: usize = 1024 * 1024;

/// [`stream_off`] with an explicit split (tests use tiny parts).
fn stream_off_with(path: &Path, split: par::Split) -> Option<TriMesh> {
    let cap = if split.pieces > 1 {
        split.buffer
    } else {
        crate::stream::CHUNK
    };
    let mut ch = crate::stream::Chunked::open_with(path, cap)?;
    ch.fill(64 * 1024)?;
    let head = parse_head(ch.avail(), ch.len(), path).ok()?;
    // The counts line must have ended inside what was read.
    if head.body == 0 || ch.avail().get(head.body - 1) != Some(&b'\n') {
        return None;
    }
    ch.consume(head.body);
    let mut line = head.line;
    let mut body = Body::new(&head);
    let mut scratch = par::Scratch::new();
    loop {
        ch.fill_more()?;
        let avail = ch.avail();
        // At most `split.step` bytes per step if a line ends in them.
        let lim = avail.len().min(split.step);
        let seg = if ch.at_eof() && lim == avail.len() {
            lim
        } else {
            let first_after = || {
                avail[lim..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map(|k| lim + k)
            };
            match avail[..lim]
                .iter()
                .rposition(|&b| b == b'\n')
                .or_else(first_after)
            {
                Some(k) => k + 1,
                None if ch.at_eof() => avail.len(),
                None => continue, // a line longer than the buffer: grow
            }
        };
        let last = ch.at_eof() && seg == avail.len();
        let done = if split.pieces > 1 {
            par::decode(&mut body, &avail[..seg], &head, path, split, &mut scratch)?
        } else {
            let (done, l) = body.lines(&avail[..seg], line, &head, path).ok()?;
            line = l;
            done
        };
        if done {
            return Some(body.finish());
        }
        if last {
            return None; // truncated: parse_off reports it
        }
        ch.consume(seg);
    }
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

#[cfg(test)]
mod fast_path_tests;
