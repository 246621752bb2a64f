//! The heat method for geodesic distance (Crane, Weischedel & Wardetzky 2013).
//!
//! 1. Heat flow: `(A + t W) u = δ_S` with `t = h²`, `h` the mean edge
//!    length, `δ_S` the indicator of the sources (`W` the PSD cotangent
//!    stiffness, `A` the lumped mass).
//! 2. Per face, `X = −∇u / |∇u|` (piecewise-constant unit field).
//! 3. Poisson: `W φ = −div X` (integrated divergence, the cotan formula),
//!    with `W` regularised as `W + ε A`, `ε = 1e-10 · tr W / tr A`, which only
//!    moves the constant mode; then `φ` is shifted so that its minimum over
//!    the sources is 0.
//!
//! Boundaries use the natural (Neumann) condition only. Both matrices are
//! factorised once (sparse LLᵀ with AMD ordering); each query costs two
//! sparse triangular solve pairs plus O(n_faces).

use super::topology::check_sources;
use crate::error::GeodesicError;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;

/// Per-face data for gradient and divergence.
#[derive(Clone, Debug)]
struct FaceOps {
    corners: [u32; 3],
    /// `∇u = Σ_i u_i grad[i]` (vectors `N × e_i / 2A`).
    grad: [[f64; 3]; 3],
    /// Edge vectors `p_{i+1} − p_i` for `i = 0, 1, 2`.
    edge: [[f64; 3]; 3],
    /// Cotangent of the angle at each corner.
    cot: [f64; 3],
}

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
    faces: Vec<FaceOps>,
}

fn cotangents(p: [[f64; 3]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    let twice_area = norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    for (i, o) in out.iter_mut().enumerate() {
        let a = p[i];
        let b = p[(i + 1) % 3];
        let c = p[(i + 2) % 3];
        *o = dot(sub(b, a), sub(c, a)) / twice_area;
    }
    out
}

impl HeatSolver {
    /// Factorises `A + tW` (with `t = h²`) and `W + εA`.
    ///
    /// # Errors
    /// Empty mesh, NaN positions, zero-area faces
    /// ([`GeodesicError::DegenerateMesh`]) or a failed factorisation
    /// ([`GeodesicError::NotPositiveDefinite`]).
    pub fn new(mesh: &TriMesh) -> Result<Self, GeodesicError> {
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
        if mesh.n_faces() == 0 || n == 0 {
            return Err(GeodesicError::Empty { what: "mesh faces" });
        }
        if !(t.is_finite() && t > 0.0) {
            return Err(GeodesicError::NonFinite { what: "heat time" });
        }
        if mesh.positions.iter().flatten().any(|x| !x.is_finite()) {
            return Err(GeodesicError::NonFinite {
                what: "mesh positions",
            });
        }
        let mut faces = Vec::with_capacity(mesh.n_faces());
        let mut mass = vec![0.0; n];
        let mut trip = Vec::with_capacity(12 * mesh.n_faces());
        for f in &mesh.faces {
            if f.iter().any(|&v| v as usize >= n) {
                return Err(GeodesicError::IndexOutOfRange {
                    what: "face corner",
                    index: f.iter().map(|&v| v as usize).max().unwrap_or(0),
                    bound: n,
                });
            }
            let p = f.map(|v| mesh.positions[v as usize]);
            let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let twice_area = norm(nrm);
            if twice_area.is_nan() || twice_area <= 0.0 {
                return Err(GeodesicError::DegenerateMesh {
                    reason: "zero-area face (heat method)",
                });
            }
            let unit = nrm.map(|x| x / twice_area);
            let mut grad = [[0.0; 3]; 3];
            for (i, g) in grad.iter_mut().enumerate() {
                // edge opposite corner i, oriented counter-clockwise
                let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
                *g = cross(unit, e).map(|x| x / twice_area);
            }
            let edge = [sub(p[1], p[0]), sub(p[2], p[1]), sub(p[0], p[2])];
            let cot = cotangents(p);
            for &v in f {
                mass[v as usize] += twice_area / 6.0;
            }
            for c in 0..3 {
                let i = f[(c + 1) % 3] as usize;
                let j = f[(c + 2) % 3] as usize;
                let w = 0.5 * cot[c];
                trip.push(Triplet::new(i, j, -w));
                trip.push(Triplet::new(j, i, -w));
                trip.push(Triplet::new(i, i, w));
                trip.push(Triplet::new(j, j, w));
            }
            faces.push(FaceOps {
                corners: *f,
                grad,
                edge,
                cot,
            });
        }
        let trace_w: f64 = trip.iter().filter(|t| t.row == t.col).map(|t| t.val).sum();
        let trace_a: f64 = mass.iter().sum();
        let eps = 1e-10 * trace_w.abs() / trace_a;
        let assemble =
            |scale_w: f64, scale_a: f64| -> Result<SparseColMat<usize, f64>, GeodesicError> {
                let mut tr: Vec<Triplet<usize, usize, f64>> = trip
                    .iter()
                    .map(|e| Triplet::new(e.row, e.col, scale_w * e.val))
                    .collect();
                tr.extend(
                    mass.iter()
                        .enumerate()
                        .map(|(i, &m)| Triplet::new(i, i, scale_a * m)),
                );
                SparseColMat::try_new_from_triplets(n, n, &tr).map_err(|_| {
                    GeodesicError::DegenerateMesh {
                        reason: "sparse assembly failed",
                    }
                })
            };
        let heat_mat = assemble(t, 1.0)?;
        let poisson_mat = assemble(1.0, eps)?;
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
            faces,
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
        let mut div = Mat::<f64>::zeros(self.n, 1);
        for f in &self.faces {
            let c = f.corners.map(|v| v as usize);
            let mut g = [0.0; 3];
            for i in 0..3 {
                let ui = u[(c[i], 0)];
                for (gk, dk) in g.iter_mut().zip(&f.grad[i]) {
                    *gk += ui * dk;
                }
            }
            let gn = norm(g);
            if gn.is_nan() || gn <= 0.0 || !gn.is_finite() {
                continue;
            }
            let x = g.map(|v| -v / gn);
            for i in 0..3 {
                // e1 = p_{i+1} − p_i (opposite corner i+2), e2 = p_{i+2} − p_i
                // (opposite corner i+1)
                let e1 = f.edge[i];
                let e2 = f.edge[(i + 2) % 3].map(|v| -v);
                let val = 0.5 * (f.cot[(i + 2) % 3] * dot(e1, x) + f.cot[(i + 1) % 3] * dot(e2, x));
                div[(c[i], 0)] += val;
            }
        }
        // W φ = −div X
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
