//! Weights, their normalisation and the presets.

use crate::problem::PairData;
use crate::CoupledError;
use serde::Serialize;

/// Which estimator [`crate::estimate_pair`] runs. All three share the same
/// descriptor and commutativity terms `E₁ + E₂` and differ only in how the
/// two directions are coupled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Method {
    /// Two independent one-directional solves (OBCS*12), no coupling.
    Standard,
    /// Coupled Functional Maps (Eynard et al. 3DV 2016): orthogonal `C_{X,Y}`,
    /// `C_{Y,X}` with `μ‖C_{X,Y}C_{Y,X} − I‖²` coupling (non-convex, iterative).
    Ergb16,
    /// Adjoint regularisation (paper §5): convex quadratic, solved exactly.
    Adjoint,
}

/// Solver of the ERGB16 manifold problem on O(k) × O(k)
/// ([`crate::ergb16`] module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Ergb16Solver {
    /// Alternating Procrustes with majorisation–minimisation of the
    /// diagonality term: monotone, but its steps shrink with `α D_max`
    /// (the solver before the trust region).
    Majorization,
    /// Wen–Yin feasible gradient method: Cayley retraction, alternating
    /// Barzilai–Borwein steps, Zhang–Hager non-monotone line search
    /// (first order; slow on FAUST, kept for comparison).
    CayleyBb,
    /// Riemannian trust-region Newton method with the Cayley retraction and
    /// a block-preconditioned truncated CG inner solver (default).
    TrustRegion,
}

/// How the weights in [`Weights`] are applied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Weighting {
    /// Use the weights literally on the raw `F`, `G`, `λ` (paper parity).
    Raw,
    /// Scale-free in the descriptors' own units (not fmap-core's
    /// `WeightPreset::ScaleFree`, which normalises each descriptor column and
    /// multiplies eigenvalues by the area): eigenvalues of each shape are
    /// divided by that shape's
    /// largest used eigenvalue `λ_{k−1}` (by Weyl's law `λ_i ≈ 4πi/area`, so
    /// this is an area normalisation, `λ̂ ≈ λ·area/(4π(k−1))`, making both
    /// spectra ≈ `[0, 1]`), and every weight is multiplied by the descriptor
    /// scale `s = (‖F‖²/k_X + ‖G‖²/k_Y)/2` ([`PairData::descriptor_scale`]).
    /// The result is invariant to rescaling the shapes and the descriptors.
    DescriptorScaled,
}

/// Weights of the energy (see crate docs for the exact terms).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Weights {
    /// `α`: commutativity `‖Δ_Y C_{X,Y} − C_{X,Y}Δ_X‖² + ‖Δ_X C_{Y,X} − C_{Y,X}Δ_Y‖²` (all methods).
    pub alpha: f64,
    /// `β`: area-adjoint coupling `‖C_{X,Y} − C_{Y,X}ᵀ‖²` (Adjoint).
    pub beta: f64,
    /// `γ`: conformal-adjoint coupling `‖Δ_Y C_{X,Y} − C_{Y,X}ᵀΔ_X‖²` (Adjoint).
    pub gamma: f64,
    /// `μ`: ERGB16 invertibility coupling `‖C_{X,Y}C_{Y,X} − I‖²` (Ergb16).
    pub mu: f64,
}

impl Weights {
    /// The adjoint coupling `(β, γ)` of these weights.
    pub fn coupling(&self) -> crate::Coupling {
        crate::Coupling::new(self.beta, self.gamma)
    }
}

