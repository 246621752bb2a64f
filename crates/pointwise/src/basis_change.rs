//! The change of basis of Section 7: a basis of `L²(Y)` orthonormal for a
//! modified inner product `H̃_Y`.
//!
//! Solves the dense generalised eigenproblem `Δ_Y φ = μ H̃_Y φ`
//! (`k_Y × k_Y`) and stores the eigenvectors as the columns of `e`, so that
//! the new basis is `Φ̃_Y = Φ_Y e` with `eᵀ H̃_Y e = I` and
//! `eᵀ Δ_Y e = diag(μ)` (μ ascending). Coefficients transform as
//! `c̃ = e⁻¹ c`, hence `C̃_{X,Y} = e⁻¹ C_{X,Y}`.

use crate::dense::mul_seq;
use crate::error::{check_finite, PointwiseError};
use dec_operators::sym_eig;
use faer::{Mat, MatRef, Par};

/// Parameters of [`basis_change`].
#[derive(Clone, Debug, PartialEq)]
pub struct BasisChangeParams {
    /// Relative eigenvalue floor `ε`: the matrix used is
    /// `H_ε = U diag(max(λ_i, ε·λ_max)) Uᵀ` for `sym(H̃) = U diag(λ) Uᵀ`,
    /// which makes a merely positive semi-definite `H̃` (e.g.
    /// `C_{Y,X}ᵀC_{Y,X}` with `k_X < k_Y`, or a PSD fit whose `C` has
    /// `k_Y > k_X`) invertible with condition number `≤ 1/ε`, and leaves the
    /// well-determined part of `H̃` untouched. Default `1e-6`.
    pub epsilon: f64,
    /// Accepted `max_ij |(eᵀ H_ε e − I)_ij|`; larger gives
    /// [`PointwiseError::NotConverged`]. Default `1e-8`.
    pub orthonormality_tol: f64,
}

impl Default for BasisChangeParams {
    fn default() -> Self {
        Self {
            epsilon: 1e-6,
            orthonormality_tol: 1e-8,
        }
    }
}

/// A change of basis `Φ̃_Y = Φ_Y e` on shape Y.
#[derive(Clone, Debug)]
pub struct BasisChange {
    /// `e`, `k_Y × k_Y`: columns are the generalised eigenvectors,
    /// `eᵀ H_ε e = I`. Sign rule: the entry of largest magnitude of each
    /// column is positive.
    pub e: Mat<f64>,
    /// `e⁻¹`, `k_Y × k_Y` (closed form `Qᵀ Λ_ε^{1/2} Uᵀ`, see
    /// [`basis_change`]).
    pub e_inv: Mat<f64>,
    /// Generalised eigenvalues `μ` of `Δ_Y φ = μ H_ε φ`, ascending (`k_Y`).
    pub mu: Vec<f64>,
    /// Largest amount by which an eigenvalue of `sym(H̃)` was raised to the
    /// floor `ε·λ_max` (0 when `H̃` is well conditioned).
    pub shift: f64,
    /// Achieved `max_ij |(eᵀ H_ε e − I)_ij|` (checked against `orthonormality_tol`).
    pub orthonormality_residual: f64,
}

