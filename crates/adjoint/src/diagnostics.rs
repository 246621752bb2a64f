//! Area-preservation and conformality scores of a pair of maps.

use crate::adjoint_map::{area_adjoint_lb, conformal_adjoint_lb};
use crate::pseudo_inverse::PINV_REL_TOL;
use crate::{check, AdjointError};
use fmap_core::FunctionalMap;
use serde::Serialize;

/// How far the inverse-direction map `C₂₁` is from the adjoints of `C₁₂`
/// (paper §3.3: equal iff the map is area-preserving / conformal).
///
/// Both scores are relative Frobenius norms (0 = perfect, ≈ 1 = unrelated):
/// - `area_preservation = ‖C₂₁ − X^A(C₁₂)‖ / ‖C₂₁‖` with `X^A(C₁₂) = C₁₂ᵀ`;
/// - `conformality = ‖P(C₂₁ − X^C(C₁₂))P‖ / ‖P C₂₁ P‖` with
///   `X^C(C₁₂) = Δ₁⁺ C₁₂ᵀ Δ₂`, and `P` restricting to basis functions with
///   non-zero eigenvalue (the conformal adjoint is defined modulo constants).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AdjointDiagnostics {
    /// `‖C₂₁ − C₁₂ᵀ‖_F / ‖C₂₁‖_F`.
    pub area_preservation: f64,
    /// `‖C₂₁ − Δ₁⁺C₁₂ᵀΔ₂‖_F / ‖C₂₁‖_F` on the non-constant block.
    pub conformality: f64,
}

/// Computes [`AdjointDiagnostics`] for `C₁₂ = C_{1,2}` (`k₂ × k₁`) and
/// `C₂₁ = C_{2,1}` (`k₁ × k₂`) in Laplace–Beltrami bases with eigenvalues
/// `lambda_1` (`k₁`) and `lambda_2` (`k₂`).
///
/// A zero denominator gives `NaN`-free `0` if the numerator is zero too,
/// otherwise `+∞`.
///
/// # Errors
/// Size mismatches, NaN.
///
/// # Performance
/// O(k₁·k₂).
pub fn adjoint_diagnostics(
    c12: &FunctionalMap,
    c21: &FunctionalMap,
    lambda_1: &[f64],
    lambda_2: &[f64],
) -> Result<AdjointDiagnostics, AdjointError> {
    check::dim("C21 rows (k1 = C12.ncols())", c12.k_from(), c21.k_to())?;
    check::dim("C21 cols (k2 = C12.nrows())", c12.k_to(), c21.k_from())?;
    check::finite(c21.c.as_ref(), "C21")?;
    let xa = area_adjoint_lb(c12)?;
    let xc = conformal_adjoint_lb(c12, lambda_1, lambda_2, PINV_REL_TOL)?;
    let max1 = lambda_1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let max2 = lambda_2.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (k1, k2) = (c12.k_from(), c12.k_to());
    let (mut na, mut da, mut nc, mut dc) = (0.0, 0.0, 0.0, 0.0);
    for j in 0..k2 {
        for i in 0..k1 {
            let v = c21.c[(i, j)];
            na += (v - xa.matrix[(i, j)]).powi(2);
            da += v * v;
            let nonconst =
                lambda_1[i].abs() > PINV_REL_TOL * max1 && lambda_2[j].abs() > PINV_REL_TOL * max2;
            if nonconst {
                nc += (v - xc.matrix[(i, j)]).powi(2);
                dc += v * v;
            }
        }
    }
    let ratio = |n: f64, d: f64| {
        if d > 0.0 {
            (n / d).sqrt()
        } else if n == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    };
    Ok(AdjointDiagnostics {
        area_preservation: ratio(na, da),
        conformality: ratio(nc, dc),
    })
}
