//! Criterion benchmark: `compute_basis` on an icosphere of level 5
//! (10 242 vertices), k = 60, sequential.

use criterion::{criterion_group, criterion_main, Criterion};
use spectral_basis::{compute_basis, BasisOptions};

fn bench_eigs(c: &mut Criterion) {
    let mesh = mesh_gen::icosphere(5);
    let opts = BasisOptions::default();
    let mut g = c.benchmark_group("eigs");
    g.sample_size(10);
    g.bench_function("icosphere5_k60", |b| {
        b.iter(|| {
            let (basis, _) = compute_basis(&mesh, 60, &opts).expect("converges");
            std::hint::black_box(basis.eigenvalues[59])
        })
    });
    g.finish();
}

criterion_group!(benches, bench_eigs);
criterion_main!(benches);
