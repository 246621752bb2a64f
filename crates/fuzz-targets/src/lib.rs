//! Fuzz entry points for every input parser of the workspace, their seed
//! corpora, and a deterministic mutator.
//!
//! One [`Target`] per parser family: the mesh formats (`off`, `ply`, `obj`,
//! `gltf` — glTF and GLB), the correspondence files (`map` — adjmap-map and
//! plain vertex maps, `vts`, `landmarks`, `pairs`) and the highlight manifest
//! (`manifest`). A target's [`Target::run`] parses one input and checks what
//! an accepted input must satisfy (in-range indices, attribute lengths, a
//! written mesh reads back with the same counts); a broken invariant is a
//! panic, exactly like a crash inside the parser, so the same function serves
//! `cargo xtask fuzz` (stable, in-process, under `catch_unwind`), the
//! cargo-fuzz targets in `fuzz/` (nightly) and the replay test of
//! `fixtures/fuzz-crashers/` (`tests/fuzz_crashers.rs`).
//!
//! Seeds are generated in code from an icosahedron with normals, colours and
//! texture coordinates (and a small plain quad mesh), written by mesh-io's
//! own writers, plus hand-written variants (comments, CRLF, quads, negative
//! OBJ indices). [`Mutator`] draws byte flips, inserts, deletes, truncations,
//! splices from another corpus entry, number replacements (huge, negative,
//! NaN, inf) and duplicated lines from a seeded splitmix64 stream: the same
//! seed gives the same inputs on every machine.

use std::path::Path;

use mesh_io::{GltfContainer, PlyEncoding, TriMesh};

/// What a target made of one input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The input parsed (and passed the target's checks).
    Accepted,
    /// The input was refused with a typed error; the string is its kind
    /// (see [`error_kind`]).
    Rejected(String),
}

/// One fuzz target: a parser family with its seed corpus.
#[derive(Clone, Copy)]
pub struct Target {
    /// Name used by `cargo xtask fuzz --target` and the crasher folders.
    pub name: &'static str,
    /// What is parsed.
    pub about: &'static str,
    /// Parses one input; panics if the parser panics or an accepted input
    /// breaks an invariant.
    pub run: fn(&[u8]) -> Outcome,
    /// Valid inputs to start mutating from (each is [`Outcome::Accepted`]).
    pub seeds: fn() -> Vec<Vec<u8>>,
}

/// Every target, in a fixed order.
pub const TARGETS: &[Target] = &[
    Target {
        name: "off",
        about: "mesh_io::parse_off (OFF/COFF/NOFF)",
        run: run_off,
        seeds: seeds_off,
    },
    Target {
        name: "ply",
        about: "mesh_io::parse_ply (ASCII, binary little and big endian)",
        run: run_ply,
        seeds: seeds_ply,
    },
    Target {
        name: "obj",
        about: "mesh_io::parse_obj",
        run: run_obj,
        seeds: seeds_obj,
    },
    Target {
        name: "gltf",
        about: "mesh_io::parse_gltf (glTF JSON and GLB, no external buffers)",
        run: run_gltf,
        seeds: seeds_gltf,
    },
    Target {
        name: "xyz",
        about: "mesh_io::parse_xyz (XYZ points, optional normals)",
        run: run_xyz,
        seeds: seeds_xyz,
    },
    Target {
        name: "map",
        about: "mesh_io::parse_map_file and parse_vertex_map",
        run: run_map,
        seeds: seeds_map,
    },
    Target {
        name: "vts",
        about: "mesh_io::parse_vts",
        run: run_vts,
        seeds: seeds_vts,
    },
    Target {
        name: "landmarks",
        about: "mesh_io::parse_landmarks",
        run: run_landmarks,
        seeds: seeds_landmarks,
    },
    Target {
        name: "pairs",
        about: "mesh_io::parse_pair_list",
        run: run_pairs,
        seeds: seeds_pairs,
    },
    Target {
        name: "manifest",
        about: "consistency::manifest::parse_manifest (highlight manifest JSON)",
        run: run_manifest,
        seeds: seeds_manifest,
    },
];

/// The target called `name`.
pub fn target(name: &str) -> Option<&'static Target> {
    TARGETS.iter().find(|t| t.name == name)
}

