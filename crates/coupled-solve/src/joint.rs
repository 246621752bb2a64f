//! The paper's adjoint coupling (§5) on top of fmap-core's full energy
//! (descriptors, Laplacian and descriptor commutativity, orientation terms),
//! and fmap-core's matching pipeline with that coupled fit as its
//! initialisation.
//!
//! # Energy (solver units of [`FmapSolver`])
//! `P̃` is `C_{X,Y}` (`k_Y × k_X`, `L²(X) → L²(Y)`, induced by `T : Y → X`)
//! and `Q̃` is `C_{Y,X}` (`k_X × k_Y`), both in the units of fmap-core's
//! solver (for the `ScaleFree` preset: the maps between the area-normalised
//! shapes; the returned maps are multiplied back by
//! [`FmapSolver::output_scale`]). With `E_f`, `E_r` the two one-directional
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
//! A convex quadratic with `2 k_X k_Y` unknowns minus the fixed first
//! columns; solved exactly by dense Cholesky of the assembled normal
//! equations (`O((2k²)³/3)`, memory `8·(2k²)²` bytes: 5 MB and ≈ 25 ms at
//! `k = 20`). The relative optimality residual `‖∇E‖/‖∇E(x₀)‖` (`x₀`: free
//! entries zero) is recomputed matrix-free at the solution and must be at
//! most [`AdjointFitOptions::residual_tol`].

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use fmap_core::estimate::FmapSolver;
use fmap_core::pipeline::{match_shapes_with, FitRequest, MatchResult, PipelineOptions};
use fmap_core::{FmapError, FmapProblem, FunctionalMap};
use mesh_io::TriMesh;
use serde::Serialize;
use spectral_basis::LbBasis;

/// Largest number of unknowns `2 k_X k_Y` the dense joint solve accepts
/// (memory `8·N²` bytes ≈ 1.3 GB at the limit, `k ≈ 80`).
pub const MAX_JOINT_UNKNOWNS: usize = 12_800;

/// Weights and guarantee of [`solve_adjoint_fit`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AdjointFitOptions {
    /// `β`: area-adjoint coupling `½β‖P̃ − Q̃ᵀ‖²` (per entry). Default 1e-2.
    pub beta: f64,
    /// `γ`: conformal-adjoint coupling `½γ‖Δ̂_Y P̃ − Q̃ᵀΔ̂_X‖²`. Default 1e-2.
    pub gamma: f64,
    /// Required relative optimality residual. Default 1e-8.
    pub residual_tol: f64,
}

impl Default for AdjointFitOptions {
    fn default() -> Self {
        Self {
            beta: 1e-2,
            gamma: 1e-2,
            residual_tol: 1e-8,
        }
    }
}

impl AdjointFitOptions {
    /// Options with the given coupling weights (default tolerance).
    pub fn with_weights(beta: f64, gamma: f64) -> Self {
        Self {
            beta,
            gamma,
            ..Self::default()
        }
    }
}

/// Result of [`solve_adjoint_fit`].
#[derive(Clone, Debug)]
pub struct AdjointFit {
    /// `C_{X,Y}` (`k_Y × k_X`), in output units.
    pub c_xy: FunctionalMap,
    /// `C_{Y,X}` (`k_X × k_Y`), in output units.
    pub c_yx: FunctionalMap,
    /// Achieved relative optimality residual.
    pub relative_residual: f64,
    /// Energy `E(P̃, Q̃)` at the solution (solver units).
    pub energy: f64,
}

/// Scaled spectra `(μ over Y, ν over X)` (see module docs).
fn scaled_spectra(fwd: &FmapProblem) -> (Vec<f64>, Vec<f64>) {
    let mu: Vec<f64> = fwd.evals_y.iter().map(|l| l * fwd.area_y).collect();
    let nu: Vec<f64> = fwd.evals_x.iter().map(|l| l * fwd.area_x).collect();
    let mut s = 0.0;
    for m in &mu {
        for n in &nu {
            s += (m - n).powi(2);
        }
    }
    let cnt = (mu.len() * nu.len()).max(1) as f64;
    let sigma = (s / cnt).sqrt();
    let sigma = if sigma > 0.0 { sigma } else { 1.0 };
    (
        mu.iter().map(|m| m / sigma).collect(),
        nu.iter().map(|n| n / sigma).collect(),
    )
}

fn check_weight(name: &'static str, w: f64) -> Result<(), FmapError> {
    if w.is_finite() && w >= 0.0 {
        Ok(())
    } else {
        Err(FmapError::NonFinite { what: name })
    }
}

