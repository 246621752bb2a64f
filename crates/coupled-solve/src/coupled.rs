//! The adjoint-regularised bidirectional problem of paper §5, solved
//! exactly (to a guaranteed relative optimality residual).
//!
//! # Energy (our convention, shape 1 = paper's M, shape 2 = N)
//! Unknowns `C₁₂` (`k₂ × k₁`, `L²(1) → L²(2)`) and `C₂₁` (`k₁ × k₂`):
//!
//! ```text
//! E₁ = ‖C₁₂F − G‖² + α‖Δ₂C₁₂ − C₁₂Δ₁‖²
//! E₂ = ‖C₂₁G − F‖² + α‖Δ₁C₂₁ − C₂₁Δ₂‖²
//! E₃ = β‖C₁₂ − C₂₁ᵀ‖² + γ‖Δ₂C₁₂ − C₂₁ᵀΔ₁‖²
//! ```
//!
//! `C₂₁ᵀ = X^A(C₂₁)` is the area adjoint of `C₂₁` and
//! `Δ₂C₁₂ − C₂₁ᵀΔ₁ = Δ₂(C₁₂ − X^C(C₂₁))` on `H¹₀`, so `E₃` pulls each map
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
//! soon as `E₁`, `E₂` are) and solved by preconditioned CG with the
//! matrix-free operator above (O(k³) per iteration). The preconditioner is
//! the exact inverse of 𝒜 with the `Q`-block `M₂ ⊗ I + diag(c)` replaced by a
//! diagonal `e` with the same inverse diagonal
//! (`e_{ij} = 1/[(M₂ + diag c_{·j})⁻¹]_{ii}`): per row `i` a `k₁ × k₁` Schur
//! complement `M₁ + diag(a − b²/e)`, Cholesky-factored once. It is exact for
//! the `β`, `γ` pairing (however large `β` is) and for `E₁`; CG only has to
//! resolve the off-diagonal part of the `Q`-block. Iteration counts therefore
//! grow when `β` is moderate and `α` tiny (see Performance below).

use crate::params::Effective;
use crate::problem::{commutator_weights, PairData};
use crate::CoupledError;
use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, MatRef, Side};
use serde::Serialize;

/// What a coupled solve achieved.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolveInfo {
    /// CG iterations.
    pub iterations: usize,
    /// Relative optimality residual `‖∇E‖ / ‖∇E(0)‖`, recomputed from scratch
    /// at the solution (not the recursive CG estimate).
    pub relative_residual: f64,
    /// Energy `E₁ + E₂ + E₃` at the solution.
    pub energy: f64,
}

/// The operator 𝒜 of the normal equations, its right-hand side and the
/// row-Schur preconditioner. Reusable for several right-hand sides.
pub struct AdjointSystem {
    m1: Mat<f64>,
    m2: Mat<f64>,
    r: Mat<f64>,
    /// `αD + β + γλ₂ᵢ²`
    a: Mat<f64>,
    /// `αD + β + γλ₁ⱼ²`
    c: Mat<f64>,
    /// `−(β + γλ₂ᵢλ₁ⱼ)`
    b: Mat<f64>,
    /// `1 / [(M₂ + diag c_{·j})⁻¹]_{ii}`
    e: Mat<f64>,
    rows: Vec<Llt<f64>>,
}

impl AdjointSystem {
    /// Assembles the system for `data` with effective weights `eff`.
    ///
    /// # Errors
    /// [`CoupledError::Singular`] if a preconditioner block cannot be
    /// factored even after a relative ridge of 1e-12.
    ///
    /// # Performance
    /// O(k²·d + k₂·k₁³).
    pub fn new(data: &PairData<'_>, eff: &Effective) -> Result<Self, CoupledError> {
        let (k1, k2) = (data.k1(), data.k2());
        let w = eff.weights;
        let (l1, l2) = (&eff.lambda_1, &eff.lambda_2);
        let m1 = data.f * data.f.transpose();
        let m2 = data.g * data.g.transpose();
        let r = data.g * data.f.transpose();
        let d = commutator_weights(l1, l2);
        let a = Mat::from_fn(k2, k1, |i, j| {
            w.alpha * d[(i, j)] + w.beta + w.gamma * l2[i] * l2[i]
        });
        let c = Mat::from_fn(k2, k1, |i, j| {
            w.alpha * d[(i, j)] + w.beta + w.gamma * l1[j] * l1[j]
        });
        let b = Mat::from_fn(k2, k1, |i, j| -(w.beta + w.gamma * l2[i] * l1[j]));
        // e_ij = 1 / [(M₂ + diag c_{·j})⁻¹]_ii: the diagonal approximation of
        // the Q-block that has the right inverse diagonal (softness) per entry.
        let mut e = Mat::<f64>::zeros(k2, k1);
        {
            let mut t = Mat::<f64>::zeros(k2, k2);
            let eye = Mat::<f64>::identity(k2, k2);
            for j in 0..k1 {
                t.copy_from(&m2);
                for i in 0..k2 {
                    t[(i, i)] += c[(i, j)];
                }
                match t.llt(Side::Lower) {
                    Ok(l) => {
                        let inv = l.solve(&eye);
                        for i in 0..k2 {
                            e[(i, j)] = if inv[(i, i)] > 0.0 {
                                1.0 / inv[(i, i)]
                            } else {
                                0.0
                            };
                        }
                    }
                    Err(_) => {
                        for i in 0..k2 {
                            e[(i, j)] = m2[(i, i)] + c[(i, j)];
                        }
                    }
                }
            }
        }
        let scale =
            (0..k1).map(|j| m1[(j, j)]).fold(0.0f64, f64::max) + a.norm_max().max(e.norm_max());
        let mut rows = Vec::with_capacity(k2);
        let mut s = Mat::<f64>::zeros(k1, k1);
        for i in 0..k2 {
            s.copy_from(&m1);
            for j in 0..k1 {
                let eij = e[(i, j)];
                let schur = if eij > 0.0 {
                    a[(i, j)] - b[(i, j)] * b[(i, j)] / eij
                } else {
                    a[(i, j)]
                };
                s[(j, j)] += schur.max(0.0);
            }
            let llt = match s.llt(Side::Lower) {
                Ok(l) => l,
                Err(_) => {
                    for j in 0..k1 {
                        s[(j, j)] += 1e-12 * scale.max(f64::MIN_POSITIVE);
                    }
                    s.llt(Side::Lower).map_err(|_| CoupledError::Singular {
                        what: "adjoint preconditioner row block",
                    })?
                }
            };
            rows.push(llt);
        }
        Ok(Self {
            m1,
            m2,
            r,
            a,
            c,
            b,
            e,
            rows,
        })
    }