/// Vertex count the correspondence targets check indices against.
pub const N_VERTICES: usize = 12;
/// Landmark pair limit of the `landmarks` target (`adjmap`'s `--landmarks` limit).
pub const MAX_LANDMARKS: usize = 100;

// ---------------------------------------------------------------- targets

fn reject(e: &dyn std::fmt::Display) -> Outcome {
    Outcome::Rejected(error_kind(&e.to_string()))
}

/// What every accepted mesh must satisfy; then the mesh is validated and
/// written back with `write`, and what the writer accepts must read back
/// with `parse` with the same counts.
fn check_mesh(
    m: &TriMesh,
    write: impl Fn(&TriMesh, &mut Vec<u8>) -> mesh_io::Result<()>,
    parse: impl Fn(&[u8]) -> mesh_io::Result<TriMesh>,
) -> Outcome {
    let n = m.n_vertices();
    assert!(
        m.faces.iter().flatten().all(|&i| (i as usize) < n),
        "accepted a face index >= n_vertices = {n}"
    );
    let lens = [
        m.normals.as_ref().map(Vec::len),
        m.colors.as_ref().map(Vec::len),
        m.uvs.as_ref().map(Vec::len),
    ];
    assert!(
        lens.iter().flatten().all(|&l| l == n),
        "attribute lengths {lens:?} differ from n_vertices = {n}"
    );
    let _ = mesh_io::validate(m);
    let mut buf = Vec::new();
    if write(m, &mut buf).is_ok() {
        match parse(&buf) {
            Ok(back) => assert!(
                back.n_vertices() == n && back.n_faces() == m.n_faces(),
                "round trip changed the counts: {n} vertices, {} faces -> {}, {}",
                m.n_faces(),
                back.n_vertices(),
                back.n_faces()
            ),
            Err(e) => panic!("a mesh the writer accepted does not read back: {e}"),
        }
    }
    Outcome::Accepted
}

fn mesh_outcome(
    r: mesh_io::Result<TriMesh>,
    write: impl Fn(&TriMesh, &mut Vec<u8>) -> mesh_io::Result<()>,
    parse: impl Fn(&[u8]) -> mesh_io::Result<TriMesh>,
) -> Outcome {
    match r {
        Ok(m) => check_mesh(&m, write, parse),
        Err(e) => reject(&e),
    }
}

fn parse_off(d: &[u8]) -> mesh_io::Result<TriMesh> {
    mesh_io::parse_off(d, "fuzz.off")
}
fn parse_xyz(d: &[u8]) -> mesh_io::Result<TriMesh> {
    mesh_io::parse_xyz(d, "fuzz.xyz")
}
fn parse_ply(d: &[u8]) -> mesh_io::Result<TriMesh> {
    mesh_io::parse_ply(d, "fuzz.ply")
}
fn parse_obj(d: &[u8]) -> mesh_io::Result<TriMesh> {
    mesh_io::parse_obj(d, "fuzz.obj")
}
fn parse_gltf(d: &[u8]) -> mesh_io::Result<TriMesh> {
    mesh_io::parse_gltf(d, "fuzz.gltf", None)
}

/// `off` target.
pub fn run_off(data: &[u8]) -> Outcome {
    mesh_outcome(
        parse_off(data),
        |m, b| mesh_io::write_off_to(b, m, "rt.off"),
        parse_off,
    )
}

/// `ply` target (the round trip alternates the encoding with the input's length).
pub fn run_ply(data: &[u8]) -> Outcome {
    let enc = [
        PlyEncoding::Ascii,
        PlyEncoding::BinaryLittleEndian,
        PlyEncoding::BinaryBigEndian,
    ][data.len() % 3];
    mesh_outcome(
        parse_ply(data),
        |m, b| mesh_io::write_ply_to(b, m, enc, "rt.ply"),
        parse_ply,
    )
}

/// `obj` target.
pub fn run_obj(data: &[u8]) -> Outcome {
    mesh_outcome(
        parse_obj(data),
        |m, b| mesh_io::write_obj_to(b, m, "rt.obj"),
        parse_obj,
    )
}

