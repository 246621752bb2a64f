//! PLY reader (ASCII, binary little- and big-endian) and writer.
//!
//! # Accepted dialect
//! - Header: `ply`, `format ascii|binary_little_endian|binary_big_endian 1.0`,
//!   `comment`/`obj_info` lines, `element <name> <count>`,
//!   `property <type> <name>`, `property list <count type> <item type> <name>`,
//!   `end_header`; LF or CRLF. Types: `char uchar short ushort int uint float
//!   double` and the sized aliases `int8 … float64`.
//! - Element `vertex`: scalar properties `x y z` (any numeric type, any
//!   order), optional `nx ny nz` (→ [`TriMesh::normals`]) and `red green blue`
//!   (uchar as is, float/double in `[0,1]` scaled by 255, → [`TriMesh::colors`]).
//! - Element `face`: list property `vertex_indices` (or `vertex_index`, else the
//!   first list property), any count/index integer types; polygons are
//!   fan-triangulated. All other elements and properties are skipped.
//!
//! # Bounds
//! Before allocating, each element count is checked against the bytes left:
//! binary needs `count × (sum of scalar sizes + list count sizes)` bytes,
//! ASCII at least 2 bytes per property value. Every list count is checked
//! against the remaining bytes before it is read. Violations are
//! [`MeshIoError::HostileCount`] / [`MeshIoError::Truncated`].
//!
//! # Performance
//! [`crate::read_mesh`] streams binary files whose vertex element is all
//! scalars and whose face element is one `uchar`-counted `int`/`uint` list
//! through a reused 256 KiB buffer (no whole-file `Vec`, one pass, output
//! reserved exactly and bounded by the file length); any other file, and
//! every file the stream finds malformed, goes through [`parse_ply`] on the
//! whole file, so results and errors are the same. Triangle records are
//! decoded in blocks with a fused count/range check (no second pass).

use std::io::Read;
use std::path::Path;

use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_f64, parse_i64, show};
use crate::TriMesh;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &[u8]) -> Option<Scalar> {
        Some(match s {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }
    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    line: usize,
}

impl Element {
    fn min_binary_size(&self) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => s.size() as u64,
                Kind::List { count, .. } => count.size() as u64,
            })
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Le,
    Be,
}

/// Byte encoding of a written PLY file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlyEncoding {
    /// `binary_little_endian` (the default: compact, fast, widely read).
    #[default]
    BinaryLittleEndian,
    /// `binary_big_endian`.
    BinaryBigEndian,
    /// `ascii` (shortest round-trip float formatting).
    Ascii,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    body: usize,
}

fn parse_header(data: &[u8], file: &Path) -> Result<Header> {
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let mut next_line = |pos: &mut usize| -> Option<&[u8]> {
        if *pos >= data.len() {
            return None;
        }
        let rest = &data[*pos..];
        let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        *pos += (end + 1).min(rest.len());
        line_no += 1;
        Some(rest[..end].strip_suffix(b"\r").unwrap_or(&rest[..end]))
    };
    let magic = next_line(&mut pos);
    if magic.map(|m| m.trim_ascii_end()) != Some(b"ply") {
        return Err(MeshIoError::parse(
            file,
            Location::Line(1),
            "missing `ply` magic line",
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut ln = 1usize;
    loop {
        let Some(line) = next_line(&mut pos) else {
            return Err(MeshIoError::truncated(
                file,
                Location::Line(ln + 1),
                "header without `end_header`",
            ));
        };
        ln += 1;
        let at = Location::Line(ln);
        let toks: Vec<&[u8]> = crate::text::tokens(line).collect();
        match toks.first().copied().unwrap_or(b"") {
            b"" | b"comment" | b"obj_info" => {}
            b"format" => {
                encoding = Some(match toks.get(1).copied() {
                    Some(b"ascii") => Encoding::Ascii,
                    Some(b"binary_little_endian") => Encoding::Le,
                    Some(b"binary_big_endian") => Encoding::Be,
                    _ => {
                        return Err(MeshIoError::parse(
                            file,
                            at,
                            format!("unknown format line `{}`", show(line)),
                        ))
                    }
                });
            }
            b"element" => {
                let (Some(name), Some(c)) = (toks.get(1), toks.get(2)) else {
                    return Err(MeshIoError::parse(
                        file,
                        at,
                        "`element` needs a name and a count",
                    ));
                };
                let count = crate::text::parse_u64(c).ok_or_else(|| {
                    MeshIoError::parse(file, at, format!("bad element count `{}`", show(c)))
                })?;
                elements.push(Element {
                    name: String::from_utf8_lossy(name).into_owned(),
                    count,
                    props: Vec::new(),
                    line: ln,
                });
            }
            b"property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(MeshIoError::parse(
                        file,
                        at,
                        "`property` before any `element`",
                    ));
                };
                let bad =
                    || MeshIoError::parse(file, at, format!("bad property line `{}`", show(line)));
                let (kind, name) = if toks.get(1) == Some(&&b"list"[..]) {
                    let count = toks.get(2).and_then(|t| Scalar::parse(t)).ok_or_else(bad)?;
                    let item = toks.get(3).and_then(|t| Scalar::parse(t)).ok_or_else(bad)?;
                    if count.is_float() {
                        return Err(bad());
                    }
                    (Kind::List { count, item }, toks.get(4).ok_or_else(bad)?)
                } else {
                    let s = toks.get(1).and_then(|t| Scalar::parse(t)).ok_or_else(bad)?;
                    (Kind::Scalar(s), toks.get(2).ok_or_else(bad)?)
                };
                let name = String::from_utf8_lossy(name).into_owned();
                // Two properties of one name make the file ambiguous (which
                // `x` is the coordinate?): refused, not resolved silently.
                if el.props.iter().any(|p| p.name == name) {
                    return Err(MeshIoError::parse(
                        file,
                        at,
                        format!(
                            "duplicate property `{}` in element `{}`",
                            show(name.as_bytes()),
                            el.name
                        ),
                    ));
                }
                el.props.push(Property { name, kind });
            }
            b"end_header" => break,
            other => {
                return Err(MeshIoError::parse(
                    file,
                    at,
                    format!("unknown header keyword `{}`", show(other)),
                ))
            }
        }
    }
    let encoding = encoding
        .ok_or_else(|| MeshIoError::parse(file, Location::Line(2), "missing `format` line"))?;
    Ok(Header {
        encoding,
        elements,
        body: pos,
    })
}

