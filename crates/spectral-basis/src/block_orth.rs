//! Block orthonormalisation in the `A`-inner product: CGS2 against the
//! existing basis (selective: one pass, whose update is skipped when the
//! measured coefficients are negligible), then CholQR/CholQR2 inside the
//! block, with a column-wise fallback (and random replacement) when the
//! block is rank deficient.

use crate::mass::MassRef;
use faer::linalg::matmul::matmul;
use faer::reborrow::{IntoConst, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Relative norm below which a column counts as linearly dependent.
const DEPENDENT: f64 = 1e-10;
/// CholQR is abandoned when `min L_jj / max L_jj` falls below this.
const CHOLQR_MIN_RCOND: f64 = 1e-6;
/// The second CholQR pass is skipped when the first factor has
/// `max L_jj / min L_jj ≤` this: one pass leaves an orthogonality defect of
/// about `ε·κ(z)²`, and the diagonal ratio of `L` estimates `κ(z)` (a lower
/// bound; the final `ΦᵀAΦ` check in `eigsh` guards the result either way).
const CHOLQR_ONE_PASS_COND: f64 = 10.0;
/// After the block-Lanczos local step, the full pass against the basis
/// computes `c = QᵀAz` and skips the update `z ← z − Qc` (and leaves `c` out
/// of `H`) when `max_j ‖c_j‖ / ‖z_j‖_A <` this: the new block is then
/// `A`-orthogonal to the basis up to this level, which is measured, not
/// assumed. Measured on FAUST/SCAPE/icospheres: the ratio is 1e-15…1e-12
/// in practice, so the second GEMM of the pass is almost always saved.
const SKIP_UPDATE_BELOW: f64 = 1e-12;

/// Workspace for [`orthonormalize_block`] (`n × b` and `b × max_cols` buffers).
pub(crate) struct OrthWork {
    az: Mat<f64>,
    c: Mat<f64>,
}

impl OrthWork {
    pub fn new(n: usize, b: usize, max_cols: usize) -> Self {
        Self {
            az: Mat::zeros(n, b),
            c: Mat::zeros(b, max_cols),
        }
    }
}

/// `A`-norm of every column of `z`, using `az = A z`.
fn col_dots(z: MatRef<'_, f64>, az: MatRef<'_, f64>) -> Vec<f64> {
    (0..z.ncols())
        .map(|j| {
            let (zc, ac) = (z.col(j), az.col(j));
            let mut s = 0.0;
            for i in 0..z.nrows() {
                s += zc[i] * ac[i];
            }
            s
        })
        .collect()
}

/// Dense Cholesky of a small SPD `g` (`b × b`, in place, lower factor).
/// Returns `false` if a pivot is not positive.
fn small_cholesky(g: &mut [f64], b: usize) -> bool {
    for j in 0..b {
        let mut d = g[j * b + j];
        for p in 0..j {
            d -= g[j * b + p] * g[j * b + p];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        g[j * b + j] = d;
        for i in j + 1..b {
            let mut s = g[i * b + j];
            for p in 0..j {
                s -= g[i * b + p] * g[j * b + p];
            }
            g[i * b + j] = s / d;
        }
    }
    true
}

/// Coefficients of `z` along `q[:, start..end]` that are known in advance
/// (block Lanczos: by symmetry of `H`), plus the block `q[:, end..end+b]`
/// whose coefficients are computed locally before the full pass.
pub(crate) struct Known<'a> {
    pub start: usize,
    pub end: usize,
    /// `(end − start) × b`.
    pub coef: MatRef<'a, f64>,
}

/// `q` is `n × nb` `A`-orthonormal, `z` is `n × b`. On return
/// `z_in = q · coef + z_out · r` with `z_out` `A`-orthonormal and
/// `A`-orthogonal to `q` (exactly up to rounding without `known`; with
/// `known`, `max |q ᵀ A z_out| < 1e-12` relative, see `SKIP_UPDATE_BELOW`);
/// `coef` (`nb × b`) and `r` (`b × b`, upper triangular) are overwritten.
/// Columns found linearly dependent are replaced by random directions (with
/// a zero diagonal in `r`); the number of replaced columns is returned.
///
/// # Performance
/// O(n·nb·b): with `known` usually one skinny GEMM `qᵀAz` (the update is
/// skipped when negligible), at most four (CGS2); O(n·b²) for CholQR, whose
/// second pass runs only when the first factor is ill-conditioned.
#[allow(clippy::too_many_arguments)]
pub(crate) fn orthonormalize_block(
    q: MatRef<'_, f64>,
    mut z: MatMut<'_, f64>,
    a: MassRef<'_>,
    work: &mut OrthWork,
    mut coef: MatMut<'_, f64>,
    mut r: MatMut<'_, f64>,
    rng: &mut ChaCha8Rng,
    known: Option<Known<'_>>,
    par: Par,
) -> usize {
    let (n, b) = (z.nrows(), z.ncols());
    let nb = q.ncols();
    let az = &mut work.az;
    // `az_fresh`: `az == A z` for the current `z` (saves re-applying `A`).
    let mut az_fresh = false;
    let norms0: Vec<f64> = match a {
        // Fused `Σ a_i z_i²`: no pass writing `A z`.
        MassRef::Diagonal(d) => (0..b)
            .map(|j| {
                let zc = z.as_ref().col(j);
                let s: f64 = d.iter().enumerate().map(|(i, di)| di * zc[i] * zc[i]).sum();
                s.max(0.0).sqrt()
            })
            .collect(),
        MassRef::Sparse(_) => {
            a.apply(az.as_mut(), z.as_ref(), par);
            az_fresh = true;
            col_dots(z.as_ref(), az.as_ref())
                .into_iter()
                .map(|s| s.max(0.0).sqrt())
                .collect()
        }
    };
    coef.fill(0.0);
    r.fill(0.0);
    // With known coefficients: the local block-Lanczos step first, then one
    // full CGS pass, and a second one only if the first removed more than
    // 1/√2 of some column's norm ("twice is enough", Kahan–Parlett).
    let selective = known.is_some();
    if let Some(kn) = known {
        let len = kn.end - kn.start;
        if len > 0 {
            matmul(
                z.rb_mut(),
                Accum::Add,
                q.subcols(kn.start, len),
                kn.coef,
                -1.0,
                par,
            );
            for j in 0..b {
                for i in 0..len {
                    coef[(kn.start + i, j)] += kn.coef[(i, j)];
                }
            }
        }
        let qe = q.subcols(kn.end, b);
        if len > 0 || !az_fresh {
            a.apply(az.as_mut(), z.as_ref(), par);
        }
        let mut d = Mat::<f64>::zeros(b, b);
        matmul(
            d.as_mut(),
            Accum::Replace,
            qe.transpose(),
            az.as_ref(),
            1.0,
            par,
        );
        matmul(z.rb_mut(), Accum::Add, qe, d.as_ref(), -1.0, par);
        for j in 0..b {
            for i in 0..b {
                coef[(kn.end + i, j)] += d[(i, j)];
            }
        }
        a.apply(az.as_mut(), z.as_ref(), par);
        az_fresh = true;
    }
    // CGS2 against q.
    if nb > 0 {
        for pass in 0..2 {
            if !az_fresh {
                a.apply(az.as_mut(), z.as_ref(), par);
                az_fresh = true;
            }
            let before = if selective {
                col_dots(z.as_ref(), az.as_ref())
            } else {
                Vec::new()
            };
            // cᵀ = (Az)ᵀ q: with the b-row output faer's GEMM packs only the
            // small n × b operand instead of repacking q (n × nb) every call.
            let mut ct = work.c.as_mut().submatrix_mut(0, 0, b, nb);
            matmul(
                ct.rb_mut(),
                Accum::Replace,
                az.as_ref().transpose(),
                q,
                1.0,
                par,
            );
            let c = ct.as_ref().transpose();
            if selective && pass == 0 {
                let ratio = (0..b)
                    .map(|j| {
                        let c2: f64 = (0..nb).map(|i| c[(i, j)] * c[(i, j)]).sum();
                        (c2 / before[j]).sqrt()
                    })
                    // NaN (a zero column) counts as large: keep the update.
                    .fold(
                        0.0,
                        |m: f64, r| if r.is_nan() { f64::INFINITY } else { m.max(r) },
                    );
                if ratio < SKIP_UPDATE_BELOW {
                    break;
                }
            }
            matmul(z.rb_mut(), Accum::Add, q, c, -1.0, par);
            az_fresh = false;
            for j in 0..b {
                for i in 0..nb {
                    coef[(i, j)] += c[(i, j)];
                }
            }
            if selective && pass == 0 {
                // ‖z − qc‖²_A = ‖z‖²_A − ‖c‖² (q is A-orthonormal).
                let keep = (0..b).all(|j| {
                    let c2: f64 = (0..nb).map(|i| c[(i, j)] * c[(i, j)]).sum();
                    before[j] > 0.0 && before[j] - c2 >= 0.5 * before[j]
                });
                if keep {
                    break;
                }
            }
        }
    }
    // CholQR inside the block (CholQR2 when the first pass is not
    // well-conditioned).
    let mut rr = vec![0.0; b * b];
    for i in 0..b {
        rr[i * b + i] = 1.0;
    }
    let mut ok = true;
    for pass in 0..2 {
        if !az_fresh {
            a.apply(az.as_mut(), z.as_ref(), par);
        }
        az_fresh = false;
        let mut g = Mat::<f64>::zeros(b, b);
        matmul(
            g.as_mut(),
            Accum::Replace,
            z.as_ref().transpose(),
            az.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut l = vec![0.0; b * b];
        for i in 0..b {
            for j in 0..=i {
                l[i * b + j] = 0.5 * (g[(i, j)] + g[(j, i)]);
            }
        }
        if !small_cholesky(&mut l, b) {
            ok = false;
            break;
        }
        let dmax = (0..b).map(|j| l[j * b + j]).fold(0.0, f64::max);
        let dmin = (0..b).map(|j| l[j * b + j]).fold(f64::INFINITY, f64::min);
        let scale_ok = (0..b).all(|j| l[j * b + j] > DEPENDENT * 1e2 * norms0[j].max(1e-300));
        if dmin < CHOLQR_MIN_RCOND * dmax || !scale_ok {
            ok = false;
            break;
        }
        // z <- z L^{-T}: column j = (z_j - sum_{p<j} z_p L[j,p]) / L[j,j].
        for j in 0..b {
            for p in 0..j {
                let f = l[j * b + p];
                if f != 0.0 {
                    let (zp, mut zj) = two_cols(z.rb_mut(), p, j);
                    for i in 0..n {
                        zj[i] -= f * zp[i];
                    }
                }
            }
            let d = 1.0 / l[j * b + j];
            let mut zj = z.rb_mut().col_mut(j);
            for i in 0..n {
                zj[i] *= d;
            }
        }
        // rr <- L^T rr (both upper triangular; L^T[i,p] = l[p*b+i]).
        let mut new = vec![0.0; b * b];
        for i in 0..b {
            for j in i..b {
                let mut s = 0.0;
                for p in i..=j {
                    s += l[p * b + i] * rr[p * b + j];
                }
                new[i * b + j] = s;
            }
        }
        rr = new;
        if pass == 0 && dmax <= CHOLQR_ONE_PASS_COND * dmin {
            break;
        }
    }
    if ok {
        for i in 0..b {
            for j in 0..b {
                r[(i, j)] = rr[i * b + j];
            }
        }
        return 0;
    }
    // Fallback: column-wise CGS2 against q and the previous columns.
    let mut replaced = 0;
    r.fill(0.0);
    let mut azc = vec![0.0; n];
    for j in 0..b {
        for _pass in 0..2 {
            project_out(
                q,
                z.rb_mut(),
                j,
                a,
                &mut azc,
                Some(coef.rb_mut()),
                Some(r.rb_mut()),
                par,
            );
        }
        let nrm = a_norm(z.as_ref(), j, a, &mut azc);
        if nrm > DEPENDENT * norms0[j] && nrm > 0.0 && norms0[j] > 0.0 {
            r[(j, j)] = nrm;
            scale_col(z.rb_mut(), j, 1.0 / nrm);
            continue;
        }
        replaced += 1;
        r[(j, j)] = 0.0;
        loop {
            {
                let mut zj = z.rb_mut().col_mut(j);
                for i in 0..n {
                    zj[i] = rng.random::<f64>() * 2.0 - 1.0;
                }
            }
            let before = a_norm(z.as_ref(), j, a, &mut azc);
            for _pass in 0..2 {
                project_out(q, z.rb_mut(), j, a, &mut azc, None, None, par);
            }
            let nrm = a_norm(z.as_ref(), j, a, &mut azc);
            if nrm > 1e-3 * before {
                scale_col(z.rb_mut(), j, 1.0 / nrm);
                break;
            }
        }
    }
    replaced
}

/// Splits out column `p` (read) and column `j > p` (write).
fn two_cols(
    z: MatMut<'_, f64>,
    p: usize,
    j: usize,
) -> (faer::ColRef<'_, f64>, faer::ColMut<'_, f64>) {
    debug_assert!(p < j);
    let (left, right) = z.split_at_col_mut(j);
    (left.into_const().col(p), right.col_mut(0))
}

fn scale_col(mut z: MatMut<'_, f64>, j: usize, s: f64) {
    let mut c = z.rb_mut().col_mut(j);
    for i in 0..c.nrows() {
        c[i] *= s;
    }
}

/// `A`-norm of column `j` of `z`.
fn a_norm(z: MatRef<'_, f64>, j: usize, a: MassRef<'_>, azc: &mut [f64]) -> f64 {
    let n = z.nrows();
    let mut out = faer::MatMut::from_column_major_slice_mut(azc, n, 1);
    a.apply(out.rb_mut(), z.subcols(j, 1), Par::Seq);
    let zc = z.col(j);
    let mut s = 0.0;
    for i in 0..n {
        s += zc[i] * azc[i];
    }
    s.max(0.0).sqrt()
}

/// One classical Gram–Schmidt pass of column `j` against `q` and the
/// columns `0..j` of `z`, accumulating coefficients when given.
#[allow(clippy::too_many_arguments)]
fn project_out(
    q: MatRef<'_, f64>,
    mut z: MatMut<'_, f64>,
    j: usize,
    a: MassRef<'_>,
    azc: &mut [f64],
    coef: Option<MatMut<'_, f64>>,
    r: Option<MatMut<'_, f64>>,
    par: Par,
) {
    let n = z.nrows();
    {
        let out = faer::MatMut::from_column_major_slice_mut(azc, n, 1);
        a.apply(out, z.as_ref().subcols(j, 1), Par::Seq);
    }
    let azv = faer::MatRef::from_column_major_slice(azc, n, 1);
    if q.ncols() > 0 {
        let mut c = Mat::<f64>::zeros(q.ncols(), 1);
        matmul(c.as_mut(), Accum::Replace, q.transpose(), azv, 1.0, par);
        matmul(
            z.rb_mut().subcols_mut(j, 1),
            Accum::Add,
            q,
            c.as_ref(),
            -1.0,
            par,
        );
        if let Some(mut coef) = coef {
            for i in 0..q.ncols() {
                coef[(i, j)] += c[(i, 0)];
            }
        }
    }
    if j > 0 {
        let (left, mut right) = z.rb_mut().split_at_col_mut(j);
        let left = left.into_const();
        let mut c = Mat::<f64>::zeros(j, 1);
        matmul(
            c.as_mut(),
            Accum::Replace,
            left.transpose(),
            azv,
            1.0,
            Par::Seq,
        );
        matmul(
            right.rb_mut().subcols_mut(0, 1),
            Accum::Add,
            left,
            c.as_ref(),
            -1.0,
            Par::Seq,
        );
        if let Some(mut r) = r {
            for i in 0..j {
                r[(i, j)] += c[(i, 0)];
            }
        }
    }
}
