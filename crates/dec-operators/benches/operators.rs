//! Assembly cost of the operators on a 40 962-vertex icosphere (level 6) and
//! of the intrinsic Delaunay flips on a perturbed one.
//! Run: `cargo bench -p dec-operators --bench operators`.

use criterion::{criterion_group, criterion_main, Criterion};
use dec_operators::*;
use std::hint::black_box;

fn perturbed(level: u32, amp: f64) -> mesh_io::TriMesh {
    let mut m = mesh_gen::icosphere(level);
    for (i, p) in m.positions.iter_mut().enumerate() {
        let r = 1.0 + amp * (((i as f64) * 12.9898).sin() * 43_758.545).fract();
        *p = p.map(|c| c * r);
    }
    m
}

fn bench(c: &mut Criterion) {
    let mesh = mesh_gen::icosphere(6);
    let mut g = c.benchmark_group("icosphere6_40962v");
    g.sample_size(10);
    g.bench_function("cotan_laplacian", |b| {
        b.iter(|| cotan_laplacian(black_box(&mesh)))
    });
    g.bench_function("lumped_mass", |b| b.iter(|| lumped_mass(black_box(&mesh))));
    g.bench_function("voronoi_mass", |b| {
        b.iter(|| voronoi_mass(black_box(&mesh)))
    });
    g.bench_function("fem_mass", |b| b.iter(|| fem_mass(black_box(&mesh))));
    g.bench_function("gradient", |b| b.iter(|| gradient(black_box(&mesh))));
    let n = mesh.n_vertices();
    let mut trip = Vec::new();
    for f in &mesh.faces {
        for a in 0..3 {
            for b in 0..3 {
                trip.push(faer::sparse::Triplet::new(
                    f[a] as usize,
                    f[b] as usize,
                    1.0,
                ));
            }
        }
    }
    g.bench_function("assembly_counting_sort_9_per_face", |b| {
        b.iter(|| assembly::csc_from_triplets(n, n, black_box(&trip)))
    });
    g.bench_function("assembly_faer_try_new_from_triplets_9_per_face", |b| {
        b.iter(|| {
            faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(n, n, black_box(&trip))
                .unwrap()
        })
    });
    let bumpy = perturbed(6, 0.01);
    g.bench_function("intrinsic_delaunay_laplacian_perturbed", |b| {
        b.iter(|| intrinsic_delaunay_laplacian(black_box(&bumpy)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