/// `xyz` target (points only: an accepted input has no faces).
pub fn run_xyz(data: &[u8]) -> Outcome {
    let r = parse_xyz(data);
    if let Ok(m) = &r {
        assert!(
            m.faces.is_empty(),
            "an XYZ file produced {} faces",
            m.n_faces()
        );
    }
    mesh_outcome(r, |m, b| mesh_io::write_xyz_to(b, m, "rt.xyz"), parse_xyz)
}

/// `gltf` target (glTF JSON or GLB, told apart by the content).
pub fn run_gltf(data: &[u8]) -> Outcome {
    let c = if data.len() % 2 == 0 {
        GltfContainer::Json
    } else {
        GltfContainer::Binary
    };
    mesh_outcome(
        parse_gltf(data),
        |m, b| mesh_io::write_gltf_to(b, m, c, "rt.gltf"),
        parse_gltf,
    )
}

fn check_indices(v: &[u32], n: usize, what: &str) {
    assert!(
        v.iter().all(|&i| (i as usize) < n),
        "{what}: accepted an index >= {n}"
    );
}

/// `map` target: the adjmap-map reader and the plain vertex-map reader
/// (with and without a vertex count) on every input; the outcome is the
/// adjmap-map reader's for input starting with its header, else the plain
/// reader's (as `adjmap eval` detects the format).
pub fn run_map(data: &[u8]) -> Outcome {
    let plain = mesh_io::parse_vertex_map(data, "fuzz.txt", Some(N_VERTICES));
    if let Ok(v) = &plain {
        check_indices(v, N_VERTICES, "vertex map");
    }
    let _ = mesh_io::parse_vertex_map(data, "fuzz.txt", None);
    let map = mesh_io::parse_map_file(data, "fuzz.map");
    if let Ok(m) = &map {
        assert_eq!(m.target.len(), m.n_from, "entries != from=");
        check_indices(&m.target, m.n_to, "adjmap-map");
    }
    let r = if data.starts_with(b"# adjmap-map") {
        map.map(|_| ())
    } else {
        plain.map(|_| ())
    };
    match r {
        Ok(()) => Outcome::Accepted,
        Err(e) => reject(&e),
    }
}

/// `vts` target: with a vertex count (its outcome) and without.
pub fn run_vts(data: &[u8]) -> Outcome {
    let _ = mesh_io::parse_vts(data, "fuzz.vts", None);
    match mesh_io::parse_vts(data, "fuzz.vts", Some(N_VERTICES)) {
        Ok(v) => {
            check_indices(&v, N_VERTICES, "vts");
            Outcome::Accepted
        }
        Err(e) => reject(&e),
    }
}

/// `landmarks` target.
pub fn run_landmarks(data: &[u8]) -> Outcome {
    match mesh_io::parse_landmarks(data, "fuzz.txt", N_VERTICES, N_VERTICES, MAX_LANDMARKS) {
        Ok(v) => {
            assert!(v.len() <= MAX_LANDMARKS, "{} pairs accepted", v.len());
            assert!(
                v.iter()
                    .all(|&(a, b)| (a as usize) < N_VERTICES && (b as usize) < N_VERTICES),
                "accepted an out-of-range landmark"
            );
            Outcome::Accepted
        }
        Err(e) => reject(&e),
    }
}

/// `pairs` target.
pub fn run_pairs(data: &[u8]) -> Outcome {
    match mesh_io::parse_pair_list(data, "fuzz.txt") {
        Ok(v) => {
            assert!(
                v.iter().all(|(a, b)| !a.is_empty() && !b.is_empty()),
                "empty shape name accepted"
            );
            Outcome::Accepted
        }
        Err(e) => reject(&e),
    }
}

/// `manifest` target.
pub fn run_manifest(data: &[u8]) -> Outcome {
    use consistency::manifest::{parse_manifest, Correspondence, MAX_M};
    match parse_manifest(data, Path::new("fuzz.json")) {
        Ok(m) => {
            assert!(m.shapes.len() >= 2, "{} shapes accepted", m.shapes.len());
            assert!((3..=MAX_M).contains(&m.m), "m = {} accepted", m.m);
            assert!(
                (1..=m.m).contains(&m.n_functions),
                "n_functions = {} accepted",
                m.n_functions
            );
            if let Correspondence::Vts(v) = &m.correspondence {
                assert_eq!(v.len(), m.shapes.len(), "vts count != shape count");
            }
            Outcome::Accepted
        }
        Err(e) => reject(&e),
    }
}

