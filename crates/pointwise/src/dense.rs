//! Small dense kernels with explicit parallelism.
//!
//! faer's convenience methods (`self_adjoint_eigen`, `&a * &b`) use the
//! global parallelism setting; on this project's shared 2-core machines the
//! resulting rayon oversubscription made a `60 × 60` EVD take tens of
//! milliseconds. Everything here runs with the `Par` it is given (the
//! `k × k` kernels always sequentially); the symmetric EVD is the
//! workspace's one, [`dec_operators::sym_eig`], called with `Par::Seq`.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// `a · b` with parallelism `par`.
pub(crate) fn mul(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, par);
    out
}

/// `a · b`, sequential (for the small `k × k` products).
pub(crate) fn mul_seq(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    mul(a, b, Par::Seq)
}

/// Sequential Cholesky factor `L` (lower, `a = L Lᵀ`) of a symmetric
/// positive definite `k × k` matrix, or `None` if a pivot is not positive.
pub(crate) fn cholesky_seq(a: MatRef<'_, f64>) -> Option<Mat<f64>> {
    let k = a.nrows();
    let mut l = Mat::<f64>::zeros(k, k);
    for j in 0..k {
        let mut d = a[(j, j)];
        for t in 0..j {
            d -= l[(j, t)] * l[(j, t)];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in j + 1..k {
            let mut v = a[(i, j)];
            for t in 0..j {
                v -= l[(i, t)] * l[(j, t)];
            }
            l[(i, j)] = v / d;
        }
    }
    Some(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_and_evd_reconstruct() {
        let b = Mat::<f64>::from_fn(5, 5, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j { 3.0 } else { 0.0 }
        });
        let a = mul_seq(b.as_ref(), b.transpose());
        let l = cholesky_seq(a.as_ref()).unwrap();
        assert!((mul_seq(l.as_ref(), l.transpose()) - &a).norm_l2() < 1e-12 * a.norm_l2());
        let (lam, u) = dec_operators::sym_eig(a.as_ref(), Par::Seq).unwrap();
        assert!(lam.windows(2).all(|w| w[0] <= w[1]));
        let us = Mat::<f64>::from_fn(5, 5, |i, j| u[(i, j)] * lam[j]);
        assert!((mul_seq(us.as_ref(), u.transpose()) - &a).norm_l2() < 1e-12 * a.norm_l2());
        let indefinite = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 2.0 });
        assert!(cholesky_seq(indefinite.as_ref()).is_none());
    }
}
