//! The CG backend of [`CoupledProblem`] for structured problems (no
//! operator terms, no fixed entries): the paper's §5 energy with descriptor
//! and Laplacian-commutativity terms, solved to a guaranteed relative
//! optimality residual at any `k`.
//!
//! # Energy
//! In the notation of this module (`1` = X, `2` = Y; `P = C_{X,Y}` and
//! `Q = C_{Y,X}ᵀ`, both `k_Y × k_X`), the problem's energy is, up to the
//! factor ½ of [`CoupledProblem`],
//!
//! ```text
//! E₁ = ‖PF − G‖² + α‖Δ₂P − PΔ₁‖²            (forward, M₁ = w_d FFᵀ)
//! E₂ = ‖QᵀG − F‖² + α‖Δ₁Qᵀ − QᵀΔ₂‖²         (reverse, M₂ = w_d GGᵀ)
//! E₃ = β‖P − Q‖² + γ‖Δ₂P − QΔ₁‖²
//! ```
//!
//! with `Δ₁ = Λ_X`, `Δ₂ = Λ_Y` the coupling spectra, `α` the Laplacian
//! weight of each direction in those units (`w_l c²`, `c` the ratio of the
//! Laplacian to the coupling spectra) and the two solvers' ridges added to
//! the diagonal. `Q = X^A(C_{Y,X})` is the area adjoint and
//! `Δ₂P − QΔ₁ = Δ₂(P − X^C(C_{Y,X}))` on `H¹₀`, so `E₃` pulls each map
//! towards the adjoint of the other.
//!
//! # Normal equations
//! With `P = C₁₂`, `Q = C₂₁ᵀ` (both `k₂ × k₁`), `M₁ = FFᵀ`, `M₂ = GGᵀ`,
//! `R = GFᵀ`, `D_{ij} = (λ₂ᵢ − λ₁ⱼ)²`, `∇E = 2(𝒜(P,Q) − (R,R))` with
//!
//! ```text
//! 𝒜_P = P M₁ + (αD + β + γλ₂ᵢ²) ∘ P − (β + γλ₂ᵢλ₁ⱼ) ∘ Q
//! 𝒜_Q = M₂ Q + (αD + β + γλ₁ⱼ²) ∘ Q − (β + γλ₂ᵢλ₁ⱼ) ∘ P
//! ```
//!
//! `M₁` couples the entries of a row of `P`, `M₂` those of a column of `Q`,
//! and `E₃` pairs entry `(i,j)` of `P` with entry `(i,j)` of `Q` — so rows of
//! `C₁₂` are coupled to columns of `C₂₁ᵀ` and the `2k₁k₂` system does not
//! split into independent blocks. It is SPD (a sum of PSD terms, definite as
//! soon as `E₁`, `E₂` are) and solved by preconditioned CG (O(k³) per
//! iteration).
//!
//! # Kronecker form and the preconditioner
//! Every entrywise weight is a sum of separable terms
//! (`D_{ij} = λ₂ᵢ² − 2λ₂ᵢλ₁ⱼ + λ₁ⱼ²`), so with `Λₛ = diag λₛ`
//!
//! ```text
//! 𝒜_P = B₂ P + P A₁ − 2α Λ₂ P Λ₁ − β Q − γ Λ₂ Q Λ₁
//! 𝒜_Q = A₂ Q + Q B₁ − 2α Λ₂ Q Λ₁ − β P − γ Λ₂ P Λ₁
//! Aₛ = Mₛ + αΛₛ²,   Bₛ = β + (α + γ)Λₛ²
//! ```
//!
//! CG runs in the rotated unknowns `P̂ = U₂ᵀ P U₁`, `Q̂ = U₂ᵀ Q U₁` with
//! `Uₛ` the eigenvectors of `Mₛ + τₛΛₛ²`, `τₛ = max(α, 10⁻³·mean diag Mₛ /
//! max λₛ²)` (= α for the scale-free defaults), so `Aₛ` is (near) diagonal
//! in that basis. Taking `Mₛ + τΛₛ²` rather than `Mₛ` matters: `Mₛ = FFᵀ`,
//! `GGᵀ` have rank ≤ d (descriptor count) and the `Λ²` term chooses the basis
//! of their (near) null space so that `Λₛ` is as diagonal as possible there,
//! which is where the commutativity and `γ` terms are all that constrain the
//! maps (plain eigenvectors of `Mₛ`: 2–20× more iterations). The
//! preconditioner is the 2 × 2 block diagonal of the rotated operator — per
//! entry `(p, q)` the pair `(P̂_{pq}, Q̂_{pq})` with blocks
//! `[B̂₂ₚₚ + Â₁_qq − 2αΛ̂₂ₚₚΛ̂₁_qq, −β − γΛ̂₂ₚₚΛ̂₁_qq; ·, Â₂ₚₚ + B̂₁_qq − 2αΛ̂₂ₚₚΛ̂₁_qq]`
//! (`X̂ = UᵀXU`) — SPD as principal blocks of an SPD operator (guarded by a
//! ridge); it is exact for `M₁`, `M₂` (in the rotated basis) and for the
//! constant `β` pairing, and approximates the `Λ`-dependent terms by their
//! rotated diagonals. Cost: two symmetric EVDs of `k₁ × k₁` and `k₂ × k₂` at
//! setup; per iteration the rotated operator is 8 GEMMs of size ≤
//! `max(k₁,k₂)³`, the preconditioner O(k₁k₂).
//!
//! The rotated operator only drives CG. The iterate is kept in the original
//! basis: each pass rotates the true residual (entrywise operator
//! [`PcgSystem::apply`]) in, runs PCG, and adds the rotated-back
//! correction (defect correction). The guarantee `‖∇E‖/‖∇E(0)‖ ≤ tol` is
//! checked with that entrywise residual; one pass suffices except when the
//! rotations' rounding is amplified (huge `β`), where a second short pass
//! recovers it.
//!
//! # Performance
//! Iterations on synthetic data (bench `coupled_solve`, 20 descriptors) with
//! the scale-free defaults: 46 at 60 × 60 (≈ 6 ms), 63 at 100 × 100
//! (≈ 25 ms); on FAUST WKS descriptors 250–340 (test
//! `faust_adjoint_iterations`). The previous preconditioner (row-Schur
//! blocks with a diagonal `Q`-block) needed 400 / 1100 and 2k–8.6k. The
//! remaining iterations come from the `Λ`-dependent terms in the (near) null
//! space of `M₁`, `M₂`, which the rotated diagonal only approximates.

