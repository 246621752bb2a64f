//! The heat method for geodesic distance (Crane, Weischedel & Wardetzky 2013),
//! on `dec-operators`' operators.
//!
//! 1. Heat flow: `(A + t W) u = δ_S` with `t = h²`, `h` the mean edge
//!    length, `δ_S` the indicator of the sources (`W` the PSD cotangent
//!    stiffness [`cotan_laplacian`], `A` the [`lumped_mass`]).
//! 2. Per face, `X = −∇u / |∇u|` (piecewise-constant unit field, `∇u = G u`
//!    with the [`gradient`](fn@gradient) `G`).
//! 3. Poisson: `W φ = −Div X` ([`divergence`](fn@divergence) `Div = −Gᵀ D`,
//!    the integrated divergence — the cotan formula of the paper), with `W`
//!    regularised as `W + ε A`, `ε = 1e-10 · tr W / tr A`, which only
//!    moves the constant mode; then `φ` is shifted so that its minimum over
//!    the sources is 0.
//!
//! Boundaries use the natural (Neumann) condition only. Both matrices are
//! factorised once (sparse LLᵀ with AMD ordering); each query costs two
//! sparse triangular solve pairs plus two sparse products with 9 non-zeros
//! per face.

use super::topology::check_sources;
use crate::error::GeodesicError;
use dec_operators::assembly::csc_from_triplets;
use dec_operators::{cotan_laplacian, divergence, face_areas, gradient, lumped_mass};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;

/// Heat-method distance solver with both factorisations cached
/// (geometry-central's `HeatMethodDistanceSolver`).
///
/// Accuracy: an `O(h)` approximation of the geodesic distance (about 1 %
/// relative on a level-4 icosphere, see `tests/geodesic_heat.rs`); it is
/// smooth, not exact, and slightly too large near the cut locus.
///
/// # Performance
/// [`HeatSolver::new`]: two sparse Cholesky factorisations (≈ O(n^1.5));
/// [`HeatSolver::distance`]: two solves with `n`-vectors, O(n log n)-ish.
#[derive(Clone, Debug)]
pub struct HeatSolver {
    n: usize,
    t: f64,
    heat: Llt<usize, f64>,
    poisson: Llt<usize, f64>,
    /// [`gradient`](fn@gradient) `G` (`3·n_faces × n`).
    grad: SparseColMat<usize, f64>,
    /// [`divergence`](fn@divergence) `Div = −Gᵀ D` (`n × 3·n_faces`).
    div: SparseColMat<usize, f64>,
}

/// `scale_w · W + diag(scale_a · mass)`.
fn shifted(
    w: &SparseColMat<usize, f64>,
    scale_w: f64,
    mass: &[f64],
    scale_a: f64,
) -> SparseColMat<usize, f64> {
    let n = w.ncols();
    let mut trip = Vec::with_capacity(w.compute_nnz() + n);
    for j in 0..n {
        let rows = w.as_ref().row_idx_of_col_raw(j);
        let vals = w.as_ref().val_of_col(j);
        trip.extend(
            rows.iter()
                .zip(vals)
                .map(|(&i, &v)| Triplet::new(i, j, scale_w * v)),
        );
    }
    trip.extend(
        mass.iter()
            .enumerate()
            .map(|(i, &m)| Triplet::new(i, i, scale_a * m)),
    );
    csc_from_triplets(n, n, &trip)
}

impl HeatSolver {
    /// Factorises `A + tW` (with `t = h²`) and `W + εA`.
    ///
    /// # Errors
    /// Empty mesh, NaN positions, zero-area faces
    /// ([`GeodesicError::DegenerateMesh`]) or a failed factorisation
    /// ([`GeodesicError::NotPositiveDefinite`]).
    pub fn new(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        check_mesh(mesh)?;
        let mut sum = 0.0;
        let mut cnt = 0usize;
        for f in &mesh.faces {
            for i in 0..3 {
                let a = mesh.positions[f[i] as usize];
                let b = mesh.positions[f[(i + 1) % 3] as usize];
                sum += norm(sub(a, b));
                cnt += 1;
            }
        }
        if cnt == 0 {
            return Err(GeodesicError::Empty { what: "mesh faces" });
        }
        let h = sum / cnt as f64;
        Self::with_time(mesh, h * h)
    }

