//! One entry point for solving a [`CoupledProblem`]: [`solve_coupled`] with a
//! [`Backend`].

use crate::dense::DenseSystem;
use crate::pcg::PcgSystem;
use crate::problem::{CoupledProblem, Coupling};
use crate::CoupledError;
use faer::Mat;
use fmap_core::FunctionalMap;
use serde::Serialize;

/// How [`solve_coupled`] solves the normal equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
pub enum Backend {
    /// [`Backend::Pcg`] when the problem [is structured](CoupledProblem::is_structured),
    /// else [`Backend::Dense`].
    #[default]
    Auto,
    /// Dense Cholesky of the `2k_Xk_Y` normal equations ([`crate::dense`]):
    /// any problem, `2k_Xk_Y ≤` [`crate::dense::MAX_DENSE_UNKNOWNS`].
    Dense,
    /// Kronecker-preconditioned CG ([`crate::pcg`]): structured problems
    /// only, any `k`, `O(k³)` per iteration.
    Pcg,
}

/// Tolerances of [`solve_coupled`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolveOptions {
    /// Backend. Default [`Backend::Auto`].
    pub backend: Backend,
    /// Guaranteed relative optimality residual `‖∇E‖/‖∇E(x₀)‖` (`x₀`: the
    /// free entries zero), recomputed at the solution. Default `1e-10`.
    pub tol: f64,
    /// Largest residual that still returns the maps with
    /// [`CoupledSolution::converged`] `= false` (callers report it as a
    /// warning); above it the solve is [`CoupledError::NotConverged`].
    /// Default `1e-6`.
    pub accept_tol: f64,
    /// CG iteration cap. Default 20 000.
    pub max_iter: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            backend: Backend::Auto,
            tol: 1e-10,
            accept_tol: 1e-6,
            max_iter: 20_000,
        }
    }
}

/// The minimiser of a [`CoupledProblem`].
#[derive(Clone, Debug)]
pub struct CoupledSolution {
    /// `C_{X,Y}` (`k_Y × k_X`), output units.
    pub c_xy: FunctionalMap,
    /// `C_{Y,X}` (`k_X × k_Y`), output units.
    pub c_yx: FunctionalMap,
    /// Recomputed relative optimality residual.
    pub relative_residual: f64,
    /// `relative_residual ≤ tol`.
    pub converged: bool,
    /// CG iterations (0 for the dense backend).
    pub iterations: usize,
    /// The backend that ran (never `Auto`).
    pub backend: Backend,
    /// Energy `E(P, Q)` of [`CoupledProblem`] at the solution (solver
    /// units, without the ridge).
    pub energy: f64,
}

/// Minimises the adjoint-coupled energy of `problem` with the weights
/// `coupling`.
///
/// With `β = γ = 0` the result is the two independent fmap-core solutions.
///
/// # Errors
/// [`CoupledError::InvalidWeight`]; [`CoupledError::TooLarge`] (dense
/// backend beyond its size limit); [`CoupledError::Unsupported`] (CG backend
/// on a problem with operator terms or fixed entries);
/// [`CoupledError::Singular`]; [`CoupledError::NotConverged`] when the
/// recomputed residual exceeds `max(tol, accept_tol)`.
///
/// # Performance
/// Dense: `O((2k_Xk_Y)³/3)`; CG: `O(k³)` setup and per iteration (module
/// [`crate::pcg`]).
pub fn solve_coupled(
    problem: &CoupledProblem,
    coupling: &Coupling,
    opts: &SolveOptions,
) -> Result<CoupledSolution, CoupledError> {
    let backend = match opts.backend {
        Backend::Auto if problem.is_structured() => Backend::Pcg,
        Backend::Auto => Backend::Dense,
        b => b,
    };
    // Both backends recompute the residual independently of their solve:
    // the dense one with the problem's matrix-free gradient, the CG one with
    // its entrywise operator (not the rotated one that drives CG).
    let (p, q, iterations, residual) = match backend {
        Backend::Pcg => {
            let sys = PcgSystem::new(problem, coupling)?;
            let (p, qt, it, res) = sys.solve(opts.tol, opts.accept_tol, opts.max_iter)?;
            (p, qt.transpose().to_owned(), it, res)
        }
        _ => {
            let (p, q, res) = DenseSystem::new(problem)?.solve(coupling)?;
            (p, q, 0, res)
        }
    };
    finish(problem, coupling, opts, backend, p, q, iterations, residual)
}

/// The checked [`CoupledSolution`] of `(p, q)` (solver units) with the
/// recomputed `residual`: [`CoupledError::NotConverged`] above
/// `max(tol, accept_tol)`, else the maps in output units and the energy.
/// Shared by [`solve_coupled`] and the pipeline fit
/// ([`crate::solve_adjoint_fits`], one dense assembly for several
/// couplings).
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish(
    problem: &CoupledProblem,
    coupling: &Coupling,
    opts: &SolveOptions,
    backend: Backend,
    p: Mat<f64>,
    q: Mat<f64>,
    iterations: usize,
    residual: f64,
) -> Result<CoupledSolution, CoupledError> {
    let accept = opts.tol.max(opts.accept_tol);
    if residual.is_nan() || residual > accept {
        return Err(CoupledError::NotConverged {
            solver: match backend {
                Backend::Pcg => "adjoint-coupled PCG",
                _ => "adjoint-coupled dense Cholesky",
            },
            residual,
            tol: accept,
            iterations,
        });
    }
    let energy = problem.energy_solver_units(coupling, p.as_ref(), q.as_ref());
    let (sf, sr) = (
        problem.forward.output_scale(),
        problem.reverse.output_scale(),
    );
    Ok(CoupledSolution {
        c_xy: FunctionalMap::new(p * faer::Scale(sf)),
        c_yx: FunctionalMap::new(q * faer::Scale(sr)),
        relative_residual: residual,
        converged: residual <= opts.tol,
        iterations,
        backend,
        energy,
    })
}