/// A short, stable description of an error message: the file name prefix
/// removed, the message cut before the first quoted input (`` ` `` or `"`),
/// digit runs replaced by `N`, at most 60 characters. Errors of one kind
/// differ only in their numbers and the input they quote.
pub fn error_kind(message: &str) -> String {
    let m = message
        .strip_prefix("fuzz.")
        .map_or(message, |r| r.split_once(": ").map_or(r, |(_, rest)| rest));
    let m = m.split(['`', '"', '\'']).next().unwrap_or(m);
    let mut out = String::new();
    let mut last_digit = false;
    for c in m.chars() {
        if c.is_ascii_digit() {
            if !last_digit {
                out.push('N');
            }
            last_digit = true;
        } else {
            last_digit = false;
            out.push(c);
        }
    }
    let out = out
        .chars()
        .take(60)
        .collect::<String>()
        .trim_end()
        .to_string();
    if out.is_empty() {
        "`…`".into() // the message starts with the quoted input
    } else {
        out
    }
}

// ---------------------------------------------------------------- seeds

/// An icosahedron (12 vertices, 20 faces) with normals, colours and texture
/// coordinates: every optional attribute path of the writers and readers.
pub fn seed_mesh() -> TriMesh {
    let mut m = mesh_gen::icosphere(0);
    m.normals = Some(m.positions.clone());
    m.colors = Some((0..12u8).map(|i| [i * 20, 255 - i * 20, 7]).collect());
    m.uvs = Some((0..12).map(|i| [i as f64 / 12.0, 0.5]).collect());
    m
}

/// A unit square split into two triangles, no attributes.
fn plain_mesh() -> TriMesh {
    TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
}

fn written(w: impl Fn(&TriMesh, &mut Vec<u8>) -> mesh_io::Result<()>) -> Vec<Vec<u8>> {
    [seed_mesh(), plain_mesh()]
        .iter()
        .map(|m| {
            let mut b = Vec::new();
            w(m, &mut b).expect("seed mesh writes");
            b
        })
        .collect()
}

fn seeds_off() -> Vec<Vec<u8>> {
    let mut s = written(|m, b| mesh_io::write_off_to(b, m, "s.off"));
    s.push(
        b"OFF 4 2 0 # c\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3 1 0 0\r\n3 0 2 3\r\n"
            .to_vec(),
    );
    s
}

fn seeds_ply() -> Vec<Vec<u8>> {
    [
        PlyEncoding::Ascii,
        PlyEncoding::BinaryLittleEndian,
        PlyEncoding::BinaryBigEndian,
    ]
    .iter()
    .flat_map(|&e| written(move |m, b| mesh_io::write_ply_to(b, m, e, "s.ply")))
    .collect()
}

fn seeds_obj() -> Vec<Vec<u8>> {
    let mut s = written(|m, b| mesh_io::write_obj_to(b, m, "s.obj"));
    s.push(
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -3//1 -2//1 -1//1\n"
            .to_vec(),
    );
    s
}

fn seeds_xyz() -> Vec<Vec<u8>> {
    let mut pts = seed_mesh();
    pts.faces.clear();
    pts.colors = None;
    pts.uvs = None;
    let mut b = Vec::new();
    mesh_io::write_xyz_to(&mut b, &pts, "s.xyz").expect("seed points write");
    vec![
        b,
        b"# scan\r\n0 0 0\r\n1.5,2,3\n\n-1e-3\t4 5 # tail\n".to_vec(),
        b"0 0 0 0 0 1\n1 0 0 0 1 0\n".to_vec(),
    ]
}

fn seeds_gltf() -> Vec<Vec<u8>> {
    [GltfContainer::Json, GltfContainer::Binary]
        .iter()
        .flat_map(|&c| written(move |m, b| mesh_io::write_gltf_to(b, m, c, "s.gltf")))
        .collect()
}

fn index_lines(base: usize, n: usize) -> String {
    (0..n)
        .map(|i| format!("{}\n", (i * 5) % n + base))
        .collect()
}