/// Where the vertex/face data we want lives in the element lists.
struct Roles {
    vertex: Option<usize>,
    xyz: [usize; 3],
    normal: Option<[usize; 3]>,
    color: Option<[usize; 3]>,
    uv: Option<[usize; 2]>,
    face: Option<usize>,
    face_list: usize,
}

fn find_roles(h: &Header, file: &Path) -> Result<Roles> {
    let vertex = h.elements.iter().position(|e| e.name == "vertex");
    let face = h.elements.iter().position(|e| e.name == "face");
    let mut roles = Roles {
        vertex,
        xyz: [0; 3],
        normal: None,
        color: None,
        uv: None,
        face,
        face_list: 0,
    };
    if let Some(v) = vertex {
        let el = &h.elements[v];
        let find = |n: &str| {
            el.props
                .iter()
                .position(|p| p.name == n && matches!(p.kind, Kind::Scalar(_)))
        };
        let (Some(x), Some(y), Some(z)) = (find("x"), find("y"), find("z")) else {
            return Err(MeshIoError::parse(
                file,
                Location::Line(el.line),
                "element `vertex` lacks scalar properties x, y, z",
            ));
        };
        roles.xyz = [x, y, z];
        if let (Some(a), Some(b), Some(c)) = (find("nx"), find("ny"), find("nz")) {
            roles.normal = Some([a, b, c]);
        }
        if let (Some(a), Some(b), Some(c)) = (find("red"), find("green"), find("blue")) {
            roles.color = Some([a, b, c]);
        }
        roles.uv = [("u", "v"), ("s", "t"), ("texture_u", "texture_v")]
            .iter()
            .find_map(|(a, b)| Some([find(a)?, find(b)?]));
    }
    if let Some(f) = face {
        let el = &h.elements[f];
        let is_list = |p: &Property| matches!(p.kind, Kind::List { .. });
        roles.face_list = el
            .props
            .iter()
            .position(|p| is_list(p) && (p.name == "vertex_indices" || p.name == "vertex_index"))
            .or_else(|| el.props.iter().position(is_list))
            .ok_or_else(|| {
                MeshIoError::parse(
                    file,
                    Location::Line(el.line),
                    "element `face` has no list property",
                )
            })?;
        if let Kind::List { item, .. } = el.props[roles.face_list].kind {
            if item.is_float() {
                return Err(MeshIoError::parse(
                    file,
                    Location::Line(el.line),
                    "face index list has a float type",
                ));
            }
        }
        if vertex.is_none() && el.count > 0 {
            return Err(MeshIoError::parse(
                file,
                Location::Line(el.line),
                "faces without a `vertex` element",
            ));
        }
    }
    Ok(roles)
}

/// A value read from the body: integers stay exact.
#[derive(Clone, Copy)]
enum Val {
    I(i64),
    F(f64),
}

impl Val {
    fn f64(self) -> f64 {
        match self {
            Val::I(i) => i as f64,
            Val::F(f) => f,
        }
    }
}

/// Sink for decoded values, so ASCII and binary share the element logic.
trait Source {
    fn scalar(&mut self, s: Scalar) -> Result<Val>;
    /// Reads a list count and checks that `count` items of `item` can fit.
    fn list_count(&mut self, count: Scalar, item: Scalar) -> Result<u64>;
    fn skip_scalars(&mut self, s: Scalar, n: u64) -> Result<()> {
        for _ in 0..n {
            self.scalar(s)?;
        }
        Ok(())
    }
    fn at(&self) -> Location;
    fn file(&self) -> &Path;
}

