//! One step of block inverse iteration plus Rayleigh–Ritz in the original
//! pencil `(W, A)`: `X = (W − σA)⁻¹AΦ`, then the `k × k` problem
//! `XᵀWX y = λ XᵀAX y`, `Φ ← X Y`.
//!
//! Why: the Ritz vectors from the Krylov basis carry rounding errors of size
//! ~`ε` in every direction, and `W` amplifies their high-frequency part by up
//! to `λ_max`, which puts a floor under `‖Wφ − λAφ‖`. One application of
//! `(W − σA)⁻¹A` damps the high-frequency error by `(λ_i − σ)/(λ_max − σ)`.

use crate::mass::MassRef;
use crate::shift_invert::ShiftInvert;
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::reborrow::ReborrowMut;
use faer::sparse::SparseColMatRef;
use faer::{Accum, Mat, Par};

/// Replaces `phi` (`n × k`) by the polished vectors, in place; returns
/// `false` if the small projected problem is not SPD, in which case `phi`
/// holds the inverse-iteration images `X` (callers then reject it).
/// Cost: one `k`-column solve, three O(n·k²) products; extra memory
/// O(n·32 + k²) (the caller's `n × k` block is reused for `X`).
pub(crate) fn polish(
    op: &ShiftInvert,
    w: SparseColMatRef<'_, usize, f64>,
    a: MassRef<'_>,
    phi: &mut Mat<f64>,
    par: Par,
) -> bool {
    let (n, k) = (phi.nrows(), phi.ncols());
    let mut mem = op.solve_buffer(k.min(8), par);
    op.apply_in_place(a, phi.as_mut(), &mut mem, par);
    drop(mem);
    let x = &*phi;
    // XᵀWX and XᵀAX by column chunks (workspace n·CHUNK).
    const CHUNK: usize = 32;
    let mut t = Mat::<f64>::zeros(n, CHUNK.min(k));
    let mut gw = Mat::<f64>::zeros(k, k);
    let mut ga = Mat::<f64>::zeros(k, k);
    for j0 in (0..k).step_by(CHUNK) {
        let m = CHUNK.min(k - j0);
        let xc = x.as_ref().subcols(j0, m);
        let mut tc = t.as_mut().subcols_mut(0, m);
        crate::sparse_mul::csc_mul_dense(w, xc, tc.rb_mut());
        matmul(
            gw.as_mut().subcols_mut(j0, m),
            Accum::Replace,
            x.transpose(),
            tc.as_ref(),
            1.0,
            par,
        );
        a.apply(tc.rb_mut(), xc, par);
        matmul(
            ga.as_mut().subcols_mut(j0, m),
            Accum::Replace,
            x.transpose(),
            tc.as_ref(),
            1.0,
            par,
        );
    }
    drop(t);
    let ga = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (ga[(i, j)] + ga[(j, i)]));
    let Some(l) = crate::dense::llt_lower(ga, par) else {
        return false;
    };
    let l = l.as_ref();
    let mut c = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (gw[(i, j)] + gw[(j, i)]));
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut c = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let Some((_, mut y)) = crate::dense::sym_eig(c.as_ref(), par) else {
        return false;
    };
    solve_upper_triangular_in_place(l.transpose(), y.as_mut(), Par::Seq);
    // Φ ← X Y in place, by row chunks.
    const ROWS: usize = 1024;
    let mut tmp = Mat::<f64>::zeros(ROWS.min(n), k);
    for r0 in (0..n).step_by(ROWS) {
        let rows = ROWS.min(n - r0);
        let mut t = tmp.as_mut().subrows_mut(0, rows);
        matmul(
            t.rb_mut(),
            Accum::Replace,
            phi.as_ref().subrows(r0, rows),
            y.as_ref(),
            1.0,
            par,
        );
        phi.as_mut().subrows_mut(r0, rows).copy_from(t.as_ref());
    }
    true
}
