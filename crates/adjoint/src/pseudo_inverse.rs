//! Pseudo-inverses of positive semi-definite inner-product matrices.
//!
//! The conformal inner product `h^C(f, g) = ∫ ∇f·∇g` has the constants in its
//! kernel, so its Gram matrix `H = Bᵀ W B` is only PSD and the paper's eq. (9)
//! uses `H⁺`. "Near zero" is decided by one documented relative threshold:
//! an eigenvalue `μ` of `H` is treated as zero when
//! `|μ| ≤ rel_tol · max_i |μ_i|` (default [`PINV_REL_TOL`]).

use crate::{check, AdjointError};
use faer::{Mat, MatRef};

/// Default relative threshold for [`psd_pseudo_inverse`] and
/// [`diag_pseudo_inverse`]: eigenvalues `|μ| ≤ 1e-8 · max|μ|` count as zero.
///
/// Chosen far above round-off of `λ_0 ≈ 0` (≈ 1e-13 relative on meshes of
/// 10⁴ vertices) and far below the smallest non-zero ratio that occurs in
/// practice (`λ_1 / λ_{k-1}` ≈ 1e-3 even in full bases of small meshes).
pub const PINV_REL_TOL: f64 = 1e-8;

/// Moore–Penrose pseudo-inverse `H⁺` of a symmetric PSD `k × k` matrix `H`,
/// via its eigendecomposition `H = U diag(μ) Uᵀ`:
/// `H⁺ = U diag(μ⁺) Uᵀ` with `μ⁺ = 1/μ` if `|μ| > rel_tol · max|μ|`, else 0.
///
/// Only the lower triangle of `h` is read.
///
/// # Errors
/// [`AdjointError::NonFinite`] for NaN input, [`AdjointError::Eigen`] if the
/// dense EVD fails, [`AdjointError::DimensionMismatch`] if `h` is not square.
///
/// # Performance
/// O(k³) (dense EVD).
pub fn psd_pseudo_inverse(h: MatRef<'_, f64>, rel_tol: f64) -> Result<Mat<f64>, AdjointError> {
    check::dim("H (square)", h.nrows(), h.ncols())?;
    check::finite(h, "H")?;
    let k = h.nrows();
    if k == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let (mu, u) =
        spectral_basis::sym_eig(h, faer::Par::Seq).ok_or(AdjointError::Eigen { what: "H" })?;
    let max = (0..k).map(|i| mu[i].abs()).fold(0.0, f64::max);
    let inv: Vec<f64> = (0..k)
        .map(|i| {
            if mu[i].abs() > rel_tol * max {
                1.0 / mu[i]
            } else {
                0.0
            }
        })
        .collect();
    let us = Mat::<f64>::from_fn(k, k, |i, j| u[(i, j)] * inv[j]);
    Ok(&us * u.transpose())
}

/// Pseudo-inverse of a diagonal matrix given by its diagonal `d`
/// (e.g. `Δ⁺` for the Laplace–Beltrami eigenvalues): `d_i⁺ = 1/d_i` if
/// `|d_i| > rel_tol · max|d|`, else 0. Cost O(k).
pub fn diag_pseudo_inverse(d: &[f64], rel_tol: f64) -> Vec<f64> {
    let max = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    d.iter()
        .map(|&x| {
            if x.abs() > rel_tol * max {
                1.0 / x
            } else {
                0.0
            }
        })
        .collect()
}