struct Bin<'a> {
    data: &'a [u8],
    pos: usize,
    be: bool,
    file: &'a Path,
}

impl Bin<'_> {
    #[inline]
    fn take<const N: usize>(&mut self) -> Result<[u8; N]> {
        match self.data.get(self.pos..self.pos + N) {
            Some(s) => {
                self.pos += N;
                let mut a = [0u8; N];
                a.copy_from_slice(s);
                if self.be {
                    a.reverse();
                }
                Ok(a)
            }
            None => Err(MeshIoError::truncated(
                self.file,
                Location::Byte(self.pos as u64),
                "binary PLY body ends mid-element",
            )),
        }
    }
}

impl Source for Bin<'_> {
    #[inline]
    fn scalar(&mut self, s: Scalar) -> Result<Val> {
        Ok(match s {
            Scalar::I8 => Val::I(i8::from_le_bytes(self.take()?) as i64),
            Scalar::U8 => Val::I(self.take::<1>()?[0] as i64),
            Scalar::I16 => Val::I(i16::from_le_bytes(self.take()?) as i64),
            Scalar::U16 => Val::I(u16::from_le_bytes(self.take()?) as i64),
            Scalar::I32 => Val::I(i32::from_le_bytes(self.take()?) as i64),
            Scalar::U32 => Val::I(u32::from_le_bytes(self.take()?) as i64),
            Scalar::F32 => Val::F(f32::from_le_bytes(self.take()?) as f64),
            Scalar::F64 => Val::F(f64::from_le_bytes(self.take()?)),
        })
    }
    fn list_count(&mut self, count: Scalar, item: Scalar) -> Result<u64> {
        let at = self.pos;
        let n = match self.scalar(count)? {
            Val::I(i) if i >= 0 => i as u64,
            _ => {
                return Err(MeshIoError::parse(
                    self.file,
                    Location::Byte(at as u64),
                    "negative list count",
                ))
            }
        };
        let left = (self.data.len() - self.pos) as u64;
        if n.saturating_mul(item.size() as u64) > left {
            return Err(MeshIoError::HostileCount {
                file: self.file.to_path_buf(),
                at: Location::Byte(at as u64),
                what: "list items".into(),
                claimed: n,
                available: left,
                min_bytes_each: item.size() as u64,
            });
        }
        Ok(n)
    }
    fn skip_scalars(&mut self, s: Scalar, n: u64) -> Result<()> {
        // list_count has checked the bound already; checked anyway.
        let bytes = (n as usize).saturating_mul(s.size());
        if bytes > self.data.len() - self.pos {
            return Err(MeshIoError::truncated(
                self.file,
                Location::Byte(self.pos as u64),
                "binary PLY body ends mid-list",
            ));
        }
        self.pos += bytes;
        Ok(())
    }
    fn at(&self) -> Location {
        Location::Byte(self.pos as u64)
    }
    fn file(&self) -> &Path {
        self.file
    }
}

struct Ascii<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    file: &'a Path,
}

impl<'a> Ascii<'a> {
    fn token(&mut self) -> Result<&'a [u8]> {
        let d = self.data;
        while self.pos < d.len() && d[self.pos].is_ascii_whitespace() {
            if d[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < d.len() && !d[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(MeshIoError::truncated(
                self.file,
                Location::Line(self.line),
                "ASCII PLY body ends mid-element",
            ));
        }
        Ok(&d[start..self.pos])
    }
}

impl Source for Ascii<'_> {
    fn scalar(&mut self, s: Scalar) -> Result<Val> {
        let t = self.token()?;
        let bad = |me: &Self| {
            MeshIoError::parse(
                me.file,
                Location::Line(me.line),
                format!("bad number `{}`", show(t)),
            )
        };
        if s.is_float() {
            let v = parse_f64(t).ok_or_else(|| bad(self))?;
            Ok(Val::F(if s == Scalar::F32 { v as f32 as f64 } else { v }))
        } else {
            Ok(Val::I(parse_i64(t).ok_or_else(|| bad(self))?))
        }
    }
    fn list_count(&mut self, count: Scalar, _item: Scalar) -> Result<u64> {
        let n = match self.scalar(count)? {
            Val::I(i) if i >= 0 => i as u64,
            _ => {
                return Err(MeshIoError::parse(
                    self.file,
                    Location::Line(self.line),
                    "negative list count",
                ))
            }
        };
        let left = (self.data.len() - self.pos) as u64;
        if n.saturating_mul(2) > left + 1 {
            return Err(MeshIoError::HostileCount {
                file: self.file.to_path_buf(),
                at: Location::Line(self.line),
                what: "list items".into(),
                claimed: n,
                available: left,
                min_bytes_each: 2,
            });
        }
        Ok(n)
    }
    fn at(&self) -> Location {
        Location::Line(self.line)
    }
    fn file(&self) -> &Path {
        self.file
    }
}

