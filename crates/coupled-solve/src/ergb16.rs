//! Baseline: Coupled Functional Maps \[ERGB16\] (Eynard, Rodolà, Glashoff,
//! Bronstein, 3DV 2016), implemented from the description in Huang &
//! Ovsjanikov §5 (no public code exists). See `docs/ERGB16.md`.
//!
//! # Problem (square `k × k` maps)
//! The formulas of this module write the shapes as 1 = X and 2 = Y (the
//! workspace's grammar): `C₁₂ = C_{X,Y}`, `C₂₁ = C_{Y,X}`, `Δ₁ = Δ_X`.
//! ```text
//! min  ‖C₁₂F − G‖² + ‖C₂₁G − F‖²
//!    + α (‖Δ₂C₁₂ − C₁₂Δ₁‖² + ‖Δ₁C₂₁ − C₂₁Δ₂‖²)      (diagonality, optional)
//!    + μ ‖C₁₂C₂₁ − I‖²
//! s.t. C₁₂ᵀC₁₂ = I,  C₂₁ᵀC₂₁ = I
//! ```
//! Non-convex (orthogonality constraints and the bilinear coupling); only a
//! critical point is guaranteed.
//!
//! # Stationarity
//! With `∇₁₂E`, `∇₂₁E` the Euclidean gradients, the Riemannian gradient on
//! O(k) × O(k) is `(C₁₂ skew(C₁₂ᵀ∇₁₂E), C₂₁ skew(C₂₁ᵀ∇₂₁E))`. Every solver
//! reports the relative Riemannian gradient
//! `‖(skew(C₁₂ᵀ∇₁₂E), skew(C₂₁ᵀ∇₂₁E))‖ / ‖(∇₁₂E, ∇₂₁E)‖` (0 at a critical
//! point) and sets [`Ergb16Output::converged`] iff it is
//! `≤ Params::ergb16_grad_tol`. Tangent vectors are written `(C₁₂Ω₁₂,
//! C₂₁Ω₂₁)` with skew `Ω` (Frobenius metric), the gradient is
//! `(skew(C₁₂ᵀ∇₁₂E), skew(C₂₁ᵀ∇₂₁E))` in these coordinates, and steps use
//! the Cayley retraction `C ↦ C (I − Ω/2)⁻¹(I + Ω/2)`, which is orthogonal
//! for every skew `Ω` and equals `C exp(Ω)` to second order.
//!
//! # Solver [`Ergb16Solver::TrustRegion`] (default)
//! Riemannian trust-region Newton method (Absil, Baker & Gallivan, Found.
//! Comput. Math. 2007) on O(k) × O(k). The Riemannian Hessian in skew
//! coordinates is `skew(Cᵀ∇²E[CΩ]) − ½(SΩ + ΩS)` per factor,
//! `S = sym(Cᵀ∇E)`, with the exact Euclidean Hessian of `E` (including the
//! cross terms between `C₁₂` and `C₂₁`). Each outer iteration solves the
//! trust-region subproblem by truncated CG (Steihaug–Toint): residual
//! `≤ ‖grad‖·min(0.1, relative gradient)`, negative curvature or the
//! boundary `‖Ω‖ ≤ Δ` (Frobenius, i.e. radians), at most `k(k−1)` inner
//! iterations. The ratio `ρ` of actual to predicted decrease (regularised by
//! `1e3·ε·max(|E|, 1)` against rounding) shrinks `Δ` by 4 below ¼ and
//! doubles it on the boundary above ¾, up to `Δ̄ = π√(2k)`, from `Δ̄/8`;
//! steps are accepted if `ρ > 0.1` and the energy does not increase, and the
//! solver stops as stalled once `Δ < 1e-12 Δ̄`.
//!
//! The Hessian is ill-conditioned (FAUST_r 002 → 007, k = 60, at the
//! solution: eigenvalues from 5e-8 to 19, about 1300 of the 3540 below 1e-2,
//! set only by the small `α` term); unpreconditioned CG needed 14 000 –
//! 27 000 Hessian products per solve to reach 1e-6, and (block-)Jacobi
//! preconditioners in the standard basis made it worse. The preconditioner is block-diagonal in a basis that diagonalises the
//! data and coupling terms: factor 2 in the eigenbasis `V` of
//! `½(C₂₁ᵀ sym(C₁₂ᵀGFᵀ) C₂₁ + sym(C₂₁ᵀFGᵀ))` (both data terms act as
//! `Ω ↦ PΩ + ΩP`, `P ≈ GGᵀ`), factor 1 in the frame `W = C₂₁V`; the coupling
//! is flat along `(Ω₁₂, Ω₂₁) = (C₂₁ΩC₂₁ᵀ, −Ω)`, so the basis pair
//! `(W E_{ij} Wᵀ, V E_{ij} Vᵀ)`, `E_{ij} = (e_ie_jᵀ − e_je_iᵀ)/√2`, carries
//! the exact 2 × 2 block of the Hessian for each `i < j` (data, `α` term
//! with its cross term, coupling with its `R = C₁₂C₂₁ − I` term and the
//! `S` terms; only the couplings between different `(i, j)` are dropped).
//! Each block is inverted with its eigenvalues' magnitudes floored at 1e-12
//! of the largest. Cost per Hessian product: ~24 `k × k` GEMMs; per outer
//! iteration additionally one `k × k` symmetric eigendecomposition and
//! ~`2k + 25` GEMMs for the preconditioner.
//!
//! # Solver [`Ergb16Solver::CayleyBb`]: Wen–Yin feasible method
//! Wen & Yin, *A feasible method for optimization with orthogonality
//! constraints*, Math. Program. 142 (2013): steps `C(τ) = C R(−τW)`,
//! `W = Cᵀ∇E − ∇EᵀC = 2 skew(Cᵀ∇E)` per factor (one `τ` for both factors),
//! i.e. Wen–Yin's `Y(τ) = (I + τ/2 A)⁻¹(I − τ/2 A)C`, `A = ∇Cᵀ − C∇ᵀ =
//! CWCᵀ`, in the right-multiplied form, with `dE/dτ(0) = −½‖W‖²`.
//! Barzilai–Borwein step sizes alternate `⟨S,S⟩/|⟨S,Y⟩|` and
//! `|⟨S,Y⟩|/⟨Y,Y⟩` (`S` the step, `Y` the change of `CW`), accepted by the
//! Zhang–Hager non-monotone Armijo test `E(τ) ≤ c − 1e-4·τ·½‖W‖²`
//! (`c ← (γqc + E)/(γq + 1)`, `q ← γq + 1`, `γ = 0.85`), backtracking
//! `τ ← τ/5` up to 30 times (then stalled), first `τ = 1/‖(∇₁₂E, ∇₂₁E)‖`.
//! The best iterate is returned unless the last one meets the tolerance
//! without exceeding the starting energy. It is first order and slow on the
//! FAUST problems (`docs/ERGB16.md`); kept for comparison.
//!
//! # Safeguards of both Riemannian solvers
//! The Cayley retraction stays in the connected component (signs of
//! `det C₁₂`, `det C₂₁`) of its start, and from the polar-factor start some
//! FAUST_r pairs are in the wrong one (energy 1.3–1.4 instead of
//! 0.015–0.08, where the trust region then crawls along negative curvature
//! for 20 000 iterations). The Procrustes steps of MM can change
//! components, so the Riemannian solvers start after 10 MM sweeps, and a
//! converged point (for the trust region also every 100 iterations) is
//! checked by one more MM sweep: if that sweep changes the sign of
//! `det C₁₂` or `det C₂₁` and lowers the energy, the solver restarts from
//! the MM point, else the converged point is returned (or the solver
//! continues). (An energy-decrease test instead would restart on MM's own
//! slow progress: at a loose tolerance such as 1e-4 it ran the
//! 20 000-iteration cap in MM sweeps.)
//! Orthogonality is checked at every retraction and restored by the polar
//! factor if `‖CᵀC − I‖ > 1e-12`. The energy never ends above the one at
//! the initialisation.
//!
//! # Solver [`Ergb16Solver::Majorization`]: alternating Procrustes with MM
//! On the orthogonal group `‖CF‖`, `‖C‖`, `‖CC₂₁‖` are constant, so with the
//! other map fixed the descriptor and coupling terms are linear in `C`. The
//! diagonality term `Σ D_{ij}C_{ij}²` is majorised at the current iterate
//! `C₀` by its tangent plus `D_max‖C − C₀‖²` (also linear on O(k)). Each
//! half-step therefore maximises `⟨C, M⟩` over O(k):
//! `C = UVᵀ` for `M = UΣVᵀ` (Procrustes), with
//! `M₁₂ = GFᵀ + μC₂₁ᵀ + α(D_max − D)∘C₁₂`, and symmetrically for `C₂₁`.
//! Every half-step does not increase the energy (MM), so the energy
//! converges monotonically; it stops when the relative Riemannian gradient
//! is `≤ ergb16_grad_tol`, when one sweep lowers the energy by less than
//! `ergb16_tol` (relative) or after `ergb16_max_iter` sweeps. Cost: two
//! `k × k` SVDs per sweep. Its steps are small where `α D_max` dominates
//! and it stops at the 2000-sweep cap far from stationarity on FAUST.
//!
//! # Initialisation (all solvers)
//! Orthogonal polar factors of the standard (uncoupled) solutions.

