//! Private readers for the shared benchmark data (geodesic and eval tests
//! only; the data is never copied into the repository). Minimal OFF and
//! 1-based `.vts` parsing, independent of `mesh-io`'s readers.
#![allow(dead_code)]

use mesh_io::TriMesh;
use std::path::{Path, PathBuf};

/// Root of the shared data, if present.
pub fn data_root() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    p.is_dir().then_some(p)
}

/// Minimal OFF reader (polygons fan-triangulated, CRLF tolerant).
pub fn read_off(path: &Path) -> TriMesh {
    let text = std::fs::read_to_string(path).expect("read OFF");
    let mut tokens = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(|l| l.split_whitespace())
        .map(str::to_owned);
    let head = tokens.next().expect("header");
    assert!(head.ends_with("OFF"));
    let nv: usize = tokens.next().unwrap().parse().unwrap();
    let nf: usize = tokens.next().unwrap().parse().unwrap();
    let _ne = tokens.next();
    let mut pos = Vec::with_capacity(nv);
    for _ in 0..nv {
        let mut p = [0.0; 3];
        for c in &mut p {
            *c = tokens.next().unwrap().parse().unwrap();
        }
        pos.push(p);
    }
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nf {
        let k: usize = tokens.next().unwrap().parse().unwrap();
        let idx: Vec<u32> = (0..k)
            .map(|_| tokens.next().unwrap().parse().unwrap())
            .collect();
        for j in 1..k - 1 {
            faces.push([idx[0], idx[j], idx[j + 1]]);
        }
    }
    TriMesh::new(pos, faces)
}

/// Reads a 1-based `.vts` file into 0-based indices.
pub fn read_vts(path: &Path) -> Vec<u32> {
    std::fs::read_to_string(path)
        .expect("read vts")
        .split_whitespace()
        .map(|t| t.parse::<u32>().unwrap() - 1)
        .collect()
}
