//! Criterion benchmark: `compute_basis` on an icosphere of level 5
//! (10 242 vertices), k = 60 and k = 200, sequential.
//!
//! Run: `cargo bench -p spectral-basis --bench eigs`. The scipy comparison
//! on real meshes is `scripts/compare_scipy.sh` (see docs/BENCHMARKS.md).

use criterion::{criterion_group, criterion_main, Criterion};
use spectral_basis::{compute_basis, BasisOptions};

fn bench_eigs(c: &mut Criterion) {
    let mesh = mesh_gen::icosphere(5);
    let opts = BasisOptions::default();
    let mut g = c.benchmark_group("eigs");
    g.sample_size(10);
    for k in [60usize, 200] {
        g.bench_function(format!("icosphere5_k{k}"), |b| {
            b.iter(|| {
                let (basis, _) = compute_basis(&mesh, k, &opts).expect("converges");
                std::hint::black_box(basis.eigenvalues[k - 1])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_eigs);
criterion_main!(benches);
