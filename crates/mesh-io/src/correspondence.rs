//! Correspondence files: `.vts` (1-based), plain 0-based vertex maps, and the
//! self-describing `adjmap-map` format, plus ground truth from `.vts` pairs.
//!
//! # Formats
//! | format | one line per | index base | header |
//! |---|---|---|---|
//! | `.vts` (FAUST_r, TOSCA_r, SCAPE_a) | entry `k` | **1** | none |
//! | plain vertex map (pyFM `lion2cat`) | source vertex `i` | 0 | none |
//! | `adjmap-map` (ours) | source vertex `i` | given | `# adjmap-map v1 from=<n_from> to=<n_to> base=<0\|1>` |
//! | pair list (`test_pairs_in_this_split.txt`, `test_pairs.txt`) | pair of shape names | — | none |
//! | landmarks (`adjmap match --landmarks`) | pair `src tgt` | 0 | none (`#` comments) |
//!
//! All readers return **0-based** `u32` indices. Each non-empty line holds one
//! integer (surrounding whitespace and CRLF allowed); blank lines are only
//! allowed at the end of the file, so line `k` is always entry `k`.
//! When a vertex count is given every index is checked against it
//! ([`MeshIoError::IndexOutOfRange`] with the line number).
//!
//! ## `adjmap-map` v1
//! ```text
//! # adjmap-map v1 from=4 to=3 base=0
//! 0
//! 2
//! 2
//! 1
//! ```
//! It stores a pointwise map `T: from → to`: line `i` after the header is
//! `T(i)`, an index into the `to` shape, written in base `base`. There are
//! exactly `n_from` entries, each `< n_to`. Further `key=value` fields in the
//! header are ignored (forward compatibility); `#` lines after the header are
//! comments. In `fmap-core` terms a file with `from = Y`, `to = X` is the
//! `PointMap { target, n_target: n_X }` that induces `C_{X,Y}` (`k_Y × k_X`).

use std::io::Write;
use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_i64, show};

/// A pointwise map `T: from → to` with its shape sizes, as stored in an
/// `adjmap-map` file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MapFile {
    /// Number of vertices of the source shape (`= target.len()`).
    pub n_from: usize,
    /// Number of vertices of the target shape (every entry is `< n_to`).
    pub n_to: usize,
    /// `target[i] = T(i)`, 0-based.
    pub target: Vec<u32>,
}

/// Parses index lines starting at `first_line` (1-based line number of the
/// first line of `data`), subtracting `base`, checking `< n` when given.
fn parse_index_lines(
    data: &[u8],
    file: &Path,
    first_line: usize,
    base: i64,
    n: Option<usize>,
    allow_comments: bool,
    header_limit: bool,
) -> Result<Vec<u32>> {
    let mut out = Vec::with_capacity(data.len() / 2);
    let mut blank_at: Option<usize> = None;
    for (k, raw) in data.split(|&b| b == b'\n').enumerate() {
        let ln = first_line + k;
        let line = raw.trim_ascii();
        if line.is_empty() {
            blank_at.get_or_insert(ln);
            continue;
        }
        if allow_comments && line.starts_with(b"#") {
            continue;
        }
        if let Some(b) = blank_at {
            return Err(MeshIoError::parse(
                file,
                Location::Line(b),
                "blank line inside an index list (entries must be consecutive lines)",
            ));
        }
        let at = Location::Line(ln);
        let v = parse_i64(line).ok_or_else(|| {
            MeshIoError::parse(
                file,
                at,
                format!("expected one integer, found `{}`", show(line)),
            )
        })?;
        let v0 = v - base;
        let limit = n.unwrap_or(u32::MAX as usize) as i64;
        if base == 1 && v == 0 {
            return Err(MeshIoError::parse(
                file,
                at,
                "index 0 in a 1-based file (.vts entries count vertices from 1); \
                 if this is a 0-based map, do not name it .vts",
            ));
        }
        if v < 0 {
            return Err(MeshIoError::parse(
                file,
                at,
                format!("negative index {v} (indices are vertex numbers, base {base})"),
            ));
        }
        if header_limit && v0 >= limit {
            return Err(MeshIoError::parse(
                file,
                at,
                format!(
                    "entry {} is {v} but the header declares to={limit}: every entry must be below {} (base {base})",
                    out.len(),
                    limit + base
                ),
            ));
        }
        if v0 < 0 || v0 >= limit {
            return Err(MeshIoError::IndexOutOfRange {
                file: file.to_path_buf(),
                at,
                index: v0,
                n: n.unwrap_or(u32::MAX as usize),
            });
        }
        out.push(v0 as u32);
    }
    Ok(out)
}

fn read_file(path: &Path) -> Result<Vec<u8>> {
    crate::read_input(path)
}