use crate::problem::{commutator_weights, CoupledProblem, Coupling};
use crate::CoupledError;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// The operator 𝒜 of the normal equations, its right-hand side and the
/// rotated-basis 2 × 2 block preconditioner (module docs). Reusable for
/// several solves.
pub struct PcgSystem {
    m1: Mat<f64>,
    m2: Mat<f64>,
    /// Right-hand sides of the `P` and `Q` blocks (`k₂ × k₁`): the forward
    /// solver's `w_d G Fᵀ` and the transposed reverse one.
    r: Mat<f64>,
    rq: Mat<f64>,
    /// `b = −(β + γλ₂ᵢλ₁ⱼ)`: the `P`–`Q` pairing.
    b: Mat<f64>,
    /// `a + b = αD + γλ₂ᵢ(λ₂ᵢ − λ₁ⱼ)` with `a = αD + β + γλ₂ᵢ²` the
    /// diagonal weight of `P`, computed without cancellation.
    apb: Mat<f64>,
    /// `c + b = αD + γλ₁ⱼ(λ₁ⱼ − λ₂ᵢ)`, `c = αD + β + γλ₁ⱼ²` (for `Q`).
    cpb: Mat<f64>,
    /// Rotation bases: eigenvectors of `M₁ + τ₁Λ₁²` (`k₁ × k₁`), `M₂ + τ₂Λ₂²`.
    u1: Mat<f64>,
    u2: Mat<f64>,
    /// `U₁ᵀ(M₁ + αΛ₁²)U₁`, `U₂ᵀ(M₂ + αΛ₂²)U₂`.
    ah1: Mat<f64>,
    ah2: Mat<f64>,
    /// `Uᵀ(β + (α+γ)Λ²)U`.
    bh1: Mat<f64>,
    bh2: Mat<f64>,
    /// `UᵀΛU`.
    lh1: Mat<f64>,
    lh2: Mat<f64>,
    /// `α` of the `P` (forward) and `Q` (reverse) blocks.
    alpha: f64,
    alpha_q: f64,
    beta: f64,
    gamma: f64,
    /// Inverse 2 × 2 blocks of the preconditioner (`k₂ × k₁` each):
    /// `[ipp ipq; ipq iqq]` per rotated entry.
    ipp: Mat<f64>,
    iqq: Mat<f64>,
    ipq: Mat<f64>,
}

