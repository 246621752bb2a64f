//! The paper's adjoint coupling (§5) on top of fmap-core's full energy
//! (descriptors, Laplacian and descriptor commutativity, orientation terms),
//! and fmap-core's matching pipeline with that coupled fit as its
//! initialisation.
//!
//! # Energy (solver units of [`FmapSolver`](fmap_core::estimate::FmapSolver))
//! `P̃` is `C_{X,Y}` (`k_Y × k_X`, `L²(X) → L²(Y)`, induced by `T : Y → X`)
//! and `Q̃` is `C_{Y,X}` (`k_X × k_Y`), both in the units of fmap-core's
//! solver (for the `ScaleFree` preset: the maps between the area-normalised
//! shapes; the returned maps are multiplied back by
//! [`FmapSolver::output_scale`](fmap_core::estimate::FmapSolver::output_scale)). With `E_f`, `E_r` the two one-directional
//! fmap-core energies ([`fmap_core::estimate::NormalOperator::energy`]):
//!
//! ```text
//! E(P̃, Q̃) = E_f(P̃) + E_r(Q̃) + ½β‖P̃ − Q̃ᵀ‖² + ½γ‖Δ̂_Y P̃ − Q̃ᵀ Δ̂_X‖²
//! ```
//!
//! `Q̃ᵀ` is the area adjoint `X^A(C_{Y,X})` (paper eq. 10), and the γ term
//! compares `P̃` with the conformal adjoint (eq. 10, `Δ_Y P̃ = Q̃ᵀ Δ_X`).
//! `Δ̂` are the eigenvalues times the shape's area (dimensionless), divided
//! by `σ = √mean_{ij}(λ^Y_i a_Y − λ^X_j a_X)²`, the same unit in which
//! fmap-core normalises its Laplacian term; so `β` and `γ` are per-entry
//! weights comparable with `w_lap` of the `ScaleFree` preset.
//!
//! # Solver
//! The problem is a [`CoupledProblem`] ([`CoupledProblem::new`]); with its
//! orientation and commutativity operators and fixed constant columns only
//! the dense backend ([`crate::dense`]) applies: Cholesky of the `2 k_X
//! k_Y` normal equations minus the fixed first columns
//! (`O((2k²)³/3)`, memory `8·(2k²)²` bytes: 5 MB and ≈ 25 ms at `k = 20`).
//! The relative optimality residual `‖∇E‖/‖∇E(x₀)‖` (`x₀`: free entries
//! zero) is recomputed matrix-free at the solution and must be at most
//! the estimate options' `residual_tol` (fmap-core's `EstimateOptions`,
//! default `1e-8`). The coupling weights are a [`Coupling`], the type the
//! raw estimators' presets use too ([`crate::Weights::coupling`]).

use crate::dense::DenseSystem;
use crate::problem::{CoupledProblem, Coupling};
use crate::solve::{finish, Backend, CoupledSolution, SolveOptions};
use crate::CoupledError;
use faer::MatRef;
use fmap_core::pipeline::{match_shapes_with, FitRequest, MatchResult, PipelineOptions};
use fmap_core::{FmapError, FmapProblem};
use mesh_io::TriMesh;
use spectral_basis::LbBasis;

/// Result of [`solve_adjoint_fit`]: the [`CoupledSolution`] of the dense
/// backend (`C_{X,Y}`, `C_{Y,X}` in output units, residual, energy in
/// solver units).
pub type AdjointFit = CoupledSolution;

/// The coupled energy `E(P̃, Q̃)` of the module docs (without the ridge) at
/// `C_{X,Y}` (`k_Y × k_X`) and `C_{Y,X}` (`k_X × k_Y`) given in output
/// units (as returned by [`solve_adjoint_fit`]). Cost `O(k³·(1 + #ops))`.
///
/// # Errors
/// As [`CoupledProblem::new`] and [`CoupledProblem::energy`] (maps of the
/// wrong shape, invalid weights).
pub fn joint_energy(
    forward: &FmapProblem,
    reverse: &FmapProblem,
    estimate: &fmap_core::EstimateOptions,
    coupling: &Coupling,
    c_xy: MatRef<'_, f64>,
    c_yx: MatRef<'_, f64>,
) -> Result<f64, CoupledError> {
    CoupledProblem::new(forward, reverse, estimate)?.energy(coupling, c_xy, c_yx)
}

/// Exact minimiser of the adjoint-coupled energy of the module docs for the
/// problems `forward` (`C_{X,Y}`) and `reverse` (`C_{Y,X}`, X and Y
/// swapped), both solved with fmap-core's normalisation `estimate`.
///
/// With `β = γ = 0` it returns the two independent fmap-core solutions.
///
/// # Errors
/// [`CoupledError::DimensionMismatch`] if `reverse` is not `forward` with
/// the roles swapped; [`CoupledError::TooLarge`] if `2 k_X k_Y >`
/// [`crate::dense::MAX_DENSE_UNKNOWNS`]; [`CoupledError::InvalidWeight`];
/// [`CoupledError::Singular`] if the system is singular;
/// [`CoupledError::NotConverged`] if the recomputed residual exceeds the
/// tolerance; fmap-core's validation ([`CoupledError::Fmap`]).
///
/// # Performance
/// Assembly `O(N₁²·(1 + #ops))` per direction (`N₁ = k_X k_Y`), Cholesky
/// `O((2N₁)³/3)`.
pub fn solve_adjoint_fit(
    forward: &FmapProblem,
    reverse: &FmapProblem,
    estimate: &fmap_core::EstimateOptions,
    coupling: &Coupling,
) -> Result<AdjointFit, CoupledError> {
    let mut fits = solve_adjoint_fits(forward, reverse, estimate, std::slice::from_ref(coupling))?;
    Ok(fits.remove(0))
}

