//! Speed targets: the adjoint-coupled solve for 60 × 60 maps (7 200
//! unknowns) ≤ 50 ms and 100 × 100 ≤ 300 ms, on synthetic descriptor data
//! with FAUST-like structure (20 descriptors, Weyl-like spectra).
//! Run: `cargo bench -p coupled-solve --bench coupled_solve`.

use coupled_solve::{estimate_pair, Method, Params};
use criterion::{criterion_group, criterion_main, Criterion};
use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Data {
    f: Mat<f64>,
    g: Mat<f64>,
    l1: Vec<f64>,
    l2: Vec<f64>,
}

fn data(k: usize, d: usize, seed: u64) -> Data {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let c = Mat::from_fn(k, k, |i, j| {
        if i == j {
            if r.random::<f64>() < 0.5 {
                -1.0
            } else {
                1.0
            }
        } else if i.abs_diff(j) <= 2 {
            0.1 * (2.0 * r.random::<f64>() - 1.0)
        } else {
            0.0
        }
    });
    let f = Mat::from_fn(k, d, |i, _| {
        (2.0 * r.random::<f64>() - 1.0) / (1.0 + i as f64)
    });
    let noise = Mat::from_fn(k, d, |i, _| {
        0.1 * (2.0 * r.random::<f64>() - 1.0) / (1.0 + i as f64)
    });
    let g = &c * &f + noise;
    let spec = |r: &mut ChaCha8Rng| -> Vec<f64> {
        (0..k)
            .map(|i| {
                if i == 0 {
                    0.0
                } else {
                    7.0 * (i as f64 + 0.5 * r.random::<f64>())
                }
            })
            .collect()
    };
    let l1 = spec(&mut r);
    let l2 = spec(&mut r);
    Data { f, g, l1, l2 }
}

fn bench(c: &mut Criterion) {
    for &k in &[60usize, 100] {
        let d = data(k, 20, 1);
        for (name, params) in [
            ("scale_free", Params::with_method(Method::Adjoint)),
            ("paper_raw", Params::paper()),
        ] {
            // report iterations once (outside timing)
            let (_, _, rep) =
                estimate_pair(d.f.as_ref(), d.g.as_ref(), &d.l1, &d.l2, &params).unwrap();
            eprintln!(
                "k = {k} {name}: {} PCG iterations, residual {:.2e}",
                rep.iterations, rep.relative_residual
            );
            c.bench_function(&format!("adjoint_coupled_{k}x{k}_{name}"), |b| {
                b.iter(|| estimate_pair(d.f.as_ref(), d.g.as_ref(), &d.l1, &d.l2, &params).unwrap())
            });
        }
        let std = Params::with_method(Method::Standard);
        c.bench_function(&format!("standard_{k}x{k}"), |b| {
            b.iter(|| estimate_pair(d.f.as_ref(), d.g.as_ref(), &d.l1, &d.l2, &std).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
