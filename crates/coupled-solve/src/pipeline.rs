//! One entry point for the three estimators on raw descriptors
//! ([`estimate_pair`]) and the glue from two bases to it
//! ([`estimate_from_bases`], [`pair_descriptors`]), shared by `adjmap match
//! --method adjoint|ergb16`, the xtask protocols and the examples.

use crate::ergb16::solve_ergb16;
use crate::params::{Effective, Method, Params};
use crate::problem::{raw_options, raw_problem, CoupledProblem, PairData};
use crate::solve::{solve_coupled, Backend, SolveOptions};
use crate::CoupledError;
use faer::{Mat, MatRef};
use fmap_core::pipeline::{compute_descriptors, DescriptorOptions};
use fmap_core::FunctionalMap;
use serde::Serialize;
use spectral_basis::LbBasis;
use std::time::Instant;

/// What [`estimate_pair`] did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairReport {
    /// The method run.
    pub method: Method,
    /// Iterations (CG for Adjoint; for ERGB16 those of
    /// `Params::ergb16_solver`, see [`crate::Ergb16Output::iterations`]; 0
    /// for Standard).
    pub iterations: usize,
    /// Relative optimality residual `‖∇E‖/‖∇E(0)‖` (Standard: max of the two
    /// directions; Adjoint: of the coupled system; ERGB16: relative norm of
    /// the Riemannian gradient on O(k) × O(k), see
    /// [`crate::Ergb16Output::relative_gradient`]).
    pub relative_residual: f64,
    /// Whether the solver met its tolerance: Standard / Adjoint
    /// `relative_residual ≤ Params::tol` (between `tol` and
    /// `Params::accept_tol` the maps are returned with `false`; above, the
    /// call is [`CoupledError::NotConverged`]); ERGB16
    /// `relative_residual ≤ Params::ergb16_grad_tol`. `false` is not an
    /// error (the maps are usable) and callers should report it.
    pub converged: bool,
    /// Final energy of the method's own objective.
    pub energy: f64,
    /// Wall time of the solve in seconds.
    pub seconds: f64,
    /// Weights and eigenvalue scaling actually used.
    pub effective: Effective,
}

/// Spectral descriptor coefficients of a shape pair for the raw estimators:
/// fmap-core's [`compute_descriptors`]
/// with `opts` (per-vertex descriptors of X and Y), projected on the first
/// `k` basis functions: `(F, G)` with `F = Φ_Xᵀ A_X D_X` (`k × d`) and `G`
/// likewise on Y.
///
/// # Errors
/// fmap-core's descriptor errors (as [`CoupledError::Fmap`]);
/// [`CoupledError::DimensionMismatch`] if a basis has fewer than `k`
/// functions.
///
/// # Performance
/// As `compute_descriptors` plus `O(n·k·d)` per shape.
pub fn pair_descriptors(
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    k: usize,
    opts: &DescriptorOptions,
) -> Result<(Mat<f64>, Mat<f64>), CoupledError> {
    for b in [basis_x, basis_y] {
        if b.k() < k {
            return Err(CoupledError::DimensionMismatch {
                what: "basis size (must be at least the map size k)",
                expected: k,
                got: b.k(),
            });
        }
    }
    let (dx, dy) = compute_descriptors(basis_x, basis_y, opts)?;
    Ok((
        basis_x.project(dx.as_ref(), k),
        basis_y.project(dy.as_ref(), k),
    ))
}