/// Parses a whitespace-separated table: one record per line with as many
/// fields as one of `widths`, in file order; blank lines and `#` comment
/// lines are skipped. Fields are returned as written (no path or name
/// check). `what` describes a record for the error message ("two shape
/// names"). Cost `O(len(data))`.
///
/// # Errors
/// [`MeshIoError::Parse`] (with the line number) for a line whose field
/// count is not in `widths`, or text that is not UTF-8.
pub fn parse_columns(
    data: &[u8],
    name: impl AsRef<Path>,
    widths: &[usize],
    what: &str,
) -> Result<Vec<Vec<String>>> {
    let file = name.as_ref();
    let text = std::str::from_utf8(data).map_err(|e| {
        MeshIoError::parse(file, Location::Byte(e.valid_up_to() as u64), "not UTF-8")
    })?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<String> = line.split_whitespace().map(str::to_string).collect();
        if !widths.contains(&fields.len()) {
            return Err(MeshIoError::parse(
                file,
                Location::Line(k + 1),
                format!("expected {what}, found `{}`", show(line.as_bytes())),
            ));
        }
        out.push(fields);
    }
    Ok(out)
}

/// Parses a pair list (FAUST_r's `test_pairs_in_this_split.txt`): one pair
/// of whitespace-separated shape names per line, as `(first, second)` in
/// file order; blank lines and `#` comment lines are skipped. The names are
/// returned as written (no existence check; the pair is "match `first` to
/// `second`", the direction the benchmark's evaluation uses).
///
/// # Errors
/// [`MeshIoError::Parse`] (with the line number) for a line with one name
/// or more than two, or text that is not UTF-8.
pub fn parse_pair_list(data: &[u8], name: impl AsRef<Path>) -> Result<Vec<(String, String)>> {
    Ok(parse_columns(data, name, &[2], "two shape names")?
        .into_iter()
        .map(|mut f| {
            let b = f.pop().unwrap_or_default();
            (f.pop().unwrap_or_default(), b)
        })
        .collect())
}

/// Reads a pair list; see [`parse_pair_list`].
///
/// # Errors
/// As [`parse_pair_list`], plus [`MeshIoError::Io`].
pub fn read_pair_list(path: impl AsRef<Path>) -> Result<Vec<(String, String)>> {
    let path = path.as_ref();
    parse_pair_list(&read_file(path)?, path)
}

/// Parses landmark pairs `src tgt` (two 0-based vertex indices per line,
/// whitespace separated; blank lines and `#` comment lines skipped), each
/// checked against the vertex counts `n_src` and `n_tgt`; at most
/// `max_pairs` pairs.
///
/// # Errors
/// [`MeshIoError::Parse`] (with the line number) for text that is not UTF-8,
/// a line that is not two integers, an index out of range, or more than
/// `max_pairs` pairs.
pub fn parse_landmarks(
    data: &[u8],
    name: impl AsRef<Path>,
    n_src: usize,
    n_tgt: usize,
    max_pairs: usize,
) -> Result<Vec<(u32, u32)>> {
    let file = name.as_ref();
    let text = std::str::from_utf8(data).map_err(|e| {
        MeshIoError::parse(file, Location::Byte(e.valid_up_to() as u64), "not UTF-8")
    })?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let at = Location::Line(i + 1);
        if out.len() == max_pairs {
            return Err(MeshIoError::parse(
                file,
                at,
                format!(
                    "more than {max_pairs} landmark pairs (the limit of --landmarks); keep a well-spread subset"
                ),
            ));
        }
        let mut it = l.split_whitespace().map(str::parse::<u32>);
        let (Some(Ok(a)), Some(Ok(b)), None) = (it.next(), it.next(), it.next()) else {
            let shown: String = l.chars().take(60).flat_map(char::escape_debug).collect();
            return Err(MeshIoError::parse(
                file,
                at,
                format!("expected `src_vertex tgt_vertex` (two 0-based integers), found `{shown}`"),
            ));
        };
        if a as usize >= n_src || b as usize >= n_tgt {
            return Err(MeshIoError::parse(
                file,
                at,
                format!("landmark ({a}, {b}) out of range (SRC has {n_src}, TGT {n_tgt} vertices)"),
            ));
        }
        out.push((a, b));
    }
    Ok(out)
}

/// Reads a landmark file; see [`parse_landmarks`].
///
/// # Errors
/// As [`parse_landmarks`], plus [`MeshIoError::Io`] and the refusals of
/// [`crate::read_input`] (non-regular or oversized files).
pub fn read_landmarks(
    path: impl AsRef<Path>,
    n_src: usize,
    n_tgt: usize,
    max_pairs: usize,
) -> Result<Vec<(u32, u32)>> {
    let path = path.as_ref();
    parse_landmarks(&read_file(path)?, path, n_src, n_tgt, max_pairs)
}

