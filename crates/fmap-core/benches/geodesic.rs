//! Geodesic distances and exact evaluation on generated meshes.
//!
//! `cargo bench -p fmap-core --bench geodesic`

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Par;
use fmap_core::eval::{evaluate_with, EvalInput, EvalParams, GroundTruth};
use fmap_core::geodesic::{EdgeGraph, ExactGeodesic, HeatSolver};
use fmap_core::PointMap;
use mesh_io::TriMesh;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// A unit-ish sphere with smooth bumps (many saddle vertices).
fn bumpy_sphere(level: u32) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    for p in &mut m.positions {
        let r = 1.0 + 0.15 * (5.0 * p[0]).sin() * (4.0 * p[1]).cos() * (3.0 * p[2] + 1.0).sin();
        for c in p.iter_mut() {
            *c *= r;
        }
    }
    m
}

/// A map that sends each vertex a few random edge steps away (seeded),
/// i.e. small local errors like a good correspondence method.
fn perturbed_identity(mesh: &TriMesh, steps: usize, seed: u64) -> PointMap {
    let n = mesh.n_vertices();
    let mut nbr = vec![Vec::new(); n];
    for f in &mesh.faces {
        for i in 0..3 {
            nbr[f[i] as usize].push(f[(i + 1) % 3]);
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = (0..n as u32)
        .map(|mut v| {
            for _ in 0..steps {
                let l = &nbr[v as usize];
                v = l[rng.random_range(0..l.len())];
            }
            v
        })
        .collect();
    PointMap::new(target, n)
}

fn bench(c: &mut Criterion) {
    let mesh = bumpy_sphere(4); // 2 562 vertices
    let exact = ExactGeodesic::new(&mesh).unwrap();
    let heat = HeatSolver::new(&mesh).unwrap();
    let graph = EdgeGraph::new(&mesh).unwrap();
    let mut g = c.benchmark_group("geodesic_bumpy_sphere_2562");
    g.sample_size(10);
    g.bench_function("exact_full_row", |b| {
        b.iter(|| black_box(exact.distances(&[7]).unwrap()))
    });
    g.bench_function("heat_row_prefactored", |b| {
        b.iter(|| black_box(heat.distance(&[7]).unwrap()))
    });
    g.bench_function("heat_factorise", |b| {
        b.iter(|| black_box(HeatSolver::new(&mesh).unwrap()))
    });
    g.bench_function("dijkstra_row", |b| {
        b.iter(|| black_box(graph.distances(&[7]).unwrap()))
    });
    g.finish();

    let map = perturbed_identity(&mesh, 3, 1);
    let gt = GroundTruth::Dense((0..mesh.n_vertices() as u32).collect());
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &map,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    let mut g = c.benchmark_group("eval_bumpy_sphere_2562_all_vertices");
    g.sample_size(10);
    g.bench_function("exact_seq", |b| {
        b.iter(|| black_box(evaluate_with(&input, &exact, &EvalParams::default()).unwrap()))
    });
    g.bench_function("exact_2_threads", |b| {
        b.iter(|| {
            black_box(
                evaluate_with(
                    &input,
                    &exact,
                    &EvalParams::default().with_par(Par::rayon(2)),
                )
                .unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
