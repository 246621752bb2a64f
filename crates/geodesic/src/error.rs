//! The crate's error type.

use thiserror::Error;

/// Errors of `geodesic` (bad input, degenerate meshes, failed
/// factorisations). The messages are those `fmap-core` printed when this
/// code lived there (`fmap_core::FmapError::Geodesic` wraps it transparently).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeodesicError {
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
    /// A linear system that should be symmetric positive definite was not.
    #[error("system not positive definite in {what}")]
    NotPositiveDefinite {
        /// Which solve.
        what: &'static str,
    },
    /// A mesh is degenerate (zero area, no faces).
    #[error("degenerate mesh: {reason}")]
    DegenerateMesh {
        /// What is wrong.
        reason: &'static str,
    },
}