fn energy_solver_units(
    sf: &FmapSolver,
    sr: &FmapSolver,
    mu: &[f64],
    nu: &[f64],
    o: &AdjointFitOptions,
    p: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> f64 {
    let mut energy = sf.normal_operator().energy(p) + sr.normal_operator().energy(q);
    for j in 0..p.ncols() {
        for i in 0..p.nrows() {
            let d = p[(i, j)] - q[(j, i)];
            let r = mu[i] * p[(i, j)] - q[(j, i)] * nu[j];
            energy += 0.5 * (o.beta * d * d + o.gamma * r * r);
        }
    }
    energy
}

/// The coupled energy `E(P̃, Q̃)` of the module docs (without the ridge) at
/// `C_{X,Y}` (`k_Y × k_X`) and `C_{Y,X}` (`k_X × k_Y`) given in output
/// units (as returned by [`solve_adjoint_fit`]). Cost `O(k³·(1 + #ops))`.
///
/// # Errors
/// As [`FmapSolver::new`]; [`FmapError::SizeMismatch`] for maps of the
/// wrong shape.
pub fn joint_energy(
    forward: &FmapProblem,
    reverse: &FmapProblem,
    estimate: &fmap_core::EstimateOptions,
    o: &AdjointFitOptions,
    c_xy: MatRef<'_, f64>,
    c_yx: MatRef<'_, f64>,
) -> Result<f64, FmapError> {
    let (kx, ky) = (forward.k_x(), forward.k_y());
    if (c_xy.nrows(), c_xy.ncols()) != (ky, kx) || (c_yx.nrows(), c_yx.ncols()) != (kx, ky) {
        return Err(FmapError::SizeMismatch {
            what: "joint_energy maps (k_Y x k_X and k_X x k_Y)",
            expected: kx * ky,
            got: c_xy.nrows() * c_xy.ncols(),
        });
    }
    let sf = FmapSolver::new(forward, estimate)?;
    let sr = FmapSolver::new(reverse, estimate)?;
    let (mu, nu) = scaled_spectra(forward);
    let p = c_xy * faer::Scale(1.0 / sf.output_scale());
    let q = c_yx * faer::Scale(1.0 / sr.output_scale());
    Ok(energy_solver_units(
        &sf,
        &sr,
        &mu,
        &nu,
        o,
        p.as_ref(),
        q.as_ref(),
    ))
}

/// Gradient of the coupled energy at `(p, q)` (solver units), with the
/// fixed entries zeroed. Returns `(∇_P, ∇_Q)`. Cost `O(k³·(1 + #ops))`.
#[allow(clippy::too_many_arguments)]
fn gradient(
    sf: &FmapSolver,
    sr: &FmapSolver,
    rho: (f64, f64),
    mu: &[f64],
    nu: &[f64],
    o: &AdjointFitOptions,
    p: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> (Mat<f64>, Mat<f64>) {
    let (opf, opr) = (sf.normal_operator(), sr.normal_operator());
    let mut gp = opf.apply(p) + p * faer::Scale(rho.0) - opf.rhs();
    let mut gq = opr.apply(q) + q * faer::Scale(rho.1) - opr.rhs();
    for j in 0..p.ncols() {
        for i in 0..p.nrows() {
            let d = p[(i, j)] - q[(j, i)];
            let r = mu[i] * p[(i, j)] - q[(j, i)] * nu[j];
            gp[(i, j)] += o.beta * d + o.gamma * mu[i] * r;
            gq[(j, i)] += -o.beta * d - o.gamma * nu[j] * r;
        }
    }
    if sf.fixed_constant().is_some() {
        gp.col_mut(0).fill(0.0);
    }
    if sr.fixed_constant().is_some() {
        gq.col_mut(0).fill(0.0);
    }
    (gp, gq)
}

/// Exact minimiser of the adjoint-coupled energy of the module docs for the
/// problems `forward` (`C_{X,Y}`) and `reverse` (`C_{Y,X}`, X and Y
/// swapped), both solved with fmap-core's normalisation `estimate`.
///
/// With `β = γ = 0` it returns the two independent fmap-core solutions.
///
/// # Errors
/// [`FmapError::SizeMismatch`] if `reverse` is not `forward` with the roles
/// swapped or `2 k_X k_Y >` [`MAX_JOINT_UNKNOWNS`];
/// [`FmapError::NonFinite`] for a negative or non-finite weight;
/// [`FmapError::NotPositiveDefinite`] if the system is singular;
/// [`FmapError::NotConverged`] if the recomputed residual exceeds the
/// tolerance.
///
/// # Performance
/// Assembly `O(N₁²·(1 + #ops))` per direction (`N₁ = k_X k_Y`), Cholesky
/// `O((2N₁)³/3)`.
pub fn solve_adjoint_fit(
    forward: &FmapProblem,
    reverse: &FmapProblem,
    estimate: &fmap_core::EstimateOptions,
    o: &AdjointFitOptions,
) -> Result<AdjointFit, FmapError> {
    JointSystem::new(forward, reverse, estimate)?.solve(o)
}

/// [`solve_adjoint_fit`] for several weight settings on the same problems:
/// the two fmap-core normal matrices are assembled once. Returns one fit per
/// setting, in order.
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
    fits: &[AdjointFitOptions],
) -> Result<Vec<AdjointFit>, FmapError> {
    let sys = JointSystem::new(forward, reverse, estimate)?;
    fits.iter().map(|o| sys.solve(o)).collect()
}

/// The assembled, coupling-free part of the joint normal equations.
struct JointSystem {
    sf: FmapSolver,
    sr: FmapSolver,
    rho: (f64, f64),
    mu: Vec<f64>,
    nu: Vec<f64>,
    /// Dense `blockdiag(H_f + ρ_f, H_r + ρ_r)`: `P̃[i,j] ↦ i + k_Y j`,
    /// `Q̃[a,b] ↦ N₁ + a + k_X b`.
    h: Mat<f64>,
    rhs: Vec<f64>,
}

impl JointSystem {
    fn new(
        forward: &FmapProblem,
        reverse: &FmapProblem,
        estimate: &fmap_core::EstimateOptions,
    ) -> Result<Self, FmapError> {
        let (kx, ky) = (forward.k_x(), forward.k_y());
        if reverse.k_x() != ky || reverse.k_y() != kx {
            return Err(FmapError::SizeMismatch {
                what: "reverse problem (k_X, k_Y swapped)",
                expected: ky,
                got: reverse.k_x(),
            });
        }
        let n1 = kx * ky;
        let n = 2 * n1;
        if n > MAX_JOINT_UNKNOWNS {
            return Err(FmapError::SizeMismatch {
                what: "adjoint fit unknowns 2 k_X k_Y (dense solve limit)",
                expected: MAX_JOINT_UNKNOWNS,
                got: n,
            });
        }
        let sf = FmapSolver::new(forward, estimate)?;
        let sr = FmapSolver::new(reverse, estimate)?;
        let (opf, opr) = (sf.normal_operator(), sr.normal_operator());
        let rho = (
            opf.absolute_ridge(estimate.ridge),
            opr.absolute_ridge(estimate.ridge),
        );
        let mut h = Mat::<f64>::zeros(n, n);
        h.as_mut()
            .submatrix_mut(0, 0, n1, n1)
            .copy_from(opf.assemble_dense(rho.0));
        h.as_mut()
            .submatrix_mut(n1, n1, n1, n1)
            .copy_from(opr.assemble_dense(rho.1));
        let mut rhs = vec![0.0; n];
        for j in 0..kx {
            for i in 0..ky {
                rhs[i + ky * j] = opf.rhs()[(i, j)];
            }
        }
        for b in 0..ky {
            for a in 0..kx {
                rhs[n1 + a + kx * b] = opr.rhs()[(a, b)];
            }
        }
        let (mu, nu) = scaled_spectra(forward);
        Ok(Self {
            sf,
            sr,
            rho,
            mu,
            nu,
            h,
            rhs,
        })
    }

    fn solve(&self, o: &AdjointFitOptions) -> Result<AdjointFit, FmapError> {
        check_weight("adjoint fit beta", o.beta)?;
        check_weight("adjoint fit gamma", o.gamma)?;
        let (sf, sr, mu, nu) = (&self.sf, &self.sr, &self.mu, &self.nu);
        let (kx, ky) = (nu.len(), mu.len());
        let n1 = kx * ky;
        let n = 2 * n1;
        // Fixed first columns: P̃[:,0] = c_f e₀, Q̃[:,0] = c_r e₀.
        let mut x = vec![0.0; n];
        let mut free = vec![true; n];
        if let Some(c) = sf.fixed_constant() {
            free[..ky].fill(false);
            x[0] = c;
        }
        if let Some(c) = sr.fixed_constant() {
            free[n1..n1 + kx].fill(false);
            x[n1] = c;
        }
        let idx: Vec<usize> = (0..n).filter(|&t| free[t]).collect();
        let mut pos = vec![usize::MAX; n];
        for (r, &t) in idx.iter().enumerate() {
            pos[t] = r;
        }
        let nf = idx.len();
        // H_ff plus the coupling (which only touches (u,u), (v,v), (u,v)).
        let mut hff = Mat::<f64>::from_fn(nf, nf, |r, c| self.h[(idx[r], idx[c])]);
        let mut hc = |t: usize, s: usize, v: f64| {
            if pos[t] != usize::MAX && pos[s] != usize::MAX {
                hff[(pos[t], pos[s])] += v;
            }
        };
        let mut coupling = Vec::with_capacity(3 * n1);
        for j in 0..kx {
            for i in 0..ky {
                let u = i + ky * j;
                let v = n1 + j + kx * i;
                let off = -(o.beta + o.gamma * mu[i] * nu[j]);
                hc(u, u, o.beta + o.gamma * mu[i] * mu[i]);
                hc(v, v, o.beta + o.gamma * nu[j] * nu[j]);
                hc(u, v, off);
                hc(v, u, off);
                coupling.push((u, v, off));
            }
        }
        // Right-hand side minus the fixed entries' columns (base and coupling).
        let mut b = Mat::<f64>::from_fn(nf, 1, |r, _| self.rhs[idx[r]]);
        for s in (0..n).filter(|&s| !free[s] && x[s] != 0.0) {
            for (r, &t) in idx.iter().enumerate() {
                b[(r, 0)] -= self.h[(t, s)] * x[s];
            }
        }
        for &(u, v, off) in &coupling {
            if !free[u] && free[v] {
                b[(pos[v], 0)] -= off * x[u];
            }
            if !free[v] && free[u] {
                b[(pos[u], 0)] -= off * x[v];
            }
        }
        let llt = hff
            .llt(Side::Lower)
            .map_err(|_| FmapError::NotPositiveDefinite {
                what: "adjoint-coupled fit normal equations",
            })?;
        let sol = llt.solve(b.as_ref());
        for (r, &t) in idx.iter().enumerate() {
            x[t] = sol[(r, 0)];
        }
        let p = Mat::<f64>::from_fn(ky, kx, |i, j| x[i + ky * j]);
        let q = Mat::<f64>::from_fn(kx, ky, |a, b| x[n1 + a + kx * b]);

        // Guarantee: recomputed, matrix-free relative residual.
        let (gp, gq) = gradient(sf, sr, self.rho, mu, nu, o, p.as_ref(), q.as_ref());
        let mut p0 = Mat::<f64>::zeros(ky, kx);
        let mut q0 = Mat::<f64>::zeros(kx, ky);
        if let Some(c) = sf.fixed_constant() {
            p0[(0, 0)] = c;
        }
        if let Some(c) = sr.fixed_constant() {
            q0[(0, 0)] = c;
        }
        let (g0p, g0q) = gradient(sf, sr, self.rho, mu, nu, o, p0.as_ref(), q0.as_ref());
        let num = (gp.squared_norm_l2() + gq.squared_norm_l2()).sqrt();
        let den = (g0p.squared_norm_l2() + g0q.squared_norm_l2()).sqrt();
        let relative_residual = if den > 0.0 { num / den } else { num };
        if relative_residual.is_nan() || relative_residual > o.residual_tol {
            return Err(FmapError::NotConverged {
                what: "adjoint-coupled fit",
                residual: relative_residual,
                tol: o.residual_tol,
            });
        }
        let energy = energy_solver_units(sf, sr, mu, nu, o, p.as_ref(), q.as_ref());
        Ok(AdjointFit {
            c_xy: FunctionalMap::new(p * faer::Scale(sf.output_scale())),
            c_yx: FunctionalMap::new(q * faer::Scale(sr.output_scale())),
            relative_residual,
            energy,
        })
    }
}

/// The weight settings [`match_shapes_adjoint`] starts from by default:
/// `(β, γ) = (0, 0)` (the uncoupled fit, i.e. fmap-core's own), `(0.1, 0.1)`
/// and `(10, 1)` (strong area-adjoint coupling). Which one wins is decided
/// per pair by the pipeline's orientation score; on FAUST_r the strongly
/// coupled start is the one that escapes the partial-symmetry solutions
/// (docs/BENCHMARKS.md, "Adjoint-coupled pipeline").
pub fn default_fits() -> Vec<AdjointFitOptions> {
    vec![
        AdjointFitOptions::with_weights(0.0, 0.0),
        AdjointFitOptions::with_weights(0.1, 0.1),
        AdjointFitOptions::with_weights(10.0, 1.0),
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
/// As [`fmap_core::match_shapes`] and [`solve_adjoint_fit`];
/// [`FmapError::Empty`] if `fits` is empty.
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
/// assert_eq!(r.candidates.len(), 2 * default_fits().len()); // × orientation
/// ```
pub fn match_shapes_adjoint(
    mesh_x: &TriMesh,
    basis_x: &LbBasis,
    mesh_y: &TriMesh,
    basis_y: &LbBasis,
    opts: &PipelineOptions,
    fits: &[AdjointFitOptions],
) -> Result<MatchResult, FmapError> {
    match_shapes_with(
        mesh_x,
        basis_x,
        mesh_y,
        basis_y,
        opts,
        &mut |req: &FitRequest<'_>| {
            Ok(
                solve_adjoint_fits(req.forward, req.reverse, req.estimate, fits)?
                    .into_iter()
                    .map(|r| r.c_xy)
                    .collect(),
            )
        },
    )
}
