//! Dense reference eigensolver for small meshes and test oracles.

use crate::basis::LbBasis;
use faer::{Mat, Side};

/// Solves `W φ = λ A φ` densely for a diagonal `A` and returns the smallest
/// `k` eigenpairs, A-orthonormal. Cost O(n³) time, O(n²) memory: use only for
/// `n` up to a few thousand (tests, oracles).
///
/// Sign rule: each eigenvector is flipped so that its entry of largest
/// absolute value... (provisional; see crate docs for the final rule).
///
/// # Panics
/// If sizes mismatch or `k > n`.
pub fn eigs_dense(w: &Mat<f64>, mass: &[f64], k: usize) -> LbBasis {
    let n = mass.len();
    assert_eq!(w.nrows(), n);
    assert!(k <= n);
    let s: Vec<f64> = mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let t = Mat::<f64>::from_fn(n, n, |i, j| s[i] * w[(i, j)] * s[j]);
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .expect("dense EVD converges");
    let vals = evd.S().column_vector();
    let u = evd.U();
    let mut vectors = Mat::<f64>::from_fn(n, k, |i, j| s[i] * u[(i, j)]);
    for j in 0..k {
        let mut best = 0.0f64;
        for i in 0..n {
            if vectors[(i, j)].abs() > best.abs() + 1e-12 {
                best = vectors[(i, j)];
            }
        }
        if best < 0.0 {
            for i in 0..n {
                vectors[(i, j)] = -vectors[(i, j)];
            }
        }
    }
    LbBasis {
        eigenvalues: (0..k).map(|j| vals[j]).collect(),
        vectors,
        mass: mass.to_vec(),
    }
}