/// Parameters of [`crate::estimate_pair`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Params {
    /// Estimator. Default [`Method::Adjoint`].
    pub method: Method,
    /// Weights. Default: scale-free `α = 1e-3, β = 0.1, γ = 10, μ = 1`.
    ///
    /// `(β, γ)` chosen on the **FAUST_r training split only** (the 22 listed
    /// pairs with both shapes in tr_reg_000–019; docs/ARCHITECTURE.md,
    /// "Tuning rule"): `cargo xtask bench-faust --data …/FAUST_r --pair-list
    /// train.txt --methods adjoint --beta B --gamma G --samples 200` over
    /// `β ∈ {0.1, 0.3, 1, 3, 10} × γ ∈ {0.03, …, 100}` (20 WKS, 60 × 60, no
    /// ICP), rule: the smallest γ (the CG cost grows with γ) among the
    /// settings within 0.002 of the best mean error. Train: 0.0732 against
    /// 0.0956 for the previous `(1, 0.1)`; the 47 held-out FAUST_r pairs,
    /// not looked at for the choice: 0.1322 against 0.1469. Both tables are
    /// generated in docs/REPRODUCTION.md ("Default weights"). `α` and `μ`
    /// were not re-tuned (α = 1e-3 is the earlier choice on real FAUST pairs
    /// that include test pairs).
    pub weights: Weights,
    /// Weight normalisation. Default [`Weighting::DescriptorScaled`].
    pub weighting: Weighting,
    /// Guaranteed relative optimality residual `‖∇E‖/‖∇E(0)‖` of the convex
    /// solves (Standard, Adjoint). Default `1e-10`.
    pub tol: f64,
    /// Largest relative residual of the convex solves that still returns
    /// the maps (with [`crate::PairReport::converged`] `= false`, which
    /// callers report as a warning) when `tol` is missed; above it the solve
    /// is [`crate::CoupledError::NotConverged`]. Default `1e-6`: a residual
    /// of 1e-6 moves the map by far less than the descriptor noise (the
    /// paper's weights without the diagonality term end around 4e-7 after
    /// the CG cap on real FAUST pairs, an ill-conditioned system, not a
    /// broken one).
    pub accept_tol: f64,
    /// Iteration cap of the preconditioned CG (Adjoint). Default 20000.
    pub max_iter: usize,
    /// ERGB16: include the diagonality (commutativity, `α`) term.
    /// Default `true`.
    pub ergb16_diagonality: bool,
    /// ERGB16: solver on O(k) × O(k). Default
    /// [`Ergb16Solver::TrustRegion`].
    pub ergb16_solver: Ergb16Solver,
    /// ERGB16: iteration cap, always a bound (at the cap the best iterate is
    /// returned with `converged = false`): sweeps of
    /// [`Ergb16Solver::Majorization`]; for the Riemannian solvers their
    /// iterations plus their MM warm-up/check sweeps (each trust-region
    /// iteration runs at most `k(k−1)` Hessian products). Default 20 000
    /// (was 2000 MM sweeps; the trust region needs 30–48 on the FAUST_r
    /// pairs of `docs/ERGB16.md`).
    pub ergb16_max_iter: usize,
    /// ERGB16 stationarity tolerance: stop, with `converged = true`, once the
    /// relative Riemannian gradient
    /// `‖(skew(C_{X,Y}ᵀ∇_{X,Y}E), skew(C_{Y,X}ᵀ∇_{Y,X}E))‖ / ‖(∇_{X,Y}E, ∇_{Y,X}E)‖` is at most
    /// this. Default `1e-8`: on the FAUST_r pairs of `docs/ERGB16.md` (with
    /// diagonality) the map at 1e-8 is within 5e-5 (relative Frobenius) of
    /// the one at 1e-10 with the same nearest-neighbour pointwise map, while
    /// at 1e-6 it still differs by up to 2e-2 and on up to 2.6% of the
    /// vertices; the trust region reaches 1e-8 in ~1 s per pair, and stalls
    /// at the rounding level around 1e-10.
    pub ergb16_grad_tol: f64,
    /// ERGB16 [`Ergb16Solver::Majorization`] only: also stop when the
    /// relative energy decrease of one sweep is below this. Default `1e-9`.
    pub ergb16_tol: f64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            method: Method::Adjoint,
            weights: Weights {
                alpha: 1e-3,
                beta: 0.1,
                gamma: 10.0,
                mu: 1.0,
            },
            weighting: Weighting::DescriptorScaled,
            tol: 1e-10,
            accept_tol: 1e-6,
            max_iter: 20_000,
            ergb16_diagonality: true,
            ergb16_solver: Ergb16Solver::TrustRegion,
            ergb16_max_iter: 20_000,
            ergb16_grad_tol: 1e-8,
            ergb16_tol: 1e-9,
        }
    }
}

impl Params {
    /// Scale-free defaults with another method.
    pub fn with_method(method: Method) -> Self {
        Self {
            method,
            ..Self::default()
        }
    }

    /// Paper parity: `(α, β, γ) = (0.01, 5000, 1.13)` used literally
    /// ([`Weighting::Raw`]) on unnormalised descriptors and eigenvalues.
    pub fn paper() -> Self {
        Self {
            weights: Weights {
                alpha: 0.01,
                beta: 5000.0,
                gamma: 1.13,
                mu: 1.0,
            },
            weighting: Weighting::Raw,
            ..Self::default()
        }
    }

    /// Parity with the values reported for the authors' code:
    /// `β = 500`, `γ = 4.54e-7`, `α = 0.01`, raw. The authors' code's own
    /// normalisation of descriptors/eigenvalues is not available to us (no
    /// public code in our corpora), so these are applied literally; see the
    /// crate docs.
    pub fn authors_code() -> Self {
        Self {
            weights: Weights {
                alpha: 0.01,
                beta: 500.0,
                gamma: 4.54e-7,
                mu: 1.0,
            },
            weighting: Weighting::Raw,
            ..Self::default()
        }
    }

    /// The weights and eigenvalues actually used on `data`.
    ///
    /// # Errors
    /// [`CoupledError::InvalidWeight`] for negative or non-finite weights.
    pub fn effective(&self, data: &PairData<'_>) -> Result<Effective, CoupledError> {
        let w = self.weights;
        for (name, value) in [
            ("alpha", w.alpha),
            ("beta", w.beta),
            ("gamma", w.gamma),
            ("mu", w.mu),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CoupledError::InvalidWeight { name, value });
            }
        }
        match self.weighting {
            Weighting::Raw => Ok(Effective {
                weights: w,
                lambda_x: data.lambda_x.to_vec(),
                lambda_y: data.lambda_y.to_vec(),
            }),
            Weighting::DescriptorScaled => {
                let s = data.descriptor_scale();
                let norm = |l: &[f64]| {
                    let top = l.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let top = if top > 0.0 { top } else { 1.0 };
                    l.iter().map(|x| x / top).collect::<Vec<_>>()
                };
                Ok(Effective {
                    weights: Weights {
                        alpha: w.alpha * s,
                        beta: w.beta * s,
                        gamma: w.gamma * s,
                        mu: w.mu * s,
                    },
                    lambda_x: norm(data.lambda_x),
                    lambda_y: norm(data.lambda_y),
                })
            }
        }
    }
}

/// Weights and eigenvalues after normalisation (what the solvers see).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Effective {
    /// Weights multiplying the raw-descriptor energy terms.
    pub weights: Weights,
    /// Diagonal of `Δ_X` as used (`k_X`).
    pub lambda_x: Vec<f64>,
    /// Diagonal of `Δ_Y` as used (`k_Y`).
    pub lambda_y: Vec<f64>,
}