fn seeds_map() -> Vec<Vec<u8>> {
    let n = N_VERTICES;
    vec![
        format!(
            "# adjmap-map v1 from={n} to={n} base=0\n{}",
            index_lines(0, n)
        )
        .into_bytes(),
        format!(
            "# adjmap-map v1 from={n} to={n} base=1 extra=x\r\n# comment\n{}",
            index_lines(1, n)
        )
        .into_bytes(),
        index_lines(0, n).into_bytes(),
    ]
}

fn seeds_vts() -> Vec<Vec<u8>> {
    vec![
        index_lines(1, N_VERTICES).into_bytes(),
        index_lines(1, 5).replace('\n', "\r\n").into_bytes(),
    ]
}

fn seeds_landmarks() -> Vec<Vec<u8>> {
    vec![
        b"# src tgt\n0 0\n5 7\n11 3\n".to_vec(),
        b"1\t2\r\n\r\n3 4\n".to_vec(),
    ]
}

fn seeds_pairs() -> Vec<Vec<u8>> {
    vec![b"# pairs\ntr_reg_080 tr_reg_081\ncat0 cat1\n".to_vec()]
}

fn seeds_manifest() -> Vec<Vec<u8>> {
    vec![
        br#"{ "name": "faust", "shapes": ["a.off", "b.off", "c.off"],
  "correspondence": "identity", "m": 60, "n_functions": 5, "up": "y" }"#
            .to_vec(),
        br#"{"shapes":["a.ply","b.obj"],"correspondence":{"vts":["a.vts","b.vts"]},"m":8,
  "inner_product":"area","epsilon":{"relative_residual":{"tol":0.1,"min_k":3}},"n_functions":2,"up":"z"}"#
            .to_vec(),
    ]
}

// ---------------------------------------------------------------- mutator

/// splitmix64: small, seeded, the same on every platform.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`0` for `n = 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// Replacement numbers: huge, negative, non-finite, boundary values.
const NUMBERS: &[&[u8]] = &[
    b"-1",
    b"0",
    b"-0",
    b"1",
    b"3",
    b"255",
    b"65536",
    b"2147483648",
    b"4294967295",
    b"4294967296",
    b"999999999999",
    b"18446744073709551615",
    b"18446744073709551616",
    b"-9223372036854775809",
    b"nan",
    b"NaN",
    b"-inf",
    b"inf",
    b"1e308",
    b"1e999",
    b"-1e-320",
    b"0x10",
    b"1.5",
];

/// Structural tokens of the formats.
const TOKENS: &[&[u8]] = &[
    b"\n",
    b"\r\n",
    b" ",
    b"\t",
    b"#",
    b"/",
    b"//",
    b"-",
    b".",
    b"e",
    b"=",
    b"\xff\xff\xff\xff",
    b"\0\0\0\0",
    b"\xc3\x28",
    b"property list uint int vertex_indices\n",
    b"property float x\n",
    b"element face 4000000000\n",
    b"element vertex 1\n",
    b"end_header\n",
    b"format binary_big_endian 1.0\n",
    b"v 1 2 3\n",
    b"f 1 2 3 4 5\n",
    b"vt 0 0\n",
    b"OFF\n",
    b"COFF\n",
    b"# adjmap-map v1 from=3 to=3 base=1\n",
    b"\"count\":4294967295",
    b"\"byteStride\":1",
    b"\"byteOffset\":4294967295",
    b"\"mode\":5",
    b"\"children\":[0]",
    b"\"componentType\":5126",
    b"\"m\":",
    b"\"shapes\":[",
    b"\"vts\"",
    b"\"identity\"",
    b"null",
    b"true",
    b"{",
    b"}",
    b"[",
    b"]",
    b",",
    b":",
    b"\"",
];

/// Draws mutated inputs from a corpus.
#[derive(Clone, Debug)]
pub struct Mutator {
    /// The random stream.
    pub rng: Rng,
    /// Inputs longer than this are cut to it.
    pub max_len: usize,
}

impl Mutator {
    /// A mutator seeded with `seed`.
    pub fn new(seed: u64, max_len: usize) -> Self {
        Self {
            rng: Rng(seed),
            max_len,
        }
    }

