//! Block Krylov–Schur (thick-restart block Lanczos with full
//! reorthogonalisation) for the largest eigenvalues `θ` of the
//! `A`-self-adjoint operator `S = (W − σA)⁻¹A`.
//!
//! Invariant after each expansion (`V` `A`-orthonormal, `m` columns with
//! known images, `b` residual columns):
//! `S V_m = V_m H_m + V_{m:m+b} B`, `H_m = V_mᵀ A S V_m` (symmetric),
//! `B = H[m..m+b, 0..m]`. A restart keeps `p` Ritz vectors `U = V_m Y_p`,
//! giving `S U = U Θ_p + V_{m:m+b} (B Y_p)` — the Krylov–Schur form.

use crate::block_orth::{orthonormalize_block, Known, OrthWork};
use crate::mass::MassRef;
use crate::shift_invert::ShiftInvert;
use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, Par, Side};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Iteration parameters.
pub(crate) struct KsParams {
    pub k: usize,
    pub block: usize,
    pub ncv: usize,
    pub tol: f64,
    pub max_restarts: usize,
    pub seed: u64,
    pub par: Par,
    /// Stop early (with [`KsFailure::multiplet`]) as soon as this many
    /// converged Ritz values are numerically equal (`None`: never).
    pub multiplet_limit: Option<usize>,
}

/// Iteration result: Ritz values `θ` (descending) and `A`-orthonormal Ritz
/// vectors (`n × k`).
pub(crate) struct KsOutput {
    pub theta: Vec<f64>,
    pub vectors: Mat<f64>,
    pub restarts: usize,
    pub iterations: usize,
    pub n_solves: usize,
    pub replaced_columns: usize,
    /// Seconds in operator applications (solves), orthogonalisation,
    /// Rayleigh–Ritz + checks, and restarts.
    pub timings: [f64; 4],
}

/// Failure: how many pairs met the Krylov tolerance, and the largest
/// Krylov residual estimate among the wanted ones.
pub(crate) struct KsFailure {
    pub converged: usize,
    pub max_estimate: f64,
    /// Size of the converged cluster that reached `multiplet_limit`.
    pub multiplet: Option<usize>,
    /// The work done before stopping (counters and timings; no vectors).
    pub spent: Box<KsOutput>,
}

/// Convergence level (Krylov residual estimate) of the Ritz values that
/// the early multiplet probe compares: Ritz values are accurate to about
/// the square of it, far inside [`MULTIPLET_RTOL`].
const PROBE_TOL: f64 = 1e-6;

/// Ritz pairs of the symmetrised `H[0..m, 0..m]`: values `θ` descending,
/// vectors `Y` (`m × m`), `BY` (`b × m`, `B = H[m..m+b, 0..m]`) and the
/// relative residual estimates `‖(BY)_j‖ / |θ_j|`. `None` if the dense
/// eigensolver fails. Cost O(m³).
struct Ritz {
    theta: Vec<f64>,
    y: Mat<f64>,
    by: Mat<f64>,
    est: Vec<f64>,
}

fn ritz(h: &Mat<f64>, m: usize, b: usize) -> Option<Ritz> {
    let hm = Mat::<f64>::from_fn(m, m, |i, j| 0.5 * (h[(i, j)] + h[(j, i)]));
    let evd = hm.self_adjoint_eigen(Side::Lower).ok()?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let theta: Vec<f64> = (0..m).map(|i| s[m - 1 - i]).collect();
    let y = Mat::<f64>::from_fn(m, m, |i, j| u[(i, m - 1 - j)]);
    let mut by = Mat::<f64>::zeros(b, m);
    matmul(
        by.as_mut(),
        Accum::Replace,
        h.as_ref().submatrix(m, 0, b, m),
        y.as_ref(),
        1.0,
        Par::Seq,
    );
    let est = (0..m)
        .map(|j| {
            let s2: f64 = (0..b).map(|i| by[(i, j)] * by[(i, j)]).sum();
            s2.sqrt() / theta[j].abs().max(f64::MIN_POSITIVE)
        })
        .collect();
    Some(Ritz { theta, y, by, est })
}

/// Relative gap below which two converged Ritz values count as one
/// repeated eigenvalue. Converged values (`est ≤ 1e-10`) are accurate to
/// ~`est²` relative; real meshes separate distinct eigenvalues by far more.
pub(crate) const MULTIPLET_RTOL: f64 = 1e-9;

