//! Small generated meshes shared by the integration tests.
#![allow(dead_code)]

use mesh_io::TriMesh;
use std::path::{Path, PathBuf};

/// `n × m` grid of quads on [0,1]², split into 2·n·m CCW triangles (normal +z).
pub fn grid(n: u32, m: u32) -> TriMesh {
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            p.push([i as f64 / n as f64, j as f64 / m as f64, 0.0]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut f = Vec::new();
    for j in 0..m {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, f)
}

/// Torus with `n × m` quads (genus 1, closed, outward oriented).
pub fn torus(n: u32, m: u32) -> TriMesh {
    let (r1, r2) = (1.0, 0.3);
    let mut p = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let u = i as f64 / n as f64 * std::f64::consts::TAU;
            let v = j as f64 / m as f64 * std::f64::consts::TAU;
            p.push([
                (r1 + r2 * v.cos()) * u.cos(),
                (r1 + r2 * v.cos()) * u.sin(),
                r2 * v.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (j % m) * n + (i % n);
    let mut f = Vec::new();
    for j in 0..m {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, f)
}

/// Regular octahedron (closed, genus 0, outward CCW).
pub fn octahedron() -> TriMesh {
    let p = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let f = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    TriMesh::new(p, f)
}

/// Asserts the error message names the file.
pub fn assert_names(e: &mesh_io::MeshIoError, name: &str) {
    let s = e.to_string();
    assert!(s.contains(name), "error `{s}` does not name `{name}`");
}

/// `../shared/data` next to the workspace, if present (real-data tests skip
/// themselves otherwise).
pub fn shared_data_dir() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    d.is_dir().then_some(d)
}

/// Every file under `dir` (recursively, sorted by path) for which `keep`
/// holds.
pub fn files_under(dir: &Path, keep: &dyn Fn(&Path) -> bool) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            out.extend(files_under(&p, keep));
        } else if keep(&p) {
            out.push(p);
        }
    }
    out
}
