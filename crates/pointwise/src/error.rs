//! The crate's error type.

/// Errors of pointwise map recovery. Bad input (sizes, NaN, degenerate
/// inner products) is reported here, never by a panic.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum PointwiseError {
    /// Two inputs that must agree in size do not.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which quantity.
        what: &'static str,
        /// Required size.
        expected: usize,
        /// Size found.
        got: usize,
    },
    /// A functional map asks for more basis functions than a basis holds.
    #[error("{what} needs {needed} basis functions but the basis has {available}")]
    BasisTooSmall {
        /// Which shape's basis.
        what: &'static str,
        /// Basis functions needed.
        needed: usize,
        /// Basis functions available.
        available: usize,
    },
    /// An input contains NaN or ±∞.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An input is empty (zero rows/columns/vertices).
    #[error("empty input: {what}")]
    Empty {
        /// Which input.
        what: &'static str,
    },
    /// The inner-product matrix `H̃` is not positive definite even after
    /// adding `ε·λ_max(H̃)·I` (or has no positive eigenvalue at all).
    #[error("inner product H̃ not positive definite (λ_max = {lambda_max:e}, ε = {epsilon:e})")]
    NotPositiveDefinite {
        /// Largest eigenvalue of the symmetrised `H̃`.
        lambda_max: f64,
        /// Relative regulariser used.
        epsilon: f64,
    },
    /// A matrix that must be inverted is numerically singular.
    #[error("{what} is numerically singular (reciprocal condition ≈ {rcond:e})")]
    Singular {
        /// Which matrix.
        what: &'static str,
        /// Estimated reciprocal condition number.
        rcond: f64,
    },
    /// A dense decomposition (EVD/Cholesky) failed to converge.
    #[error("dense decomposition failed: {what}")]
    Decomposition {
        /// Which decomposition.
        what: &'static str,
    },
    /// Error from `fmap-core` (conversion / search).
    #[error(transparent)]
    Fmap(#[from] fmap_core::FmapError),
    /// Error from `adjoint` (κ, multiplication operators).
    #[error(transparent)]
    Adjoint(#[from] adjoint::AdjointError),
    /// An iterative solver stopped at its iteration cap above tolerance.
    #[error("{solver} not converged after {iterations} iterations (residual {residual:e} > tolerance {tolerance:e})")]
    NotConverged {
        /// Which solver.
        solver: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Final residual (solver-specific, documented on the solver).
        residual: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
}

/// Checks that every entry of `m` is finite.
pub(crate) fn check_finite(
    m: faer::MatRef<'_, f64>,
    what: &'static str,
) -> Result<(), PointwiseError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(PointwiseError::NonFinite { what });
            }
        }
    }
    Ok(())
}