/// Parses a PLY file (any encoding) from memory. `name` is used in errors.
///
/// # Errors
/// [`MeshIoError::Parse`] (bad header, numbers), [`MeshIoError::Truncated`]
/// (body shorter than announced, including binary files cut mid-element),
/// [`MeshIoError::HostileCount`], [`MeshIoError::IndexOutOfRange`].
///
/// # Performance
/// One pass, O(file size); binary vertex elements with only scalar
/// properties are decoded with a fixed-stride fast path.
pub fn parse_ply(data: &[u8], name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let h = parse_header(data, file)?;
    let roles = find_roles(&h, file)?;
    let remaining = (data.len() - h.body) as u64;
    let mut need: u128 = 0;
    for el in &h.elements {
        let each = match h.encoding {
            Encoding::Ascii => 2 * el.props.len() as u64,
            _ => el.min_binary_size(),
        };
        need += el.count as u128 * each as u128;
        if need > remaining as u128 + 1 {
            return Err(MeshIoError::HostileCount {
                file: file.to_path_buf(),
                at: Location::Line(el.line),
                what: format!("`{}` elements", el.name),
                claimed: el.count,
                available: remaining,
                min_bytes_each: each,
            });
        }
    }
    let nv = roles.vertex.map_or(0, |v| h.elements[v].count);
    if nv > u32::MAX as u64 {
        return Err(MeshIoError::unsupported(file, "more than 2^32-1 vertices"));
    }
    let mut mesh = TriMesh::default();
    match h.encoding {
        Encoding::Ascii => {
            let mut src = Ascii {
                data,
                pos: h.body,
                line: 1 + data[..h.body].iter().filter(|&&b| b == b'\n').count(),
                file,
            };
            read_elements(&h, &roles, &mut src, &mut mesh)?;
        }
        enc => {
            let mut src = Bin {
                data,
                pos: h.body,
                be: enc == Encoding::Be,
                file,
            };
            read_elements(&h, &roles, &mut src, &mut mesh)?;
        }
    }
    Ok(mesh)
}

trait FastPaths {
    fn fast_vertices(
        &mut self,
        _el: &Element,
        _roles: &Roles,
        _mesh: &mut TriMesh,
    ) -> Result<bool> {
        Ok(false)
    }
    fn fast_faces(&mut self, _el: &Element, _nv: usize, _mesh: &mut TriMesh) -> Result<bool> {
        Ok(false)
    }
}

impl FastPaths for Ascii<'_> {}

#[inline(always)]
fn scalar_at(d: &[u8], ty: Scalar, be: bool) -> f64 {
    macro_rules! rd {
        ($t:ty, $n:expr) => {{
            let mut a = [0u8; $n];
            a.copy_from_slice(&d[..$n]);
            if be {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            }
        }};
    }
    match ty {
        Scalar::I8 => d[0] as i8 as f64,
        Scalar::U8 => d[0] as f64,
        Scalar::I16 => rd!(i16, 2) as f64,
        Scalar::U16 => rd!(u16, 2) as f64,
        Scalar::I32 => rd!(i32, 4) as f64,
        Scalar::U32 => rd!(u32, 4) as f64,
        Scalar::F32 => rd!(f32, 4) as f64,
        Scalar::F64 => rd!(f64, 8),
    }
}