/// Size of the largest converged cluster that could be hiding further
/// copies *inside* the wanted set: a run of consecutive (descending)
/// converged Ritz values within [`MULTIPLET_RTOL`] of their neighbours that
/// ends before position `k − 1`. (A cluster reaching position `k − 1` fills
/// every remaining wanted slot with the same eigenvalue, so missing copies
/// would not change the result.) Returns 0 when there is none (single
/// values do not count).
pub(crate) fn hiding_cluster(theta: &[f64], converged: impl Fn(usize) -> bool, k: usize) -> usize {
    let mut best = 0;
    let mut run = 0;
    for j in 0..theta.len() {
        if !converged(j) {
            run = 0;
            continue;
        }
        let joins = j > 0
            && run > 0
            && (theta[j - 1] - theta[j]).abs() <= MULTIPLET_RTOL * theta[j - 1].abs();
        run = if joins { run + 1 } else { 1 };
        let ends_here = j + 1 == theta.len()
            || !converged(j + 1)
            || (theta[j] - theta[j + 1]).abs() > MULTIPLET_RTOL * theta[j].abs();
        if ends_here && j + 1 < k && run >= 2 {
            best = best.max(run);
        }
    }
    best
}

/// Row-chunk size for the in-place restart product `V ← V Y`.
const ROW_CHUNK: usize = 2048;

