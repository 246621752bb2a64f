//! Synthetic pair data: descriptors related by a near-diagonal orthogonal map.
#![allow(dead_code)]

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub struct Synthetic {
    pub f: Mat<f64>,
    pub g: Mat<f64>,
    pub lambda_1: Vec<f64>,
    pub lambda_2: Vec<f64>,
    /// The ground-truth C₁₂ (k₂ × k₁).
    pub c_true: Mat<f64>,
}

/// `G = C* F + noise·N` with `C*` a block-diagonal orthogonal matrix
/// (random 2×2 rotations on consecutive pairs, random signs), eigenvalues
/// ≈ Weyl-like `i·scale` with jitter on both shapes.
pub fn synthetic(k1: usize, k2: usize, d: usize, noise: f64, seed: u64) -> Synthetic {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let mut c = Mat::<f64>::zeros(k2, k1);
    let m = k1.min(k2);
    let mut i = 0;
    while i < m {
        if i + 1 < m && r.random::<f64>() < 0.5 {
            let a: f64 = r.random::<f64>() * 0.6;
            let (s, co) = a.sin_cos();
            c[(i, i)] = co;
            c[(i, i + 1)] = -s;
            c[(i + 1, i)] = s;
            c[(i + 1, i + 1)] = co;
            i += 2;
        } else {
            c[(i, i)] = if r.random::<f64>() < 0.5 { -1.0 } else { 1.0 };
            i += 1;
        }
    }
    let f = Mat::from_fn(k1, d, |i, _| {
        (2.0 * r.random::<f64>() - 1.0) / (1.0 + i as f64).sqrt()
    });
    let nz = Mat::from_fn(k2, d, |_, _| 2.0 * r.random::<f64>() - 1.0);
    let g = &c * &f + faer::Scale(noise) * &nz;
    let spec = |k: usize, r: &mut ChaCha8Rng| -> Vec<f64> {
        (0..k)
            .map(|i| {
                if i == 0 {
                    0.0
                } else {
                    0.05 * (i as f64 + 0.3 * r.random::<f64>())
                }
            })
            .collect()
    };
    let lambda_1 = spec(k1, &mut r);
    let lambda_2 = spec(k2, &mut r);
    Synthetic {
        f,
        g,
        lambda_1,
        lambda_2,
        c_true: c,
    }
}

pub fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}