    /// A mutated copy of a random corpus entry: 1 to 4 stacked mutations
    /// (splices draw from another entry).
    pub fn next_input(&mut self, corpus: &[Vec<u8>]) -> Vec<u8> {
        let mut d = corpus[self.rng.below(corpus.len())].clone();
        for _ in 0..1 + self.rng.below(4) {
            let other = &corpus[self.rng.below(corpus.len())];
            self.mutate(&mut d, other);
        }
        d.truncate(self.max_len);
        d
    }

    /// One mutation of `d` in place; `other` is the splice partner.
    pub fn mutate(&mut self, d: &mut Vec<u8>, other: &[u8]) {
        let r = &mut self.rng;
        let len = d.len();
        match r.below(11) {
            // Bit flip / random byte.
            0 if len > 0 => {
                let i = r.below(len);
                d[i] ^= 1 << r.below(8);
            }
            1 if len > 0 => {
                let i = r.below(len);
                d[i] = r.next_u64() as u8;
            }
            2 => {
                let i = r.below(len + 1);
                d.insert(i, r.next_u64() as u8);
            }
            3 if len > 0 => {
                let i = r.below(len);
                let j = (i + 1 + r.below(16)).min(len);
                d.drain(i..j);
            }
            4 if len > 0 => d.truncate(r.below(len)),
            // Splice: a chunk of `other` inserted, or `other`'s tail pasted.
            5 if !other.is_empty() => {
                let i = r.below(other.len());
                let j = (i + 1 + r.below(64)).min(other.len());
                let k = r.below(len + 1);
                if r.below(2) == 0 {
                    d.splice(k..k, other[i..j].iter().copied());
                } else {
                    d.truncate(k);
                    d.extend_from_slice(&other[i..]);
                }
            }
            6 => {
                let i = r.below(len + 1);
                let t = TOKENS[r.below(TOKENS.len())];
                d.splice(i..i, t.iter().copied());
            }
            // Replace a number (the digit run around a random position, or
            // the next one after it) with a hostile one.
            7 | 8 if len > 0 => {
                let start = r.below(len);
                if let Some(off) = d[start..].iter().position(u8::is_ascii_digit) {
                    let mut i = start + off;
                    while i > 0 && (d[i - 1].is_ascii_digit() || d[i - 1] == b'.') {
                        i -= 1;
                    }
                    let mut j = i;
                    while j < d.len() && (d[j].is_ascii_digit() || b".eE+-".contains(&d[j])) {
                        j += 1;
                    }
                    let t = NUMBERS[r.below(NUMBERS.len())];
                    d.splice(i..j, t.iter().copied());
                }
            }
            // Duplicate a line (1 to 8 extra copies).
            9 if len > 0 => {
                let at = r.below(len);
                let s = d[..at]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |p| p + 1);
                let e = d[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(len, |p| at + p + 1);
                let line = d[s..e].to_vec();
                for _ in 0..1 + r.below(8) {
                    d.splice(e..e, line.iter().copied());
                }
            }
            // Copy a chunk of the input elsewhere in it.
            _ if len > 1 => {
                let i = r.below(len);
                let j = (i + 1 + r.below(32)).min(len);
                let chunk = d[i..j].to_vec();
                let k = r.below(d.len() + 1);
                d.splice(k..k, chunk);
            }
            _ => d.extend_from_slice(NUMBERS[r.below(NUMBERS.len())]),
        }
    }
}

/// 64-bit FNV-1a of `data`.
pub fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// [`fnv1a`] as 16 hex digits: the file name of a crasher.
pub fn content_hash(data: &[u8]) -> String {
    format!("{:016x}", fnv1a(data))
}

/// The folder of kept crashers, `fixtures/fuzz-crashers/` of the workspace.
pub fn crashers_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/fuzz-crashers")
}

/// Runs `target` on `data` under `catch_unwind`: `Err` carries the panic
/// message. (The default panic hook still prints; callers that run many
/// inputs install their own, see `cargo xtask fuzz`.)
pub fn exec(target: &Target, data: &[u8]) -> Result<Outcome, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| (target.run)(data))).map_err(|p| {
        p.downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "non-string panic payload".into())
    })
}
