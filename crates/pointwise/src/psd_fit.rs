//! `H̃ = argmin_{H ⪰ 0} ½‖X − H C‖²_F` by accelerated projected gradient
//! (FISTA with adaptive restart), no SDP package.
//!
//! Shapes: `X`, `C` are `k × m`; `H` is `k × k` symmetric positive
//! semi-definite. In Section 7 the matrix `X` is the adjoint estimate
//! `X^A_{X,Y}` and `C = C_{X,Y}` (`k_Y × k_X`),
//! and `H̃` plays the area shape difference `D^A_{Y,X}` of Prop. 3.1
//! (`X^A = D^A C`).
//!
//! # Method and guarantee
//! On symmetric matrices the gradient is `G(H) = ½(H S + S H) − B` with
//! `S = C Cᵀ`, `B = sym(X Cᵀ)`; it is `λ_max(S)`-Lipschitz. Each step is
//! `H ← Π(Y − G(Y)/L)` with `Π` the projection onto the PSD cone (symmetric
//! EVD, negative eigenvalues set to 0), Nesterov momentum, and a gradient
//! restart (O'Donoghue & Candès 2015) when momentum points uphill. The start
//! is the projection of the unconstrained symmetric minimiser (a Lyapunov
//! equation solved in the eigenbasis of `S`).
//!
//! Stopping: the relative proximal-gradient (KKT) residual
//! `r(H) = L‖H − Π(H − G(H)/L)‖_F / max(‖B‖_F, 1e-300)` is `≤ tol`; `r = 0`
//! iff `H` is optimal (`H ⪰ 0`, `G ⪰ 0`, `HG = 0`).

use crate::dense::mul_seq;
use crate::error::{check_finite, PointwiseError};
use dec_operators::sym_eig;
use faer::{Mat, MatRef, Par};

/// Parameters of [`fit_psd`].
#[derive(Clone, Debug, PartialEq)]
pub struct PsdFitParams {
    /// Tolerance on the relative KKT residual `r(H)`. Default `1e-9`.
    pub tol: f64,
    /// Iteration cap; reaching it is an error. Default `20 000`.
    pub max_iter: usize,
    /// Residual evaluated every `check_every` iterations (it costs one EVD).
    /// Default 10.
    pub check_every: usize,
}

impl Default for PsdFitParams {
    fn default() -> Self {
        Self {
            tol: 1e-9,
            max_iter: 20_000,
            check_every: 10,
        }
    }
}

/// Convergence report of [`fit_psd`].
#[derive(Clone, Debug, PartialEq)]
pub struct PsdFitInfo {
    /// FISTA iterations performed (0 if the projected start was optimal).
    pub iterations: usize,
    /// Final relative KKT residual `r(H)` (`≤ tol`).
    pub kkt_residual: f64,
    /// Final objective `½‖X − H C‖²_F`.
    pub objective: f64,
    /// Number of momentum restarts.
    pub restarts: usize,
    /// Smallest eigenvalue of the unconstrained symmetric minimiser
    /// (`≥ 0` means the constraint is inactive).
    pub unconstrained_min_eig: f64,
}

/// The error of a failed EVD in this module.
const EVD_FAILED: PointwiseError = PointwiseError::Decomposition {
    what: "symmetric EVD (PSD fit)",
};