use crate::params::{Effective, Ergb16Solver, Params};
use crate::pipeline::solve_one_direction;
use crate::problem::{commutator_weights, PairData};
use crate::CoupledError;
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, MatRef, Par};

/// Result of [`solve_ergb16`].
#[derive(Clone, Debug)]
pub struct Ergb16Output {
    /// `C_{X,Y}` (`C₁₂` of the module docs; `k × k`, orthogonal).
    pub c_xy: Mat<f64>,
    /// `C_{Y,X}` (`C₂₁`; `k × k`, orthogonal).
    pub c_yx: Mat<f64>,
    /// Iterations of the solver used: MM sweeps for
    /// [`Ergb16Solver::Majorization`]; for the Riemannian solvers the MM
    /// warm-up and check sweeps plus their own iterations (accepted steps of
    /// [`Ergb16Solver::CayleyBb`], outer iterations of
    /// [`Ergb16Solver::TrustRegion`]).
    pub iterations: usize,
    /// Hessian-vector products (truncated-CG iterations) of
    /// [`Ergb16Solver::TrustRegion`], 0 for the other solvers; each costs
    /// about as much as one iteration of the others.
    pub hessian_products: usize,
    /// Final objective (never above the objective at the initialisation).
    pub energy: f64,
    /// `(‖skew(C₁₂ᵀ∇₁₂)‖² + ‖skew(C₂₁ᵀ∇₂₁)‖²)^½ / (‖∇₁₂‖² + ‖∇₂₁‖²)^½`:
    /// relative Riemannian gradient on O(k) × O(k) (0 at a critical point).
    pub relative_gradient: f64,
    /// `relative_gradient ≤ Params::ergb16_grad_tol`. `false` means the solver
    /// stopped at `ergb16_max_iter`, at MM's energy-decrease test or (Cayley)
    /// at the rounding level before reaching the tolerance; the maps are still
    /// the best found and usable, but not a certified critical point.
    pub converged: bool,
}

/// Orthogonal polar factor `U Vᵀ` of `m = U Σ Vᵀ` (the Procrustes solution
/// `argmax_{C ∈ O(k)} ⟨C, m⟩`). faer's SVD can report non-convergence on
/// some well-scaled matrices near the end of a long MM run (seen on FAUST
/// 017 → 001 without diagonality after ~3000 sweeps); then the scaled Newton
/// iteration `X ← ½(γX + (γX)⁻ᵀ)` (Higham 1986) gives the same factor for a
/// nonsingular `m`, and its orthogonality is checked (`‖XᵀX − I‖ ≤ 1e-10`).
fn procrustes(m: MatRef<'_, f64>) -> Result<Mat<f64>, CoupledError> {
    if let Ok(svd) = m.svd() {
        return Ok(svd.U() * svd.V().transpose());
    }
    polar_newton(m).ok_or(CoupledError::Svd)
}

fn polar_newton(m: MatRef<'_, f64>) -> Option<Mat<f64>> {
    use faer::linalg::solvers::DenseSolveCore;
    let k = m.nrows();
    if k != m.ncols() || !m.is_all_finite() {
        return None;
    }
    let mut x = m.to_owned();
    for _ in 0..100 {
        let inv = x.partial_piv_lu().inverse();
        if !inv.is_all_finite() {
            return None;
        }
        let (nx, ni) = (x.norm_l2(), inv.norm_l2());
        let g = if nx > 0.0 && ni > 0.0 {
            (ni / nx).sqrt()
        } else {
            1.0
        };
        let next = faer::Scale(0.5 * g) * &x + faer::Scale(0.5 / g) * inv.transpose();
        let delta = (&next - &x).norm_l2() / next.norm_l2().max(f64::MIN_POSITIVE);
        x = next;
        if delta < 1e-15 {
            break;
        }
    }
    let err = (x.transpose() * &x - Mat::<f64>::identity(k, k)).norm_l2();
    (err <= 1e-10).then_some(x)
}

/// Minimum-norm least squares `C = G F⁺` of `C F = G` (`F`: k₁ × q,
/// `G`: k₂ × q), computed as `G Fᵀ (F Fᵀ + εI)⁻¹` with `ε = 1e-12·tr(F Fᵀ)/k₁`.
/// Cost O(k₁²q + k₁³).
fn min_norm_solution(f: MatRef<'_, f64>, g: MatRef<'_, f64>) -> Result<Mat<f64>, CoupledError> {
    let k1 = f.nrows();
    let mut s = f * f.transpose();
    let tr: f64 = (0..k1).map(|i| s[(i, i)]).sum();
    let eps = 1e-12 * tr.max(f64::MIN_POSITIVE) / k1.max(1) as f64;
    for i in 0..k1 {
        s[(i, i)] += eps;
    }
    let llt = s
        .llt(faer::Side::Lower)
        .map_err(|_| CoupledError::Singular {
            what: "F Fᵀ + εI (ERGB16 initialisation)",
        })?;
    // C = G Fᵀ S⁻¹  ⇔  Cᵀ = S⁻¹ F Gᵀ (S symmetric)
    Ok(llt.solve(f * g.transpose()).transpose().to_owned())
}

/// ERGB16 energy at `(C₁₂, C₂₁)` with diagonality weight `alpha`.
pub fn ergb16_energy(
    data: &PairData<'_>,
    eff: &Effective,
    alpha: f64,
    c_xy: MatRef<'_, f64>,
    c_yx: MatRef<'_, f64>,
) -> f64 {
    let d = commutator_weights(&eff.lambda_x, &eff.lambda_y);
    energy_with(data, &d, alpha, eff.weights.mu, c_xy, c_yx)
}

/// `a b` without threading (`k × k` products are far too small for it: on
/// two cores a 60 × 60 product takes 14 µs sequentially, 45 µs with rayon).
fn mul(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut c = Mat::zeros(a.nrows(), b.ncols());
    matmul(c.as_mut(), Accum::Replace, a, b, 1.0, Par::Seq);
    c
}

