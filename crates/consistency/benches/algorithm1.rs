//! Speed of Algorithm 1 (10 and 50 shapes, m = 60). Run:
//! `cargo bench -p consistency --bench algorithm1` (the renderer's bench
//! is `cargo bench -p viz --bench render`).

use consistency::{highlight_deformations, CollectionShape, HighlightOptions, ShapeCollection};
use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use rand::{Rng, SeedableRng};
use spectral_basis::LbBasis;
use std::hint::black_box;
use std::time::Duration;

/// A collection of `n` shapes with random near-orthogonal `m × m` maps (the
/// cost of Algorithm 1 does not depend on the maps' content).
fn collection(n: usize, m: usize) -> ShapeCollection {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let basis = LbBasis {
        eigenvalues: (0..m).map(|i| i as f64).collect(),
        vectors: Mat::from_fn(m, m, |i, j| if i == j { 1.0 } else { 0.0 }),
        mass: vec![1.0; m],
    };
    let shapes = (0..n)
        .map(|i| CollectionShape {
            name: format!("s{i}"),
            basis: basis.clone(),
            mesh: None,
        })
        .collect();
    ShapeCollection::from_maps(shapes, m, |_, _| {
        Mat::from_fn(m, m, |i, j| {
            (if i == j { 1.0 } else { 0.0 }) + 0.05 * (rng.random::<f64>() - 0.5)
        })
    })
    .expect("valid collection")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("algorithm1");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for n in [10usize, 50] {
        let col = collection(n, 60);
        g.bench_function(format!("n{n}_m60"), |b| {
            b.iter(|| {
                black_box(highlight_deformations(&col, &HighlightOptions::default()).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
