//! The standard one-directional estimate (OBCS*12, paper §5 first equation):
//! `C₁₂ = argmin ‖C F − G‖² + α‖Δ₂C − CΔ₁‖²`, solved exactly row by row.

use crate::problem::commutator_weights;
use crate::CoupledError;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

/// Exact minimiser `C` (`k₂ × k₁`) of `‖C F − G‖² + α‖Δ₂C − CΔ₁‖²` for
/// `F` (`k₁ × d`), `G` (`k₂ × d`), `λ₁` (`k₁`), `λ₂` (`k₂`), and its
/// relative optimality residual `‖∇E(C)‖ / ‖∇E(0)‖`.
///
/// With diagonal `Δ` the normal equations decouple by rows:
/// `(F Fᵀ + α diag_j (λ₂ᵢ − λ₁ⱼ)²) cᵢᵀ = F gᵢᵀ` (`k₁ × k₁` each), solved by
/// dense Cholesky plus one step of iterative refinement.
///
/// # Errors
/// [`CoupledError::Singular`] if a row system is not positive definite
/// (e.g. fewer descriptors than `k₁` and `α = 0`).
///
/// # Performance
/// O(k₁²·d + k₂·k₁³).
pub fn solve_one_direction(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_1: &[f64],
    lambda_2: &[f64],
    alpha: f64,
) -> Result<(Mat<f64>, f64), CoupledError> {
    let (k1, k2) = (f.nrows(), g.nrows());
    let m1 = f * f.transpose();
    let r = g * f.transpose(); // k2 × k1
    let d = commutator_weights(lambda_1, lambda_2);
    let mut c = Mat::<f64>::zeros(k2, k1);
    let mut s = Mat::<f64>::zeros(k1, k1);
    for i in 0..k2 {
        s.copy_from(&m1);
        for j in 0..k1 {
            s[(j, j)] += alpha * d[(i, j)];
        }
        let llt = s.llt(Side::Lower).map_err(|_| CoupledError::Singular {
            what: "row system F Fᵀ + α diag(D_i)",
        })?;
        let rhs = Mat::<f64>::from_fn(k1, 1, |j, _| r[(i, j)]);
        let mut x = llt.solve(&rhs);
        // one step of iterative refinement
        let res = &rhs - &s * &x;
        x += llt.solve(&res);
        for j in 0..k1 {
            c[(i, j)] = x[(j, 0)];
        }
    }
    let grad = &c * &m1 + Mat::<f64>::from_fn(k2, k1, |i, j| alpha * d[(i, j)] * c[(i, j)]) - &r;
    let denom = r.norm_l2();
    let rel = if denom > 0.0 {
        grad.norm_l2() / denom
    } else {
        grad.norm_l2()
    };
    Ok((c, rel))
}