/// [`ergb16_energy`] with the commutator weights `d = D₁₂` (`k₂ × k₁`)
/// precomputed.
fn energy_with(
    data: &PairData<'_>,
    d: &Mat<f64>,
    alpha: f64,
    mu: f64,
    c_xy: MatRef<'_, f64>,
    c_yx: MatRef<'_, f64>,
) -> f64 {
    let k = c_xy.nrows();
    let mut diag = 0.0;
    for i in 0..k {
        for j in 0..k {
            diag += d[(i, j)] * (c_xy[(i, j)].powi(2) + c_yx[(j, i)].powi(2));
        }
    }
    let inv = mul(c_xy, c_yx) - Mat::<f64>::identity(k, k);
    (mul(c_xy, data.f) - data.g).norm_l2().powi(2)
        + (mul(c_yx, data.g) - data.f).norm_l2().powi(2)
        + alpha * diag
        + mu * inv.norm_l2().powi(2)
}

/// The fixed data of one ERGB16 problem.
struct Problem<'a> {
    data: PairData<'a>,
    k: usize,
    alpha: f64,
    mu: f64,
    /// `D₁₂` (`k × k`), weights of `C₁₂`'s diagonality term.
    d12: Mat<f64>,
    /// `D₂₁ = D₁₂ᵀ`, weights of `C₂₁`'s.
    d21: Mat<f64>,
    /// `F Fᵀ`, `G Gᵀ` (for Hessian products).
    ff: Mat<f64>,
    gg: Mat<f64>,
}

/// An iterate with its energy and gradients.
struct Point {
    c_xy: Mat<f64>,
    c_yx: Mat<f64>,
    energy: f64,
    /// Euclidean gradients.
    g12: Mat<f64>,
    g21: Mat<f64>,
    /// `W = Cᵀ∇E − ∇EᵀC = 2 skew(Cᵀ∇E)` per factor.
    w12: Mat<f64>,
    w21: Mat<f64>,
    /// `‖W₁₂‖² + ‖W₂₁‖²`.
    w_norm2: f64,
    /// `‖(∇₁₂E, ∇₂₁E)‖`.
    grad_norm: f64,
    relative_gradient: f64,
}

fn skew(a: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] - a[(j, i)]))
}

fn sym(a: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

impl<'a> Problem<'a> {
    fn new(data: PairData<'a>, alpha: f64, mu: f64, l1: &[f64], l2: &[f64]) -> Self {
        let (f, g) = (data.f, data.g);
        Self {
            data,
            k: data.k_x(),
            alpha,
            mu,
            d12: commutator_weights(l1, l2), // k2 × k1
            d21: commutator_weights(l2, l1), // k1 × k2
            ff: mul(f, f.transpose()),
            gg: mul(g, g.transpose()),
        }
    }

    fn energy(&self, c_xy: MatRef<'_, f64>, c_yx: MatRef<'_, f64>) -> f64 {
        energy_with(&self.data, &self.d12, self.alpha, self.mu, c_xy, c_yx)
    }

    /// Euclidean gradients `(∇₁₂E, ∇₂₁E)`:
    /// `∇₁₂E = 2(C₁₂F − G)Fᵀ + 2α D₁₂∘C₁₂ + 2μ (C₁₂C₂₁ − I)C₂₁ᵀ`,
    /// `∇₂₁E = 2(C₂₁G − F)Gᵀ + 2α D₂₁∘C₂₁ + 2μ C₁₂ᵀ(C₁₂C₂₁ − I)`.
    fn gradient(&self, c_xy: &Mat<f64>, c_yx: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let (k, alpha, mu) = (self.k, self.alpha, self.mu);
        let (f, g) = (self.data.f, self.data.g);
        let r = mul(c_xy.as_ref(), c_yx.as_ref()) - Mat::<f64>::identity(k, k);
        let g12 = faer::Scale(2.0) * mul((mul(c_xy.as_ref(), f) - g).as_ref(), f.transpose())
            + Mat::from_fn(k, k, |i, j| 2.0 * alpha * self.d12[(i, j)] * c_xy[(i, j)])
            + faer::Scale(2.0 * mu) * mul(r.as_ref(), c_yx.transpose());
        let g21 = faer::Scale(2.0) * mul((mul(c_yx.as_ref(), g) - f).as_ref(), g.transpose())
            + Mat::from_fn(k, k, |i, j| 2.0 * alpha * self.d21[(i, j)] * c_yx[(i, j)])
            + faer::Scale(2.0 * mu) * mul(c_xy.transpose(), r.as_ref());
        (g12, g21)
    }

    /// The iterate `(c_xy, c_yx)` with energy `energy` (already computed).
    fn point_with(&self, c_xy: Mat<f64>, c_yx: Mat<f64>, energy: f64) -> Point {
        let (g12, g21) = self.gradient(&c_xy, &c_yx);
        let w = |c: &Mat<f64>, g: &Mat<f64>| {
            let a = mul(c.transpose(), g.as_ref());
            let at = a.transpose().to_owned();
            a - at
        };
        let (w12, w21) = (w(&c_xy, &g12), w(&c_yx, &g21));
        let w_norm2 = w12.norm_l2().powi(2) + w21.norm_l2().powi(2);
        let grad_norm = (g12.norm_l2().powi(2) + g21.norm_l2().powi(2)).sqrt();
        // ‖skew(Cᵀ∇)‖ = ½‖W‖
        let relative_gradient = if grad_norm > 0.0 {
            0.5 * w_norm2.sqrt() / grad_norm
        } else {
            0.0
        };
        Point {
            c_xy,
            c_yx,
            energy,
            g12,
            g21,
            w12,
            w21,
            w_norm2,
            grad_norm,
            relative_gradient,
        }
    }

    fn point(&self, c_xy: Mat<f64>, c_yx: Mat<f64>) -> Point {
        let e = self.energy(c_xy.as_ref(), c_yx.as_ref());
        self.point_with(c_xy, c_yx, e)
    }

    /// `(C₁₂ R(Ω₁₂), C₂₁ R(Ω₂₁))` with the Cayley retraction `R`, its
    /// orthogonality restored by the polar factor if it drifted above
    /// `1e-12`, and its energy.
    fn retract(&self, x: &Point, omega: &Skew2) -> Result<(Mat<f64>, Mat<f64>, f64), CoupledError> {
        let mut y12 = mul(x.c_xy.as_ref(), cayley(&omega.a).as_ref());
        let mut y21 = mul(x.c_yx.as_ref(), cayley(&omega.b).as_ref());
        if orthogonality_error(&y12).max(orthogonality_error(&y21)) > 1e-12 {
            y12 = procrustes(y12.as_ref())?;
            y21 = procrustes(y21.as_ref())?;
        }
        let e = self.energy(y12.as_ref(), y21.as_ref());
        Ok((y12, y21, e))
    }
}

/// A tangent vector `(C₁₂Ω₁₂, C₂₁Ω₂₁)` of O(k) × O(k) in its skew
/// coordinates `(Ω₁₂, Ω₂₁)` (the Frobenius metric on them is the embedded
/// one, `C` being orthogonal).
#[derive(Clone)]
struct Skew2 {
    a: Mat<f64>,
    b: Mat<f64>,
}

impl Skew2 {
    fn zeros(k: usize) -> Self {
        Self {
            a: Mat::zeros(k, k),
            b: Mat::zeros(k, k),
        }
    }
    fn dot(&self, o: &Self) -> f64 {
        inner(&self.a, &o.a) + inner(&self.b, &o.b)
    }
    fn norm2(&self) -> f64 {
        self.dot(self)
    }
    /// `self += s·o`.
    fn axpy(&mut self, s: f64, o: &Self) {
        self.a += faer::Scale(s) * &o.a;
        self.b += faer::Scale(s) * &o.b;
    }
    fn scaled(&self, s: f64) -> Self {
        Self {
            a: faer::Scale(s) * &self.a,
            b: faer::Scale(s) * &self.b,
        }
    }
}

/// The Riemannian Hessian of the energy at one point, in skew coordinates:
/// for `Δ = (C₁₂Ω₁₂, C₂₁Ω₂₁)`,
/// `Hess[Ω] = skew(Cᵀ ∇²E[Δ]) − ½(SΩ + ΩS)` per factor, `S = sym(Cᵀ∇E)`
/// (the second-order expansion of `E(C exp Ω)`; the Cayley retraction
/// agrees with `exp` to second order). The Euclidean Hessian is
/// `∇²₁₂E[Δ] = 2Δ₁₂FFᵀ + 2αD₁₂∘Δ₁₂ + 2μ(dR C₂₁ᵀ + RΔ₂₁ᵀ)`,
/// `∇²₂₁E[Δ] = 2Δ₂₁GGᵀ + 2αD₂₁∘Δ₂₁ + 2μ(Δ₁₂ᵀR + C₁₂ᵀdR)`,
/// `R = C₁₂C₂₁ − I`, `dR = Δ₁₂C₂₁ + C₁₂Δ₂₁`.
struct Hessian<'p> {
    pb: &'p Problem<'p>,
    c_xy: &'p Mat<f64>,
    c_yx: &'p Mat<f64>,
    s12: Mat<f64>,
    s21: Mat<f64>,
    r: Mat<f64>,
    /// Preconditioner basis: `V` for `Ω₂₁`, `W = C₂₁V` for `Ω₁₂`.
    v: Mat<f64>,
    w: Mat<f64>,
    /// Preconditioner: per `i < j` the inverse `[m11 m12; m12 m22]` of the
    /// floored 2 × 2 block of the Hessian on the basis pair
    /// `(W E_{ij} Wᵀ, V E_{ij} Vᵀ)` (module docs).
    m11: Mat<f64>,
    m12: Mat<f64>,
    m22: Mat<f64>,
}

