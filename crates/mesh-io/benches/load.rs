//! Load-time benchmark: a generated ~1M-triangle mesh written once as binary
//! PLY and as OFF to a temp dir; each is loaded with `read_mesh` and compared
//! with a plain `std::fs::read` of the same file (the IO floor).
//!
//! Target: `read_mesh` ≤ 2× the raw read for both files. Run:
//! `cargo bench -p mesh-io --bench load -- --warm-up-time 1 --measurement-time 3`
//!
//! Caveat (docs/BENCHMARKS.md): glibc's dynamic mmap/trim thresholds make
//! the cost of the 12 MB output vectors depend on what ran before in the
//! process (fresh pages cost ~2.4 µs each on the benchmark VM), so always
//! run the whole group in this order (`fs_read` first) and compare within
//! one run.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use mesh_io::TriMesh;

/// `n × n` quads → 2n² triangles on a wavy height field (irregular floats).
fn wavy_grid(n: u32) -> TriMesh {
    let mut p = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            p.push([x, y, 0.1 * (7.0 * x).sin() * (5.0 * y).cos()]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut f = Vec::with_capacity((2 * n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(p, f)
}

fn bench(c: &mut Criterion) {
    let mesh = wavy_grid(708); // 1 002 528 triangles, 502 681 vertices
    let dir = std::env::temp_dir().join(format!("mesh-io-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ply = dir.join("big.ply");
    let off = dir.join("big.off");
    mesh_io::write_mesh(&ply, &mesh).unwrap();
    mesh_io::write_mesh(&off, &mesh).unwrap();
    assert_eq!(mesh_io::read_mesh(&ply).unwrap(), mesh);
    assert_eq!(mesh_io::read_mesh(&off).unwrap(), mesh);
    let mut g = c.benchmark_group("load_1M_triangles");
    g.sample_size(10);
    for (name, path) in [("ply_binary", &ply), ("off", &off)] {
        let bytes = std::fs::metadata(path).unwrap().len();
        eprintln!("{name}: {} MB", bytes as f64 / 1e6);
        g.bench_function(format!("{name}/fs_read"), |b| {
            b.iter(|| black_box(std::fs::read(path).unwrap()))
        });
        g.bench_function(format!("{name}/read_mesh"), |b| {
            b.iter(|| black_box(mesh_io::read_mesh(path).unwrap()))
        });
        let data = std::fs::read(path).unwrap();
        g.bench_function(format!("{name}/parse_in_memory"), |b| {
            b.iter(|| {
                black_box(if name == "off" {
                    mesh_io::parse_off(&data, "x").unwrap()
                } else {
                    mesh_io::parse_ply(&data, "x").unwrap()
                })
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