/// The raw estimator from two bases: [`pair_descriptors`] then
/// [`estimate_pair`] with the first `k` eigenvalues. Returns `C_{X,Y}`
/// (`k × k`, `L²(X) → L²(Y)`, induced by `T : Y → X`), `C_{Y,X}` and the
/// report.
///
/// # Errors
/// As [`pair_descriptors`] and [`estimate_pair`].
///
/// # Example
/// ```
/// use coupled_solve::{estimate_from_bases, Params};
/// use fmap_core::pipeline::DescriptorOptions;
/// use spectral_basis::{compute_basis, BasisOptions};
/// let mesh = mesh_gen::icosphere(2);
/// let (basis, _) = compute_basis(&mesh, 20, &BasisOptions::default()).unwrap();
/// let mut d = DescriptorOptions::default();
/// d.k_descr = 20;
/// let (c_xy, c_yx, report) =
///     estimate_from_bases(&basis, &basis, 10, &d, &Params::default()).unwrap();
/// assert_eq!((c_xy.k_to(), c_xy.k_from()), (10, 10));
/// assert_eq!((c_yx.k_to(), c_yx.k_from()), (10, 10));
/// assert!(report.converged);
/// ```
pub fn estimate_from_bases(
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    k: usize,
    descriptors: &DescriptorOptions,
    params: &Params,
) -> Result<(FunctionalMap, FunctionalMap, PairReport), CoupledError> {
    let (f, g) = pair_descriptors(basis_x, basis_y, k, descriptors)?;
    estimate_pair(
        f.as_ref(),
        g.as_ref(),
        &basis_x.eigenvalues[..k],
        &basis_y.eigenvalues[..k],
        params,
    )
}

/// Estimates `C_{X,Y}` (`k_Y × k_X`, `L²(X) → L²(Y)`, induced by a
/// pointwise map `Y → X`) and `C_{Y,X}` (`k_X × k_Y`) from descriptor
/// coefficients `F` (`k_X × d`) on X and `G` (`k_Y × d`) on Y, and the
/// Laplace–Beltrami eigenvalues `λ_X` (`k_X`), `λ_Y` (`k_Y`), with the method
/// in `params.method`. All methods share `E₁ + E₂` (descriptors + `α`
/// commutativity) and differ only in the coupling (crate docs).
///
/// Standard runs fmap-core's row-wise solve of each direction, Adjoint the
/// CG backend of [`CoupledProblem::from_pair`] (both through the same
/// problem type, fmap-core's [`fmap_core::estimate::WeightPreset::Raw`]),
/// ERGB16 its manifold solver ([`crate::ergb16`]).
///
/// # Errors
/// Invalid input ([`CoupledError::DimensionMismatch`], `NonFinite`,
/// `InvalidWeight`), singular systems, or the Standard / Adjoint solver
/// ending above `Params::accept_tol` (missing only `Params::tol`, or ERGB16
/// missing `ergb16_grad_tol`, is reported by [`PairReport::converged`]
/// instead).
///
/// # Performance
/// Standard: `O(k_Y k_X³)`; Adjoint: `O(k³)` setup and per CG iteration;
/// ERGB16: `O(k³)` per iteration.
pub fn estimate_pair(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_x: &[f64],
    lambda_y: &[f64],
    params: &Params,
) -> Result<(FunctionalMap, FunctionalMap, PairReport), CoupledError> {
    let data = PairData::new(f, g, lambda_x, lambda_y)?;
    let eff = params.effective(&data)?;
    let t0 = Instant::now();
    let (c_xy, c_yx, iterations, relative_residual, energy, converged) = match params.method {
        Method::Standard => {
            let (lx, ly, a) = (&eff.lambda_x, &eff.lambda_y, eff.weights.alpha);
            let (c_xy, r_xy) = standard_direction(f, g, lx, ly, a, params)?;
            let (c_yx, r_yx) = standard_direction(g, f, ly, lx, a, params)?;
            let res = r_xy.max(r_yx);
            let mut e = eff.clone();
            e.weights.beta = 0.0;
            e.weights.gamma = 0.0;
            let energy = adjoint_energy(&data, &e, c_xy.as_ref(), c_yx.as_ref());
            (c_xy, c_yx, 0, res, energy, res <= params.tol)
        }
        Method::Adjoint => {
            let problem = CoupledProblem::from_pair(&data, &eff)?;
            let coupling = eff.weights.coupling();
            let opts = SolveOptions {
                backend: Backend::Pcg,
                tol: params.tol,
                accept_tol: params.accept_tol,
                max_iter: params.max_iter,
            };
            let sol = solve_coupled(&problem, &coupling, &opts)?;
            let energy = adjoint_energy(&data, &eff, sol.c_xy.c.as_ref(), sol.c_yx.c.as_ref());
            (
                sol.c_xy.c,
                sol.c_yx.c,
                sol.iterations,
                sol.relative_residual,
                energy,
                sol.converged,
            )
        }
        Method::Ergb16 => {
            let out = solve_ergb16(&data, &eff, params)?;
            (
                out.c_xy,
                out.c_yx,
                out.iterations,
                out.relative_gradient,
                out.energy,
                out.converged,
            )
        }
    };
    let seconds = t0.elapsed().as_secs_f64();
    Ok((
        FunctionalMap::new(c_xy),
        FunctionalMap::new(c_yx),
        PairReport {
            method: params.method,
            iterations,
            relative_residual,
            energy,
            converged,
            seconds,
            effective: eff,
        },
    ))
}

