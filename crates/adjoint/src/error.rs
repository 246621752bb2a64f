//! The crate's error type.

use thiserror::Error;

/// Errors of the `adjoint` crate: bad input (sizes, NaN, matrices that are not
/// positive definite), never caller bugs.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum AdjointError {
    /// Two matrices that must agree in one dimension do not.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which operand is wrong (e.g. `"H_X"`).
        what: &'static str,
        /// The size implied by the other operands.
        expected: usize,
        /// The size found.
        got: usize,
    },
    /// An input contains NaN or ±∞.
    #[error("{what} contains a non-finite value")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An inner-product matrix that must be SPD has no Cholesky factor.
    #[error("{what} is not symmetric positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
    /// A dense eigendecomposition failed to converge.
    #[error("eigendecomposition of {what} did not converge")]
    Eigen {
        /// Which matrix.
        what: &'static str,
    },
}
