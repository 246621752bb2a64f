//! The problem types: [`PairData`] (raw descriptor coefficients and
//! eigenvalues, shared by all three estimators) and [`CoupledProblem`], the
//! one adjoint-coupled problem of §5 that both backends solve.

use crate::params::Effective;
use crate::CoupledError;
use faer::{Mat, MatRef};
use fmap_core::estimate::{EstimateOptions, FmapProblem, FmapSolver, WeightPreset};
use serde::Serialize;

/// Descriptors and spectra of a shape pair.
///
/// - `f`: `k_X × d`, spectral coefficients of `d` descriptors on X
///   (`F = Φ_Xᵀ A_X D_X`);
/// - `g`: `k_Y × d`, the same descriptors on Y (column `c` of `g`
///   corresponds to column `c` of `f`);
/// - `lambda_x` (`k_X`), `lambda_y` (`k_Y`): the diagonals of `Δ_X`, `Δ_Y`.
///
/// Maps: `C_{X,Y} : L²(X) → L²(Y)` is `k_Y × k_X` (want `C_{X,Y} F ≈ G`),
/// `C_{Y,X}` is `k_X × k_Y` (want `C_{Y,X} G ≈ F`).
#[derive(Clone, Copy, Debug)]
pub struct PairData<'a> {
    /// `F` (`k_X × d`).
    pub f: MatRef<'a, f64>,
    /// `G` (`k_Y × d`).
    pub g: MatRef<'a, f64>,
    /// Eigenvalues of X (`k_X`).
    pub lambda_x: &'a [f64],
    /// Eigenvalues of Y (`k_Y`).
    pub lambda_y: &'a [f64],
}

impl<'a> PairData<'a> {
    /// Validates sizes and finiteness.
    ///
    /// # Errors
    /// [`CoupledError::DimensionMismatch`], [`CoupledError::NonFinite`].
    pub fn new(
        f: MatRef<'a, f64>,
        g: MatRef<'a, f64>,
        lambda_x: &'a [f64],
        lambda_y: &'a [f64],
    ) -> Result<Self, CoupledError> {
        dim("G columns (descriptor count d)", f.ncols(), g.ncols())?;
        dim("lambda_x (k_X = F rows)", f.nrows(), lambda_x.len())?;
        dim("lambda_y (k_Y = G rows)", g.nrows(), lambda_y.len())?;
        finite(f, "F")?;
        finite(g, "G")?;
        if !lambda_x.iter().chain(lambda_y).all(|x| x.is_finite()) {
            return Err(CoupledError::NonFinite {
                what: "eigenvalues",
            });
        }
        Ok(Self {
            f,
            g,
            lambda_x,
            lambda_y,
        })
    }

    /// `k_X`.
    pub fn k_x(&self) -> usize {
        self.f.nrows()
    }

    /// `k_Y`.
    pub fn k_y(&self) -> usize {
        self.g.nrows()
    }

    /// Descriptor scale `s = (‖F‖²_F / k_X + ‖G‖²_F / k_Y) / 2`: the mean
    /// descriptor energy per basis function, the unit of the scale-free
    /// weights.
    pub fn descriptor_scale(&self) -> f64 {
        let nf = self.f.norm_l2().powi(2) / self.k_x().max(1) as f64;
        let ng = self.g.norm_l2().powi(2) / self.k_y().max(1) as f64;
        0.5 * (nf + ng)
    }
}

