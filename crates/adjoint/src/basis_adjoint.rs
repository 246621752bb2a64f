//! Area and conformal adjoints in arbitrary (not necessarily orthonormal)
//! bases, paper eqs. 8–9.

use crate::adjoint_map::{adjoint_psd, adjoint_spd, Adjoint};
use crate::inner_product::{area_gram, conformal_gram};
use crate::{AdjointError, InnerProduct};
use faer::sparse::SparseColMat;
use faer::MatRef;

/// Area adjoint in arbitrary bases, eq. 8:
/// `X^A = (B_Xᵀ A_X B_X)⁻¹ Cᵀ (B_Yᵀ A_Y B_Y)` (`k_X × k_Y`).
///
/// `c` is `C_{X,Y}` (`k_Y × k_X`) expressed in the bases `B_X` (`n_X × k_X`)
/// and `B_Y` (`n_Y × k_Y`); `a_x`, `a_y` are the lumped mass diagonals.
///
/// # Errors
/// Size mismatches, NaN, a rank-deficient `B_X` (Gram not SPD).
///
/// # Performance
/// O(n_X·k_X² + n_Y·k_Y² + k³).
pub fn area_adjoint(
    c: MatRef<'_, f64>,
    b_x: MatRef<'_, f64>,
    a_x: &[f64],
    b_y: MatRef<'_, f64>,
    a_y: &[f64],
) -> Result<Adjoint, AdjointError> {
    let h_x = area_gram(b_x, a_x)?;
    let h_y = area_gram(b_y, a_y)?;
    adjoint_spd(c, h_x.as_ref(), h_y.as_ref(), InnerProduct::Area)
}

/// Conformal adjoint in arbitrary bases, eq. 9:
/// `X^C = (B_Xᵀ W_X B_X)⁺ Cᵀ (B_Yᵀ W_Y B_Y)` (`k_X × k_Y`), pseudo-inverse
/// with relative threshold `rel_tol` (see [`crate::psd_pseudo_inverse`]).
///
/// `c` is `C_{X,Y}` (`k_Y × k_X`); `W_X`, `W_Y` the cotangent matrices.
///
/// # Errors
/// Size mismatches, NaN, EVD failure.
///
/// # Performance
/// O(nnz(W)·k + n·k² + k³).
pub fn conformal_adjoint(
    c: MatRef<'_, f64>,
    b_x: MatRef<'_, f64>,
    w_x: &SparseColMat<usize, f64>,
    b_y: MatRef<'_, f64>,
    w_y: &SparseColMat<usize, f64>,
    rel_tol: f64,
) -> Result<Adjoint, AdjointError> {
    let h_x = conformal_gram(b_x, w_x)?;
    let h_y = conformal_gram(b_y, w_y)?;
    adjoint_psd(
        c,
        h_x.as_ref(),
        h_y.as_ref(),
        InnerProduct::Conformal,
        rel_tol,
    )
}