/// `dst = lhs · rhs` (sequential GEMM).
fn gemm(dst: MatMut<'_, f64>, lhs: MatRef<'_, f64>, rhs: MatRef<'_, f64>) {
    matmul(dst, Accum::Replace, lhs, rhs, 1.0, Par::Seq);
}

/// `Uᵀ diag(w) U` for a square `U`.
fn congruence_diag(u: &Mat<f64>, w: &[f64]) -> Mat<f64> {
    let wu = Mat::from_fn(u.nrows(), u.ncols(), |i, j| w[i] * u[(i, j)]);
    let mut out = Mat::<f64>::zeros(u.ncols(), u.ncols());
    gemm(out.as_mut(), u.transpose(), wu.as_ref());
    out
}

/// Eigenvectors of `M + τΛ²`, `τ = max(α, 10⁻³·mean diag M / max λ²)`.
fn rotation_basis(m: &Mat<f64>, lambda: &[f64], alpha: f64) -> Result<Mat<f64>, CoupledError> {
    let k = m.nrows();
    if k == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let mean_diag = (0..k).map(|i| m[(i, i)]).sum::<f64>() / k as f64;
    let top = lambda.iter().fold(0.0f64, |t, l| t.max(l * l));
    let floor = if top > 0.0 {
        1e-3 * mean_diag / top
    } else {
        0.0
    };
    let tau = alpha.max(floor);
    let mut t = m.clone();
    for i in 0..k {
        t[(i, i)] += tau * lambda[i] * lambda[i];
    }
    // sequential EVD (the global rayon pool oversubscribes a shared machine)
    let (_, u) = spectral_basis::sym_eig(t.as_ref(), Par::Seq).ok_or(CoupledError::Singular {
        what: "adjoint preconditioner eigenbasis (EVD did not converge)",
    })?;
    Ok(u)
}

/// Preallocated `k₂ × k₁` buffers for GEMM intermediates of the rotated
/// operator and the basis rotations.
struct Work {
    t: Mat<f64>,
    u: Mat<f64>,
}

