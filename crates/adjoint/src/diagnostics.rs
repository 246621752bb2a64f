//! Area-preservation and conformality scores of a pair of maps.

use crate::adjoint_map::{area_adjoint_lb, conformal_adjoint_lb};
use crate::pseudo_inverse::PINV_REL_TOL;
use crate::{check, AdjointError};
use fmap_core::FunctionalMap;
use serde::Serialize;

/// How far the inverse-direction map `C_{Y,X}` is from the adjoints of `C_{X,Y}`
/// (paper §3.3: equal iff the map is area-preserving / conformal).
///
/// Both scores are relative Frobenius norms (0 = perfect, ≈ 1 = unrelated):
/// - `area_preservation = ‖C_{Y,X} − X^A(C_{X,Y})‖ / ‖C_{Y,X}‖` with `X^A(C_{X,Y}) = C_{X,Y}ᵀ`;
/// - `conformality = ‖P(C_{Y,X} − X^C(C_{X,Y}))P‖ / ‖P C_{Y,X} P‖` with
///   `X^C(C_{X,Y}) = Δ_X⁺ C_{X,Y}ᵀ Δ_Y`, and `P` restricting to basis functions with
///   non-zero eigenvalue (the conformal adjoint is defined modulo constants).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AdjointDiagnostics {
    /// `‖C_{Y,X} − C_{X,Y}ᵀ‖_F / ‖C_{Y,X}‖_F`.
    pub area_preservation: f64,
    /// `‖C_{Y,X} − Δ_X⁺C_{X,Y}ᵀΔ_Y‖_F / ‖C_{Y,X}‖_F` on the non-constant block.
    pub conformality: f64,
}

/// Computes [`AdjointDiagnostics`] for `C_{X,Y}` (`k_Y × k_X`) and
/// `C_{Y,X}` (`k_X × k_Y`) in Laplace–Beltrami bases with eigenvalues
/// `lambda_x` (`k_X`) and `lambda_y` (`k_Y`).
///
/// A zero denominator gives `NaN`-free `0` if the numerator is zero too,
/// otherwise `+∞`.
///
/// # Errors
/// Size mismatches, NaN.
///
/// # Performance
/// O(k_X·k_Y).
pub fn adjoint_diagnostics(
    c_xy: &FunctionalMap,
    c_yx: &FunctionalMap,
    lambda_x: &[f64],
    lambda_y: &[f64],
) -> Result<AdjointDiagnostics, AdjointError> {
    check::dim("C_YX rows (k_X = C_XY columns)", c_xy.k_from(), c_yx.k_to())?;
    check::dim("C_YX columns (k_Y = C_XY rows)", c_xy.k_to(), c_yx.k_from())?;
    check::finite(c_yx.c.as_ref(), "C_YX")?;
    let xa = area_adjoint_lb(c_xy)?;
    let xc = conformal_adjoint_lb(c_xy, lambda_x, lambda_y, PINV_REL_TOL)?;
    let max_x = lambda_x.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let max_y = lambda_y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (kx, ky) = (c_xy.k_from(), c_xy.k_to());
    let (mut na, mut da, mut nc, mut dc) = (0.0, 0.0, 0.0, 0.0);
    for j in 0..ky {
        for i in 0..kx {
            let v = c_yx.c[(i, j)];
            na += (v - xa.matrix[(i, j)]).powi(2);
            da += v * v;
            let nonconst = lambda_x[i].abs() > PINV_REL_TOL * max_x
                && lambda_y[j].abs() > PINV_REL_TOL * max_y;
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
