//! Synthetic pair data: descriptors related by a near-diagonal orthogonal map.
#![allow(dead_code)]

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub struct Synthetic {
    pub f: Mat<f64>,
    pub g: Mat<f64>,
    pub lambda_x: Vec<f64>,
    pub lambda_y: Vec<f64>,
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
    let lambda_x = spec(k1, &mut r);
    let lambda_y = spec(k2, &mut r);
    Synthetic {
        f,
        g,
        lambda_x,
        lambda_y,
        c_true: c,
    }
}

pub fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}

/// The raw problem of `data` with weights `eff` solved by `backend`:
/// `(C_{X,Y}, C_{Y,X}, solution)`.
pub fn solve_raw(
    data: &coupled_solve::PairData<'_>,
    eff: &coupled_solve::Effective,
    backend: coupled_solve::Backend,
    tol: f64,
    accept_tol: f64,
    max_iter: usize,
) -> Result<(Mat<f64>, Mat<f64>, coupled_solve::CoupledSolution), coupled_solve::CoupledError> {
    let problem = coupled_solve::CoupledProblem::from_pair(data, eff)?;
    let coupling = coupled_solve::Coupling::new(eff.weights.beta, eff.weights.gamma);
    let opts = coupled_solve::SolveOptions {
        backend,
        tol,
        accept_tol,
        max_iter,
    };
    let sol = coupled_solve::solve_coupled(&problem, &coupling, &opts)?;
    Ok((sol.c_xy.c.clone(), sol.c_yx.c.clone(), sol))
}

/// The CG backend's system for `data` with weights `eff`.
pub fn pcg_system(
    data: &coupled_solve::PairData<'_>,
    eff: &coupled_solve::Effective,
) -> coupled_solve::PcgSystem {
    let problem = coupled_solve::CoupledProblem::from_pair(data, eff).unwrap();
    let coupling = coupled_solve::Coupling::new(eff.weights.beta, eff.weights.gamma);
    coupled_solve::PcgSystem::new(&problem, &coupling).unwrap()
}
