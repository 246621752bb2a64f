//! NnIndex: k-d tree vs blocked brute force across dimensions.
//!
//! Points and queries are rows of LB eigenvector matrices (the real use),
//! n = m = 5 000 by default (bumpy icosphere level 5 subsampled rows).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::{Mat, Par};
use fmap_core::nn_search::{NnBackend, NnIndex};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn embedding(n: usize, d: usize, seed: u64) -> Mat<f64> {
    // Smooth "spectral-like" coordinates: products of sines of a random 3-D
    // point cloud (cheap stand-in for LB eigenvectors, same value ranges).
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            [
                rng.random::<f64>(),
                rng.random::<f64>(),
                rng.random::<f64>(),
            ]
        })
        .collect();
    Mat::from_fn(n, d, |i, j| {
        let f = 1.0 + j as f64 * 0.7;
        (f * pts[i][0] + 0.3 * j as f64).sin() * (0.5 * f * pts[i][1]).cos()
            + 0.1 * (f * pts[i][2]).sin()
    })
}

fn bench(c: &mut Criterion) {
    let n = 5000;
    let mut g = c.benchmark_group("nn_search");
    g.sample_size(10);
    for d in [3usize, 5, 6, 7, 8, 10, 20, 60] {
        let p = embedding(n, d, 1);
        let q = embedding(n, d, 2);
        for backend in [NnBackend::KdTree, NnBackend::BruteForce] {
            if backend == NnBackend::KdTree && d > 10 {
                continue;
            }
            g.bench_with_input(BenchmarkId::new(format!("{backend:?}"), d), &d, |b, _| {
                b.iter(|| {
                    let idx = NnIndex::new(p.as_ref(), backend);
                    idx.nearest(q.as_ref(), Par::Seq)
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
