//! Nearest-neighbour recovery of \[OBCS*12\] in its two forms, delegating to
//! `fmap_core::convert::fmap_to_pointwise` after this crate's validation.
//!
//! Given `C_{M,N}` (`k_N × k_M`, induced by `T : N → M`), recover `T` by
//! matching, for every vertex `y ∈ N`, an embedding of `δ_y` against the
//! images under `C` of the embeddings of all `x ∈ M`.

use crate::checks::check_fmap_and_bases;
use crate::error::PointwiseError;
use faer::Par;
pub use fmap_core::convert::Recovery as Embedding;
use fmap_core::{FunctionalMap, PointMap};
use spectral_basis::LbBasis;

/// Nearest-neighbour pointwise recovery \[OBCS*12\]: `T̂ : N → M` from
/// `C_{M,N}`.
///
/// `T̂(y) = argmin_x ‖e_N(y) − C e_M(x)‖₂` where `e_N(y)` is row `y` of `Φ_N`
/// (first `k_N` columns) and `e_M(x)` row `x` of `Φ_M` (first `k_M`
/// columns), both multiplied by the vertex area for [`Embedding::Dirac`].
///
/// - `c_mn`: `C_{M,N} : L²(M) → L²(N)`, `k_N × k_M`.
/// - returns `PointMap` with `target[y] = x`, `n_source = n_N`, `n_target = n_M`.
///
/// # Errors
/// [`PointwiseError::BasisTooSmall`] if `k_M > basis_m.k()` or
/// `k_N > basis_n.k()`; [`PointwiseError::NonFinite`] /
/// [`PointwiseError::Empty`] for NaN or empty inputs.
///
/// # Performance
/// O(n_M·k_M·k_N) to embed plus the exact search of `fmap_core::NnIndex`
/// (O(n_N·n_M·k_N) GEMM flops for `k_N > 7`).
pub fn nn_recovery(
    c_mn: &FunctionalMap,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
    embedding: Embedding,
    par: Par,
) -> Result<PointMap, PointwiseError> {
    check_fmap_and_bases(c_mn.c.as_ref(), basis_m, basis_n)?;
    Ok(fmap_core::convert::fmap_to_pointwise(
        c_mn, basis_m, basis_n, embedding, par,
    )?)
}