/// Decodes `uchar 3` + three 32-bit indices records (`body.len()` a multiple
/// of 13) into `out`; returns whether every record had count 3 and all
/// indices are `< nv` (i32 negatives read as huge u32 and fail). When it
/// returns `false` the caller truncates `out` and locates the problem.
///
/// Blocks of 512 records are decoded into a stack buffer (count check fused,
/// no loop-carried max), range-checked with one branch-free vectorisable
/// pass over the L1-resident block, then appended: ~1.4 ns per record here
/// against ~2.1 ns for a per-record max.
#[inline(never)]
fn decode_tris<const BE: bool>(body: &[u8], nv: u32, out: &mut Vec<[u32; 3]>) -> bool {
    const B: usize = 512;
    let rd = |r: &[u8; 13], o: usize| {
        let a = [r[o], r[o + 1], r[o + 2], r[o + 3]];
        if BE {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    let mut bad = 0u32;
    let mut block = [[0u32; 3]; B];
    for blk in body.chunks(13 * B) {
        let n = blk.len() / 13;
        let mut c = 0u8;
        for (r, o) in blk.chunks_exact(13).zip(block.iter_mut()) {
            let Ok(r) = <&[u8; 13]>::try_from(r) else {
                continue; // unreachable: chunks_exact(13)
            };
            c |= r[0] ^ 3;
            *o = [rd(r, 1), rd(r, 5), rd(r, 9)];
        }
        let done = &block[..n];
        bad |= c as u32;
        bad |= done
            .as_flattened()
            .iter()
            .fold(0u32, |a, &x| a | (x >= nv) as u32);
        out.extend_from_slice(done);
    }
    bad == 0
}

/// Byte layout of a binary vertex element whose properties are all scalars:
/// `(offset, type)` of each wanted value inside one fixed-size record.
struct VertexLayout {
    stride: usize,
    xyz: [(usize, Scalar); 3],
    normal: Option<[(usize, Scalar); 3]>,
    color: Option<[(usize, Scalar); 3]>,
    uv: Option<[(usize, Scalar); 2]>,
    be: bool,
}

impl VertexLayout {
    /// `None` if the element has a list property (no fixed stride).
    fn new(el: &Element, roles: &Roles, be: bool) -> Option<VertexLayout> {
        let mut offs = Vec::with_capacity(el.props.len());
        let mut stride = 0usize;
        for p in &el.props {
            let Kind::Scalar(s) = p.kind else {
                return None;
            };
            offs.push((stride, s));
            stride += s.size();
        }
        Some(VertexLayout {
            stride,
            xyz: roles.xyz.map(|i| offs[i]),
            normal: roles.normal.map(|idx| idx.map(|i| offs[i])),
            color: roles.color.map(|idx| idx.map(|i| offs[i])),
            uv: roles.uv.map(|idx| idx.map(|i| offs[i])),
            be,
        })
    }

    /// Output vectors with room for `n` vertices (the caller has bounded `n`
    /// by the file size).
    fn start(&self, n: usize, mesh: &mut TriMesh) {
        mesh.positions = Vec::with_capacity(n);
        mesh.normals = self.normal.map(|_| Vec::with_capacity(n));
        mesh.colors = self.color.map(|_| Vec::with_capacity(n));
        mesh.uvs = self.uv.map(|_| Vec::with_capacity(n));
    }

    /// Appends the vertices of `body` (`body.len()` a multiple of the
    /// stride; a trailing partial record is ignored). One pass per output
    /// array, O(body.len()); positions stored as x,y,z `float`/`double` at
    /// the start of the record take a dispatch-free path.
    fn decode(&self, body: &[u8], mesh: &mut TriMesh) {
        let (stride, be) = (self.stride, self.be);
        let [ox, oy, oz] = self.xyz;
        let pos = &mut mesh.positions;
        use Scalar::{F32, F64};
        match (be, ox, oy, oz) {
            (false, (0, F32), (4, F32), (8, F32)) => {
                pos.extend(body.chunks_exact(stride).map(|c| {
                    let c: &[u8; 12] = c[..12].try_into().unwrap_or(&[0; 12]);
                    let f =
                        |o: usize| f32::from_le_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]) as f64;
                    [f(0), f(4), f(8)]
                }))
            }
            (true, (0, F32), (4, F32), (8, F32)) => {
                pos.extend(body.chunks_exact(stride).map(|c| {
                    let c: &[u8; 12] = c[..12].try_into().unwrap_or(&[0; 12]);
                    let f =
                        |o: usize| f32::from_be_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]) as f64;
                    [f(0), f(4), f(8)]
                }))
            }
            (false, (0, F64), (8, F64), (16, F64)) => {
                pos.extend(body.chunks_exact(stride).map(|c| {
                    let c: &[u8; 24] = c[..24].try_into().unwrap_or(&[0; 24]);
                    let f = |o: usize| {
                        let mut a = [0u8; 8];
                        a.copy_from_slice(&c[o..o + 8]);
                        f64::from_le_bytes(a)
                    };
                    [f(0), f(8), f(16)]
                }))
            }
            (true, (0, F64), (8, F64), (16, F64)) => {
                pos.extend(body.chunks_exact(stride).map(|c| {
                    let c: &[u8; 24] = c[..24].try_into().unwrap_or(&[0; 24]);
                    let f = |o: usize| {
                        let mut a = [0u8; 8];
                        a.copy_from_slice(&c[o..o + 8]);
                        f64::from_be_bytes(a)
                    };
                    [f(0), f(8), f(16)]
                }))
            }
            _ => pos.extend(
                body.chunks_exact(stride)
                    .map(|c| [ox, oy, oz].map(|(o, t)| scalar_at(&c[o..], t, be))),
            ),
        }
        if let (Some(o), Some(nrm)) = (self.normal, mesh.normals.as_mut()) {
            nrm.extend(
                body.chunks_exact(stride)
                    .map(|c| o.map(|(o, t)| scalar_at(&c[o..], t, be))),
            );
        }
        if let (Some(o), Some(uv)) = (self.uv, mesh.uvs.as_mut()) {
            uv.extend(
                body.chunks_exact(stride)
                    .map(|c| o.map(|(o, t)| scalar_at(&c[o..], t, be))),
            );
        }
        if let (Some(o), Some(col)) = (self.color, mesh.colors.as_mut()) {
            col.extend(body.chunks_exact(stride).map(|c| {
                o.map(|(o, t)| {
                    let v = scalar_at(&c[o..], t, be);
                    to_color(if t.is_float() {
                        Val::F(v)
                    } else {
                        Val::I(v as i64)
                    })
                })
            }));
        }
    }
}