    /// As [`HeatSolver::new`] with an explicit heat time `t > 0` (in squared
    /// length units; Crane et al. recommend `t = h²`).
    ///
    /// # Errors
    /// As [`HeatSolver::new`], or `t` not finite and positive.
    pub fn with_time(mesh: &TriMesh, t: f64) -> Result<Self, GeodesicError> {
        let n = mesh.n_vertices();
        check_mesh(mesh)?;
        if !(t.is_finite() && t > 0.0) {
            return Err(GeodesicError::NonFinite { what: "heat time" });
        }
        // dec-operators gives degenerate faces zero weight, area and
        // gradient; the heat method refuses them instead (below this
        // threshold, or non-finite, `triangle_hat_gradients` returns zeros).
        if face_areas(mesh)
            .iter()
            .any(|&a| !(2.0 * a > f64::MIN_POSITIVE && a.is_finite()))
        {
            return Err(GeodesicError::DegenerateMesh {
                reason: "zero-area face (heat method)",
            });
        }
        let w = cotan_laplacian(mesh);
        let mass = lumped_mass(mesh);
        let trace_w: f64 = (0..n)
            .map(|j| {
                let rows = w.as_ref().row_idx_of_col_raw(j);
                let vals = w.as_ref().val_of_col(j);
                rows.iter()
                    .zip(vals)
                    .filter(|(&i, _)| i == j)
                    .map(|(_, &v)| v)
                    .sum::<f64>()
            })
            .sum();
        let trace_a: f64 = mass.iter().sum();
        let eps = 1e-10 * trace_w.abs() / trace_a;
        let heat_mat = shifted(&w, t, &mass, 1.0);
        let poisson_mat = shifted(&w, 1.0, &mass, eps);
        let heat =
            heat_mat
                .sp_cholesky(Side::Lower)
                .map_err(|_| GeodesicError::NotPositiveDefinite {
                    what: "heat method A + tW",
                })?;
        let poisson = poisson_mat.sp_cholesky(Side::Lower).map_err(|_| {
            GeodesicError::NotPositiveDefinite {
                what: "heat method W + εA",
            }
        })?;
        Ok(Self {
            n,
            t,
            heat,
            poisson,
            grad: gradient(mesh),
            div: divergence(mesh),
        })
    }

    /// The heat time `t` used (squared length units).
    pub fn time_step(&self) -> f64 {
        self.t
    }

    /// Number of vertices `n`.
    pub fn n_vertices(&self) -> usize {
        self.n
    }

    /// Approximate geodesic distance from the nearest of `sources` to every
    /// vertex (`n` entries, `≥ 0`, 0 at the closest source).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    pub fn distance(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        check_sources(sources, self.n)?;
        let mut u = Mat::<f64>::zeros(self.n, 1);
        for &s in sources {
            u[(s as usize, 0)] = 1.0;
        }
        self.heat.solve_in_place(u.as_mut());
        // X = −∇u / |∇u| per face (faces with ∇u = 0 or non-finite: X = 0)
        let mut x = Mat::<f64>::zeros(self.grad.nrows(), 1);
        sparse_dense_matmul(
            x.as_mut(),
            Accum::Replace,
            self.grad.as_ref(),
            u.as_ref(),
            1.0,
            Par::Seq,
        );
        for f in 0..x.nrows() / 3 {
            let g = [x[(3 * f, 0)], x[(3 * f + 1, 0)], x[(3 * f + 2, 0)]];
            let gn = norm(g);
            let ok = gn.is_finite() && gn > 0.0;
            for (d, gd) in g.iter().enumerate() {
                x[(3 * f + d, 0)] = if ok { -gd / gn } else { 0.0 };
            }
        }
        let mut div = Mat::<f64>::zeros(self.n, 1);
        sparse_dense_matmul(
            div.as_mut(),
            Accum::Replace,
            self.div.as_ref(),
            x.as_ref(),
            1.0,
            Par::Seq,
        );
        // W φ = −Div X
        for i in 0..self.n {
            div[(i, 0)] = -div[(i, 0)];
        }
        self.poisson.solve_in_place(div.as_mut());
        let shift = sources
            .iter()
            .map(|&s| div[(s as usize, 0)])
            .fold(f64::INFINITY, f64::min);
        Ok((0..self.n)
            .map(|i| (div[(i, 0)] - shift).max(0.0))
            .collect())
    }
}

/// One-off heat-method distances (see [`HeatSolver`]).
///
/// # Errors
/// As [`HeatSolver::new`] and [`HeatSolver::distance`].
pub fn heat_geodesic_distances(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
    HeatSolver::new(mesh)?.distance(sources)
}

/// Non-empty, finite positions, face corners in range: what both
/// constructors need before reading any position.
fn check_mesh(mesh: &TriMesh) -> Result<(), GeodesicError> {
    let n = mesh.n_vertices();
    if mesh.n_faces() == 0 || n == 0 {
        return Err(GeodesicError::Empty { what: "mesh faces" });
    }
    if mesh.positions.iter().flatten().any(|x| !x.is_finite()) {
        return Err(GeodesicError::NonFinite {
            what: "mesh positions",
        });
    }
    if let Some(f) = mesh
        .faces
        .iter()
        .find(|f| f.iter().any(|&v| v as usize >= n))
    {
        return Err(GeodesicError::IndexOutOfRange {
            what: "face corner",
            index: f.iter().map(|&v| v as usize).max().unwrap_or(0),
            bound: n,
        });
    }
    Ok(())
}