impl PcgSystem {
    /// Assembles the system for `problem` with the coupling `coupling`.
    ///
    /// # Errors
    /// [`CoupledError::Unsupported`] if the problem is not
    /// [structured](CoupledProblem::is_structured);
    /// [`CoupledError::InvalidWeight`]; [`CoupledError::Singular`] if a
    /// symmetric eigendecomposition of the preconditioner fails (only
    /// possible for non-finite data).
    ///
    /// # Performance
    /// O(k₁³ + k₂³ + k₁k₂(k₁ + k₂)): two symmetric EVDs and a few GEMMs.
    pub fn new(problem: &CoupledProblem, coupling: &Coupling) -> Result<Self, CoupledError> {
        coupling.validate()?;
        if !problem.is_structured() {
            return Err(CoupledError::Unsupported {
                what: "the CG backend needs a problem without operator terms or fixed entries (use the dense backend)",
            });
        }
        let (opf, opr) = (
            problem.forward.normal_operator(),
            problem.reverse.normal_operator(),
        );
        let (k1, k2) = (problem.k_x(), problem.k_y());
        let (l1, l2) = (&problem.nu, &problem.mu);
        let c2 = problem.lap_over_coupling * problem.lap_over_coupling;
        let alpha = opf.laplacian_spectra().2 * c2;
        let alpha_q = opr.laplacian_spectra().2 * c2;
        let (beta, gamma) = (coupling.beta, coupling.gamma);
        let (rho_p, rho_q) = problem.rho;
        let m1 = opf.weighted_fft().to_owned();
        let m2 = opr.weighted_fft().to_owned();
        let r = opf.rhs().to_owned();
        let rq = opr.rhs().transpose().to_owned();
        let d = commutator_weights(l1, l2);
        let b = Mat::from_fn(k2, k1, |i, j| -(beta + gamma * l2[i] * l1[j]));
        let apb = Mat::from_fn(k2, k1, |i, j| {
            alpha * d[(i, j)] + gamma * l2[i] * (l2[i] - l1[j]) + rho_p
        });
        let cpb = Mat::from_fn(k2, k1, |i, j| {
            alpha_q * d[(i, j)] + gamma * l1[j] * (l1[j] - l2[i]) + rho_q
        });

        let u1 = rotation_basis(&m1, l1, alpha)?;
        let u2 = rotation_basis(&m2, l2, alpha_q)?;
        let sq = |l: &[f64], s: f64, o: f64| l.iter().map(|x| o + s * x * x).collect::<Vec<_>>();
        let rotate_sym = |u: &Mat<f64>, m: &Mat<f64>, l: &[f64], a: f64| {
            // Uᵀ(M + aΛ²)U
            let mut mu = Mat::<f64>::zeros(m.nrows(), u.ncols());
            gemm(mu.as_mut(), m.as_ref(), u.as_ref());
            let mut out = Mat::<f64>::zeros(u.ncols(), u.ncols());
            gemm(out.as_mut(), u.transpose(), mu.as_ref());
            out + congruence_diag(u, &sq(l, a, 0.0))
        };
        // P block: B₂ P + P A₁ (forward α); Q block: A₂ Q + Q B₁ (reverse α).
        let ah1 = rotate_sym(&u1, &m1, l1, alpha);
        let ah2 = rotate_sym(&u2, &m2, l2, alpha_q);
        let bh1 = congruence_diag(&u1, &sq(l1, alpha_q + gamma, beta + rho_q));
        let bh2 = congruence_diag(&u2, &sq(l2, alpha + gamma, beta + rho_p));
        let lh1 = congruence_diag(&u1, l1);
        let lh2 = congruence_diag(&u2, l2);

        // 2 × 2 blocks of the rotated operator's diagonal, inverted.
        let scale = (0..k1)
            .map(|q| ah1[(q, q)] + bh1[(q, q)])
            .chain((0..k2).map(|p| ah2[(p, p)] + bh2[(p, p)]))
            .fold(0.0f64, f64::max);
        let ridge = 1e-13 * scale.max(f64::MIN_POSITIVE);
        let mut ipp = Mat::<f64>::zeros(k2, k1);
        let mut iqq = Mat::<f64>::zeros(k2, k1);
        let mut ipq = Mat::<f64>::zeros(k2, k1);
        for q in 0..k1 {
            for p in 0..k2 {
                let ll = lh2[(p, p)] * lh1[(q, q)];
                let x = (bh2[(p, p)] + ah1[(q, q)] - 2.0 * alpha * ll).max(0.0) + ridge;
                let z = (ah2[(p, p)] + bh1[(q, q)] - 2.0 * alpha_q * ll).max(0.0) + ridge;
                let y = -beta - gamma * ll;
                let det = x * z - y * y;
                if det > 1e-12 * x * z {
                    ipp[(p, q)] = z / det;
                    iqq[(p, q)] = x / det;
                    ipq[(p, q)] = -y / det;
                } else {
                    // numerically singular block: drop the pairing (still SPD)
                    ipp[(p, q)] = 1.0 / x;
                    iqq[(p, q)] = 1.0 / z;
                }
            }
        }
        Ok(Self {
            m1,
            m2,
            r,
            rq,
            b,
            apb,
            cpb,
            u1,
            u2,
            ah1,
            ah2,
            bh1,
            bh2,
            lh1,
            lh2,
            alpha,
            alpha_q,
            beta,
            gamma,
            ipp,
            iqq,
            ipq,
        })
    }