impl FastPaths for Bin<'_> {
    /// Fixed-stride decoding when every vertex property is a scalar.
    fn fast_vertices(&mut self, el: &Element, roles: &Roles, mesh: &mut TriMesh) -> Result<bool> {
        let Some(layout) = VertexLayout::new(el, roles, self.be) else {
            return Ok(false);
        };
        let n = el.count as usize;
        let bytes = n * layout.stride; // bounded by the header check
        let Some(body) = self.data.get(self.pos..self.pos + bytes) else {
            return Err(MeshIoError::truncated(
                self.file,
                Location::Byte(self.data.len() as u64),
                "binary PLY body ends inside the vertex element",
            ));
        };
        layout.start(n, mesh);
        layout.decode(body, mesh);
        self.pos += bytes;
        Ok(true)
    }

    /// Faces whose only property is a `uchar`-counted 32-bit index list:
    /// triangles decoded without per-value dispatch.
    fn fast_faces(&mut self, el: &Element, nv: usize, mesh: &mut TriMesh) -> Result<bool> {
        if el.props.len() != 1 {
            return Ok(false);
        }
        let Kind::List {
            count: Scalar::U8,
            item,
        } = el.props[0].kind
        else {
            return Ok(false);
        };
        if !matches!(item, Scalar::I32 | Scalar::U32) {
            return Ok(false);
        }
        let be = self.be;
        let rd = |d: &[u8], o: usize| {
            let a = [d[o], d[o + 1], d[o + 2], d[o + 3]];
            if be {
                u32::from_be_bytes(a)
            } else {
                u32::from_le_bytes(a)
            }
        };
        mesh.faces = Vec::with_capacity(el.count as usize);
        let d = self.data;
        let mut pos = self.pos;
        // All-triangle body: one optimistic decode pass, validated at the end.
        let tri_bytes = el.count as usize * 13; // bounded by the header check
        if let Some(body) = d.get(pos..pos + tri_bytes) {
            let ok = if be {
                decode_tris::<true>(body, nv as u32, &mut mesh.faces)
            } else {
                decode_tris::<false>(body, nv as u32, &mut mesh.faces)
            };
            if ok {
                self.pos = pos + tri_bytes;
                return Ok(true);
            }
            mesh.faces.clear(); // fall back to locate the polygon / bad index
        }
        for fi in 0..el.count {
            match d.get(pos..pos + 13) {
                Some(rec) if rec[0] == 3 => {
                    let t = [rd(rec, 1), rd(rec, 5), rd(rec, 9)];
                    // i32 negatives become huge u32: caught by the same test.
                    if t.iter().any(|&v| v as usize >= nv) {
                        let k = t.iter().position(|&v| v as usize >= nv).unwrap_or(0);
                        let v = if item == Scalar::I32 {
                            t[k] as i32 as i64
                        } else {
                            t[k] as i64
                        };
                        return Err(MeshIoError::IndexOutOfRange {
                            file: self.file.to_path_buf(),
                            at: Location::Byte((pos + 1 + 4 * k) as u64),
                            index: v,
                            n: nv,
                        });
                    }
                    mesh.faces.push(t);
                    pos += 13;
                }
                _ => {
                    // Polygon, degenerate count or truncation: generic path
                    // for this one face.
                    self.pos = pos;
                    let mut one = el.clone();
                    one.count = 1;
                    let mut tmp = TriMesh::default();
                    read_faces(&one, 0, nv, self, &mut tmp).map_err(|e| match e {
                        MeshIoError::Parse { file, at, msg } => MeshIoError::Parse {
                            file,
                            at,
                            msg: msg.replacen("face 0", &format!("face {fi}"), 1),
                        },
                        e => e,
                    })?;
                    mesh.faces.extend(tmp.faces);
                    pos = self.pos;
                }
            }
        }
        self.pos = pos;
        Ok(true)
    }
}

/// Decodes the whole face records at the start of `buf` (at most `max`
/// records, `uchar` count + 32-bit indices of type `item`), fan-triangulating
/// polygons into `out`. Returns `(bytes used, records read)`, or `None` if a
/// record has fewer than 3 vertices or an index outside `0..nv` (the caller
/// then lets the general parser report it). A record cut by the end of `buf`
/// is left for the next call. Cost: O(bytes used).
fn face_batch(
    buf: &[u8],
    max: usize,
    be: bool,
    nv: usize,
    out: &mut Vec<[u32; 3]>,
) -> Option<(usize, usize)> {
    // Optimistic all-triangle pass over the whole 13-byte records.
    let n = (buf.len() / 13).min(max);
    let mark = out.len();
    let ok = if be {
        decode_tris::<true>(&buf[..n * 13], nv as u32, out)
    } else {
        decode_tris::<false>(&buf[..n * 13], nv as u32, out)
    };
    if ok {
        return Some((n * 13, n));
    }
    out.truncate(mark);
    // Record by record (polygons, or locating the bad record).
    let rd = |o: usize| {
        let a = [buf[o], buf[o + 1], buf[o + 2], buf[o + 3]];
        if be {
            u32::from_be_bytes(a)
        } else {
            u32::from_le_bytes(a)
        }
    };
    let (mut p, mut read) = (0usize, 0usize);
    while read < max && p < buf.len() {
        let k = buf[p] as usize;
        if p + 1 + 4 * k > buf.len() {
            break;
        }
        if k < 3 {
            return None;
        }
        let v0 = rd(p + 1);
        let mut prev = rd(p + 5);
        if v0 as usize >= nv || prev as usize >= nv {
            return None;
        }
        for j in 2..k {
            let c = rd(p + 1 + 4 * j);
            // i32 negatives read as huge u32 and fail the same test.
            if c as usize >= nv {
                return None;
            }
            out.push([v0, prev, c]);
            prev = c;
        }
        p += 1 + 4 * k;
        read += 1;
    }
    Some((p, read))
}