/// `½(a + aᵀ)`, the matrix every EVD of this module decomposes.
fn symmetric_part(a: MatRef<'_, f64>) -> Mat<f64> {
    let k = a.nrows();
    Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

/// `U diag(f(λ)) Uᵀ`.
fn recompose(u: &Mat<f64>, lam: &[f64]) -> Mat<f64> {
    let k = u.nrows();
    let us = Mat::<f64>::from_fn(k, k, |i, j| u[(i, j)] * lam[j]);
    mul_seq(us.as_ref(), u.transpose())
}

/// Projection onto the PSD cone in Frobenius norm.
pub fn project_psd(a: MatRef<'_, f64>) -> Result<Mat<f64>, PointwiseError> {
    let (lam, u) = sym_eig(symmetric_part(a).as_ref(), Par::Seq).ok_or(EVD_FAILED)?;
    let lp: Vec<f64> = lam.iter().map(|&l| l.max(0.0)).collect();
    Ok(recompose(&u, &lp))
}

/// The unconstrained minimiser of `½‖X − H C‖²_F` over symmetric `H`:
/// the minimum-norm solution of `½(H S + S H) = sym(X Cᵀ)`, `S = C Cᵀ`.
///
/// # Errors
/// Size mismatch, NaN, or EVD failure.
pub fn fit_symmetric_unconstrained(
    x: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<Mat<f64>, PointwiseError> {
    check_inputs(x, c)?;
    let (s, b) = normal_terms(x, c);
    lyapunov_solve(&s, &b)
}

fn lyapunov_solve(s: &Mat<f64>, b: &Mat<f64>) -> Result<Mat<f64>, PointwiseError> {
    let k = s.nrows();
    let (sig, u) = sym_eig(symmetric_part(s.as_ref()).as_ref(), Par::Seq).ok_or(EVD_FAILED)?;
    let smax = sig.last().copied().unwrap_or(0.0).max(0.0);
    let bp = mul_seq(mul_seq(u.transpose(), b.as_ref()).as_ref(), u.as_ref());
    let hp = Mat::<f64>::from_fn(k, k, |i, j| {
        let d = 0.5 * (sig[i] + sig[j]);
        if d > 1e-14 * smax {
            bp[(i, j)] / d
        } else {
            0.0
        }
    });
    Ok(mul_seq(
        mul_seq(u.as_ref(), hp.as_ref()).as_ref(),
        u.transpose(),
    ))
}

fn normal_terms(x: MatRef<'_, f64>, c: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>) {
    let s = mul_seq(c, c.transpose());
    let xc = mul_seq(x, c.transpose());
    let k = s.nrows();
    let b = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (xc[(i, j)] + xc[(j, i)]));
    (s, b)
}

fn check_inputs(x: MatRef<'_, f64>, c: MatRef<'_, f64>) -> Result<(), PointwiseError> {
    if x.nrows() != c.nrows() {
        return Err(PointwiseError::DimensionMismatch {
            what: "X rows vs C rows",
            expected: c.nrows(),
            got: x.nrows(),
        });
    }
    if x.ncols() != c.ncols() {
        return Err(PointwiseError::DimensionMismatch {
            what: "X cols vs C cols",
            expected: c.ncols(),
            got: x.ncols(),
        });
    }
    if c.nrows() == 0 || c.ncols() == 0 {
        return Err(PointwiseError::Empty {
            what: "C (PSD fit)",
        });
    }
    check_finite(x, "X (PSD fit)")?;
    check_finite(c, "C (PSD fit)")
}

fn gradient(h: &Mat<f64>, s: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    let hs = mul_seq(h.as_ref(), s.as_ref());
    let k = h.nrows();
    Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (hs[(i, j)] + hs[(j, i)]) - b[(i, j)])
}

fn objective(x: MatRef<'_, f64>, c: MatRef<'_, f64>, h: &Mat<f64>) -> f64 {
    let r = mul_seq(h.as_ref(), c);
    let mut acc = 0.0;
    for j in 0..r.ncols() {
        for i in 0..r.nrows() {
            acc += (x[(i, j)] - r[(i, j)]).powi(2);
        }
    }
    0.5 * acc
}

fn step(y: &Mat<f64>, g: &Mat<f64>, inv_l: f64) -> Result<Mat<f64>, PointwiseError> {
    let k = y.nrows();
    let z = Mat::<f64>::from_fn(k, k, |i, j| y[(i, j)] - inv_l * g[(i, j)]);
    project_psd(z.as_ref())
}

fn frob(a: &Mat<f64>) -> f64 {
    a.norm_l2()
}