/// [`solve_adjoint_fit`] for several weight settings on the same problems:
/// the problem and the two fmap-core normal matrices are assembled once.
/// Returns one fit per setting, in order.
///
/// # Errors
/// As [`solve_adjoint_fit`].
///
/// # Performance
/// One assembly plus one Cholesky `O((2N₁)³/3)` per setting.
pub fn solve_adjoint_fits(
    forward: &FmapProblem,
    reverse: &FmapProblem,
    estimate: &fmap_core::EstimateOptions,
    fits: &[Coupling],
) -> Result<Vec<AdjointFit>, CoupledError> {
    let problem = CoupledProblem::new(forward, reverse, estimate)?;
    let sys = DenseSystem::new(&problem)?;
    let opts = SolveOptions {
        backend: Backend::Dense,
        tol: estimate.residual_tol,
        accept_tol: estimate.residual_tol,
        ..SolveOptions::default()
    };
    fits.iter()
        .map(|coupling| {
            let (p, q, residual) = sys.solve(coupling)?;
            finish(&problem, coupling, &opts, Backend::Dense, p, q, 0, residual)
        })
        .collect()
}

/// The weight settings [`match_shapes_adjoint`] starts from by default:
/// `(β, γ) = (0, 0)` (the uncoupled fit, i.e. fmap-core's own), `(0.1, 0.1)`
/// and `(10, 1)` (strong area-adjoint coupling). Which one wins is decided
/// per pair by the pipeline's orientation score; on FAUST_r the strongly
/// coupled start is the one that escapes the partial-symmetry solutions
/// (docs/BENCHMARKS.md, "Adjoint-coupled pipeline").
pub fn default_fits() -> Vec<Coupling> {
    vec![
        Coupling::new(0.0, 0.0),
        Coupling::new(0.1, 0.1),
        Coupling::new(10.0, 1.0),
    ]
}

/// fmap-core's matching pipeline ([`fmap_core::match_shapes`]: WKS,
/// orientation term, flip check, ZoomOut) with its initial `k_init` fit
/// replaced by the adjoint-coupled bidirectional fit of [`solve_adjoint_fit`],
/// once per weight setting in `fits` (see [`default_fits`]). Every setting and
/// orientation gives a candidate; the one whose map, refined to the check
/// size, has the lowest orientation score is refined to `k_final`. Returns
/// `T : Y → X` (as `match_shapes`); `MatchResult::candidates[i].fit_index`
/// indexes `fits`.
///
/// # Errors
/// As [`fmap_core::match_shapes`] (as [`CoupledError::Fmap`]) and
/// [`solve_adjoint_fit`]; `FmapError::Empty` if `fits` is empty.
///
/// # Performance
/// As `match_shapes` plus, per setting and orientation, one dense joint
/// solve (≈ 25 ms at `k_init = 20`) and one ZoomOut to the check size.
///
/// # Example
/// ```
/// use coupled_solve::joint::{default_fits, match_shapes_adjoint};
/// use fmap_core::PipelineOptions;
/// use spectral_basis::{compute_basis, BasisOptions};
/// let mesh = mesh_gen::icosphere(2);
/// let (basis, _) = compute_basis(&mesh, 30, &BasisOptions::default()).unwrap();
/// let mut o = PipelineOptions::default();
/// o.k_init = 10;
/// o.k_final = 30;
/// o.descriptors.k_descr = 30;
/// let r = match_shapes_adjoint(&mesh, &basis, &mesh, &basis, &o, &default_fits()).unwrap();
/// assert_eq!(r.point_map.target.len(), mesh.n_vertices());
/// // × orientation, plus the orientation twin of each orientation's first fit
/// assert_eq!(r.candidates.len(), 2 * default_fits().len() + 2);
/// ```
pub fn match_shapes_adjoint(
    mesh_x: &TriMesh,
    basis_x: &LbBasis,
    mesh_y: &TriMesh,
    basis_y: &LbBasis,
    opts: &PipelineOptions,
    fits: &[Coupling],
) -> Result<MatchResult, CoupledError> {
    // fmap-core's pipeline takes a fit returning `FmapError`; a coupled-solve
    // failure is kept aside and returned as itself.
    let mut failure: Option<CoupledError> = None;
    let result = match_shapes_with(
        mesh_x,
        basis_x,
        mesh_y,
        basis_y,
        opts,
        &mut |req: &FitRequest<'_>| match solve_adjoint_fits(
            req.forward,
            req.reverse,
            req.estimate,
            fits,
        ) {
            Ok(v) => Ok(v.into_iter().map(|r| r.c_xy).collect()),
            Err(CoupledError::Fmap(e)) => Err(e),
            Err(e) => {
                failure = Some(e);
                Err(FmapError::Empty {
                    what: "adjoint-coupled fit (failed)",
                })
            }
        },
    );
    match (result, failure) {
        (_, Some(e)) => Err(e),
        (r, None) => Ok(r?),
    }
}