/// Streaming reader behind [`crate::read_mesh`] for `.ply` files.
///
/// Binary files whose vertex element has only scalar properties and whose
/// face element is a single `uchar`-counted `int`/`uint` index list are
/// decoded from a reused [`crate::stream::CHUNK`]-byte buffer straight into
/// the output (no whole-file buffer, one pass). Everything else — ASCII,
/// other layouts, extra elements with data, and every malformed, truncated
/// or hostile file — is read fully and handed to [`parse_ply`], so results
/// and errors are exactly those of [`parse_ply`].
///
/// # Errors
/// As [`parse_ply`], plus [`MeshIoError::Io`].
///
/// # Performance
/// O(file size), one read of each byte; allocates the output (capacities
/// bounded by the file size) and one 256 KiB buffer.
pub(crate) fn read_ply_path(path: &Path) -> Result<TriMesh> {
    if let Some(mesh) = stream_ply(path) {
        return Ok(mesh);
    }
    let data = crate::read_input(path)?;
    parse_ply(&data, path)
}

/// The streaming fast path; `None` = "use the general path".
fn stream_ply(path: &Path) -> Option<TriMesh> {
    let mut ch = crate::stream::Chunked::open(path)?;
    ch.fill(64 * 1024)?;
    let h = parse_header(ch.avail(), path).ok()?;
    // The header must have ended with a newline inside what was read (else a
    // longer read could place `end_header` or the body elsewhere).
    if h.body == 0 || ch.avail().get(h.body - 1) != Some(&b'\n') {
        return None;
    }
    let be = match h.encoding {
        Encoding::Ascii => return None,
        Encoding::Le => false,
        Encoding::Be => true,
    };
    let roles = find_roles(&h, path).ok()?;
    // Same bound as `parse_ply`, against the file length.
    let remaining = ch.len().checked_sub(h.body as u64)?;
    let mut need: u128 = 0;
    for el in &h.elements {
        need += el.count as u128 * el.min_binary_size() as u128;
    }
    if need > remaining as u128 + 1 {
        return None;
    }
    let nv = roles.vertex.map_or(0, |v| h.elements[v].count);
    if nv > u32::MAX as u64 {
        return None;
    }
    let nv = nv as usize;
    ch.consume(h.body);
    let mut mesh = TriMesh::default();
    for (ei, el) in h.elements.iter().enumerate() {
        if el.props.is_empty() {
            continue;
        }
        let n = el.count as usize; // bounded by `need` above
        if Some(ei) == roles.vertex {
            let layout = VertexLayout::new(el, &roles, be)?;
            let stride = layout.stride;
            layout.start(n, &mut mesh);
            let mut left = n;
            while left > 0 {
                let got = ch.fill(stride.max(crate::stream::CHUNK / 2))?;
                let k = (got / stride.max(1)).min(left);
                if k == 0 {
                    return None; // truncated
                }
                layout.decode(&ch.avail()[..k * stride], &mut mesh);
                ch.consume(k * stride);
                left -= k;
            }
        } else if Some(ei) == roles.face {
            let [p] = el.props.as_slice() else {
                return None;
            };
            if !matches!(
                p.kind,
                Kind::List {
                    count: Scalar::U8,
                    item: Scalar::I32 | Scalar::U32
                }
            ) {
                return None;
            }
            mesh.faces = Vec::with_capacity(n);
            let mut left = n;
            while left > 0 {
                ch.fill(1 + 4 * 255)?;
                let (used, read) = face_batch(ch.avail(), left, be, nv, &mut mesh.faces)?;
                if read == 0 {
                    return None; // truncated
                }
                ch.consume(used);
                left -= read;
            }
        } else {
            return None;
        }
    }
    Some(mesh)
}