    /// `(𝒜_P, 𝒜_Q)` applied to `(P, Q)` (both `k₂ × k₁`). O(k₁k₂(k₁ + k₂)).
    pub fn apply(&self, p: MatRef<'_, f64>, q: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>) {
        let mut ap = p * &self.m1;
        let mut aq = &self.m2 * q;
        for j in 0..p.ncols() {
            for i in 0..p.nrows() {
                ap[(i, j)] += self.a[(i, j)] * p[(i, j)] + self.b[(i, j)] * q[(i, j)];
                aq[(i, j)] += self.c[(i, j)] * q[(i, j)] + self.b[(i, j)] * p[(i, j)];
            }
        }
        (ap, aq)
    }

    /// The right-hand side `R = G Fᵀ` (same for both blocks).
    pub fn rhs(&self) -> MatRef<'_, f64> {
        self.r.as_ref()
    }

    /// Preconditioner: exact inverse of 𝒜 with `M₂` replaced by `diag(M₂)`.
    fn precondition(&self, rp: &Mat<f64>, rq: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
        let (k2, k1) = (rp.nrows(), rp.ncols());
        let mut zp = Mat::<f64>::zeros(k2, k1);
        let mut zq = Mat::<f64>::zeros(k2, k1);
        let mut v = Mat::<f64>::zeros(k1, 1);
        for i in 0..k2 {
            for j in 0..k1 {
                let eij = self.e[(i, j)];
                let t = if eij > 0.0 {
                    self.b[(i, j)] * rq[(i, j)] / eij
                } else {
                    0.0
                };
                v[(j, 0)] = rp[(i, j)] - t;
            }
            self.rows[i].solve_in_place(v.as_mut());
            for j in 0..k1 {
                zp[(i, j)] = v[(j, 0)];
                let eij = self.e[(i, j)];
                zq[(i, j)] = if eij > 0.0 {
                    (rq[(i, j)] - self.b[(i, j)] * v[(j, 0)]) / eij
                } else {
                    0.0
                };
            }
        }
        (zp, zq)
    }

    /// Relative optimality residual `‖𝒜(P,Q) − (R,R)‖ / ‖(R,R)‖`.
    pub fn relative_residual(&self, p: MatRef<'_, f64>, q: MatRef<'_, f64>) -> f64 {
        let (ap, aq) = self.apply(p, q);
        let num = ((&ap - &self.r).norm_l2().powi(2) + (&aq - &self.r).norm_l2().powi(2)).sqrt();
        let den = 2f64.sqrt() * self.r.norm_l2();
        if den > 0.0 {
            num / den
        } else {
            num
        }
    }

    /// Preconditioned CG from a zero start to relative residual `tol`.
    ///
    /// # Errors
    /// [`CoupledError::NotConverged`] if the recomputed relative residual at
    /// exit exceeds `tol`.
    pub fn solve(
        &self,
        tol: f64,
        max_iter: usize,
    ) -> Result<(Mat<f64>, Mat<f64>, usize, f64), CoupledError> {
        let (k2, k1) = (self.r.nrows(), self.r.ncols());
        let dot = |a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>| -> f64 {
            let mut s = 0.0;
            for j in 0..k1 {
                for i in 0..k2 {
                    s += a[(i, j)] * b[(i, j)] + c[(i, j)] * d[(i, j)];
                }
            }
            s
        };
        let mut p = Mat::<f64>::zeros(k2, k1);
        let mut q = Mat::<f64>::zeros(k2, k1);
        let mut rp = self.r.clone();
        let mut rq = self.r.clone();
        let bnorm = 2f64.sqrt() * self.r.norm_l2();
        if bnorm == 0.0 {
            return Ok((p, q, 0, 0.0));
        }
        let (mut zp, mut zq) = self.precondition(&rp, &rq);
        let mut dp = zp.clone();
        let mut dq = zq.clone();
        let mut rz = dot(&rp, &zp, &rq, &zq);
        let mut it = 0;
        while it < max_iter {
            let rnorm = dot(&rp, &rp, &rq, &rq).sqrt();
            if rnorm <= 0.5 * tol * bnorm {
                // confirm with a freshly computed residual
                if self.relative_residual(p.as_ref(), q.as_ref()) <= tol {
                    break;
                }
                let (ap, aq) = self.apply(p.as_ref(), q.as_ref());
                rp = &self.r - &ap;
                rq = &self.r - &aq;
                (zp, zq) = self.precondition(&rp, &rq);
                dp = zp.clone();
                dq = zq.clone();
                rz = dot(&rp, &zp, &rq, &zq);
            }
            let (ap, aq) = self.apply(dp.as_ref(), dq.as_ref());
            let dad = dot(&dp, &ap, &dq, &aq);
            if dad <= 0.0 {
                break;
            }
            let step = rz / dad;
            p += faer::Scale(step) * &dp;
            q += faer::Scale(step) * &dq;
            rp -= faer::Scale(step) * &ap;
            rq -= faer::Scale(step) * &aq;
            (zp, zq) = self.precondition(&rp, &rq);
            let rz_new = dot(&rp, &zp, &rq, &zq);
            let beta = rz_new / rz;
            rz = rz_new;
            dp = &zp + faer::Scale(beta) * &dp;
            dq = &zq + faer::Scale(beta) * &dq;
            it += 1;
        }
        let res = self.relative_residual(p.as_ref(), q.as_ref());
        if res > tol {
            return Err(CoupledError::NotConverged {
                solver: "adjoint-coupled PCG",
                residual: res,
                tol,
                iterations: it,
            });
        }
        Ok((p, q, it, res))
    }
}

