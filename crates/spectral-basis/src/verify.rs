//! A-posteriori checks of an eigenbasis: Rayleigh quotients, residuals and
//! `A`-orthonormality, computed from the original `W` and `A`.

use crate::mass::MassRef;
use faer::linalg::matmul::matmul;
use faer::sparse::SparseColMatRef;
use faer::{Accum, Mat, MatRef, Par};

/// Result of [`check_pairs`].
pub(crate) struct PairCheck {
    /// Rayleigh quotients `λ_i = φᵀWφ / φᵀAφ`.
    pub lambda: Vec<f64>,
    /// `r_i = ‖Wφ − λAφ‖ / ‖Aφ‖`.
    pub residuals: Vec<f64>,
    /// `ρ_i = r_i / λ_ref`.
    pub relative: Vec<f64>,
    /// `‖φ_i‖₂ / ‖Aφ_i‖₂` (units 1/area): converts an absolute rounding
    /// error in `Wφ_i` into the residual's units (see [`Conditioning`]).
    pub norm_ratio: Vec<f64>,
}

/// Rayleigh quotients and residuals of the columns of `phi` (`n × k`).
/// `λ_ref = max(max_i |λ_i|, lambda_floor)`, `lambda_floor` typically `1/area`.
/// Cost O(nnz(W)·k + n·k).
pub(crate) fn check_pairs(
    w: SparseColMatRef<'_, usize, f64>,
    a: MassRef<'_>,
    phi: MatRef<'_, f64>,
    lambda_floor: f64,
    par: Par,
) -> PairCheck {
    let (n, k) = (phi.nrows(), phi.ncols());
    // Column chunks keep the workspace at 2·n·CHUNK doubles.
    const CHUNK: usize = 16;
    let mut wp = Mat::<f64>::zeros(n, CHUNK.min(k));
    let mut ap = Mat::<f64>::zeros(n, CHUNK.min(k));
    let mut lambda = Vec::with_capacity(k);
    let mut residuals = Vec::with_capacity(k);
    let mut norm_ratio = Vec::with_capacity(k);
    for j in 0..k {
        let jj = j % CHUNK;
        if jj == 0 {
            let m = CHUNK.min(k - j);
            let blk = phi.subcols(j, m);
            // `W` is symmetric: `Wᵀ X = W X`.
            crate::sparse_mul::csc_tmul_dense(w, blk, wp.as_mut().subcols_mut(0, m));
            a.apply(ap.as_mut().subcols_mut(0, m), blk, par);
        }
        let (p, wc, ac) = (phi.col(j), wp.col(jj), ap.col(jj));
        let pw = lane_sum(n, |i| p[i] * wc[i]);
        let pa = lane_sum(n, |i| p[i] * ac[i]);
        let l = pw / pa;
        let rr = lane_sum(n, |i| {
            let d = wc[i] - l * ac[i];
            d * d
        });
        let aa = lane_sum(n, |i| ac[i] * ac[i]);
        let pp = lane_sum(n, |i| p[i] * p[i]);
        lambda.push(l);
        residuals.push((rr / aa).sqrt());
        norm_ratio.push((pp / aa).sqrt());
    }
    let mut chk = PairCheck {
        lambda,
        residuals,
        relative: Vec::new(),
        norm_ratio,
    };
    chk.refresh_relative(lambda_floor);
    chk
}

impl PairCheck {
    /// Recomputes `relative` from `lambda` and `residuals` (after some
    /// columns were replaced). Cost O(k).
    pub fn refresh_relative(&mut self, lambda_floor: f64) {
        let lref = self.lambda.iter().fold(lambda_floor, |m, l| m.max(l.abs()));
        self.relative = self.residuals.iter().map(|r| r / lref).collect();
    }
}

