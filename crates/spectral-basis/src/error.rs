//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong while computing a Laplace–Beltrami basis.
///
/// Bad input (non-finite values, mismatched sizes, zero mass) and numerical
/// failure (no convergence, failed factorisation) are reported here; panics
/// are reserved for caller bugs documented under `# Panics`.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SpectralError {
    /// A vertex coordinate or matrix entry is NaN or infinite.
    #[error("non-finite input: {what}")]
    NonFinite {
        /// Which input held the non-finite value.
        what: &'static str,
    },
    /// Matrix / vector sizes do not agree.
    #[error("dimension mismatch: {what} (expected {expected}, got {got})")]
    DimensionMismatch {
        /// Which quantity mismatched.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        got: usize,
    },
    /// More eigenpairs than degrees of freedom were requested, or `k == 0`.
    #[error("invalid k = {k} for a problem of size n = {n}")]
    InvalidK {
        /// Requested number of eigenpairs.
        k: usize,
        /// Problem size (number of vertices).
        n: usize,
    },
    /// The mass matrix is not positive definite (e.g. a vertex in no face,
    /// or a vertex whose faces all have zero area).
    #[error("mass matrix is not positive definite (first bad vertex {vertex}, mass {mass:e})")]
    SingularMass {
        /// Index of the first vertex with non-positive mass.
        vertex: usize,
        /// Its (lumped) mass.
        mass: f64,
    },
    /// The mesh has no faces or no vertices.
    #[error("empty mesh")]
    EmptyMesh,
    /// A face references a vertex that does not exist.
    #[error("face {face} references vertex {vertex} but the mesh has {n_vertices} vertices")]
    BadFaceIndex {
        /// Face index.
        face: usize,
        /// Offending vertex index.
        vertex: usize,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// The sparse Cholesky factorisation of `W − σA` failed for every shift
    /// tried.
    #[error("Cholesky factorisation of W - sigma*A failed for all shifts tried (last sigma {last_sigma:e})")]
    FactorizationFailed {
        /// The last shift tried.
        last_sigma: f64,
    },
    /// The iteration stopped before all `requested` pairs reached the tolerance.
    #[error("eigensolver did not converge: {converged}/{requested} pairs, max residual {max_residual:e}")]
    NotConverged {
        /// Number of requested pairs.
        requested: usize,
        /// Number of pairs that met the tolerance.
        converged: usize,
        /// Largest relative residual among the requested pairs.
        max_residual: f64,
    },
    /// The computed basis failed the final `ΦᵀAΦ = I` check.
    #[error("computed basis is not A-orthonormal: max |PhiT A Phi - I| = {deviation:e}")]
    NotOrthonormal {
        /// `max_ij |(ΦᵀAΦ − I)_ij|`.
        deviation: f64,
    },
    /// The robust or point-cloud Laplacian could not be built.
    #[error("robust Laplacian: {0}")]
    Laplacian(String),
    /// The requested feature (e.g. a mass kind) is not available.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// The dense eigen-decomposition failed (should not happen for finite input).
    #[error("dense eigendecomposition failed")]
    DenseEvd,
    /// Cache IO failed (only for writing; corrupt cache files are recomputed).
    #[error("basis cache IO error: {0}")]
    Io(#[from] std::io::Error),
}