impl<'p> Hessian<'p> {
    fn new(pb: &'p Problem<'p>, x: &'p Point) -> Self {
        let k = pb.k;
        let (c_xy, c_yx) = (x.c_xy.as_ref(), x.c_yx.as_ref());
        let s12 = sym(&mul(c_xy.transpose(), x.g12.as_ref()));
        let s21 = sym(&mul(c_yx.transpose(), x.g21.as_ref()));
        let r = mul(c_xy, c_yx) - Mat::<f64>::identity(k, k);
        // Preconditioner basis (module docs): factor 2 in the eigenbasis V of
        // the data terms' P (≈ GGᵀ), factor 1 in the frame W = C₂₁V, so that
        // the basis pair (W E_{ij} Wᵀ, V E_{ij} Vᵀ) has the same `dR` and the
        // coupling is one exact 2 × 2 block per (i, j).
        let sq = |m: MatRef<'_, f64>| Mat::from_fn(k, k, |i, j| m[(i, j)] * m[(i, j)]);
        let (alpha, mu) = (pb.alpha, pb.mu);
        let gf = mul(pb.data.g, pb.data.f.transpose());
        let p1 = mul(
            mul(
                c_yx.transpose(),
                sym(&mul(c_xy.transpose(), gf.as_ref())).as_ref(),
            )
            .as_ref(),
            c_yx,
        );
        let p2 = sym(&mul(c_yx.transpose(), gf.transpose()));
        let avg = faer::Scale(0.5) * (&p1 + &p2);
        let v = match spectral_basis::sym_eig(avg.as_ref(), faer::Par::Seq) {
            Some((_, u)) if u.is_all_finite() => u,
            _ => Mat::identity(k, k),
        };
        let w = mul(c_yx, v.as_ref());
        let ut = mul(c_xy, w.as_ref()); // C₁₂W
        let congr =
            |b: &Mat<f64>, m: MatRef<'_, f64>| mul(mul(b.transpose(), m).as_ref(), b.as_ref());
        let a1 = congr(&w, pb.ff.as_ref());
        let a2 = congr(&v, pb.gg.as_ref());
        let st1 = congr(&w, s12.as_ref());
        let st2 = congr(&v, s21.as_ref());
        // α term: 2α⟨M, D∘M⟩ for M = (u_i b_jᵀ − u_j b_iᵀ)/√2 is
        // α(T_ij + T_ji − 2X_ij), T = (U∘U)ᵀD(B∘B),
        // X_ij = Σ_r u_ri u_rj Σ_s D_rs b_si b_sj.
        let alpha_diag = |u: &Mat<f64>, b: &Mat<f64>, d: &Mat<f64>| {
            let t = mul(
                mul(sq(u.as_ref()).transpose(), d.as_ref()).as_ref(),
                sq(b.as_ref()).as_ref(),
            );
            let mut out = Mat::<f64>::zeros(k, k);
            if alpha > 0.0 {
                for i in 0..k {
                    let bi = Mat::from_fn(k, k, |s, j| b[(s, i)] * b[(s, j)]);
                    let z = mul(d.as_ref(), bi.as_ref());
                    for j in i + 1..k {
                        let mut x = 0.0;
                        for r in 0..k {
                            x += u[(r, i)] * u[(r, j)] * z[(r, j)];
                        }
                        let val = alpha * (t[(i, j)] + t[(j, i)] - 2.0 * x);
                        out[(i, j)] = val;
                        out[(j, i)] = val;
                    }
                }
            }
            out
        };
        let al1 = alpha_diag(&ut, &w, &pb.d12);
        let al2 = alpha_diag(&w, &v, &pb.d21);
        // cross term 2μ(⟨dR, dR'⟩ + ⟨R, Δ₁₂Δ₂₁⟩) = 2μ(1 − ½(Y_ii + Y_jj)),
        // Y = (C₁₂W)ᵀ R V
        let y = mul(mul(ut.transpose(), r.as_ref()).as_ref(), v.as_ref());
        let mut blocks = Vec::with_capacity(k * k.saturating_sub(1) / 2);
        let mut top = f64::MIN_POSITIVE;
        for j in 0..k {
            for i in 0..j {
                let a = a1[(i, i)] + a1[(j, j)] + al1[(i, j)] + 2.0 * mu
                    - 0.5 * (st1[(i, i)] + st1[(j, j)]);
                let c = a2[(i, i)] + a2[(j, j)] + al2[(i, j)] + 2.0 * mu
                    - 0.5 * (st2[(i, i)] + st2[(j, j)]);
                let off = 2.0 * mu * (1.0 - 0.5 * (y[(i, i)] + y[(j, j)]));
                let mid = 0.5 * (a + c);
                let rad = (0.25 * (a - c) * (a - c) + off * off).sqrt();
                let (lp, lm) = (mid + rad, mid - rad);
                // unit eigenvector of lp
                let (mut v1, mut v2) = if a >= c { (lp - c, off) } else { (off, lp - a) };
                if v1.abs() + v2.abs() <= 1e-300 {
                    (v1, v2) = (1.0, 0.0);
                }
                let nv = (v1 * v1 + v2 * v2).sqrt();
                (v1, v2) = (v1 / nv, v2 / nv);
                top = top.max(lp.abs()).max(lm.abs());
                blocks.push((i, j, lp, lm, v1, v2));
            }
        }
        let floor = 1e-12 * top;
        let (mut m11, mut m12, mut m22) = (Mat::zeros(k, k), Mat::zeros(k, k), Mat::zeros(k, k));
        for (i, j, lp, lm, v1, v2) in blocks {
            let (ip, im) = (1.0 / lp.abs().max(floor), 1.0 / lm.abs().max(floor));
            // inverse = ip v vᵀ + im w wᵀ, w = (−v2, v1)
            let (a, b, c) = (
                ip * v1 * v1 + im * v2 * v2,
                (ip - im) * v1 * v2,
                ip * v2 * v2 + im * v1 * v1,
            );
            for (u, w) in [(i, j), (j, i)] {
                m11[(u, w)] = a;
                m12[(u, w)] = b;
                m22[(u, w)] = c;
            }
        }
        Self {
            pb,
            c_xy: &x.c_xy,
            c_yx: &x.c_yx,
            s12,
            s21,
            r,
            v,
            w,
            m11,
            m12,
            m22,
        }
    }