/// Parses `.vts` text (1-based, one index per line) into 0-based indices.
/// `n_vertices`: vertex count of the shape the indices point into, if known.
///
/// # Errors
/// [`MeshIoError::Parse`] for non-integers or inner blank lines,
/// [`MeshIoError::IndexOutOfRange`] for `0` or values `> n_vertices`.
pub fn parse_vts(
    data: &[u8],
    name: impl AsRef<Path>,
    n_vertices: Option<usize>,
) -> Result<Vec<u32>> {
    parse_index_lines(data, name.as_ref(), 1, 1, n_vertices, false, false)
}

/// Reads a `.vts` file; see [`parse_vts`].
///
/// # Errors
/// As [`parse_vts`], plus [`MeshIoError::Io`].
pub fn read_vts(path: impl AsRef<Path>, n_vertices: Option<usize>) -> Result<Vec<u32>> {
    let path = path.as_ref();
    parse_vts(&read_file(path)?, path, n_vertices)
}

/// Writes 0-based `indices` as a `.vts` file (1-based), atomically.
///
/// # Errors
/// [`MeshIoError::Io`].
pub fn write_vts(path: impl AsRef<Path>, indices: &[u32]) -> Result<()> {
    write_index_lines(path.as_ref(), None, indices, 1)
}

/// Parses a plain 0-based vertex map (line `i` = image of source vertex `i`).
/// `n_target`: vertex count of the target shape, if known.
///
/// # Errors
/// As [`parse_vts`], with base 0.
pub fn parse_vertex_map(
    data: &[u8],
    name: impl AsRef<Path>,
    n_target: Option<usize>,
) -> Result<Vec<u32>> {
    parse_index_lines(data, name.as_ref(), 1, 0, n_target, false, false)
}

/// Reads a plain 0-based vertex map file (e.g. pyFM's `lion2cat`: line `j` is
/// the cat vertex matched to lion vertex `j`).
///
/// # Errors
/// As [`parse_vertex_map`], plus [`MeshIoError::Io`].
pub fn read_vertex_map(path: impl AsRef<Path>, n_target: Option<usize>) -> Result<Vec<u32>> {
    let path = path.as_ref();
    parse_vertex_map(&read_file(path)?, path, n_target)
}

/// Writes a plain 0-based vertex map, atomically.
///
/// # Errors
/// [`MeshIoError::Io`].
pub fn write_vertex_map(path: impl AsRef<Path>, target: &[u32]) -> Result<()> {
    write_index_lines(path.as_ref(), None, target, 0)
}

fn write_index_lines(path: &Path, header: Option<String>, v: &[u32], base: u64) -> Result<()> {
    write_atomic(path, |w| {
        let io = |e| MeshIoError::io(path, e);
        if let Some(h) = &header {
            writeln!(w, "{h}").map_err(io)?;
        }
        for &i in v {
            writeln!(w, "{}", i as u64 + base).map_err(io)?;
        }
        Ok(())
    })
}

/// Parses an `adjmap-map` v1 file (format in the module docs).
///
/// # Errors
/// [`MeshIoError::Parse`] for a missing/invalid header or entries,
/// [`MeshIoError::IndexOutOfRange`] for entries `≥ to`, and a parse error if
/// the number of entries differs from `from`.
pub fn parse_map_file(data: &[u8], name: impl AsRef<Path>) -> Result<MapFile> {
    let file = name.as_ref();
    let end = data.iter().position(|&b| b == b'\n').unwrap_or(data.len());
    let head = data[..end].trim_ascii();
    let bad = |m: &str| MeshIoError::parse(file, Location::Line(1), m.to_string());
    let mut toks = crate::text::tokens(head);
    if toks.next() != Some(b"#") || toks.next() != Some(b"adjmap-map") {
        return Err(bad(
            "expected header `# adjmap-map v1 from=<n> to=<n> base=<0|1>`",
        ));
    }
    if toks.next() != Some(b"v1") {
        return Err(bad("unsupported adjmap-map version (expected v1)"));
    }
    let (mut from, mut to, mut base) = (None, None, None);
    for t in toks {
        let Some(eq) = t.iter().position(|&b| b == b'=') else {
            return Err(bad(&format!("header field `{}` is not key=value", show(t))));
        };
        let (k, v) = (&t[..eq], &t[eq + 1..]);
        let num =
            || crate::text::parse_u64(v).ok_or_else(|| bad(&format!("bad value in `{}`", show(t))));
        match k {
            b"from" => from = Some(num()?),
            b"to" => to = Some(num()?),
            b"base" => base = Some(num()?),
            _ => {}
        }
    }
    let (Some(from), Some(to), Some(base)) = (from, to, base) else {
        return Err(bad("header needs from=, to= and base="));
    };
    if base > 1 {
        return Err(bad("base must be 0 or 1"));
    }
    if to > u32::MAX as u64 || from > u32::MAX as u64 {
        return Err(bad("counts above 2^32-1"));
    }
    let rest = data.get(end + 1..).unwrap_or(&[]);
    if from.saturating_mul(2) > rest.len() as u64 + 1 {
        return Err(MeshIoError::HostileCount {
            file: file.to_path_buf(),
            at: Location::Line(1),
            what: "map entries".into(),
            claimed: from,
            available: rest.len() as u64,
            min_bytes_each: 2,
        });
    }
    let target = parse_index_lines(rest, file, 2, base as i64, Some(to as usize), true, true)?;
    if target.len() as u64 != from {
        return Err(MeshIoError::parse(
            file,
            Location::File,
            format!(
                "header says from={from} but the file has {} entries",
                target.len()
            ),
        ));
    }
    Ok(MapFile {
        n_from: from as usize,
        n_to: to as usize,
        target,
    })
}