/// The one problem of the paper's §5: two one-directional functional-map
/// energies coupled through the adjoints.
///
/// `P = C_{X,Y}` (`k_Y × k_X`, `L²(X) → L²(Y)`, induced by `T : Y → X`) and
/// `Q = C_{Y,X}` (`k_X × k_Y`) minimise, in the solver units of
/// [`FmapSolver`],
///
/// ```text
/// E(P, Q) = E_f(P) + E_r(Q) + ½β‖P − Qᵀ‖² + ½γ‖Λ_Y P − Qᵀ Λ_X‖²
/// ```
///
/// with `E_f`, `E_r` the fmap-core energies of the forward and reverse
/// problems ([`fmap_core::estimate::NormalOperator::energy`], plus the
/// solvers' ridge) and `Λ_X = diag ν`, `Λ_Y = diag μ` the *coupling
/// spectra*. `Qᵀ` is the area adjoint `X^A(C_{Y,X})` of paper eq. 10, and
/// `Λ_Y P = Qᵀ Λ_X` says `P` is the conformal adjoint of `Q`.
///
/// Built two ways, one type:
/// - [`CoupledProblem::new`] from fmap-core problems (any terms: descriptors,
///   Laplacian and descriptor commutativity, orientation; fixed constant
///   column) — the matching pipeline's fit;
/// - [`CoupledProblem::from_pair`] from raw descriptor coefficients and
///   eigenvalues ([`PairData`], [`crate::Effective`] weights): the paper's
///   energy `E₁ + E₂ + E₃` (crate docs) equals `2E` with
///   `E_f(P) = ½‖PF − G‖² + ½α‖Λ_Y P − PΛ_X‖²` (fmap-core's
///   [`WeightPreset::Raw`]) and the coupling spectra the eigenvalues.
///
/// Solved by [`crate::solve_coupled`] with a [`crate::Backend`]: the dense
/// Cholesky of the `2k_Xk_Y` normal equations (any problem; the test
/// oracle) or the Kronecker-preconditioned CG (problems without operator
/// terms or fixed entries, any `k`).
#[derive(Clone, Debug)]
pub struct CoupledProblem {
    pub(crate) forward: FmapSolver,
    pub(crate) reverse: FmapSolver,
    /// Coupling spectrum of Y (`k_Y`).
    pub(crate) mu: Vec<f64>,
    /// Coupling spectrum of X (`k_X`).
    pub(crate) nu: Vec<f64>,
    /// Absolute ridges `(ρ_f, ρ_r)` of the two solvers.
    pub(crate) rho: (f64, f64),
    /// `c` with Laplacian spectra `= c ×` coupling spectra, both directions
    /// (`σ` for `ScaleFree`, 1 otherwise): what the CG backend's Kronecker
    /// form needs.
    pub(crate) lap_over_coupling: f64,
}

impl CoupledProblem {
    /// The coupled problem of `forward` (`C_{X,Y}`) and `reverse`
    /// (`C_{Y,X}`: the same data with X and Y swapped), both normalised by
    /// fmap-core's `estimate` options. Coupling spectra: for
    /// [`WeightPreset::ScaleFree`] the eigenvalues times the shape's area
    /// divided by `σ = √mean_{ij}(λ^Y_i a_Y − λ^X_j a_X)²` (the unit in
    /// which `ScaleFree` normalises its Laplacian term, so `β`, `γ` are
    /// per-entry weights comparable with its `w_lap`); for the other presets
    /// the eigenvalues as given.
    ///
    /// # Errors
    /// [`CoupledError::DimensionMismatch`] if `reverse` is not `forward`
    /// with the roles swapped; fmap-core's validation
    /// ([`CoupledError::Fmap`]).
    ///
    /// # Performance
    /// Two [`FmapSolver::new`]: `O(k²·m + #ops·k²)`.
    pub fn new(
        forward: &FmapProblem,
        reverse: &FmapProblem,
        estimate: &EstimateOptions,
    ) -> Result<Self, CoupledError> {
        dim(
            "reverse problem k_X (= forward k_Y)",
            forward.k_y(),
            reverse.k_x(),
        )?;
        dim(
            "reverse problem k_Y (= forward k_X)",
            forward.k_x(),
            reverse.k_y(),
        )?;
        let sf = FmapSolver::new(forward, estimate)?;
        let sr = FmapSolver::new(reverse, estimate)?;
        let rho = (
            sf.normal_operator().absolute_ridge(estimate.ridge),
            sr.normal_operator().absolute_ridge(estimate.ridge),
        );
        let (mu, nu, c) = if estimate.preset == WeightPreset::ScaleFree {
            scale_free_spectra(forward)
        } else {
            (forward.evals_y.clone(), forward.evals_x.clone(), 1.0)
        };
        Ok(Self {
            forward: sf,
            reverse: sr,
            mu,
            nu,
            rho,
            lap_over_coupling: c,
        })
    }

    /// The paper's raw problem `E₁ + E₂ + E₃` (crate docs) for `data` with
    /// the effective weights `eff` (`α` in `E_f`, `E_r`; `β`, `γ` are passed
    /// to the solve), as `½(E₁ + E₂ + E₃)`: fmap-core's
    /// [`WeightPreset::Raw`] with `w_d = 1`, `w_l = α`, no ridge, no fixed
    /// entries and no residual tolerance of the one-directional solvers
    /// (callers check theirs); X carries `F`, `λ_X`, Y carries `G`, `λ_Y`.
    ///
    /// # Errors
    /// As [`CoupledProblem::new`] (the data is already validated by
    /// [`PairData::new`]).
    pub fn from_pair(data: &PairData<'_>, eff: &Effective) -> Result<Self, CoupledError> {
        let forward = raw_problem(data.f, data.g, &eff.lambda_x, &eff.lambda_y);
        let reverse = raw_problem(data.g, data.f, &eff.lambda_y, &eff.lambda_x);
        Self::new(&forward, &reverse, &raw_options(eff.weights.alpha))
    }

