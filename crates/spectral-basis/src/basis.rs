//! The Laplace–Beltrami eigenbasis type.

use faer::{Mat, MatRef};

/// The first `k` eigenpairs of the generalised problem `W φ = λ A φ` on one
/// mesh, together with the mass matrix they are orthonormal for.
///
/// # Conventions
/// - `eigenvalues` ascending, `λ_0 ≈ 0` (one near-zero value per connected
///   component).
/// - `vectors` is `Φ` (`n_vertices × k`), `Φᵀ A Φ = I`.
/// - `mass` is the diagonal of the (lumped) `A` (`n_vertices` entries).
#[derive(Clone, Debug)]
pub struct LbBasis {
    /// Eigenvalues `λ_0 ≤ … ≤ λ_{k-1}` (`k` entries).
    pub eigenvalues: Vec<f64>,
    /// Eigenvectors `Φ`, `n_vertices × k`, A-orthonormal.
    pub vectors: Mat<f64>,
    /// Diagonal of the mass matrix `A` (`n_vertices` entries).
    pub mass: Vec<f64>,
}

impl LbBasis {
    /// Number of vertices `n`.
    pub fn n_vertices(&self) -> usize {
        self.vectors.nrows()
    }

    /// Number of basis functions `k`.
    pub fn k(&self) -> usize {
        self.vectors.ncols()
    }

    /// The first `k` columns as a view (`n × k`).
    ///
    /// # Panics
    /// If `k > self.k()`.
    pub fn truncated(&self, k: usize) -> MatRef<'_, f64> {
        assert!(
            k <= self.k(),
            "requested {k} basis functions, have {}",
            self.k()
        );
        self.vectors.as_ref().subcols(0, k)
    }

    /// Spectral coefficients `Φ_kᵀ A f` of per-vertex functions `f`
    /// (`n × m` in, `k × m` out). Cost O(n·k·m).
    pub fn project(&self, f: MatRef<'_, f64>, k: usize) -> Mat<f64> {
        assert_eq!(f.nrows(), self.n_vertices());
        let af = Mat::<f64>::from_fn(f.nrows(), f.ncols(), |i, j| self.mass[i] * f[(i, j)]);
        self.truncated(k).transpose() * &af
    }

    /// Per-vertex functions `Φ_k c` from coefficients `c` (`k × m` in, `n × m` out).
    pub fn reconstruct(&self, c: MatRef<'_, f64>) -> Mat<f64> {
        self.truncated(c.nrows()) * c
    }
}