/// Reads an `adjmap-map` v1 file.
///
/// # Errors
/// As [`parse_map_file`], plus [`MeshIoError::Io`].
pub fn read_map_file(path: impl AsRef<Path>) -> Result<MapFile> {
    let path = path.as_ref();
    parse_map_file(&read_file(path)?, path)
}

/// Writes an `adjmap-map` v1 file with `base=0`, atomically.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if `map.target.len() != map.n_from` or an
/// entry is `≥ map.n_to`; [`MeshIoError::Io`].
pub fn write_map_file(path: impl AsRef<Path>, map: &MapFile) -> Result<()> {
    let path = path.as_ref();
    if map.target.len() != map.n_from {
        return Err(MeshIoError::invalid(path, "target.len() != n_from"));
    }
    if let Some((i, &t)) = map
        .target
        .iter()
        .enumerate()
        .find(|(_, &t)| t as usize >= map.n_to)
    {
        return Err(MeshIoError::invalid(
            path,
            format!("entry {i} = {t} is not < n_to = {}", map.n_to),
        ));
    }
    let header = format!("# adjmap-map v1 from={} to={} base=0", map.n_from, map.n_to);
    write_index_lines(path, Some(header), &map.target, 0)
}

fn check_same_len(a: &[u32], b: &[u32]) -> Result<()> {
    if a.len() != b.len() {
        return Err(MeshIoError::invalid(
            "<vts pair>",
            format!("A.vts has {} entries but B.vts has {}", a.len(), b.len()),
        ));
    }
    Ok(())
}

/// Sparse ground truth from two `.vts` lists (0-based, as returned by
/// [`read_vts`]): `a_vts[k]` on shape A corresponds to `b_vts[k]` on shape B.
///
/// **Direction: returns pairs `(b, a)`, i.e. the map `B → A`** restricted to
/// the listed B vertices, one pair per entry `k` in entry order (a B vertex
/// listed twice gives two pairs).
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if the lists differ in length.
pub fn gt_pairs_from_vts(a_vts: &[u32], b_vts: &[u32]) -> Result<Vec<(u32, u32)>> {
    check_same_len(a_vts, b_vts)?;
    Ok(b_vts.iter().copied().zip(a_vts.iter().copied()).collect())
}

/// Dense ground truth `T: B → A` (`target[b] = a`, length `n_b`) from two
/// `.vts` lists, for when `b_vts` covers every vertex of B. When a B vertex
/// is listed several times the **first** entry wins. In `fmap-core` terms this
/// is `PointMap { target, n_target: n_A }` with `Y = B`, `X = A`, which induces
/// `C_{A,B}` (`k_B × k_A`).
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if the lists differ in length, an entry of
/// `b_vts` is `≥ n_b`, or some B vertex is not listed (message gives the count
/// and the first missing vertex).
pub fn gt_dense_from_vts(a_vts: &[u32], b_vts: &[u32], n_b: usize) -> Result<Vec<u32>> {
    check_same_len(a_vts, b_vts)?;
    let mut t: Vec<Option<u32>> = vec![None; n_b];
    for (&a, &b) in a_vts.iter().zip(b_vts) {
        let slot = t.get_mut(b as usize).ok_or_else(|| {
            MeshIoError::invalid(
                "<vts pair>",
                format!("B.vts entry {b} is not < n_b = {n_b}"),
            )
        })?;
        slot.get_or_insert(a);
    }
    let missing = t.iter().filter(|x| x.is_none()).count();
    if missing > 0 {
        let first = t.iter().position(|x| x.is_none()).unwrap_or(0);
        return Err(MeshIoError::invalid(
            "<vts pair>",
            format!("B.vts does not cover shape B: {missing} of {n_b} vertices missing (first: {first})"),
        ));
    }
    Ok(t.into_iter().map(|x| x.unwrap_or(0)).collect())
}