fn read_elements<S: Source + FastPaths>(
    h: &Header,
    roles: &Roles,
    src: &mut S,
    mesh: &mut TriMesh,
) -> Result<()> {
    let nv = roles.vertex.map_or(0, |v| h.elements[v].count) as usize;
    for (ei, el) in h.elements.iter().enumerate() {
        if el.props.is_empty() {
            continue;
        }
        if Some(ei) == roles.vertex {
            if !src.fast_vertices(el, roles, mesh)? {
                read_vertices(el, roles, src, mesh)?;
            }
        } else if Some(ei) == roles.face {
            if !src.fast_faces(el, nv, mesh)? {
                read_faces(el, roles.face_list, nv, src, mesh)?;
            }
        } else {
            for _ in 0..el.count {
                skip_instance(el, src)?;
            }
        }
    }
    Ok(())
}

fn skip_instance<S: Source>(el: &Element, src: &mut S) -> Result<()> {
    for p in &el.props {
        match p.kind {
            Kind::Scalar(s) => {
                src.scalar(s)?;
            }
            Kind::List { count, item } => {
                let n = src.list_count(count, item)?;
                src.skip_scalars(item, n)?;
            }
        }
    }
    Ok(())
}

fn to_color(v: Val) -> u8 {
    match v {
        Val::I(i) => i.clamp(0, 255) as u8,
        Val::F(f) => (f.clamp(0.0, 1.0) * 255.0).round() as u8,
    }
}

fn read_vertices<S: Source>(
    el: &Element,
    roles: &Roles,
    src: &mut S,
    mesh: &mut TriMesh,
) -> Result<()> {
    let n = el.count as usize;
    mesh.positions = Vec::with_capacity(n);
    let mut normals = roles.normal.map(|_| Vec::with_capacity(n));
    let mut colors = roles.color.map(|_| Vec::with_capacity(n));
    let mut uvs = roles.uv.map(|_| Vec::with_capacity(n));
    let mut vals: Vec<Val> = vec![Val::I(0); el.props.len()];
    for _ in 0..n {
        for (p, v) in el.props.iter().zip(vals.iter_mut()) {
            match p.kind {
                Kind::Scalar(s) => *v = src.scalar(s)?,
                Kind::List { count, item } => {
                    let k = src.list_count(count, item)?;
                    src.skip_scalars(item, k)?;
                }
            }
        }
        mesh.positions.push(roles.xyz.map(|i| vals[i].f64()));
        if let (Some(nrm), Some(idx)) = (normals.as_mut(), roles.normal) {
            nrm.push(idx.map(|i| vals[i].f64()));
        }
        if let (Some(col), Some(idx)) = (colors.as_mut(), roles.color) {
            col.push(idx.map(|i| to_color(vals[i])));
        }
        if let (Some(uv), Some(idx)) = (uvs.as_mut(), roles.uv) {
            uv.push(idx.map(|i| vals[i].f64()));
        }
    }
    mesh.normals = normals;
    mesh.colors = colors;
    mesh.uvs = uvs;
    Ok(())
}

fn read_faces<S: Source>(
    el: &Element,
    list: usize,
    nv: usize,
    src: &mut S,
    mesh: &mut TriMesh,
) -> Result<()> {
    mesh.faces = Vec::with_capacity(el.count as usize);
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    for fi in 0..el.count {
        for (pi, p) in el.props.iter().enumerate() {
            match p.kind {
                Kind::Scalar(s) => {
                    src.scalar(s)?;
                }
                Kind::List { count, item } if pi == list => {
                    let at = src.at();
                    let k = src.list_count(count, item)?;
                    if k < 3 {
                        return Err(MeshIoError::parse(
                            src.file(),
                            at,
                            format!("face {fi}: {k} vertices (need at least 3)"),
                        ));
                    }
                    poly.clear();
                    for _ in 0..k {
                        let at = src.at();
                        let v = match src.scalar(item)? {
                            Val::I(i) => i,
                            // float index types are rejected in the header
                            Val::F(f) => f as i64,
                        };
                        if v < 0 || v as u64 >= nv as u64 {
                            return Err(MeshIoError::IndexOutOfRange {
                                file: src.file().to_path_buf(),
                                at,
                                index: v,
                                n: nv,
                            });
                        }
                        poly.push(v as u32);
                    }
                    for j in 1..poly.len() - 1 {
                        mesh.faces.push([poly[0], poly[j], poly[j + 1]]);
                    }
                }
                Kind::List { count, item } => {
                    let k = src.list_count(count, item)?;
                    src.skip_scalars(item, k)?;
                }
            }
        }
    }
    Ok(())
}

/// Reads PLY from any reader (read fully into memory first).
///
/// # Errors
/// As [`parse_ply`], plus [`MeshIoError::Io`].
pub fn read_ply_from(mut reader: impl Read, name: impl AsRef<Path>) -> Result<TriMesh> {
    let mut data = Vec::new();
    reader
        .read_to_end(&mut data)
        .map_err(|e| MeshIoError::io(name.as_ref(), e))?;
    parse_ply(&data, name)
}

mod write;
pub use write::write_ply_to;

#[cfg(test)]
mod stream_tests;
