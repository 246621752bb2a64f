//! One entry point for the three estimators.

use crate::coupled::solve_adjoint_coupled;
use crate::ergb16::solve_ergb16;
use crate::params::{Effective, Method, Params};
use crate::problem::PairData;
use crate::standard::solve_one_direction;
use crate::CoupledError;
use faer::MatRef;
use fmap_core::FunctionalMap;
use serde::Serialize;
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

/// Estimates `C₁₂` (`k₂ × k₁`, `L²(1) → L²(2)`, induced by a pointwise map
/// `2 → 1`) and `C₂₁` (`k₁ × k₂`) from descriptor coefficients
/// `F` (`k₁ × d`) on shape 1 and `G` (`k₂ × d`) on shape 2, and the
/// Laplace–Beltrami eigenvalues `λ₁` (`k₁`), `λ₂` (`k₂`), with the method in
/// `params.method`. All methods share `E₁ + E₂` (descriptors + `α`
/// commutativity) and differ only in the coupling (crate docs).
///
/// # Errors
/// Invalid input ([`CoupledError::DimensionMismatch`], `NonFinite`,
/// `InvalidWeight`), singular systems, or the Standard / Adjoint solver
/// ending above `Params::accept_tol` (missing only `Params::tol`, or ERGB16
/// missing `ergb16_grad_tol`, is reported by [`PairReport::converged`]
/// instead).
///
/// # Performance
/// Standard / Adjoint: O(k⁴) setup + O(k³) per CG iteration;
/// ERGB16: O(k³) per iteration.
pub fn estimate_pair(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_1: &[f64],
    lambda_2: &[f64],
    params: &Params,
) -> Result<(FunctionalMap, FunctionalMap, PairReport), CoupledError> {
    let data = PairData::new(f, g, lambda_1, lambda_2)?;
    let eff = params.effective(&data)?;
    let t0 = Instant::now();
    let (c12, c21, iterations, relative_residual, energy, converged) = match params.method {
        Method::Standard => {
            let a = eff.weights.alpha;
            let (c12, r1) = solve_one_direction(f, g, &eff.lambda_1, &eff.lambda_2, a)?;
            let (c21, r2) = solve_one_direction(g, f, &eff.lambda_2, &eff.lambda_1, a)?;
            let res = r1.max(r2);
            if res.is_nan() || res > params.tol.max(params.accept_tol) {
                return Err(CoupledError::NotConverged {
                    solver: "standard row Cholesky",
                    residual: res,
                    tol: params.tol.max(params.accept_tol),
                    iterations: 1,
                });
            }
            let mut e = eff.clone();
            e.weights.beta = 0.0;
            e.weights.gamma = 0.0;
            let energy = crate::coupled::adjoint_energy(&data, &e, c12.as_ref(), c21.as_ref());
            (c12, c21, 0, res, energy, res <= params.tol)
        }
        Method::Adjoint => {
            let (c12, c21, info) =
                solve_adjoint_coupled(&data, &eff, params.tol, params.accept_tol, params.max_iter)?;
            (
                c12,
                c21,
                info.iterations,
                info.relative_residual,
                info.energy,
                info.converged,
            )
        }
        Method::Ergb16 => {
            let out = solve_ergb16(&data, &eff, params)?;
            (
                out.c12,
                out.c21,
                out.iterations,
                out.relative_gradient,
                out.energy,
                out.converged,
            )
        }
    };
    let seconds = t0.elapsed().as_secs_f64();
    Ok((
        FunctionalMap::new(c12),
        FunctionalMap::new(c21),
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