/// Builds the basis change for the inner product `h_tilde` (`H̃_Y`,
/// `k_Y × k_Y`, symmetric positive semi-definite) and the LB eigenvalues
/// `delta_y` (`Δ_Y`, the first `k_Y` eigenvalues of Y).
///
/// Method: `sym(H̃) = U diag(λ) Uᵀ`, floor `λ_ε = max(λ, ε λ_max)`,
/// `S = Λ_ε^{-1/2} Uᵀ Δ_Y U Λ_ε^{-1/2} = Q diag(μ) Qᵀ` (dense symmetric
/// EVDs), `e = U Λ_ε^{-1/2} Q`, `e⁻¹ = Qᵀ Λ_ε^{1/2} Uᵀ`.
///
/// # Errors
/// [`PointwiseError::DimensionMismatch`] if `h_tilde` is not square or
/// `delta_y.len() != k_Y`; [`PointwiseError::NonFinite`];
/// [`PointwiseError::NotPositiveDefinite`] if `λ_max(H̃) ≤ 0` or `ε ≤ 0`; [`PointwiseError::Decomposition`]
/// if the dense EVD fails; [`PointwiseError::NotConverged`] if the achieved
/// orthonormality residual exceeds `params.orthonormality_tol` (ill-conditioned `H_ε`: increase
/// `epsilon`).
///
/// # Performance
/// O(k_Y³); negligible next to the nearest-neighbour search.
pub fn basis_change(
    h_tilde: MatRef<'_, f64>,
    delta_y: &[f64],
    params: &BasisChangeParams,
) -> Result<BasisChange, PointwiseError> {
    let k = h_tilde.nrows();
    if h_tilde.ncols() != k {
        return Err(PointwiseError::DimensionMismatch {
            what: "H̃ must be square",
            expected: k,
            got: h_tilde.ncols(),
        });
    }
    if delta_y.len() != k {
        return Err(PointwiseError::DimensionMismatch {
            what: "Δ_Y length vs H̃",
            expected: k,
            got: delta_y.len(),
        });
    }
    if k == 0 {
        return Err(PointwiseError::Empty { what: "H̃" });
    }
    check_finite(h_tilde, "H̃")?;
    if delta_y.iter().any(|d| !d.is_finite()) {
        return Err(PointwiseError::NonFinite { what: "Δ_Y" });
    }
    let h_sym = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (h_tilde[(i, j)] + h_tilde[(j, i)]));
    let (lam_h, u) = sym_eig(h_sym.as_ref(), Par::Seq)
        .ok_or(PointwiseError::Decomposition { what: "EVD of H̃" })?;
    let lambda_max = lam_h[k - 1];
    if lambda_max.is_nan() || lambda_max <= 0.0 {
        return Err(PointwiseError::NotPositiveDefinite {
            lambda_max,
            epsilon: params.epsilon,
        });
    }
    let floor = params.epsilon * lambda_max;
    if floor.is_nan() || floor <= 0.0 {
        return Err(PointwiseError::NotPositiveDefinite {
            lambda_max,
            epsilon: params.epsilon,
        });
    }
    // H_ε = U diag(max(λ, ε λ_max)) Uᵀ = R Rᵀ with R = U diag(√λ_ε).
    let lam: Vec<f64> = lam_h.iter().map(|&l| l.max(floor)).collect();
    let shift = (0..k).map(|i| lam[i] - lam_h[i]).fold(0.0f64, f64::max);
    let h_eps = Mat::<f64>::from_fn(k, k, |i, j| {
        (0..k).map(|t| u[(i, t)] * lam[t] * u[(j, t)]).sum()
    });
    let r_inv = Mat::<f64>::from_fn(k, k, |i, j| u[(i, j)] / lam[j].sqrt()); // U Λ^{-1/2}
                                                                             // S = R⁻¹ Δ R⁻ᵀ = Λ^{-1/2} Uᵀ Δ U Λ^{-1/2}.
    let d_r = Mat::<f64>::from_fn(k, k, |i, j| delta_y[i] * r_inv[(i, j)]);
    let s = mul_seq(r_inv.transpose(), d_r.as_ref());
    let s = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let (mu, mut q) = sym_eig(s.as_ref(), Par::Seq).ok_or(PointwiseError::Decomposition {
        what: "EVD of H_ε^{-1/2} Δ_Y H_ε^{-1/2}",
    })?;
    // e = U Λ^{-1/2} Q.
    let mut e = mul_seq(r_inv.as_ref(), q.as_ref());
    // Sign rule on e (and consistently on Q).
    for j in 0..k {
        let mut best = 0.0f64;
        for i in 0..k {
            if e[(i, j)].abs() > best.abs() {
                best = e[(i, j)];
            }
        }
        if best < 0.0 {
            for i in 0..k {
                e[(i, j)] = -e[(i, j)];
                q[(i, j)] = -q[(i, j)];
            }
        }
    }
    // e⁻¹ = Qᵀ Λ^{1/2} Uᵀ.
    let r_t = Mat::<f64>::from_fn(k, k, |i, j| lam[i].sqrt() * u[(j, i)]);
    let e_inv = mul_seq(q.transpose(), r_t.as_ref());
    let gram = mul_seq(mul_seq(e.transpose(), h_eps.as_ref()).as_ref(), e.as_ref());
    let mut res = 0.0f64;
    for j in 0..k {
        for i in 0..k {
            let t = if i == j { 1.0 } else { 0.0 };
            res = res.max((gram[(i, j)] - t).abs());
        }
    }
    if res.is_nan() || res > params.orthonormality_tol {
        return Err(PointwiseError::NotConverged {
            solver: "basis change (eᵀ H_ε e = I)",
            iterations: 1,
            residual: res,
            tolerance: params.orthonormality_tol,
        });
    }
    Ok(BasisChange {
        e,
        e_inv,
        mu,
        shift,
        orthonormality_residual: res,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generalised_eigenpairs_and_inverse() {
        let k = 6;
        let b = Mat::<f64>::from_fn(k, k, |i, j| {
            ((i * 3 + j * 5) % 7) as f64 * 0.1 + if i == j { 1.0 } else { 0.0 }
        });
        let h: Mat<f64> = &b * b.transpose();
        let delta: Vec<f64> = (0..k).map(|i| i as f64 * 0.7).collect();
        let bc = basis_change(h.as_ref(), &delta, &BasisChangeParams::default()).unwrap();
        let d = Mat::<f64>::from_fn(k, k, |i, j| if i == j { delta[i] } else { 0.0 });
        // Δ e = H e diag(μ)
        let lhs: Mat<f64> = &d * &bc.e;
        let rhs: Mat<f64> = &h * &bc.e;
        for j in 0..k {
            for i in 0..k {
                assert!((lhs[(i, j)] - bc.mu[j] * rhs[(i, j)]).abs() < 1e-9);
            }
        }
        assert!(bc.mu.windows(2).all(|w| w[0] <= w[1] + 1e-12));
        let id: Mat<f64> = &bc.e_inv * &bc.e;
        for j in 0..k {
            for i in 0..k {
                assert!((id[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn rejects_nan_and_zero() {
        let mut h = Mat::<f64>::identity(3, 3);
        h[(1, 1)] = f64::NAN;
        assert!(matches!(
            basis_change(h.as_ref(), &[0.0, 1.0, 2.0], &BasisChangeParams::default()),
            Err(PointwiseError::NonFinite { .. })
        ));
        let z = Mat::<f64>::zeros(3, 3);
        assert!(matches!(
            basis_change(z.as_ref(), &[0.0, 1.0, 2.0], &BasisChangeParams::default()),
            Err(PointwiseError::NotPositiveDefinite { .. })
        ));
    }
}