/// The standard one-directional estimate (OBCS*12, paper §5 first
/// equation): the exact minimiser `C` (`k_Y × k_X`) of
/// `‖CF − G‖² + α‖Δ_Y C − CΔ_X‖²` for `F` (`k_X × d`), `G` (`k_Y × d`),
/// `λ_X` (`k_X`), `λ_Y` (`k_Y`), by fmap-core's row-wise Cholesky solve
/// (one refinement step) of the raw problem ([`CoupledProblem::from_pair`]'s
/// directions), and its relative optimality residual `‖∇E(C)‖/‖∇E(0)‖`.
///
/// # Errors
/// [`CoupledError::Singular`] if a row system is not positive definite
/// (e.g. fewer descriptors than `k_X` and `α = 0`).
///
/// # Performance
/// `O(k_X²·d + k_Y·k_X³)`.
pub(crate) fn solve_one_direction(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_x: &[f64],
    lambda_y: &[f64],
    alpha: f64,
) -> Result<(Mat<f64>, f64), CoupledError> {
    let problem = raw_problem(f, g, lambda_x, lambda_y);
    let est = fmap_core::estimate::FmapSolver::new(&problem, &raw_options(alpha))?
        .solve()
        .map_err(|e| match e {
            fmap_core::FmapError::NotPositiveDefinite { .. } => CoupledError::Singular {
                what: "row system F Fᵀ + α diag(D_i)",
            },
            e => CoupledError::Fmap(e),
        })?;
    Ok((est.map.c, est.info.residual))
}

/// [`solve_one_direction`] held to `max(tol, accept_tol)`.
fn standard_direction(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_x: &[f64],
    lambda_y: &[f64],
    alpha: f64,
    params: &Params,
) -> Result<(Mat<f64>, f64), CoupledError> {
    let accept = params.tol.max(params.accept_tol);
    let (c, res) = solve_one_direction(f, g, lambda_x, lambda_y, alpha)?;
    if res.is_nan() || res > accept {
        return Err(CoupledError::NotConverged {
            solver: "standard row Cholesky",
            residual: res,
            tol: accept,
            iterations: 1,
        });
    }
    Ok((c, res))
}

/// The paper's raw energy `E₁ + E₂ + E₃` (crate docs) at `C_{X,Y}`
/// (`k_Y × k_X`) and `C_{Y,X}` (`k_X × k_Y`) with the effective weights
/// `eff`, evaluated term by term from `F`, `G` (independently of the
/// solvers' operators). `O(k²·d)`.
pub fn adjoint_energy(
    data: &PairData<'_>,
    eff: &Effective,
    c_xy: MatRef<'_, f64>,
    c_yx: MatRef<'_, f64>,
) -> f64 {
    let w = eff.weights;
    let (lx, ly) = (&eff.lambda_x, &eff.lambda_y);
    let e1 = (c_xy * data.f - data.g).norm_l2().powi(2);
    let e2 = (c_yx * data.g - data.f).norm_l2().powi(2);
    let mut reg = 0.0;
    for i in 0..data.k_y() {
        for j in 0..data.k_x() {
            let (p, q) = (c_xy[(i, j)], c_yx[(j, i)]);
            let dd = (ly[i] - lx[j]).powi(2);
            reg += w.alpha * dd * (p * p + q * q)
                + w.beta * (p - q).powi(2)
                + w.gamma * (ly[i] * p - q * lx[j]).powi(2);
        }
    }
    e1 + e2 + reg
}
