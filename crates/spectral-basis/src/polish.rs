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
use crate::verify::{check_pairs, PairCheck};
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
/// Cost: one `k`-column solve, two O(n·k²/2) Gram products and one O(n·k²); extra memory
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
    // Lower triangles of XᵀWX and XᵀAX by column chunks (workspace
    // n·CHUNK): chunk `j0..j0+m` needs rows `j0..k` only, half the flops
    // of the full products.
    const CHUNK: usize = 32;
    let mut t = Mat::<f64>::zeros(n, CHUNK.min(k));
    let mut gw = Mat::<f64>::zeros(k, k);
    let mut ga = Mat::<f64>::zeros(k, k);
    for j0 in (0..k).step_by(CHUNK) {
        let m = CHUNK.min(k - j0);
        let xc = x.as_ref().subcols(j0, m);
        let xl = x.as_ref().subcols(j0, k - j0);
        let mut tc = t.as_mut().subcols_mut(0, m);
        // `W` is symmetric: `Wᵀ X = W X`.
        crate::sparse_mul::csc_tmul_dense(w, xc, tc.rb_mut());
        matmul(
            gw.as_mut().submatrix_mut(j0, j0, k - j0, m),
            Accum::Replace,
            xl.transpose(),
            tc.as_ref(),
            1.0,
            par,
        );
        a.apply(tc.rb_mut(), xc, par);
        matmul(
            ga.as_mut().submatrix_mut(j0, j0, k - j0, m),
            Accum::Replace,
            xl.transpose(),
            tc.as_ref(),
            1.0,
            par,
        );
    }
    drop(t);
    let lower = |g: &Mat<f64>, i: usize, j: usize| g[(i.max(j), i.min(j))];
    let ga = Mat::<f64>::from_fn(k, k, |i, j| lower(&ga, i, j));
    let Some(l) = crate::dense::llt_lower(ga, par) else {
        return false;
    };
    let l = l.as_ref();
    let mut c = Mat::<f64>::from_fn(k, k, |i, j| lower(&gw, i, j));
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut c = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let Some((_, mut y)) = crate::dense::sym_eig(c.as_ref(), par) else {
        return false;
    };
    solve_upper_triangular_in_place(l.transpose(), y.as_mut(), Par::Seq);
    // Φ ← X Y in place, by row chunks.
    const ROWS: usize = 256;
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

/// A column is an outlier when its residual exceeds this multiple of the
/// median residual.
const OUTLIER_FACTOR: f64 = 10.0;
/// Neighbours within this relative eigenvalue gap join an outlier's group
/// (a Rayleigh–Ritz step can only separate vectors of a near-degenerate
/// cluster when the whole cluster is in the subspace).
const CLUSTER_RGAP: f64 = 1e-2;

/// Columns to polish again: every column whose residual exceeds
/// [`OUTLIER_FACTOR`] × the median, grown to the contiguous run (in the
/// ascending `lambda` order of `phi`) of neighbours within
/// [`CLUSTER_RGAP`]. Returns sorted indices (empty: nothing to do).
/// Cost O(k log k).
pub(crate) fn outlier_columns(residuals: &[f64], lambda: &[f64]) -> Vec<usize> {
    let k = residuals.len();
    if k < 3 {
        return Vec::new();
    }
    let mut sorted = residuals.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[k / 2];
    let mut take = vec![false; k];
    for i in 0..k {
        if residuals[i].is_nan() || residuals[i] <= OUTLIER_FACTOR * median {
            continue;
        }
        take[i] = true;
        let near = |a: f64, b: f64| (a - b).abs() <= CLUSTER_RGAP * a.abs().max(b.abs());
        let mut j = i;
        while j > 0 && near(lambda[j - 1], lambda[j]) {
            j -= 1;
            take[j] = true;
        }
        let mut j = i;
        while j + 1 < k && near(lambda[j + 1], lambda[j]) {
            j += 1;
            take[j] = true;
        }
    }
    (0..k).filter(|&i| take[i]).collect()
}

/// A second [`polish`] step on the [`outlier_columns`] of `phi` only
/// (`phi` `n × k` in ascending-λ order, `chk` its check): the columns and
/// their entries in `chk` are replaced when the worst residual of the group
/// improves. Why: the residual floor of one polish step is uneven — on
/// FAUST tr_reg_000 at k = 200 the median residual is 9.9e-12 but a
/// near-degenerate cluster (λ ≈ 863–875) sits at 2.4e-10; a second step on
/// those few columns brings them to ~1e-10 for a small fraction of a full
/// step. Cost O(n·s²) and an `s`-column solve for `s` selected columns.
pub(crate) fn repolish_outliers(
    op: &ShiftInvert,
    w: SparseColMatRef<'_, usize, f64>,
    a: MassRef<'_>,
    phi: &mut Mat<f64>,
    chk: &mut PairCheck,
    lambda_floor: f64,
    par: Par,
) {
    let sub = outlier_columns(&chk.residuals, &chk.lambda);
    if sub.is_empty() || sub.len() == phi.ncols() {
        return;
    }
    let mut ps = Mat::<f64>::from_fn(phi.nrows(), sub.len(), |i, j| phi[(i, sub[j])]);
    if !polish(op, w, a, &mut ps, par) {
        return;
    }
    let c = check_pairs(w, a, ps.as_ref(), lambda_floor, par);
    let before = sub.iter().map(|&i| chk.residuals[i]).fold(0.0, f64::max);
    let after = c.residuals.iter().cloned().fold(0.0, f64::max);
    if after.is_nan() || after >= before {
        return;
    }
    for (j, &i) in sub.iter().enumerate() {
        phi.col_mut(i).copy_from(ps.col(j));
        chk.lambda[i] = c.lambda[j];
        chk.residuals[i] = c.residuals[j];
        chk.norm_ratio[i] = c.norm_ratio[j];
    }
    chk.refresh_relative(lambda_floor);
}

#[cfg(test)]
mod tests {
    use super::outlier_columns;

    #[test]
    fn outliers_grow_to_their_near_degenerate_cluster() {
        let lambda = [1.0, 2.0, 3.0, 100.0, 100.5, 100.9, 200.0, 300.0];
        let mut res = [1e-12; 8];
        // One member of the cluster {100, 100.5, 100.9} is bad.
        res[4] = 5e-11;
        assert_eq!(outlier_columns(&res, &lambda), vec![3, 4, 5]);
        // Below 10 × median: nothing.
        res[4] = 9e-12;
        assert!(outlier_columns(&res, &lambda).is_empty());
        // An isolated outlier stays alone.
        res[7] = 1e-9;
        assert_eq!(outlier_columns(&res, &lambda), vec![7]);
    }
}
