//! The crate's error type.

use thiserror::Error;

/// Errors of `fmap-core` (bad input, failed solves). Caller bugs such as
/// passing a `k` larger than a basis panic instead (see each `# Panics`).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FmapError {
    /// Two inputs that must agree in size do not.
    #[error("size mismatch in {what}: expected {expected}, got {got}")]
    SizeMismatch {
        /// Which quantity mismatched.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        got: usize,
    },
    /// A NaN or infinite value was found in an input.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input contained it.
        what: &'static str,
    },
    /// An input is empty where at least one element is needed.
    #[error("empty input: {what}")]
    Empty {
        /// Which input.
        what: &'static str,
    },
    /// A vertex index is out of range.
    #[error("index {index} out of range in {what} (bound {bound})")]
    IndexOutOfRange {
        /// Which input.
        what: &'static str,
        /// The offending index.
        index: usize,
        /// The exclusive upper bound.
        bound: usize,
    },
    /// Not enough samples for a least-squares fit of the requested size.
    #[error("least-squares fit needs at least {needed} samples, got {got}")]
    TooFewSamples {
        /// Minimum number of samples (the number of unknown rows).
        needed: usize,
        /// Samples given.
        got: usize,
    },
    /// A linear system that should be symmetric positive definite was not
    /// (e.g. all weights zero and no descriptors).
    #[error("system not positive definite in {what}")]
    NotPositiveDefinite {
        /// Which solve.
        what: &'static str,
    },
    /// An iterative or direct solve missed its stated tolerance.
    #[error("{what}: relative residual {residual:e} above tolerance {tol:e}")]
    NotConverged {
        /// Which solve.
        what: &'static str,
        /// Achieved relative residual.
        residual: f64,
        /// Required relative residual.
        tol: f64,
    },
    /// A mesh is degenerate (zero area, no faces).
    #[error("degenerate mesh: {reason}")]
    DegenerateMesh {
        /// What is wrong.
        reason: &'static str,
    },
    /// A geodesic computation failed (the `geodesic` crate's error, with
    /// its message).
    #[error(transparent)]
    Geodesic(#[from] geodesic::GeodesicError),
    /// A dense factorisation (SVD) failed to converge.
    #[error("dense decomposition failed in {what}")]
    Decomposition {
        /// Which decomposition.
        what: &'static str,
    },
}

/// Returns [`FmapError::NonFinite`] if any value is NaN or infinite.
pub(crate) fn check_finite<'a>(
    what: &'static str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), FmapError> {
    if values.into_iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(FmapError::NonFinite { what })
    }
}

/// Checks that every entry of a matrix is finite.
pub(crate) fn check_finite_mat(
    what: &'static str,
    m: faer::MatRef<'_, f64>,
) -> Result<(), FmapError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(FmapError::NonFinite { what });
            }
        }
    }
    Ok(())
}