/// `E₁ + E₂ + E₃` at `C₁₂` (`k₂ × k₁`), `C₂₁` (`k₁ × k₂`). O(k²·d).
pub fn adjoint_energy(
    data: &PairData<'_>,
    eff: &Effective,
    c12: MatRef<'_, f64>,
    c21: MatRef<'_, f64>,
) -> f64 {
    let w = eff.weights;
    let (l1, l2) = (&eff.lambda_1, &eff.lambda_2);
    let e1 = (c12 * data.f - data.g).norm_l2().powi(2);
    let e2 = (c21 * data.g - data.f).norm_l2().powi(2);
    let mut reg = 0.0;
    for i in 0..data.k2() {
        for j in 0..data.k1() {
            let (p, q) = (c12[(i, j)], c21[(j, i)]);
            let dd = (l2[i] - l1[j]).powi(2);
            reg += w.alpha * dd * (p * p + q * q)
                + w.beta * (p - q).powi(2)
                + w.gamma * (l2[i] * p - q * l1[j]).powi(2);
        }
    }
    e1 + e2 + reg
}

/// Exact minimiser of `E₁ + E₂ + E₃` (see module docs): returns `C₁₂`
/// (`k₂ × k₁`), `C₂₁` (`k₁ × k₂`) and [`SolveInfo`]. Guarantees
/// `‖∇E‖/‖∇E(0)‖ ≤ tol` or returns [`CoupledError::NotConverged`].
///
/// # Errors
/// See [`AdjointSystem::new`], [`AdjointSystem::solve`].
///
/// # Performance
/// O(k₁k₂³ + k₂k₁³) setup + O(k₁k₂(k₁+k₂)) per CG iteration. Measured
/// (`cargo bench -p coupled-solve --bench coupled_solve`, synthetic 20
/// descriptors): with the paper's raw weights (large β) 6 iterations, ≈ 9 ms
/// at 60 × 60 and ≈ 39 ms at 100 × 100; with the scale-free defaults (small
/// α, moderate β) ≈ 400 / 1100 iterations, ≈ 135 ms / 1.2 s — the iteration
/// count is set by the conditioning of the descriptor-free directions.
pub fn solve_adjoint_coupled(
    data: &PairData<'_>,
    eff: &Effective,
    tol: f64,
    max_iter: usize,
) -> Result<(Mat<f64>, Mat<f64>, SolveInfo), CoupledError> {
    let sys = AdjointSystem::new(data, eff)?;
    let (p, q, iterations, relative_residual) = sys.solve(tol, max_iter)?;
    let c21 = q.transpose().to_owned();
    let energy = adjoint_energy(data, eff, p.as_ref(), c21.as_ref());
    Ok((
        p,
        c21,
        SolveInfo {
            iterations,
            relative_residual,
            energy,
        },
    ))
}