    fn apply(&self, om: &Skew2) -> Skew2 {
        let (pb, k) = (self.pb, self.pb.k);
        let (c_xy, c_yx) = (self.c_xy.as_ref(), self.c_yx.as_ref());
        let d12 = mul(c_xy, om.a.as_ref());
        let d21 = mul(c_yx, om.b.as_ref());
        let dr = mul(d12.as_ref(), c_yx) + mul(c_xy, d21.as_ref());
        let h12 = faer::Scale(2.0) * mul(d12.as_ref(), pb.ff.as_ref())
            + Mat::from_fn(k, k, |i, j| 2.0 * pb.alpha * pb.d12[(i, j)] * d12[(i, j)])
            + faer::Scale(2.0 * pb.mu)
                * (mul(dr.as_ref(), c_yx.transpose()) + mul(self.r.as_ref(), d21.transpose()));
        let h21 = faer::Scale(2.0) * mul(d21.as_ref(), pb.gg.as_ref())
            + Mat::from_fn(k, k, |i, j| 2.0 * pb.alpha * pb.d21[(i, j)] * d21[(i, j)])
            + faer::Scale(2.0 * pb.mu)
                * (mul(d12.transpose(), self.r.as_ref()) + mul(c_xy.transpose(), dr.as_ref()));
        let part = |c: MatRef<'_, f64>, h: &Mat<f64>, s: &Mat<f64>, o: &Mat<f64>| {
            skew(&mul(c.transpose(), h.as_ref()))
                - faer::Scale(0.5) * (mul(s.as_ref(), o.as_ref()) + mul(o.as_ref(), s.as_ref()))
        };
        Skew2 {
            a: part(c_xy, &h12, &self.s12, &om.a),
            b: part(c_yx, &h21, &self.s21, &om.b),
        }
    }

    fn precondition(&self, r: &Skew2) -> Skew2 {
        let k = self.pb.k;
        let (v, w) = (self.v.as_ref(), self.w.as_ref());
        let ra = mul(mul(w.transpose(), r.a.as_ref()).as_ref(), w);
        let rb = mul(mul(v.transpose(), r.b.as_ref()).as_ref(), v);
        let za = Mat::from_fn(k, k, |i, j| {
            self.m11[(i, j)] * ra[(i, j)] + self.m12[(i, j)] * rb[(i, j)]
        });
        let zb = Mat::from_fn(k, k, |i, j| {
            self.m12[(i, j)] * ra[(i, j)] + self.m22[(i, j)] * rb[(i, j)]
        });
        Skew2 {
            a: mul(mul(w, za.as_ref()).as_ref(), w.transpose()),
            b: mul(mul(v, zb.as_ref()).as_ref(), v.transpose()),
        }
    }
}

/// Cayley retraction factor `R(Ω) = (I − Ω/2)⁻¹ (I + Ω/2)` of a skew `Ω`
/// (orthogonal; `I − Ω/2` has eigenvalues `1 − iω/2`, so it is nonsingular
/// with condition number `≤ (1 + (‖Ω‖₂/2)²)^½`; `R(Ω) = exp(Ω) + O(‖Ω‖³)`).
fn cayley(omega: &Mat<f64>) -> Mat<f64> {
    let k = omega.nrows();
    let eye = Mat::<f64>::identity(k, k);
    let a = &eye - faer::Scale(0.5) * omega;
    let b = &eye + faer::Scale(0.5) * omega;
    a.partial_piv_lu().solve(&b)
}

fn orthogonality_error(c: &Mat<f64>) -> f64 {
    let k = c.ncols();
    (mul(c.transpose(), c.as_ref()) - Mat::<f64>::identity(k, k)).norm_l2()
}

fn inner(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * b[(i, j)];
        }
    }
    s
}

/// Runs the ERGB16 baseline (module docs) with `params.ergb16_*` settings:
/// the solver `params.ergb16_solver`, at most `params.ergb16_max_iter`
/// iterations, stopping at relative Riemannian gradient
/// `params.ergb16_grad_tol` (and, for MM, at relative energy decrease
/// `params.ergb16_tol`). The diagonality term uses `eff.weights.alpha` if
/// `params.ergb16_diagonality`, else 0. Missing the gradient tolerance is
/// not an error: the result has `converged = false`.
///
/// # Errors
/// [`CoupledError::NotSquare`] unless `k₁ = k₂`; [`CoupledError::Svd`].
///
/// # Performance
/// O(k³) per iteration (module docs).
pub fn solve_ergb16(
    data: &PairData<'_>,
    eff: &Effective,
    params: &Params,
) -> Result<Ergb16Output, CoupledError> {
    let (k1, k2) = (data.k_x(), data.k_y());
    if k1 != k2 {
        return Err(CoupledError::NotSquare {
            method: "ERGB16",
            k1,
            k2,
        });
    }
    let k = k1;
    let alpha = if params.ergb16_diagonality {
        eff.weights.alpha
    } else {
        0.0
    };
    let (l1, l2) = (&eff.lambda_x, &eff.lambda_y);
    let pb = Problem::new(*data, alpha, eff.weights.mu, l1, l2);

    // Initialisation: the polar factor of the one-directional least squares
    // with the diagonality weight in use. Without diagonality (α = 0, the
    // paper's Figure 10) `F Fᵀ` is singular for fewer descriptors than basis
    // functions, so the minimum-norm solution `G F⁺` (ridge 1e-12·tr(F Fᵀ)/k)
    // is used; any non-finite or failed solve falls back to the identity.
    let init = |a: MatRef<'_, f64>,
                b: MatRef<'_, f64>,
                la: &[f64],
                lb: &[f64]|
     -> Result<Mat<f64>, CoupledError> {
        let c = if alpha > 0.0 {
            solve_one_direction(a, b, la, lb, alpha).map(|(c, _)| c)
        } else {
            min_norm_solution(a, b)
        };
        match c {
            Ok(c) if c.is_all_finite() => procrustes(c.as_ref()),
            _ => Ok(Mat::identity(k, k)),
        }
    };
    let c_xy = init(data.f, data.g, l1, l2)?;
    let c_yx = init(data.g, data.f, l2, l1)?;
    let start = pb.point(c_xy, c_yx);
    let (x, iterations, hessian_products) = match params.ergb16_solver {
        Ergb16Solver::Majorization => {
            let (x, it) = majorization(&pb, start, params)?;
            (x, it, 0)
        }
        Ergb16Solver::CayleyBb | Ergb16Solver::TrustRegion => {
            with_mm_safeguards(&pb, start, params)?
        }
    };
    Ok(Ergb16Output {
        converged: x.relative_gradient <= params.ergb16_grad_tol,
        c_xy: x.c_xy,
        c_yx: x.c_yx,
        iterations,
        hessian_products,
        energy: x.energy,
        relative_gradient: x.relative_gradient,
    })
}

/// The constant parts of the MM surrogates.
struct MmData {
    gf: Mat<f64>,
    fg: Mat<f64>,
    dmax: f64,
}

