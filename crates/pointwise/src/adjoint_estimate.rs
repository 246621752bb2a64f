//! Estimating the area adjoint `X^A_{M,N}` from `C_{M,N}` alone through the
//! κ identity (Prop. 3.2).
//!
//! Prop. 3.2: with `κ = X^A_{N,M}(1_N)` (a function on M; `X^A_{N,M}` is the
//! area adjoint of `C_{M,N}`, i.e. `C_{M,N}ᵀ` in LB bases),
//! `X^A_{M,N}(κ·f) = C_{M,N} f` for all `f ∈ L²(M)`. `κ` is the density of
//! N's area pushed to M (`κ ≡ 1` for area-preserving maps). Restricted to
//! the first `k_M` basis functions this reads `X^A M_κ = C` with the
//! multiplication matrix `M_κ = Φ_Mᵀ A_M diag(κ) Φ_M`, hence
//! `X^A ≈ C M_κ⁻¹`.
//!
//! Direction: `X^A_{M,N} : L²(M) → L²(N)` (`k_N × k_M`, like `C_{M,N}`);
//! it is the adjoint of `C_{N,M}`, so for a bijection `X^A_{M,N} = C_{N,M}ᵀ`
//! in LB bases.

use crate::dense::mul_seq;
use crate::error::PointwiseError;
use dec_operators::sym_eig;
use faer::{Mat, Par};
use fmap_core::FunctionalMap;
use spectral_basis::LbBasis;

/// Reciprocal condition below which `M_κ` counts as singular.
pub const MULTIPLICATION_RCOND_MIN: f64 = 1e-12;

/// `X^A_{M,N}` estimated from `C_{M,N}` with the intermediate quantities.
#[derive(Clone, Debug)]
pub struct AdjointEstimate {
    /// Coefficients of `κ` in `Φ_M` (`k_M`): `C_{M,N}ᵀ (Φ_Nᵀ A_N 1_N)`.
    pub kappa_coeffs: Vec<f64>,
    /// `κ` at the vertices of M (`n_M`): `Φ_M κ_coeffs`.
    pub kappa: Vec<f64>,
    /// `M_κ = Φ_Mᵀ A_M diag(κ) Φ_M` (`k_M × k_M`, symmetric).
    pub multiplication: Mat<f64>,
    /// `X^A_{M,N} ≈ C_{M,N} M_κ⁻¹` (`k_N × k_M`).
    pub x_adjoint: Mat<f64>,
}

/// `κ = C_{M,N}ᵀ 1_N` and `X^A_{M,N} ≈ C_{M,N} M_κ⁻¹` (see module docs).
///
/// # Errors
/// Input errors as the recovery functions; [`PointwiseError::Singular`] if
/// `M_κ` has reciprocal condition `< MULTIPLICATION_RCOND_MIN` (κ vanishes on
/// a large part of M: `C` is far from a map's pull-back).
///
/// # Performance
/// O(n_M·k_M² + n_N·k_N + k_M³).
pub fn estimate_adjoint(
    c_mn: &FunctionalMap,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
) -> Result<AdjointEstimate, PointwiseError> {
    let c = c_mn.c.as_ref();
    crate::checks::check_fmap_and_bases(c, basis_m, basis_n)?;
    let k_m = c.ncols();
    // κ and M_κ from the `adjoint` crate (X = M, Y = N in its convention).
    let kappa_coeffs = adjoint::kappa_coefficients(c_mn, basis_n)?;
    let kappa = adjoint::kappa(c_mn, basis_m, basis_n)?;
    let mk = adjoint::multiplication_operator(basis_m, &kappa, k_m)?;
    let mk = Mat::<f64>::from_fn(k_m, k_m, |i, j| 0.5 * (mk[(i, j)] + mk[(j, i)]));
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
    let u_scaled = Mat::<f64>::from_fn(k_m, k_m, |i, j| u[(i, j)] / s[j]);
    let mk_inv = mul_seq(u_scaled.as_ref(), u.transpose());
    let x_adjoint = mul_seq(c, mk_inv.as_ref());
    Ok(AdjointEstimate {
        kappa_coeffs,
        kappa,
        multiplication: mk,
        x_adjoint,
    })
}