    /// `k_X`.
    pub fn k_x(&self) -> usize {
        self.nu.len()
    }

    /// `k_Y`.
    pub fn k_y(&self) -> usize {
        self.mu.len()
    }

    /// The forward solver (`C_{X,Y}`).
    pub fn forward(&self) -> &FmapSolver {
        &self.forward
    }

    /// The reverse solver (`C_{Y,X}`).
    pub fn reverse(&self) -> &FmapSolver {
        &self.reverse
    }

    /// Whether the CG backend applies: no operator terms and no fixed
    /// entries in either direction.
    pub fn is_structured(&self) -> bool {
        let plain = |s: &FmapSolver| {
            !s.normal_operator().has_operator_terms() && s.fixed_constant().is_none()
        };
        plain(&self.forward) && plain(&self.reverse)
    }

    /// `E(P, Q)` (type docs, solver units, without the ridge) at `C_{X,Y}`
    /// (`k_Y × k_X`) and `C_{Y,X}` (`k_X × k_Y`) given in output units.
    ///
    /// # Errors
    /// [`CoupledError::DimensionMismatch`] for maps of the wrong shape,
    /// [`CoupledError::InvalidWeight`] for a bad weight.
    ///
    /// # Performance
    /// `O(k³·(1 + #ops))`.
    pub fn energy(
        &self,
        coupling: &Coupling,
        c_xy: MatRef<'_, f64>,
        c_yx: MatRef<'_, f64>,
    ) -> Result<f64, CoupledError> {
        coupling.validate()?;
        let (kx, ky) = (self.k_x(), self.k_y());
        dim("C_XY rows (k_Y)", ky, c_xy.nrows())?;
        dim("C_XY columns (k_X)", kx, c_xy.ncols())?;
        dim("C_YX rows (k_X)", kx, c_yx.nrows())?;
        dim("C_YX columns (k_Y)", ky, c_yx.ncols())?;
        let p = c_xy * faer::Scale(1.0 / self.forward.output_scale());
        let q = c_yx * faer::Scale(1.0 / self.reverse.output_scale());
        Ok(self.energy_solver_units(coupling, p.as_ref(), q.as_ref()))
    }

    pub(crate) fn energy_solver_units(
        &self,
        o: &Coupling,
        p: MatRef<'_, f64>,
        q: MatRef<'_, f64>,
    ) -> f64 {
        let (mu, nu) = (&self.mu, &self.nu);
        let mut energy =
            self.forward.normal_operator().energy(p) + self.reverse.normal_operator().energy(q);
        for j in 0..p.ncols() {
            for i in 0..p.nrows() {
                let d = p[(i, j)] - q[(j, i)];
                let r = mu[i] * p[(i, j)] - q[(j, i)] * nu[j];
                energy += 0.5 * (o.beta * d * d + o.gamma * r * r);
            }
        }
        energy
    }

