//! The crate's error type.

use thiserror::Error;

/// Errors of `coupled-solve`: bad input or a solver that missed its
/// guaranteed tolerance.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CoupledError {
    /// Operands of inconsistent sizes.
    #[error("dimension mismatch for {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which operand.
        what: &'static str,
        /// Size implied by the other operands.
        expected: usize,
        /// Size found.
        got: usize,
    },
    /// NaN or ±∞ in an input.
    #[error("{what} contains a non-finite value")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A weight is negative or non-finite.
    #[error("invalid weight {name} = {value} (must be finite and >= 0)")]
    InvalidWeight {
        /// Weight name (`alpha`, `beta`, `gamma`, `mu`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A normal-equation block is singular (e.g. no descriptors and no
    /// regularisation): the least-squares problem has no unique minimiser.
    #[error("singular normal equations ({what})")]
    Singular {
        /// Which block.
        what: &'static str,
    },
    /// An iterative solver stopped above its tolerance.
    #[error("{solver} did not converge: relative residual {residual:.3e} > {tol:.1e} after {iterations} iterations")]
    NotConverged {
        /// Which solver.
        solver: &'static str,
        /// Relative residual reached.
        residual: f64,
        /// Requested tolerance.
        tol: f64,
        /// Iterations used.
        iterations: usize,
    },
    /// The method needs square maps (`k₁ = k₂`), e.g. ERGB16's orthogonality.
    #[error("{method} needs k1 == k2 (got k1 = {k1}, k2 = {k2})")]
    NotSquare {
        /// Method name.
        method: &'static str,
        /// `k₁`.
        k1: usize,
        /// `k₂`.
        k2: usize,
    },
    /// An SVD failed to converge.
    #[error("SVD did not converge")]
    Svd,
    /// A problem too large for the requested backend.
    #[error("{what}: {got} exceeds the limit {limit}")]
    TooLarge {
        /// Which size.
        what: &'static str,
        /// The limit.
        limit: usize,
        /// The size found.
        got: usize,
    },
    /// The backend cannot solve this kind of problem.
    #[error("unsupported: {what}")]
    Unsupported {
        /// Why.
        what: &'static str,
    },
    /// An error of fmap-core (problem validation, the matching pipeline).
    #[error(transparent)]
    Fmap(#[from] fmap_core::FmapError),
}
