//! Map types and their directions.
//!
//! # Direction convention (read this first)
//! The paper writes `C_{X,Y} : L²(X) → L²(Y)` for the functional map that
//! carries functions on shape X to functions on shape Y. It is induced by a
//! pointwise map in the **opposite** direction, `T : Y → X`, by pull-back:
//! `C_{X,Y} f = f ∘ T`. In reduced bases it is a `k_Y × k_X` matrix.
//! [`FunctionalMap`] stores exactly that matrix; [`PointMap`] stores `T`.

use faer::Mat;

/// A pointwise map `T : Y → X` stored as `target[y] = x` (0-based).
///
/// `target.len() == n_Y` (vertices of the shape the map starts on) and every
/// value is `< n_x` (vertices of the shape the map lands on).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PointMap {
    /// `target[y]` is the vertex of X that vertex `y` of Y maps to.
    pub target: Vec<u32>,
    /// Number of vertices of the shape the map lands on (X).
    pub n_target: usize,
}

impl PointMap {
    /// Wraps a target array, checking every index is `< n_target`.
    ///
    /// # Panics
    /// If an index is out of range (a caller bug; file inputs are checked by
    /// `mesh-io` before they get here).
    pub fn new(target: Vec<u32>, n_target: usize) -> Self {
        assert!(
            target.iter().all(|&t| (t as usize) < n_target),
            "point map index out of range (n_target = {n_target})"
        );
        Self { target, n_target }
    }

    /// The identity map on a shape with `n` vertices.
    pub fn identity(n: usize) -> Self {
        Self::new((0..n as u32).collect(), n)
    }

    /// Number of vertices of the shape the map starts on (Y).
    pub fn n_source(&self) -> usize {
        self.target.len()
    }
}

/// A functional map `C_{X,Y} : L²(X) → L²(Y)`, a `k_Y × k_X` matrix in the
/// Laplace–Beltrami bases of X (columns) and Y (rows).
///
/// It transports coefficient vectors of functions on X (length `k_X`) to
/// coefficient vectors on Y (length `k_Y`): `g = C f`. When it comes from a
/// pointwise map, that map goes `Y → X`.
#[derive(Clone, Debug)]
pub struct FunctionalMap {
    /// The `k_Y × k_X` matrix `C_{X,Y}`.
    pub c: Mat<f64>,
}

impl FunctionalMap {
    /// Wraps a `k_Y × k_X` matrix.
    pub fn new(c: Mat<f64>) -> Self {
        Self { c }
    }

    /// `k_X`: dimension of the space the map reads from (columns).
    pub fn k_from(&self) -> usize {
        self.c.ncols()
    }

    /// `k_Y`: dimension of the space the map writes to (rows).
    pub fn k_to(&self) -> usize {
        self.c.nrows()
    }
}