    /// Gradient of `E` plus the ridge at `(p, q)` (solver units), with the
    /// fixed entries zeroed. Returns `(∇_P, ∇_Q)`. Cost `O(k³·(1 + #ops))`.
    pub(crate) fn gradient(
        &self,
        o: &Coupling,
        p: MatRef<'_, f64>,
        q: MatRef<'_, f64>,
    ) -> (Mat<f64>, Mat<f64>) {
        let (sf, sr, mu, nu) = (&self.forward, &self.reverse, &self.mu, &self.nu);
        let (opf, opr) = (sf.normal_operator(), sr.normal_operator());
        let mut gp = opf.apply(p) + p * faer::Scale(self.rho.0) - opf.rhs();
        let mut gq = opr.apply(q) + q * faer::Scale(self.rho.1) - opr.rhs();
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

    /// `‖∇E(P, Q)‖ / ‖∇E(P₀, Q₀)‖` (solver units; `P₀`, `Q₀`: the free
    /// entries zeroed), the guarantee every backend checks at its result.
    pub(crate) fn relative_residual(
        &self,
        o: &Coupling,
        p: MatRef<'_, f64>,
        q: MatRef<'_, f64>,
    ) -> f64 {
        let (gp, gq) = self.gradient(o, p, q);
        let mut p0 = Mat::<f64>::zeros(self.k_y(), self.k_x());
        let mut q0 = Mat::<f64>::zeros(self.k_x(), self.k_y());
        if let Some(c) = self.forward.fixed_constant() {
            p0[(0, 0)] = c;
        }
        if let Some(c) = self.reverse.fixed_constant() {
            q0[(0, 0)] = c;
        }
        let (g0p, g0q) = self.gradient(o, p0.as_ref(), q0.as_ref());
        let num = (gp.squared_norm_l2() + gq.squared_norm_l2()).sqrt();
        let den = (g0p.squared_norm_l2() + g0q.squared_norm_l2()).sqrt();
        if den > 0.0 {
            num / den
        } else {
            num
        }
    }
}

/// The raw one-directional problem of `C_{X,Y}` with `F` (`k_X × d`) on X,
/// `G` (`k_Y × d`) on Y and the eigenvalues as given (unit areas).
pub(crate) fn raw_problem(
    f: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    lambda_x: &[f64],
    lambda_y: &[f64],
) -> FmapProblem {
    FmapProblem {
        evals_x: lambda_x.to_vec(),
        evals_y: lambda_y.to_vec(),
        area_x: 1.0,
        area_y: 1.0,
        const_sign: 1.0,
        descr_x: f.to_owned(),
        descr_y: g.to_owned(),
        comm_ops: Vec::new(),
        orient_ops: Vec::new(),
    }
}

/// fmap-core's [`WeightPreset::Raw`] with `w_d = 1`, `w_l = α`, no ridge,
/// no fixed entries and no residual tolerance of its own (the callers check
/// theirs: `estimate_pair` against `Params::tol` / `accept_tol`).
pub(crate) fn raw_options(alpha: f64) -> EstimateOptions {
    let mut o = EstimateOptions::preset(WeightPreset::Raw);
    o.w_descr = 1.0;
    o.w_lap = alpha;
    o.ridge = 0.0;
    o.fix_constant = false;
    o.residual_tol = f64::INFINITY;
    o
}

/// `ScaleFree` coupling spectra `(μ over Y, ν over X, σ)` (see
/// [`CoupledProblem::new`]).
fn scale_free_spectra(fwd: &FmapProblem) -> (Vec<f64>, Vec<f64>, f64) {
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
        sigma,
    )
}

/// The adjoint coupling weights of [`CoupledProblem`]: `½β‖P − Qᵀ‖²`
/// (area adjoint) and `½γ‖Λ_Y P − QᵀΛ_X‖²` (conformal adjoint).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Coupling {
    /// `β`.
    pub beta: f64,
    /// `γ`.
    pub gamma: f64,
}

impl Coupling {
    /// `(β, γ)`.
    pub fn new(beta: f64, gamma: f64) -> Self {
        Self { beta, gamma }
    }

    /// No coupling: the two directions are independent.
    pub fn none() -> Self {
        Self::new(0.0, 0.0)
    }

    /// # Errors
    /// [`CoupledError::InvalidWeight`] for a negative or non-finite weight.
    pub(crate) fn validate(&self) -> Result<(), CoupledError> {
        for (name, value) in [("beta", self.beta), ("gamma", self.gamma)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CoupledError::InvalidWeight { name, value });
            }
        }
        Ok(())
    }
}

pub(crate) fn dim(what: &'static str, expected: usize, got: usize) -> Result<(), CoupledError> {
    if expected == got {
        Ok(())
    } else {
        Err(CoupledError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}

pub(crate) fn finite(m: MatRef<'_, f64>, what: &'static str) -> Result<(), CoupledError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(CoupledError::NonFinite { what });
            }
        }
    }
    Ok(())
}

/// `D_{ij} = (λ^Y_i − λ^X_j)²` (`k_Y × k_X`):
/// `‖Δ_Y C − CΔ_X‖² = Σ D_{ij} C_{ij}²`.
pub(crate) fn commutator_weights(lambda_x: &[f64], lambda_y: &[f64]) -> Mat<f64> {
    Mat::from_fn(lambda_y.len(), lambda_x.len(), |i, j| {
        (lambda_y[i] - lambda_x[j]).powi(2)
    })
}