/// Solves `H̃ = argmin_{H ⪰ 0} ½‖X − H C‖²_F` (`X`, `C`: `k × m`; `H̃`:
/// `k × k`), see the module docs for the method and the guarantee.
///
/// # Errors
/// [`PointwiseError::DimensionMismatch`], [`PointwiseError::NonFinite`],
/// [`PointwiseError::Empty`] for bad input;
/// [`PointwiseError::NotConverged`] if `r(H) > tol` after `max_iter`.
///
/// # Performance
/// O(k²·m) setup, then O(k³) per iteration (one EVD + one GEMM).
pub fn fit_psd(
    x: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    params: &PsdFitParams,
) -> Result<(Mat<f64>, PsdFitInfo), PointwiseError> {
    check_inputs(x, c)?;
    let (s, b) = normal_terms(x, c);
    let lip = sym_eig(symmetric_part(s.as_ref()).as_ref(), Par::Seq)
        .ok_or(EVD_FAILED)?
        .0
        .last()
        .copied()
        .unwrap_or(0.0);
    let bnorm = frob(&b).max(1e-300);
    let h_unc = lyapunov_solve(&s, &b)?;
    let unconstrained_min_eig = sym_eig(symmetric_part(h_unc.as_ref()).as_ref(), Par::Seq)
        .ok_or(EVD_FAILED)?
        .0
        .first()
        .copied()
        .unwrap_or(0.0);
    let mut h = project_psd(h_unc.as_ref())?;
    if lip.is_nan() || lip <= 0.0 {
        // C = 0: every H is optimal; H = 0 is the minimum-norm one.
        let z = Mat::<f64>::zeros(h.nrows(), h.ncols());
        let obj = objective(x, c, &z);
        return Ok((
            z,
            PsdFitInfo {
                iterations: 0,
                kkt_residual: 0.0,
                objective: obj,
                restarts: 0,
                unconstrained_min_eig,
            },
        ));
    }
    let inv_l = 1.0 / lip;
    let residual = |h: &Mat<f64>| -> Result<f64, PointwiseError> {
        let g = gradient(h, &s, &b);
        let p = step(h, &g, inv_l)?;
        let k = h.nrows();
        let d = Mat::<f64>::from_fn(k, k, |i, j| h[(i, j)] - p[(i, j)]);
        Ok(lip * frob(&d) / bnorm)
    };
    let mut r = residual(&h)?;
    let mut y = h.clone();
    let mut t = 1.0f64;
    let mut it = 0usize;
    let mut restarts = 0usize;
    let every = params.check_every.max(1);
    while r > params.tol && it < params.max_iter {
        let g = gradient(&y, &s, &b);
        let h_new = step(&y, &g, inv_l)?;
        let t_new = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
        let k = h.nrows();
        // Gradient restart: <y − h_new, h_new − h> > 0 means momentum is uphill.
        let mut dot = 0.0;
        for j in 0..k {
            for i in 0..k {
                dot += (y[(i, j)] - h_new[(i, j)]) * (h_new[(i, j)] - h[(i, j)]);
            }
        }
        if dot > 0.0 {
            restarts += 1;
            t = 1.0;
            y = h_new.clone();
        } else {
            let beta = (t - 1.0) / t_new;
            y = Mat::<f64>::from_fn(k, k, |i, j| {
                h_new[(i, j)] + beta * (h_new[(i, j)] - h[(i, j)])
            });
            t = t_new;
        }
        h = h_new;
        it += 1;
        if it % every == 0 || it == params.max_iter {
            r = residual(&h)?;
        }
    }
    if r > params.tol {
        return Err(PointwiseError::NotConverged {
            solver: "FISTA PSD fit",
            iterations: it,
            residual: r,
            tolerance: params.tol,
        });
    }
    let obj = objective(x, c, &h);
    Ok((
        h,
        PsdFitInfo {
            iterations: it,
            kkt_residual: r,
            objective: obj,
            restarts,
            unconstrained_min_eig,
        },
    ))
}