/// `Σ_{i<n} f(i)` in four interleaved partial sums (lane `i mod 4`), added
/// as `(s0 + s1) + (s2 + s3)`: a fixed order (deterministic), and four
/// independent dependency chains instead of one.
#[inline]
fn lane_sum(n: usize, f: impl Fn(usize) -> f64) -> f64 {
    let mut s = [0.0f64; 4];
    let full = n - n % 4;
    for i in (0..full).step_by(4) {
        s[0] += f(i);
        s[1] += f(i + 1);
        s[2] += f(i + 2);
        s[3] += f(i + 3);
    }
    for i in full..n {
        s[i - full] += f(i);
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

/// `max_ij |(ΦᵀAΦ − I)_ij|`, over the lower triangle `i ≥ j` of the
/// (symmetric) Gram matrix. Cost O(n·k²/2).
pub(crate) fn orthonormality_error(a: MassRef<'_>, phi: MatRef<'_, f64>, par: Par) -> f64 {
    let (n, k) = (phi.nrows(), phi.ncols());
    // G[j0.., j0..j0+m] = Φ[:, j0..]ᵀ (AΦ)_c over column chunks of AΦ:
    // workspace n·CHUNK, only the lower triangle is formed.
    const CHUNK: usize = 32;
    let mut ap = Mat::<f64>::zeros(n, CHUNK.min(k));
    let mut g = Mat::<f64>::zeros(k, k);
    for j0 in (0..k).step_by(CHUNK) {
        let m = CHUNK.min(k - j0);
        a.apply(ap.as_mut().subcols_mut(0, m), phi.subcols(j0, m), par);
        matmul(
            g.as_mut().submatrix_mut(j0, j0, k - j0, m),
            Accum::Replace,
            phi.subcols(j0, k - j0).transpose(),
            ap.as_ref().subcols(0, m),
            1.0,
            par,
        );
    }
    let mut dev = 0.0f64;
    for j in 0..k {
        for i in j..k {
            let e = g[(i, j)] - if i == j { 1.0 } else { 0.0 };
            dev = dev.max(e.abs());
        }
    }
    if dev.is_nan() {
        f64::INFINITY
    } else {
        dev
    }
}

/// The quantities that bound the residual attainable in floating point for
/// a pair `(λ, φ)` of the pencil `(W, A)` computed with a factor of
/// `K = W − σA`:
///
/// - evaluating `Wφ − λAφ` in `f64` errs by about
///   `ε·(‖W‖ + |λ|‖A‖)·‖φ‖` (the residual cannot be checked below that);
/// - the polishing step solves with the factor, whose normwise backward
///   error `η` ([`crate::shift_invert::ShiftInvert::backward_error`],
///   measured) leaves about `η·‖K‖·‖φ‖` in the polished vector's
///   residual (`K = W − σA`). (The factor `I − (λ−σ)AK⁻¹` applied to that
///   error can amplify it by up to `|λ|/|σ|` in the directions of the
///   smallest eigenvalues; measured, it does not: with `σ = −10⁻⁵` on the
///   tiny FAUST fixture, `|λ_k|/|σ| ≈ 10⁷`, the residuals still reach
///   1e-10, so the bound would only license sloppy results.)
///
/// Both are absolute errors in `Wφ`; dividing by `‖Aφ‖` gives residual
/// units ([`PairCheck::norm_ratio`]). Norms are `∞`-norms (max absolute
/// row sums, an upper bound of the symmetric matrices' 2-norms).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Conditioning {
    /// `‖W‖_∞`.
    pub w_norm: f64,
    /// `‖A‖_∞`.
    pub a_norm: f64,
    /// The shift `σ` of the factor used for polishing (`0`: no factor).
    pub sigma: f64,
    /// Measured backward error of one solve with that factor (`ε` when
    /// there is none).
    pub eta: f64,
}

impl Conditioning {
    /// `‖W‖_∞`, `‖A‖_∞` of the pencil; `sigma = 0`, `eta = ε` until a
    /// factor is known. Cost O(nnz(W) + nnz(A)).
    pub fn of(w: SparseColMatRef<'_, usize, f64>, a: MassRef<'_>) -> Self {
        Self {
            w_norm: inf_norm(w),
            a_norm: match a {
                MassRef::Diagonal(d) => d.iter().fold(0.0, |m, v| m.max(v.abs())),
                MassRef::Sparse(m) => inf_norm(m),
            },
            sigma: 0.0,
            eta: f64::EPSILON,
        }
    }

    /// Attainable residual `r` (units of `λ`, like
    /// [`PairCheck::residuals`]) of a pair with eigenvalue `lambda` and
    /// [`PairCheck::norm_ratio`] `norm_ratio`: the rounding estimate of the
    /// type docs, without a safety factor. Cost O(1).
    pub fn floor(&self, lambda: f64, norm_ratio: f64) -> f64 {
        let l = lambda.abs();
        let s = self.sigma.abs();
        let eval = f64::EPSILON * (self.w_norm + l * self.a_norm);
        let solve = self.eta * (self.w_norm + s * self.a_norm);
        (eval + solve) * norm_ratio
    }
}

/// `max_i Σ_j |m_ij|` of a CSC matrix (for the symmetric matrices here,
/// equal to the max absolute column sum). Cost O(nnz).
fn inf_norm(m: SparseColMatRef<'_, usize, f64>) -> f64 {
    (0..m.ncols())
        .map(|j| m.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
