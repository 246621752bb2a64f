//! Load-time benchmark: a generated ~1M-triangle mesh written once as binary
//! PLY and as OFF to a temp dir; each is loaded with `read_mesh` and compared
//! with a plain `std::fs::read` of the same file (the IO floor).
//!
//! Target: `read_mesh` ≤ 2× the raw read for both files. Run:
//! `cargo bench -p mesh-io --bench load -- --warm-up-time 1 --measurement-time 3`
//!
//! `off/read_mesh_1thread` is the same call inside a one-thread rayon pool
//! (the sequential streaming decoder), for comparison with the default
//! pool's parallel decoding.
//!
//! With `MESH_IO_LOAD_ROUNDS=N` in the environment the binary instead runs
//! N interleaved rounds (`fs_read`, `read_mesh`, `read_mesh` in a one-thread
//! pool, `parse_off` in turn, OFF file only) and prints the minimum of each:
//! `MESH_IO_LOAD_ROUNDS=15 cargo bench -p mesh-io --bench load`.
//!
//! Caveat (docs/BENCHMARKS.md): glibc's dynamic mmap/trim thresholds make
//! the cost of the 12 MB output vectors depend on what ran before in the
//! process (fresh pages cost ~2.4 µs each on the benchmark VM), so always
//! run the whole group in this order (`fs_read` first) and compare within
//! one run.

use std::hint::black_box;

use criterion::{criterion_group, Criterion};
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
        if name == "off" {
            let one = one_thread_pool();
            g.bench_function(format!("{name}/read_mesh_1thread"), |b| {
                b.iter(|| black_box(one.install(|| mesh_io::read_mesh(path).unwrap())))
            });
        }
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

fn one_thread_pool() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
}

/// Min-of-`rounds` with the calls interleaved (less sensitive to other
/// processes than criterion's means).
fn interleaved(rounds: usize) {
    let mesh = wavy_grid(708);
    let dir = std::env::temp_dir().join(format!("mesh-io-bench-i-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let off = dir.join("big.off");
    mesh_io::write_mesh(&off, &mesh).unwrap();
    let data = std::fs::read(&off).unwrap();
    let one = one_thread_pool();
    let mut best = [f64::INFINITY; 4];
    let time = |f: &mut dyn FnMut()| {
        let t = std::time::Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1e3
    };
    for _ in 0..rounds {
        let t = [
            time(&mut || drop(black_box(std::fs::read(&off).unwrap()))),
            time(&mut || drop(black_box(mesh_io::read_mesh(&off).unwrap()))),
            time(&mut || drop(black_box(one.install(|| mesh_io::read_mesh(&off).unwrap())))),
            time(&mut || drop(black_box(mesh_io::parse_off(&data, "x").unwrap()))),
        ];
        for (b, t) in best.iter_mut().zip(t) {
            *b = b.min(t);
        }
    }
    println!(
        "OFF min of {rounds}: fs_read {:.1} ms, read_mesh {:.1} ms ({:.2}x), read_mesh 1-thread pool {:.1} ms ({:.2}x), parse_off {:.1} ms (rayon threads {})",
        best[0],
        best[1],
        best[1] / best[0],
        best[2],
        best[2] / best[0],
        best[3],
        rayon::current_num_threads()
    );
    // CPU time (all threads) against wall time over repeated calls: the
    // parallel decoder's extra work, and its use of a second core.
    for (label, par) in [("read_mesh", true), ("read_mesh 1-thread pool", false)] {
        let (c0, t0) = (cpu_ms(), std::time::Instant::now());
        for _ in 0..rounds {
            if par {
                drop(black_box(mesh_io::read_mesh(&off).unwrap()));
            } else {
                drop(black_box(one.install(|| mesh_io::read_mesh(&off).unwrap())));
            }
        }
        let (c, w) = (cpu_ms() - c0, t0.elapsed().as_secs_f64() * 1e3);
        println!(
            "{label}: {:.1} ms CPU, {:.1} ms wall per call",
            c / rounds as f64,
            w / rounds as f64
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// User + system CPU time of this process (all threads) in ms, from
/// `/proc/self/stat` (clock ticks of 10 ms); 0 where unavailable.
fn cpu_ms() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit_once(')').map_or("", |r| r.1);
    let f: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|x| x.parse().ok())
        .collect();
    f.iter().sum::<f64>() * 10.0
}

criterion_group!(benches, bench);

fn main() {
    if let Some(n) = std::env::var("MESH_IO_LOAD_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        interleaved(n);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
