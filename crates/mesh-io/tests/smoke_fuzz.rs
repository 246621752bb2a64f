//! Deterministic bounded mutation "smoke fuzz": every reader on ~20 000
//! mutated seed files each must return (Ok or a typed error), never panic,
//! and never allocate beyond the input size class (hostile counts are
//! rejected before allocation, so this finishes quickly).
//!
//! Complements the `cargo fuzz` targets in `fuzz/` (which need nightly).
mod common;

use mesh_io::{GltfContainer, PlyEncoding, TriMesh};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        // splitmix64
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&[u8]] = &[
    b"-1",
    b"0",
    b"4294967295",
    b"4294967296",
    b"999999999999",
    b"18446744073709551615",
    b"nan",
    b"inf",
    b"1e308",
    b"\n",
    b"\r\n",
    b" ",
    b"#",
    b"/",
    b"//",
    b"3",
    b"255",
    b"-",
    b".",
    b"e",
    b"\xff\xff\xff\xff",
    b"\0\0\0\0",
    b"property list uint int vertex_indices\n",
    b"element face 4000000000\n",
    b"\"count\":4294967295",
    b"\"byteStride\":1",
    b"\"mode\":5",
    b"\"children\":[0]",
    b"{",
    b"}",
    b"[",
    b"]",
];

fn mutate(rng: &mut Rng, seed: &[u8]) -> Vec<u8> {
    let mut d = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = d.len();
        match rng.below(7) {
            0 if len > 0 => {
                let i = rng.below(len);
                d[i] = rng.next() as u8;
            }
            1 => {
                let i = rng.below(len + 1);
                d.insert(i, rng.next() as u8);
            }
            2 if len > 0 => {
                let i = rng.below(len);
                let j = (i + 1 + rng.below(16)).min(len);
                d.drain(i..j);
            }
            3 => {
                let i = rng.below(len + 1);
                let t = TOKENS[rng.below(TOKENS.len())];
                d.splice(i..i, t.iter().copied());
            }
            4 if len > 0 => {
                d.truncate(rng.below(len));
            }
            5 if len > 1 => {
                let i = rng.below(len);
                let j = (i + 1 + rng.below(32)).min(len);
                let chunk = d[i..j].to_vec();
                let k = rng.below(d.len() + 1);
                d.splice(k..k, chunk);
            }
            _ if len > 0 => {
                // Replace a digit run with a token.
                let i = rng.below(len);
                if d[i].is_ascii_digit() {
                    let mut j = i;
                    while j < d.len() && d[j].is_ascii_digit() {
                        j += 1;
                    }
                    let t = TOKENS[rng.below(TOKENS.len())];
                    d.splice(i..j, t.iter().copied());
                }
            }
            _ => {}
        }
    }
    d
}

fn seeds_mesh() -> TriMesh {
    let mut m = common::grid(2, 1);
    m.colors = Some((0..m.n_vertices()).map(|i| [i as u8, 3, 4]).collect());
    m.normals = Some(vec![[0.0, 0.0, 1.0]; m.n_vertices()]);
    m
}

fn run(name: &str, seeds: Vec<Vec<u8>>, parse: impl Fn(&[u8]) -> mesh_io::Result<TriMesh>) {
    let mut rng = Rng(0x5EED ^ name.len() as u64);
    let mut oks = 0usize;
    for seed in &seeds {
        assert!(parse(seed).is_ok(), "{name}: seed must parse");
    }
    let iters = 20_000;
    for it in 0..iters {
        let seed = &seeds[it % seeds.len()];
        let input = mutate(&mut rng, seed);
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| parse(&input)));
        match r {
            Ok(Ok(m)) => {
                oks += 1;
                // Whatever parses must be internally consistent.
                assert!(
                    m.faces
                        .iter()
                        .flatten()
                        .all(|&i| (i as usize) < m.n_vertices()),
                    "{name}: bad index accepted"
                );
            }
            Ok(Err(e)) => assert!(!e.to_string().is_empty()),
            Err(_) => panic!(
                "{name}: reader panicked on input (iteration {it}): {:?}",
                String::from_utf8_lossy(&input)
            ),
        }
    }
    assert!(
        oks > 0 && oks < iters,
        "{name}: mutations should sometimes parse and sometimes fail ({oks})"
    );
}

#[test]
fn off_never_panics() {
    let m = seeds_mesh();
    let mut a = Vec::new();
    mesh_io::write_off_to(&mut a, &m, "s").unwrap();
    let b = b"OFF 4 2 0 # c\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3 1 0 0\r\n3 0 2 3\r\n"
        .to_vec();
    run("off", vec![a, b], |d| mesh_io::parse_off(d, "f.off"));
}

#[test]
fn obj_never_panics() {
    let m = seeds_mesh();
    let mut a = Vec::new();
    mesh_io::write_obj_to(&mut a, &m, "s").unwrap();
    let b =
        b"v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -3//1 -2//1 -1//1\n"
            .to_vec();
    run("obj", vec![a, b], |d| mesh_io::parse_obj(d, "f.obj"));
}

#[test]
fn ply_never_panics() {
    let m = seeds_mesh();
    let seeds = [
        PlyEncoding::BinaryLittleEndian,
        PlyEncoding::BinaryBigEndian,
        PlyEncoding::Ascii,
    ]
    .map(|e| {
        let mut v = Vec::new();
        mesh_io::write_ply_to(&mut v, &m, e, "s").unwrap();
        v
    })
    .to_vec();
    run("ply", seeds, |d| mesh_io::parse_ply(d, "f.ply"));
}

#[test]
fn gltf_never_panics() {
    let m = seeds_mesh();
    let seeds = [GltfContainer::Json, GltfContainer::Binary]
        .map(|c| {
            let mut v = Vec::new();
            mesh_io::write_gltf_to(&mut v, &m, c, "s").unwrap();
            v
        })
        .to_vec();
    run("gltf", seeds, |d| mesh_io::parse_gltf(d, "f.gltf", None));
}

#[test]
fn correspondence_readers_never_panic() {
    let seeds = vec![b"# adjmap-map v1 from=3 to=3 base=0\n0\n2\n1\n".to_vec()];
    run("map", seeds, |d| {
        mesh_io::parse_map_file(d, "f.map")?;
        let _ = mesh_io::parse_vts(d, "f.vts", Some(5));
        let _ = mesh_io::parse_vertex_map(d, "f.txt", None);
        Ok(TriMesh::new(vec![[0.0; 3]], vec![]))
    });
}