/// Runs the iteration. `accept(θ, Φ)` (which may modify `Φ`, e.g. polish
/// it; the accepted `Φ` is returned) performs the a-posteriori check of a
/// candidate result and returns `true` to stop; otherwise the Krylov
/// tolerance is tightened by 100× and the iteration continues.
pub(crate) fn krylov_schur(
    op: &ShiftInvert,
    a: MassRef<'_>,
    prm: &KsParams,
    mut accept: impl FnMut(&[f64], &mut Mat<f64>) -> bool,
) -> Result<KsOutput, KsFailure> {
    let n = a.n();
    let (k, b, par) = (prm.k, prm.block, prm.par);
    let m_max = prm.ncv;
    assert!(m_max + b <= n && k + 2 * b <= m_max, "caller sizes ncv");
    let mut rng = ChaCha8Rng::seed_from_u64(prm.seed);
    let mut v = Mat::<f64>::zeros(n, m_max + b);
    let mut h = Mat::<f64>::zeros(m_max + b, m_max + b);
    let mut work = OrthWork::new(n, b, m_max + b);
    let mut zblk = Mat::<f64>::zeros(n, b);
    let mut coef = Mat::<f64>::zeros(m_max + b, b);
    let mut rblk = Mat::<f64>::zeros(b, b);
    let mut mem = op.solve_buffer(b, par);
    let mut restart_tmp = Mat::<f64>::zeros(ROW_CHUNK.min(n), m_max);
    let mut tol = prm.tol;
    let mut out = KsOutput {
        theta: vec![],
        vectors: Mat::zeros(0, 0),
        restarts: 0,
        iterations: 0,
        n_solves: 0,
        replaced_columns: 0,
        timings: [0.0; 4],
    };
    let clock = std::time::Instant::now;

    // Start block: uniform(-1, 1) from the seeded stream, A-orthonormalised.
    for j in 0..b {
        for i in 0..n {
            zblk[(i, j)] = rng.random::<f64>() * 2.0 - 1.0;
        }
    }
    out.replaced_columns += orthonormalize_block(
        v.as_ref().subcols(0, 0),
        zblk.as_mut(),
        a,
        &mut work,
        coef.as_mut().subrows_mut(0, 0),
        rblk.as_mut(),
        &mut rng,
        None,
        par,
    );
    v.as_mut().subcols_mut(0, b).copy_from(&zblk);
    // Start column of the known (symmetric) coupling of the block being
    // expanded: None for the very first block.
    let mut couple_start: Option<usize> = None;
    let (mut e, mut nb) = (0usize, b);
    // Basis size of the multiplet probe: the first multiple of b ≥ m_max/3.
    let probe_at = (m_max / 3).div_ceil(b) * b;
    let mut last_estimate;
    let mut last_conv;

    loop {
        // Expand the basis block by block.
        while nb <= m_max {
            let t0 = clock();
            op.apply(a, zblk.as_mut(), v.as_ref().subcols(e, b), &mut mem, par);
            let t1 = clock();
            out.timings[0] += (t1 - t0).as_secs_f64();
            out.iterations += 1;
            out.n_solves += b;
            let known_coef = couple_start.map(|cs| {
                h.as_ref()
                    .submatrix(e, cs, b, e - cs)
                    .transpose()
                    .to_owned()
            });
            let known = couple_start.zip(known_coef.as_ref()).map(|(cs, c)| Known {
                start: cs,
                end: e,
                coef: c.as_ref(),
            });
            out.replaced_columns += orthonormalize_block(
                v.as_ref().subcols(0, nb),
                zblk.as_mut(),
                a,
                &mut work,
                coef.as_mut().subrows_mut(0, nb),
                rblk.as_mut(),
                &mut rng,
                known,
                par,
            );
            couple_start = Some(e);
            h.as_mut()
                .submatrix_mut(0, e, nb, b)
                .copy_from(coef.as_ref().subrows(0, nb));
            h.as_mut().submatrix_mut(nb, e, b, b).copy_from(&rblk);
            v.as_mut().subcols_mut(nb, b).copy_from(&zblk);
            out.timings[1] += t1.elapsed().as_secs_f64();
            e += b;
            nb += b;
            // Multiplet probe: a third into the first cycle, look for a
            // cluster of loosely converged equal Ritz values that already
            // fills the block (cheap: an e × e eigenproblem), so that a
            // re-solve with a larger block wastes a third of a cycle, not
            // a whole one.
            if let (Some(limit), 0, true) = (prm.multiplet_limit, out.restarts, e == probe_at) {
                let t_p = clock();
                if let Some(r) = ritz(&h, e, b) {
                    let cluster = hiding_cluster(&r.theta, |j| r.est[j] <= PROBE_TOL, k);
                    out.timings[2] += t_p.elapsed().as_secs_f64();
                    if cluster >= limit {
                        return Err(KsFailure {
                            converged: 0,
                            max_estimate: f64::INFINITY,
                            multiplet: Some(cluster),
                            spent: Box::new(out),
                        });
                    }
                }
            }
        }
        let m = e;
        let t_rr = clock();
        let Some(Ritz { theta, y, by, est }) = ritz(&h, m, b) else {
            return Err(KsFailure {
                converged: 0,
                max_estimate: f64::INFINITY,
                multiplet: None,
                spent: Box::new(out),
            });
        };
        let nconv = (0..k).filter(|&j| est[j] <= tol).count();
        last_conv = nconv;
        last_estimate = est[..k].iter().cloned().fold(0.0, f64::max);
        out.timings[2] += t_rr.elapsed().as_secs_f64();
        if let Some(limit) = prm.multiplet_limit {
            let cluster = hiding_cluster(&theta, |j| est[j] <= tol, k);
            if cluster >= limit {
                return Err(KsFailure {
                    converged: nconv,
                    max_estimate: last_estimate,
                    multiplet: Some(cluster),
                    spent: Box::new(out),
                });
            }
        }
        if nconv == k {
            let t_acc = clock();
            let mut phi = Mat::<f64>::zeros(n, k);
            matmul(
                phi.as_mut(),
                Accum::Replace,
                v.as_ref().subcols(0, m),
                y.as_ref().subcols(0, k),
                1.0,
                par,
            );
            let ok = accept(&theta[..k], &mut phi);
            out.timings[2] += t_acc.elapsed().as_secs_f64();
            if ok {
                out.theta = theta[..k].to_vec();
                out.vectors = phi;
                return Ok(out);
            }
            tol *= 1e-2;
            if tol < 1e-17 {
                break;
            }
        }
        if out.restarts >= prm.max_restarts {
            break;
        }
        out.restarts += 1;
        let t_rs = clock();
        // Thick restart: keep p Ritz vectors.
        let p = (k + (m - k) / 2).min(m - b);
        for r0 in (0..n).step_by(ROW_CHUNK) {
            let rows = ROW_CHUNK.min(n - r0);
            let mut tmp = restart_tmp.as_mut().submatrix_mut(0, 0, rows, p);
            matmul(
                tmp.rb_mut(),
                Accum::Replace,
                v.as_ref().submatrix(r0, 0, rows, m),
                y.as_ref().subcols(0, p),
                1.0,
                par,
            );
            v.as_mut()
                .submatrix_mut(r0, 0, rows, p)
                .copy_from(tmp.as_ref());
        }
        let resid = v.as_ref().subcols(m, b).to_owned();
        v.as_mut().subcols_mut(p, b).copy_from(&resid);
        h.fill(0.0);
        for i in 0..p {
            h[(i, i)] = theta[i];
        }
        h.as_mut()
            .submatrix_mut(p, 0, b, p)
            .copy_from(by.as_ref().subcols(0, p));
        e = p;
        nb = p + b;
        couple_start = Some(0);
        out.timings[3] += t_rs.elapsed().as_secs_f64();
    }
    Err(KsFailure {
        converged: last_conv,
        max_estimate: last_estimate,
        multiplet: None,
        spent: Box::new(out),
    })
}

#[cfg(test)]
mod tests {
    use super::hiding_cluster;

    #[test]
    fn hiding_cluster_counts_only_clusters_inside_the_wanted_set() {
        let theta = [10.0, 5.0, 5.0 * (1.0 + 1e-12), 5.0, 5.0, 3.0, 2.0];
        let all = |_: usize| true;
        // The 4-fold cluster ends at position 4; with k = 7 the wanted
        // values 3 and 2 after it could be displaced by a missing copy.
        assert_eq!(hiding_cluster(&theta, all, 7), 4);
        // With k = 5 the cluster fills the last wanted slot: harmless.
        assert_eq!(hiding_cluster(&theta, all, 5), 0);
        // An unconverged member splits the run.
        assert_eq!(hiding_cluster(&theta, |j| j != 2, 7), 2);
        // Distinct values (relative gap 1e-6) are not a cluster.
        let distinct = [4.0, 4.0 * (1.0 - 1e-6), 1.0];
        assert_eq!(hiding_cluster(&distinct, all, 3), 0);
    }
}