impl MmData {
    fn new(pb: &Problem<'_>) -> Self {
        let gf = mul(pb.data.g, pb.data.f.transpose());
        let fg = gf.transpose().to_owned();
        Self {
            gf,
            fg,
            dmax: pb.d12.norm_max(),
        }
    }
}

/// One alternating Procrustes–MM sweep from `x` (module docs).
fn mm_sweep(pb: &Problem<'_>, mm: &MmData, x: &Point) -> Result<Point, CoupledError> {
    let (k, alpha, mu) = (pb.k, pb.alpha, pb.mu);
    let (c_xy, c_yx) = (&x.c_xy, &x.c_yx);
    let m12 = &mm.gf
        + faer::Scale(mu) * c_yx.transpose()
        + Mat::from_fn(k, k, |i, j| {
            alpha * (mm.dmax - pb.d12[(i, j)]) * c_xy[(i, j)]
        });
    let c_xy = procrustes(m12.as_ref())?;
    let m21 = &mm.fg
        + faer::Scale(mu) * c_xy.transpose()
        + Mat::from_fn(k, k, |i, j| {
            alpha * (mm.dmax - pb.d21[(i, j)]) * c_yx[(i, j)]
        });
    let c_yx = procrustes(m21.as_ref())?;
    Ok(pb.point(c_xy, c_yx))
}