    /// `(𝒜_P, 𝒜_Q)` applied to `(P, Q)` (both `k₂ × k₁`), entrywise form in
    /// the original basis. The pairing is evaluated as
    /// `a∘P + b∘Q = (a + b)∘P − b∘(P − Q)` so that a large `β` does not
    /// amplify the rounding of `P` and `Q` (for `P ≈ Q`, `P − Q` is exact).
    /// O(k₁k₂(k₁ + k₂)).
    ///
    /// # Panics
    /// If `p` or `q` is not `k₂ × k₁` (a caller bug).
    pub fn apply(&self, p: MatRef<'_, f64>, q: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>) {
        let mut ap = Mat::<f64>::zeros(p.nrows(), p.ncols());
        let mut aq = Mat::<f64>::zeros(q.nrows(), q.ncols());
        gemm(ap.as_mut(), p, self.m1.as_ref());
        gemm(aq.as_mut(), self.m2.as_ref(), q);
        for j in 0..p.ncols() {
            for i in 0..p.nrows() {
                let (x, y) = (p[(i, j)], q[(i, j)]);
                let bd = self.b[(i, j)] * (x - y);
                ap[(i, j)] += self.apb[(i, j)] * x - bd;
                aq[(i, j)] += self.cpb[(i, j)] * y + bd;
            }
        }
        (ap, aq)
    }

    /// The right-hand sides `(R_P, R_Q)` of the two blocks (`k₂ × k₁`
    /// each; `w_d G Fᵀ` for both when `F`, `G` carry the same weight).
    pub fn rhs(&self) -> (MatRef<'_, f64>, MatRef<'_, f64>) {
        (self.r.as_ref(), self.rq.as_ref())
    }

    /// `‖(R_P, R_Q)‖`.
    fn rhs_norm(&self) -> f64 {
        (self.r.squared_norm_l2() + self.rq.squared_norm_l2()).sqrt()
    }

    /// `out = U₂ᵀ x U₁`.
    fn rotate_in(&self, x: MatRef<'_, f64>, out: MatMut<'_, f64>, w: &mut Work) {
        gemm(w.t.as_mut(), self.u2.transpose(), x);
        gemm(out, w.t.as_ref(), self.u1.as_ref());
    }

    /// `out = U₂ x U₁ᵀ`.
    fn rotate_out(&self, x: MatRef<'_, f64>, out: MatMut<'_, f64>, w: &mut Work) {
        gemm(w.t.as_mut(), self.u2.as_ref(), x);
        gemm(out, w.t.as_ref(), self.u1.transpose());
    }

    /// Rotated operator (Kronecker form, module docs): 8 GEMMs.
    fn apply_rotated(
        &self,
        p: MatRef<'_, f64>,
        q: MatRef<'_, f64>,
        ap: MatMut<'_, f64>,
        aq: MatMut<'_, f64>,
        w: &mut Work,
    ) {
        self.apply_rotated_half(p, q, ap, &self.bh2, &self.ah1, self.alpha, w);
        self.apply_rotated_half(q, p, aq, &self.ah2, &self.bh1, self.alpha_q, w);
    }

