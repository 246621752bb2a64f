//! Estimating the area adjoint `X^A_{X,Y}` from `C_{X,Y}` alone through the
//! κ identity (Prop. 3.2).
//!
//! Prop. 3.2: with `κ = X^A_{Y,X}(1_Y)` (a function on X; `X^A_{Y,X}` is the
//! area adjoint of `C_{X,Y}`, i.e. `C_{X,Y}ᵀ` in LB bases),
//! `X^A_{X,Y}(κ·f) = C_{X,Y} f` for all `f ∈ L²(X)`. `κ` is the density of
//! Y's area pushed to X (`κ ≡ 1` for area-preserving maps). Restricted to
//! the first `k_X` basis functions this reads `X^A M_κ = C` with the
//! multiplication matrix `M_κ = Φ_Xᵀ A_X diag(κ) Φ_X`, hence
//! `X^A ≈ C M_κ⁻¹`.
//!
//! Direction: `X^A_{X,Y} : L²(X) → L²(Y)` (`k_Y × k_X`, like `C_{X,Y}`);
//! it is the adjoint of `C_{Y,X}`, so for a bijection `X^A_{X,Y} = C_{Y,X}ᵀ`
//! in LB bases.

use crate::dense::mul_seq;
use crate::error::PointwiseError;
use dec_operators::sym_eig;
use faer::{Mat, Par};
use fmap_core::FunctionalMap;
use spectral_basis::LbBasis;

/// Reciprocal condition below which `M_κ` counts as singular.
pub const MULTIPLICATION_RCOND_MIN: f64 = 1e-12;

/// `X^A_{X,Y}` estimated from `C_{X,Y}` with the intermediate quantities.
#[derive(Clone, Debug)]
pub struct AdjointEstimate {
    /// Coefficients of `κ` in `Φ_X` (`k_X`): `C_{X,Y}ᵀ (Φ_Yᵀ A_Y 1_Y)`.
    pub kappa_coeffs: Vec<f64>,
    /// `κ` at the vertices of X (`n_X`): `Φ_X κ_coeffs`.
    pub kappa: Vec<f64>,
    /// `M_κ = Φ_Xᵀ A_X diag(κ) Φ_X` (`k_X × k_X`, symmetric).
    pub multiplication: Mat<f64>,
    /// `X^A_{X,Y} ≈ C_{X,Y} M_κ⁻¹` (`k_Y × k_X`).
    pub x_adjoint: Mat<f64>,
}

/// `κ = C_{X,Y}ᵀ 1_Y` and `X^A_{X,Y} ≈ C_{X,Y} M_κ⁻¹` (see module docs).
///
/// # Errors
/// Input errors as the recovery functions; [`PointwiseError::Singular`] if
/// `M_κ` has reciprocal condition `< MULTIPLICATION_RCOND_MIN` (κ vanishes on
/// a large part of X: `C` is far from a map's pull-back).
///
/// # Performance
/// O(n_X·k_X² + n_Y·k_Y + k_X³).
pub fn estimate_adjoint(
    c_xy: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
) -> Result<AdjointEstimate, PointwiseError> {
    let c = c_xy.c.as_ref();
    crate::checks::check_fmap_and_bases(c, basis_x, basis_y)?;
    let k_x = c.ncols();
    // κ and M_κ from the `adjoint` crate (the same `C_{X,Y}` convention).
    let kappa_coeffs = adjoint::kappa_coefficients(c_xy, basis_y)?;
    let kappa = adjoint::kappa(c_xy, basis_x, basis_y)?;
    let mk = adjoint::multiplication_operator(basis_x, &kappa, k_x)?;
    let mk = Mat::<f64>::from_fn(k_x, k_x, |i, j| 0.5 * (mk[(i, j)] + mk[(j, i)]));
    let (s, u) = sym_eig(mk.as_ref(), Par::Seq).ok_or(PointwiseError::Decomposition {
        what: "EVD of M_κ",
    })?;
    let amax = s.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let amin = s.iter().fold(f64::INFINITY, |a, &b| a.min(b.abs()));
    let rcond = if amax > 0.0 { amin / amax } else { 0.0 };
    if rcond.is_nan() || rcond < MULTIPLICATION_RCOND_MIN {
        return Err(PointwiseError::Singular {
            what: "multiplication matrix M_κ",
            rcond,
        });
    }
    let u_scaled = Mat::<f64>::from_fn(k_x, k_x, |i, j| u[(i, j)] / s[j]);
    let mk_inv = mul_seq(u_scaled.as_ref(), u.transpose());
    let x_adjoint = mul_seq(c, mk_inv.as_ref());
    Ok(AdjointEstimate {
        kappa_coeffs,
        kappa,
        multiplication: mk,
        x_adjoint,
    })
}
