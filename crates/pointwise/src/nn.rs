//! Nearest-neighbour recovery of \[OBCS*12\] in its two forms, delegating to
//! `fmap_core::convert::fmap_to_pointwise` after this crate's validation.
//!
//! Given `C_{X,Y}` (`k_Y × k_X`, induced by `T : Y → X`), recover `T` by
//! matching, for every vertex `y ∈ Y`, an embedding of `δ_y` against the
//! images under `C` of the embeddings of all `x ∈ X`.

use crate::checks::check_fmap_and_bases;
use crate::error::PointwiseError;
use faer::Par;
pub use fmap_core::convert::Recovery as Embedding;
use fmap_core::{FunctionalMap, PointMap};
use spectral_basis::LbBasis;

/// Nearest-neighbour pointwise recovery \[OBCS*12\]: `T̂ : Y → X` from
/// `C_{X,Y}`.
///
/// `T̂(y) = argmin_x ‖e_Y(y) − C e_X(x)‖₂` where `e_Y(y)` is row `y` of `Φ_Y`
/// (first `k_Y` columns) and `e_X(x)` row `x` of `Φ_X` (first `k_X`
/// columns), both multiplied by the vertex area for [`Embedding::Dirac`].
///
/// - `c_xy`: `C_{X,Y} : L²(X) → L²(Y)`, `k_Y × k_X`.
/// - returns `PointMap` with `target[y] = x`, `n_source = n_Y`, `n_target = n_X`.
///
/// # Errors
/// [`PointwiseError::BasisTooSmall`] if `k_X > basis_x.k()` or
/// `k_Y > basis_y.k()`; [`PointwiseError::NonFinite`] /
/// [`PointwiseError::Empty`] for NaN or empty inputs.
///
/// # Performance
/// O(n_X·k_X·k_Y) to embed plus the exact search of `fmap_core::NnIndex`
/// (O(n_Y·n_X·k_Y) GEMM flops for `k_Y > 7`).
pub fn nn_recovery(
    c_xy: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    embedding: Embedding,
    par: Par,
) -> Result<PointMap, PointwiseError> {
    check_fmap_and_bases(c_xy.c.as_ref(), basis_x, basis_y)?;
    Ok(fmap_core::convert::fmap_to_pointwise(
        c_xy, basis_x, basis_y, embedding, par,
    )?)
}