    /// `out = bl·x + x·ar − βy + Λ̂₂(−2αx − γy)Λ̂₁` (4 GEMMs).
    #[allow(clippy::too_many_arguments)]
    fn apply_rotated_half(
        &self,
        x: MatRef<'_, f64>,
        y: MatRef<'_, f64>,
        mut out: MatMut<'_, f64>,
        bl: &Mat<f64>,
        ar: &Mat<f64>,
        al: f64,
        w: &mut Work,
    ) {
        let (be, ga) = (self.beta, self.gamma);
        gemm(out.as_mut(), bl.as_ref(), x);
        matmul(out.as_mut(), Accum::Add, x, ar.as_ref(), 1.0, Par::Seq);
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                w.u[(i, j)] = -2.0 * al * x[(i, j)] - ga * y[(i, j)];
            }
        }
        gemm(w.t.as_mut(), self.lh2.as_ref(), w.u.as_ref());
        matmul(
            out.as_mut(),
            Accum::Add,
            w.t.as_ref(),
            self.lh1.as_ref(),
            1.0,
            Par::Seq,
        );
        for j in 0..out.ncols() {
            for i in 0..out.nrows() {
                out[(i, j)] -= be * y[(i, j)];
            }
        }
    }

    /// Preconditioner in the rotated basis: per entry a 2 × 2 solve.
    fn precondition(
        &self,
        rp: MatRef<'_, f64>,
        rq: MatRef<'_, f64>,
        mut zp: MatMut<'_, f64>,
        mut zq: MatMut<'_, f64>,
    ) {
        for j in 0..rp.ncols() {
            for i in 0..rp.nrows() {
                let (x, y) = (rp[(i, j)], rq[(i, j)]);
                zp[(i, j)] = self.ipp[(i, j)] * x + self.ipq[(i, j)] * y;
                zq[(i, j)] = self.ipq[(i, j)] * x + self.iqq[(i, j)] * y;
            }
        }
    }

    /// Relative optimality residual `‖𝒜(P,Q) − (R_P,R_Q)‖ / ‖(R_P,R_Q)‖`.
    ///
    /// # Panics
    /// As [`Self::apply`].
    pub fn relative_residual(&self, p: MatRef<'_, f64>, q: MatRef<'_, f64>) -> f64 {
        let (ap, aq) = self.apply(p, q);
        let num = ((&ap - &self.r).norm_l2().powi(2) + (&aq - &self.rq).norm_l2().powi(2)).sqrt();
        let den = self.rhs_norm();
        if den > 0.0 {
            num / den
        } else {
            num
        }
    }

    /// Preconditioned CG from a zero start to relative residual `tol`;
    /// returns `P = C_{X,Y}`, `Q = C_{Y,X}ᵀ` (both `k_Y × k_X`, solver
    /// units), the total number of
    /// CG iterations and the recomputed relative residual (above `tol` when
    /// the solve stalled or hit `max_iter` between `tol` and `accept_tol`:
    /// the caller reports it as not converged).
    ///
    /// The iterate is kept in the original basis; each pass runs PCG in the
    /// rotated basis on the current true residual (computed with
    /// [`Self::apply`]) and adds the rotated-back correction (defect
    /// correction; usually one pass, a second one when the rotations' rounding
    /// matters, e.g. for a huge `β`). Passes stop when the true residual is at
    /// most `tol`, when `max_iter` CG iterations are used up, or when a pass
    /// no longer halves the residual.
    ///
    /// # Errors
    /// [`CoupledError::NotConverged`] if the relative residual recomputed
    /// with [`Self::apply`] at exit exceeds `max(tol, accept_tol)` (or is
    /// NaN).
    ///
    /// # Performance
    /// O(k₁k₂(k₁ + k₂)) per iteration (8 GEMMs of `k₂ × k₁` operands), plus
    /// 4 GEMMs and one [`Self::apply`] per pass.
    pub fn solve(
        &self,
        tol: f64,
        accept_tol: f64,
        max_iter: usize,
    ) -> Result<(Mat<f64>, Mat<f64>, usize, f64), CoupledError> {
        let (k2, k1) = (self.r.nrows(), self.r.ncols());
        let z = || Mat::<f64>::zeros(k2, k1);
        let bnorm = self.rhs_norm();
        if bnorm == 0.0 {
            return Ok((z(), z(), 0, 0.0));
        }
        let mut w = Work { t: z(), u: z() };
        let (mut p, mut q) = (z(), z());
        let (mut tp, mut tq) = (self.r.clone(), self.rq.clone());
        let (mut dp, mut dq) = (z(), z());
        let mut res = 1.0;
        let mut it = 0;
        while res > tol && it < max_iter {
            let used = self.pcg_rotated(&tp, &tq, 0.5 * tol * bnorm, max_iter - it, &mut w);
            it += used.2;
            self.rotate_out(used.0.as_ref(), dp.as_mut(), &mut w);
            self.rotate_out(used.1.as_ref(), dq.as_mut(), &mut w);
            p += &dp;
            q += &dq;
            let (xp, xq) = self.apply(p.as_ref(), q.as_ref());
            tp = &self.r - &xp;
            tq = &self.rq - &xq;
            let new_res = (tp.norm_l2().powi(2) + tq.norm_l2().powi(2)).sqrt() / bnorm;
            let stalled = new_res.is_nan() || new_res > 0.5 * res || used.2 == 0;
            res = new_res;
            if stalled {
                break;
            }
        }
        if res.is_nan() || res > tol.max(accept_tol) {
            return Err(CoupledError::NotConverged {
                solver: "adjoint-coupled PCG",
                residual: res,
                tol: tol.max(accept_tol),
                iterations: it,
            });
        }
        Ok((p, q, it, res))
    }

    /// PCG in the rotated basis for `𝒜δ = (tp, tq)` (original-basis
    /// right-hand side) from `δ = 0` until the recursive residual norm is at
    /// most `abs_tol` or `max_iter` iterations; returns the rotated `δ` and
    /// the iteration count.
    fn pcg_rotated(
        &self,
        tp: &Mat<f64>,
        tq: &Mat<f64>,
        abs_tol: f64,
        max_iter: usize,
        w: &mut Work,
    ) -> (Mat<f64>, Mat<f64>, usize) {
        let (k2, k1) = (self.r.nrows(), self.r.ncols());
        let z = || Mat::<f64>::zeros(k2, k1);
        let dot = |a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>| -> f64 {
            let mut s = 0.0;
            for j in 0..k1 {
                for i in 0..k2 {
                    s += a[(i, j)] * b[(i, j)] + c[(i, j)] * d[(i, j)];
                }
            }
            s
        };
        let (mut p, mut q) = (z(), z());
        let (mut rp, mut rq) = (z(), z());
        let (mut zp, mut zq) = (z(), z());
        let (mut ap, mut aq) = (z(), z());
        self.rotate_in(tp.as_ref(), rp.as_mut(), w);
        self.rotate_in(tq.as_ref(), rq.as_mut(), w);
        self.precondition(rp.as_ref(), rq.as_ref(), zp.as_mut(), zq.as_mut());
        let mut dp = zp.clone();
        let mut dq = zq.clone();
        let mut rz = dot(&rp, &zp, &rq, &zq);
        let mut it = 0;
        while it < max_iter {
            if dot(&rp, &rp, &rq, &rq).sqrt() <= abs_tol {
                break;
            }
            self.apply_rotated(dp.as_ref(), dq.as_ref(), ap.as_mut(), aq.as_mut(), w);
            let dad = dot(&dp, &ap, &dq, &aq);
            if !(dad > 0.0 && rz > 0.0) {
                break;
            }
            let step = rz / dad;
            // in-place updates: no allocation inside the loop
            for j in 0..k1 {
                for i in 0..k2 {
                    p[(i, j)] += step * dp[(i, j)];
                    q[(i, j)] += step * dq[(i, j)];
                    rp[(i, j)] -= step * ap[(i, j)];
                    rq[(i, j)] -= step * aq[(i, j)];
                }
            }
            self.precondition(rp.as_ref(), rq.as_ref(), zp.as_mut(), zq.as_mut());
            let rz_new = dot(&rp, &zp, &rq, &zq);
            let beta = rz_new / rz;
            rz = rz_new;
            for j in 0..k1 {
                for i in 0..k2 {
                    dp[(i, j)] = zp[(i, j)] + beta * dp[(i, j)];
                    dq[(i, j)] = zq[(i, j)] + beta * dq[(i, j)];
                }
            }
            it += 1;
        }
        (p, q, it)
    }
}