/// Alternating Procrustes–MM sweeps from `x` (module docs).
fn majorization(
    pb: &Problem<'_>,
    mut x: Point,
    params: &Params,
) -> Result<(Point, usize), CoupledError> {
    let mm = MmData::new(pb);
    let mut it = 0;
    while it < params.ergb16_max_iter && x.relative_gradient > params.ergb16_grad_tol {
        let y = mm_sweep(pb, &mm, &x)?;
        it += 1;
        let decrease = x.energy - y.energy;
        x = y;
        if decrease <= params.ergb16_tol * x.energy.abs().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    Ok((x, it))
}

/// MM sweeps before the Riemannian iterations (they choose the connected
/// component of O(k) × O(k), which Cayley steps cannot leave).
const WARMUP_SWEEPS: usize = 10;

/// Trust-region iterations between two MM checks when not converged.
const CHECK_EVERY: usize = 100;

/// `det c > 0` (`det c = ±1` for an orthogonal `c`).
fn det_sign(c: &Mat<f64>) -> bool {
    c.determinant() > 0.0
}

/// The Riemannian solvers ([`Ergb16Solver::CayleyBb`],
/// [`Ergb16Solver::TrustRegion`]) from `x`: MM warm-up sweeps, then the
/// solver to the tolerance (the trust region in chunks of
/// [`CHECK_EVERY`] iterations), each time followed by one MM sweep as a
/// check: if that sweep moved to another connected component of
/// O(k) × O(k) (a sign of `det C₁₂` or `det C₂₁` changed) with a lower
/// energy, the solver restarts from there, else a converged point is
/// returned or the solver continues (module docs). Returns the point, the iterations (the solver's plus the
/// MM sweeps) and the Hessian products (trust region).
fn with_mm_safeguards(
    pb: &Problem<'_>,
    mut x: Point,
    params: &Params,
) -> Result<(Point, usize, usize), CoupledError> {
    let mm = MmData::new(pb);
    let (cap, tol) = (params.ergb16_max_iter, params.ergb16_grad_tol);
    let (mut it, mut products) = (0, 0);
    while it < WARMUP_SWEEPS.min(cap) && x.relative_gradient > tol {
        x = mm_sweep(pb, &mm, &x)?;
        it += 1;
    }
    loop {
        let chunk = match params.ergb16_solver {
            Ergb16Solver::TrustRegion => CHECK_EVERY.min(cap - it),
            _ => cap - it,
        };
        let (y, n) = match params.ergb16_solver {
            Ergb16Solver::TrustRegion => {
                let (y, n, h) = trust_region(pb, x, params, chunk)?;
                products += h;
                (y, n)
            }
            _ => cayley_bb(pb, x, params, chunk)?,
        };
        it += n;
        x = y;
        let converged = x.relative_gradient <= tol;
        let stalled = !converged && n < chunk;
        if it >= cap {
            break;
        }
        let y = mm_sweep(pb, &mm, &x)?;
        it += 1;
        let component = |p: &Point| (det_sign(&p.c_xy), det_sign(&p.c_yx));
        if component(&y) != component(&x) && y.energy < x.energy {
            x = y;
            continue;
        }
        if converged || stalled {
            break;
        }
    }
    Ok((x, it, products))
}

/// Wen–Yin Cayley-retraction gradient method with Barzilai–Borwein steps and
/// the Zhang–Hager non-monotone line search, from `x`, for at most `budget`
/// iterations (module docs). Returns the point and the iterations.
fn cayley_bb(
    pb: &Problem<'_>,
    mut x: Point,
    params: &Params,
    budget: usize,
) -> Result<(Point, usize), CoupledError> {
    const RHO: f64 = 1e-4;
    const GAMMA: f64 = 0.85;
    const SHRINK: f64 = 0.2;
    const MAX_BACKTRACK: usize = 30;
    let start_energy = x.energy;
    // Lowest energy seen; `best == None` means the current `x` has it.
    let mut best_energy = x.energy;
    let mut best: Option<Point> = None;
    let (mut q, mut c_ref) = (1.0, x.energy);
    let mut tau = if x.grad_norm > 0.0 && x.grad_norm.is_finite() {
        1.0 / x.grad_norm
    } else {
        1.0
    };
    let mut it = 0;
    while it < budget && x.relative_gradient > params.ergb16_grad_tol {
        // Non-monotone Armijo backtracking along the Cayley curve
        // C(t) = C R(−tW).
        let slope = 0.5 * x.w_norm2; // −dE/dt at t = 0
        let dir = Skew2 {
            a: faer::Scale(-1.0) * &x.w12,
            b: faer::Scale(-1.0) * &x.w21,
        };
        let mut t = tau;
        let mut accepted = None;
        for _ in 0..=MAX_BACKTRACK {
            let (y12, y21, e) = pb.retract(&x, &dir.scaled(t))?;
            if e.is_finite() && e <= c_ref - RHO * t * slope {
                accepted = Some((y12, y21, e));
                break;
            }
            t *= SHRINK;
        }
        let Some((y12, y21, e)) = accepted else {
            break; // stalled at the rounding level
        };
        it += 1;
        let y = pb.point_with(y12, y21, e);
        // Barzilai–Borwein step for the next iteration (S = step, Y = change of CW).
        let s12 = &y.c_xy - &x.c_xy;
        let s21 = &y.c_yx - &x.c_yx;
        let v12 = mul(y.c_xy.as_ref(), y.w12.as_ref()) - mul(x.c_xy.as_ref(), x.w12.as_ref());
        let v21 = mul(y.c_yx.as_ref(), y.w21.as_ref()) - mul(x.c_yx.as_ref(), x.w21.as_ref());
        let ss = s12.norm_l2().powi(2) + s21.norm_l2().powi(2);
        let vv = v12.norm_l2().powi(2) + v21.norm_l2().powi(2);
        let sv = (inner(&s12, &v12) + inner(&s21, &v21)).abs();
        let bb = if it % 2 == 0 { ss / sv } else { sv / vv };
        tau = if bb.is_finite() && bb > 0.0 {
            bb.clamp(1e-20, 1e20)
        } else {
            t
        };
        // Zhang–Hager reference value.
        let q_next = GAMMA * q + 1.0;
        c_ref = (GAMMA * q * c_ref + y.energy) / q_next;
        q = q_next;
        // Keep the best iterate (the search is non-monotone).
        if y.energy < best_energy {
            best_energy = y.energy;
            best = None;
        } else if best.is_none() {
            best = Some(x);
        }
        x = y;
    }
    let keep_last = best.is_none()
        || (x.relative_gradient <= params.ergb16_grad_tol && x.energy <= start_energy);
    Ok((if keep_last { x } else { best.unwrap_or(x) }, it))
}

/// Riemannian trust-region Newton method (Absil, Baker & Gallivan 2007)
/// with the Cayley retraction and a Jacobi-preconditioned truncated CG
/// (Steihaug–Toint) inner solver, from `x`, for at most `budget` outer
/// iterations (module docs). Returns the point, the outer iterations and the
/// Hessian products (inner iterations).
fn trust_region(
    pb: &Problem<'_>,
    mut x: Point,
    params: &Params,
    budget: usize,
) -> Result<(Point, usize, usize), CoupledError> {
    let k = pb.k;
    // Largest step: a rotation by π in every plane is ‖Ω‖ = π√k per factor.
    let delta_max = std::f64::consts::PI * (2.0 * k as f64).sqrt();
    let mut delta = delta_max / 8.0;
    let mut it = 0;
    let mut inner_total = 0usize;
    while it < budget && x.relative_gradient > params.ergb16_grad_tol {
        let grad = Skew2 {
            a: faer::Scale(0.5) * &x.w12,
            b: faer::Scale(0.5) * &x.w21,
        };
        let (eta, h_eta, on_boundary, n_inner) = {
            let hess = Hessian::new(pb, &x);
            truncated_cg(&hess, &grad, delta, x.relative_gradient)
        };
        inner_total += n_inner;
        it += 1;
        let model_decrease = -(grad.dot(&eta) + 0.5 * eta.dot(&h_eta));
        let (y12, y21, e) = pb.retract(&x, &eta)?;
        // ρ with Manopt's regularisation against rounding near convergence
        let reg = 1e3 * f64::EPSILON * x.energy.abs().max(1.0);
        let rho = if model_decrease > 0.0 && e.is_finite() {
            (x.energy - e + reg) / (model_decrease + reg)
        } else {
            -1.0
        };
        // accept only decreases (the energy is monotone)
        let accept = rho > 0.1 && e <= x.energy;
        if rho < 0.25 || !accept {
            delta *= 0.25;
        } else if rho > 0.75 && on_boundary {
            delta = (2.0 * delta).min(delta_max);
        }
        if accept {
            x = pb.point_with(y12, y21, e);
        } else if delta < 1e-12 * delta_max {
            break; // stalled at the rounding level
        }
    }
    Ok((x, it, inner_total))
}

/// Preconditioned truncated CG (Steihaug–Toint) for `min ⟨g,η⟩ + ½⟨η,Hη⟩`
/// within `‖η‖ ≤ Δ` (Frobenius norm of the skew coordinates, i.e. radians,
/// not the preconditioner's norm: the preconditioner is close to the
/// Hessian, whose smallest eigenvalues are ~1e-8 of its largest on FAUST, so
/// a ball in its norm allows huge rotations), stopping at residual
/// `‖r‖ ≤ ‖g‖·min(0.1, rel)` (superlinear outer convergence), on negative
/// curvature or on the boundary. Returns `(η, Hη, hit the boundary, inner
/// iterations)`.
fn truncated_cg(
    hess: &Hessian<'_>,
    g: &Skew2,
    delta: f64,
    rel: f64,
) -> (Skew2, Skew2, bool, usize) {
    let k = hess.pb.k;
    let max_inner = k * (k - 1).max(1);
    let mut eta = Skew2::zeros(k);
    let mut h_eta = Skew2::zeros(k);
    let mut r = g.clone();
    let r0 = r.norm2().sqrt();
    let stop = r0 * rel.min(0.1);
    let mut z = hess.precondition(&r);
    let mut zr = z.dot(&r);
    let mut d = z.scaled(-1.0);
    let delta2 = delta * delta;
    for j in 0..max_inner {
        let hd = hess.apply(&d);
        let kappa = d.dot(&hd);
        let a = zr / kappa;
        let (e_e, e_d, d_d) = (eta.norm2(), eta.dot(&d), d.norm2());
        if kappa <= 0.0 || !a.is_finite() || e_e + 2.0 * a * e_d + a * a * d_d >= delta2 {
            // τ ≥ 0 with ‖η + τδ‖ = Δ
            let tau = (-e_d + (e_d * e_d + d_d * (delta2 - e_e)).max(0.0).sqrt()) / d_d;
            eta.axpy(tau, &d);
            h_eta.axpy(tau, &hd);
            return (eta, h_eta, true, j + 1);
        }
        eta.axpy(a, &d);
        h_eta.axpy(a, &hd);
        r.axpy(a, &hd);
        if r.norm2().sqrt() <= stop {
            return (eta, h_eta, false, j + 1);
        }
        z = hess.precondition(&r);
        let zr_new = z.dot(&r);
        let beta = zr_new / zr;
        zr = zr_new;
        let mut d_new = z.scaled(-1.0);
        d_new.axpy(beta, &d);
        d = d_new;
    }
    (eta, h_eta, false, max_inner)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_polar_factor_equals_the_svd_one() {
        // deterministic, well-conditioned, non-symmetric
        let k = 12;
        let m = Mat::<f64>::from_fn(k, k, |i, j| {
            let x = ((i * 31 + j * 17) % 23) as f64 / 23.0 - 0.5;
            x + if i == j { 3.0 } else { 0.0 }
        });
        let svd = m.svd().unwrap();
        let want = svd.U() * svd.V().transpose();
        let got = polar_newton(m.as_ref()).unwrap();
        assert!(
            (&got - &want).norm_l2() < 1e-12,
            "{}",
            (&got - &want).norm_l2()
        );
        // singular input has no polar factor by this route
        let z = Mat::<f64>::zeros(k, k);
        assert!(polar_newton(z.as_ref()).is_none());
    }
    fn test_matrix(k: usize, seed: usize) -> Mat<f64> {
        Mat::<f64>::from_fn(k, k, |i, j| {
            (((i * 31 + j * 17 + seed * 7) % 23) as f64 / 23.0 - 0.5) * (1.0 + (i + j) as f64 * 0.1)
        })
    }

    fn skew_matrix(k: usize, seed: usize) -> Mat<f64> {
        let a = test_matrix(k, seed);
        &a - a.transpose()
    }

    /// A point of O(k) × O(k) (the polar factors of two test matrices).
    fn test_point(pb: &Problem<'_>, k: usize) -> Point {
        let c_xy = procrustes(test_matrix(k, 3).as_ref()).unwrap();
        let c_yx = procrustes(test_matrix(k, 4).as_ref()).unwrap();
        pb.point(c_xy, c_yx)
    }

    /// A pair of test skew matrices (seeds `a`, `b`).
    fn skew2(k: usize, a: usize, b: usize) -> Skew2 {
        Skew2 {
            a: skew_matrix(k, a),
            b: skew_matrix(k, b),
        }
    }

    fn test_problem<'a>(f: &'a Mat<f64>, g: &'a Mat<f64>, l: &'a [Vec<f64>; 2]) -> Problem<'a> {
        let data = PairData::new(f.as_ref(), g.as_ref(), &l[0], &l[1]).unwrap();
        Problem::new(data, 0.7, 1.3, &l[0], &l[1])
    }

    fn test_data(k: usize) -> (Mat<f64>, Mat<f64>, [Vec<f64>; 2]) {
        let f = Mat::<f64>::from_fn(k, 9, |i, j| ((i * 5 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let g = Mat::<f64>::from_fn(k, 9, |i, j| ((i * 7 + j * 2) % 13) as f64 / 13.0 - 0.5);
        let l1: Vec<f64> = (0..k).map(|i| 0.1 * i as f64).collect();
        let l2: Vec<f64> = (0..k).map(|i| 0.11 * i as f64 + 0.01).collect();
        (f, g, [l1, l2])
    }

    // Mutation tried: `R(Ω) = I + Ω/2` (no inverse) -> fails.
    #[test]
    fn cayley_retraction_is_orthogonal_and_second_order() {
        let k = 15;
        let w = skew_matrix(k, 1);
        let c = procrustes(test_matrix(k, 2).as_ref()).unwrap();
        // ‖Ω‖ ≈ 15 at t = 1: rotation angles up to ≈ 460 rad keep
        // ‖RᵀR − I‖ ≈ 1e-14; the error grows like cond(I − Ω/2)² ε (6e-12
        // at ‖Ω‖ = 1.5e5), which is why the solvers check every iterate.
        for (t, tol) in [
            (1e-3, 1e-12),
            (0.1, 1e-12),
            (1.0, 1e-12),
            (30.0, 1e-12),
            (1e4, 1e-10),
        ] {
            let q = cayley(&(faer::Scale(t) * &w));
            assert!(
                orthogonality_error(&q) <= tol,
                "{t}: {}",
                orthogonality_error(&q)
            );
            let y = &c * &q;
            assert!(orthogonality_error(&y) <= tol);
        }
        // R(tΩ) = I + tΩ + t²Ω²/2 + O(t³)
        let h = 1e-3;
        let q = cayley(&(faer::Scale(h) * &w));
        let eye = Mat::<f64>::identity(k, k);
        let want = &eye + faer::Scale(h) * &w + faer::Scale(0.5 * h * h) * (&w * &w);
        let err = (&q - &want).norm_l2();
        assert!(err <= 10.0 * h.powi(3) * w.norm_l2().powi(3), "{err}");
    }

    // Mutations tried: the α term of ∇₁₂E halved -> fails; the coupling
    // term dropped from ∇₁₂E -> fails.
    #[test]
    fn gradient_matches_finite_differences() {
        let k = 7;
        let (f, g, l) = test_data(k);
        let pb = test_problem(&f, &g, &l);
        let (c_xy, c_yx) = (test_matrix(k, 3), test_matrix(k, 4));
        let (d12, d21) = (test_matrix(k, 5), test_matrix(k, 6));
        let (g12, g21) = pb.gradient(&c_xy, &c_yx);
        let h = 1e-6;
        let e = |s: f64| {
            let a = &c_xy + faer::Scale(s) * &d12;
            let b = &c_yx + faer::Scale(s) * &d21;
            pb.energy(a.as_ref(), b.as_ref())
        };
        let fd = (e(h) - e(-h)) / (2.0 * h);
        let an = inner(&g12, &d12) + inner(&g21, &d21);
        assert!((fd - an).abs() <= 1e-6 * an.abs(), "{fd} vs {an}");
    }

    // Mutation tried: the −½(SΩ + ΩS) term dropped -> fails.
    #[test]
    fn riemannian_hessian_matches_the_second_derivative_along_the_retraction() {
        let k = 7;
        let (f, g, l) = test_data(k);
        let pb = test_problem(&f, &g, &l);
        let x = test_point(&pb, k);
        let hess = Hessian::new(&pb, &x);
        let om = skew2(k, 5, 6);
        let om2 = skew2(k, 7, 8);
        // symmetric
        let (a, b) = (om2.dot(&hess.apply(&om)), om.dot(&hess.apply(&om2)));
        assert!((a - b).abs() <= 1e-12 * a.abs().max(b.abs()), "{a} vs {b}");
        // E(R(tΩ)) = E + t⟨grad, Ω⟩ + t²/2 ⟨Ω, Hess Ω⟩ + O(t³)
        let e = |t: f64| pb.retract(&x, &om.scaled(t)).unwrap().2;
        let h = 1e-4;
        let second = (e(h) - 2.0 * x.energy + e(-h)) / (h * h);
        let an = om.dot(&hess.apply(&om));
        assert!((second - an).abs() <= 1e-5 * an.abs(), "{second} vs {an}");
        let first = (e(h) - e(-h)) / (2.0 * h);
        let grad = 0.5 * (inner(&x.w12, &om.a) + inner(&x.w21, &om.b));
        assert!(
            (first - grad).abs() <= 1e-6 * grad.abs(),
            "{first} vs {grad}"
        );
    }
    // Mutation tried: the α term's cross term dropped from the blocks -> fails.
    #[test]
    fn preconditioner_inverts_the_hessian_blocks_and_is_symmetric_positive_definite() {
        let k = 7;
        let (f, g, l) = test_data(k);
        let pb = test_problem(&f, &g, &l);
        let x = test_point(&pb, k);
        let hess = Hessian::new(&pb, &x);
        let e = |i: usize, j: usize| {
            let mut m = Mat::<f64>::zeros(k, k);
            m[(i, j)] = std::f64::consts::FRAC_1_SQRT_2;
            m[(j, i)] = -std::f64::consts::FRAC_1_SQRT_2;
            m
        };
        let frame = |b: &Mat<f64>, m: &Mat<f64>| &(b * m) * b.transpose();
        for (i, j) in [(0, 1), (2, 5), (3, 6), (5, 6)] {
            // the Hessian's 2 × 2 block on (W E Wᵀ, V E Vᵀ) ...
            let b1 = Skew2 {
                a: frame(&hess.w, &e(i, j)),
                b: Mat::zeros(k, k),
            };
            let b2 = Skew2 {
                a: Mat::zeros(k, k),
                b: frame(&hess.v, &e(i, j)),
            };
            let h = [
                b1.dot(&hess.apply(&b1)),
                b1.dot(&hess.apply(&b2)),
                b2.dot(&hess.apply(&b2)),
            ];
            // ... with its eigenvalues replaced by their magnitudes (this
            // point is far from a solution and some blocks are indefinite)
            // is the inverse of the preconditioner's block (no floor here)
            let (mid, rad) = (
                0.5 * (h[0] + h[2]),
                (0.25 * (h[0] - h[2]).powi(2) + h[1] * h[1]).sqrt(),
            );
            let (lp, lm) = (mid + rad, mid - rad);
            // |H| = (|λ₊| + |λ₋|)/2 I + (|λ₊| − |λ₋|)/(λ₊ − λ₋) (H − mid I)
            let (s0, s1) = (
                0.5 * (lp.abs() + lm.abs()),
                (lp.abs() - lm.abs()) / (lp - lm),
            );
            let abs_h = [s0 + s1 * (h[0] - mid), s1 * h[1], s0 + s1 * (h[2] - mid)];
            let (a, b, c) = (hess.m11[(i, j)], hess.m12[(i, j)], hess.m22[(i, j)]);
            let det = a * c - b * b;
            let model = [c / det, -b / det, a / det];
            for q in 0..3 {
                assert!(
                    (abs_h[q] - model[q]).abs() <= 1e-10 * lp.abs().max(lm.abs()),
                    "({i},{j}): |H| = {abs_h:?} vs {model:?}"
                );
            }
        }
        let u = skew2(k, 5, 6);
        let v = skew2(k, 7, 8);
        let (uv, vu) = (u.dot(&hess.precondition(&v)), v.dot(&hess.precondition(&u)));
        assert!(
            (uv - vu).abs() <= 1e-12 * uv.abs().max(vu.abs()),
            "{uv} vs {vu}"
        );
        assert!(u.dot(&hess.precondition(&u)) > 0.0);
        assert!(v.dot(&hess.precondition(&v)) > 0.0);
    }
}
