//! Symmetry-tolerant errors and left–right flip detection.

use crate::error::FmapError;

/// A map counts as flipped only if its error against the symmetric ground
/// truth is below `FLIP_RATIO` × its direct error …
pub const FLIP_RATIO: f64 = 0.5;
/// … and its direct mean error exceeds this (units of √area).
pub const FLIP_MIN_DIRECT_ERROR: f64 = 0.1;

/// Per-vertex `min(e_direct, e_sym)` where `e_sym` is the error against the
/// symmetric ground truth `S ∘ T*` (same pair order).
///
/// # Errors
/// [`FmapError::SizeMismatch`] when the lengths differ.
pub fn symmetric_tolerant_errors(direct: &[f64], sym: &[f64]) -> Result<Vec<f64>, FmapError> {
    if direct.len() != sym.len() {
        return Err(FmapError::SizeMismatch {
            what: "symmetric errors",
            expected: direct.len(),
            got: sym.len(),
        });
    }
    Ok(direct.iter().zip(sym).map(|(a, b)| a.min(*b)).collect())
}

/// Flip rule: `mean_sym < FLIP_RATIO · mean_direct` and
/// `mean_direct > FLIP_MIN_DIRECT_ERROR` (means of the direct errors and of
/// the errors against the symmetric ground truth alone).
pub fn is_flipped(mean_direct: f64, mean_sym: f64) -> bool {
    mean_direct > FLIP_MIN_DIRECT_ERROR && mean_sym < FLIP_RATIO * mean_direct
}
