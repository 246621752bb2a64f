//! Diagnostics returned next to every basis: [`ConvergenceReport`].

use serde::{Deserialize, Serialize};

/// What the eigensolver did and how good the result is.
///
/// Residuals are per eigenpair `i`:
/// `r_i = ‖Wφ_i − λ_i Aφ_i‖₂ / ‖Aφ_i‖₂` (units of `λ`, i.e. 1/area) and the
/// scale-free `ρ_i = r_i / λ_ref`, `λ_ref = max(max_j |λ_j|, 1/area)`.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ConvergenceReport {
    /// `"krylov-schur"` (sparse shift-invert) or `"dense"` (small problems).
    pub method: String,
    /// Problem size `n`.
    pub n: usize,
    /// Number of eigenpairs `k`.
    pub k: usize,
    /// Block size `b` of the accepted attempt (see
    /// [`crate::BasisOptions::block_size`]; earlier attempts are named in
    /// `warnings`).
    pub block_size: usize,
    /// Krylov basis size before a restart (`ncv`).
    pub ncv: usize,
    /// The shift `σ` finally used (after retries).
    pub sigma: f64,
    /// Shifts whose Cholesky factorisation failed before `sigma` worked.
    pub failed_shifts: Vec<f64>,
    /// Number of factorisation retries (`failed_shifts.len()`).
    pub retries: usize,
    /// Thick restarts performed (all attempts; likewise `iterations`,
    /// `n_solves` and the timings below).
    pub restarts: usize,
    /// Block expansion steps (each one multi-RHS solve with `b` columns).
    pub iterations: usize,
    /// Number of solved right-hand-side columns (`≈ b · iterations`).
    pub n_solves: usize,
    /// Wall seconds for assembling and factorising `W − σA`.
    pub factorization_seconds: f64,
    /// Wall seconds of the Krylov iteration and final checks.
    pub iteration_seconds: f64,
    /// Wall seconds in multi-RHS solves `(W − σA)⁻¹A X` (Krylov path).
    pub solve_seconds: f64,
    /// Wall seconds in CGS2 + CholQR2 block orthogonalisation.
    pub orthogonalization_seconds: f64,
    /// Wall seconds in Rayleigh–Ritz and the a-posteriori checks inside the loop.
    pub rayleigh_ritz_seconds: f64,
    /// Wall seconds in thick restarts (`V ← V Y`).
    pub restart_seconds: f64,
    /// Wall seconds of the final polishing step (included in `iteration_seconds`).
    pub polish_seconds: f64,
    /// `r_i` per pair (see type docs).
    pub residuals: Vec<f64>,
    /// `max_i r_i`.
    pub max_residual: f64,
    /// `max_i ρ_i`, compared against the tolerance.
    pub max_relative_residual: f64,
    /// `ρ_i` per pair (scale-free, the quantity compared with `tol`).
    pub relative_residuals: Vec<f64>,
    /// The requested tolerance on `ρ_i` ([`crate::BasisOptions::tol`]).
    pub tol: f64,
    /// `true` when every `ρ_i ≤ tol`.
    pub tolerance_met: bool,
    /// Per pair, the residual `ρ_i` attainable in floating point on this
    /// problem (rounding estimate from `‖W‖`, `|λ_i|‖A‖` and the
    /// factorisation's measured backward error, times
    /// [`crate::eigsh::ATTAINABLE_FACTOR`]); a pair above `tol` but below
    /// this is accepted.
    pub attainable_residuals: Vec<f64>,
    /// Measured normwise backward error of one solve with the factor of
    /// `W − σA` (`ε` on the dense path).
    pub solve_backward_error: f64,
    /// Why the result was accepted (see [`Acceptance`]).
    pub acceptance: Acceptance,
    /// `max_ij |(ΦᵀAΦ − I)_ij|`.
    pub orthonormality_error: f64,
    /// Eigenvalues with `|λ| ≤ 1e-6 / area` (one per connected component).
    pub near_zero_eigenvalues: usize,
    /// Connected components of the mesh (only set by `compute_basis`).
    pub connected_components: Option<usize>,
    /// Eigenvectors whose sign was fixed by the max-entry fallback.
    pub sign_fallbacks: usize,
    /// `true` when the basis was loaded from a [`crate::BasisCache`].
    pub from_cache: bool,
    /// Non-fatal findings (retries, degenerate triangles, component mismatch…).
    pub warnings: Vec<String>,
}

/// How a returned basis passed the acceptance test of [`crate::eigsh()`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Acceptance {
    /// Every `ρ_i ≤ tol`.
    #[default]
    Tolerance,
    /// Some `ρ_i > tol`, each within its attainable residual
    /// ([`ConvergenceReport::attainable_residuals`]): `tol` is not
    /// reachable in floating point on this problem. A warning says so.
    Attainable,
    /// The iteration stopped (stalled estimates or `max_restarts`) with
    /// some pairs above both; the best candidate had every
    /// `ρ_i ≤ usable_tol` and was returned with a warning.
    Usable,
}
