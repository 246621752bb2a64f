//! Block Krylov–Schur (thick-restart block Lanczos with full
//! reorthogonalisation) for the largest eigenvalues `θ` of the
//! `A`-self-adjoint operator `S = (W − σA)⁻¹A`.
//!
//! Invariant after each expansion (`V` `A`-orthonormal, `m` columns with
//! known images, `b` residual columns):
//! `S V_m = V_m H_m + V_{m:m+b} B`, `H_m = V_mᵀ A S V_m` (symmetric),
//! `B = H[m..m+b, 0..m]`. A restart keeps `p` Ritz vectors `U = V_m Y_p`,
//! giving `S U = U Θ_p + V_{m:m+b} (B Y_p)` — the Krylov–Schur form.
//!
//! Convergence is checked at the end of every cycle and, from the third
//! cycle on, also mid-cycle at the iteration where the worst wanted
//! estimate is predicted to meet the tolerance ([`next_check`]): the last
//! pairs often converge a few blocks into a cycle, and each check costs
//! only an `m × m` eigenproblem.

use crate::block_orth::{orthonormalize_block, Known, OrthWork};
use crate::mass::MassRef;
use crate::shift_invert::ShiftInvert;
use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, MatRef, Par};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Iteration parameters.
pub(crate) struct KsParams {
    pub k: usize,
    pub block: usize,
    pub ncv: usize,
    pub tol: f64,
    /// Tolerance of the caller's a-posteriori check: when the estimates
    /// stall above `tol` but below this, the candidate is tried anyway
    /// (see [`STALL_FACTOR`]).
    pub accept_tol: f64,
    /// Stop after [`STALL_GIVE_UP`] cycles without progress even when no
    /// stalled candidate was tried (set when the caller has another shift
    /// to fall back on).
    pub give_up_on_stall: bool,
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
    /// Converged count and worst wanted estimate at the last check
    /// (`(0, ∞)` before the first).
    pub last: (usize, f64),
    /// The worst wanted estimate when the result was accepted from a
    /// stalled cycle (see [`STALL_FACTOR`]), `None` when it met `tol`.
    pub stalled: Option<f64>,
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

fn ritz(h: &Mat<f64>, m: usize, b: usize, par: Par) -> Option<Ritz> {
    let hm = Mat::<f64>::from_fn(m, m, |i, j| 0.5 * (h[(i, j)] + h[(j, i)]));
    let (s, u) = crate::dense::sym_eig(hm.as_ref(), par)?;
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

/// Convergence of the wanted Ritz pairs of one Rayleigh–Ritz step: how many
/// meet `tol`, the largest estimate among the wanted ones, and the size of
/// a converged cluster that reaches `limit` (see [`hiding_cluster`]).
fn assess(r: &Ritz, k: usize, tol: f64, limit: Option<usize>) -> (usize, f64, Option<usize>) {
    let nconv = (0..k).filter(|&j| r.est[j] <= tol).count();
    let worst = r.est[..k].iter().cloned().fold(0.0, f64::max);
    let cluster = limit.and_then(|l| {
        let c = hiding_cluster(&r.theta, |j| r.est[j] <= tol, k);
        (c >= l).then_some(c)
    });
    (nconv, worst, cluster)
}

/// Forms the candidate `Φ = V_m Y_k` (`n × k`, by [`ROW_CHUNK`] rows) and hands it to `accept`;
/// the (possibly modified) `Φ` if accepted. Cost O(n·m·k) plus `accept`.
fn try_accept(
    v: MatRef<'_, f64>,
    r: &Ritz,
    m: usize,
    k: usize,
    accept: &mut impl FnMut(&[f64], &mut Mat<f64>) -> bool,
    par: Par,
) -> Option<Mat<f64>> {
    let n = v.nrows();
    let mut phi = Mat::<f64>::zeros(n, k);
    for r0 in (0..n).step_by(ROW_CHUNK) {
        let rows = ROW_CHUNK.min(n - r0);
        matmul(
            phi.as_mut().subrows_mut(r0, rows),
            Accum::Replace,
            v.submatrix(r0, 0, rows, m),
            r.y.as_ref().subcols(0, k),
            1.0,
            par,
        );
    }
    accept(&r.theta[..k], &mut phi).then_some(phi)
}

/// How much faster than the last observed rate the estimates are assumed
/// to fall when the next mid-cycle check is scheduled: within a restarted
/// cycle convergence accelerates (FAUST tr_reg_000, k = 60: the worst
/// estimate falls 0.94 e-folds per iteration over cycle 2 and 1.43 over
/// cycle 3), so the plain log-linear extrapolation checks too late.
const RATE_ACCELERATION: f64 = 1.5;

/// Iteration count at which the next mid-cycle convergence check runs:
/// log-linear extrapolation of the worst wanted estimate through the last
/// two checks `(iteration, estimate)` to `tol / 2`, with the rate scaled by
/// [`RATE_ACCELERATION`], at least one iteration ahead. `None` (no
/// mid-cycle check; the end-of-cycle check still runs) with fewer than two
/// checks or when the estimates did not decrease. Cost O(1).
fn next_check(history: &[(usize, f64)], tol: f64) -> Option<usize> {
    let [.., (i1, w1), (i2, w2)] = *history else {
        return None;
    };
    if !(w1 > 0.0 && w2 > 0.0 && w2 < w1 && i2 > i1) {
        return None;
    }
    let slope = RATE_ACCELERATION * (w2.ln() - w1.ln()) / (i2 - i1) as f64;
    let ahead = ((0.5 * tol).ln() - w2.ln()) / slope;
    Some(i2 + (ahead.ceil().max(1.0) as usize))
}

/// Row-chunk size for the in-place restart product `V ← V Y` and the
/// candidate `Φ = V Y_k`: the `256 × m` slice of `V` stays in L2 and the
/// products run ~2× faster than one tall GEMM (FAUST tr_reg_000, k = 60:
/// candidate 7.0 → 3.6 ms; restarts 10 → 7 ms with a 2048-row chunk).
const ROW_CHUNK: usize = 256;

/// A cycle's worst wanted estimate counts as stalled when it is above
/// `STALL_FACTOR ×` its reference (`Progress::reference`: the level of the
/// last 10× improvement). Rounding bounds how small the
/// estimates can get: with a shift close to 0 (`θ_0/θ_k = 1 + λ_k/|σ|` ≈
/// 2·10⁵ for FAUST tr_reg_000 at σ = −0.002, k = 60) two of them wander
/// between 1e-14 and 2e-12 for hundreds of cycles and never meet
/// [`KRYLOV_TOL_MIN`](crate::eigsh::KRYLOV_TOL_MIN). A stalled cycle whose
/// estimates are all below [`KsParams::accept_tol`] hands its candidate to
/// `accept` (which checks the true residuals); it is tried again only
/// after the worst estimate fell by this factor; after [`STALL_GIVE_UP`]
/// more cycles without that the iteration gives up.
const STALL_FACTOR: f64 = 0.1;
/// End-of-cycle checks without the worst estimate falling by
/// [`STALL_FACTOR`] below its reference (the last 10× improvement, or the
/// last rejected stalled candidate) before the iteration stops — after a
/// rejected stalled candidate, or always with [`KsParams::give_up_on_stall`]
/// (the caller then retries with another shift). Shifts very close to 0
/// stall *above* `accept_tol` (FAUST tiny fixture, σ = −1e-9: one of 60
/// pairs converges), which without this ran all `max_restarts` cycles.
const STALL_GIVE_UP: usize = 3;

/// Convergence state carried from check to check.
struct Progress {
    /// Krylov tolerance: [`KsParams::tol`], tightened 100× after a rejected
    /// converged candidate.
    tol: f64,
    /// `(iteration, worst wanted estimate)` at every check.
    history: Vec<(usize, f64)>,
    /// Worst estimate when a stalled candidate was last tried (∞: never).
    stall_tried: f64,
    /// Reference for progress: the end-of-cycle worst estimate at the last
    /// 10× improvement or rejected stalled candidate (∞ before).
    reference: f64,
    /// End-of-cycle checks since the reference was set.
    stuck_cycles: usize,
}

/// Outcome of one convergence check ([`check`]).
enum Check {
    /// A candidate passed `accept`: `out.theta` and `out.vectors` are set.
    Accepted,
    /// A converged cluster of this size reached the multiplet limit.
    Multiplet(usize),
    /// The tolerance was tightened below 1e-17 without an accepted result,
    /// or the estimates stalled ([`STALL_GIVE_UP`]).
    Exhausted,
    /// The dense eigensolver failed on `H`.
    EvdFailed,
    /// Not converged, or the candidate was rejected (the tolerance is then
    /// 100× tighter): the Ritz pairs, for a restart.
    NotYet(Ritz),
}

/// One Rayleigh–Ritz convergence check on `H[0..m, 0..m]` (end of a cycle
/// or mid-cycle): updates `out.last` and the progress, and hands the
/// candidate to `accept` when all wanted pairs meet `prog.tol`, or at the
/// end of a stalled cycle (see [`STALL_FACTOR`]).
/// Cost O(m³) plus, when converged, O(n·m·k) and `accept`.
#[allow(clippy::too_many_arguments)]
fn check(
    h: &Mat<f64>,
    v: MatRef<'_, f64>,
    m: usize,
    cycle_end: bool,
    prog: &mut Progress,
    prm: &KsParams,
    out: &mut KsOutput,
    accept: &mut impl FnMut(&[f64], &mut Mat<f64>) -> bool,
) -> Check {
    let (b, k) = (prm.block, prm.k);
    let t0 = std::time::Instant::now();
    let Some(r) = ritz(h, m, b, prm.par) else {
        return Check::EvdFailed;
    };

    let (nconv, worst, cluster) = assess(&r, k, prog.tol, prm.multiplet_limit);
    out.last = (nconv, worst);
    prog.history.push((out.iterations, worst));
    let stalled = cycle_end
        && nconv < k
        && worst <= prm.accept_tol
        && worst > STALL_FACTOR * prog.reference
        && worst < STALL_FACTOR * prog.stall_tried;
    if cycle_end {
        if worst < STALL_FACTOR * prog.reference {
            prog.reference = worst;
            prog.stuck_cycles = 0;
        } else {
            prog.stuck_cycles += 1;
            let may_stop = prm.give_up_on_stall || prog.stall_tried.is_finite();
            if may_stop && !stalled && prog.stuck_cycles > STALL_GIVE_UP {
                // Giving up: the current candidate is the last one `accept`
                // sees (it may accept it, or keep it as its best so far).
                let accepted = final_candidate(v, &r, m, k, worst, out, accept, prm.par);
                out.timings[2] += t0.elapsed().as_secs_f64();
                return if accepted {
                    Check::Accepted
                } else {
                    Check::Exhausted
                };
            }
        }
    }
    if let Some(size) = cluster {
        out.timings[2] += t0.elapsed().as_secs_f64();
        return Check::Multiplet(size);
    }
    if nconv == k || stalled {
        let phi = try_accept(v, &r, m, k, accept, prm.par);
        out.timings[2] += t0.elapsed().as_secs_f64();
        if let Some(phi) = phi {
            out.theta = r.theta[..k].to_vec();
            out.vectors = phi;
            out.stalled = (nconv < k).then_some(worst);
            return Check::Accepted;
        }
        if stalled {
            prog.stall_tried = worst;
            prog.reference = worst;
            prog.stuck_cycles = 0;
        } else {
            prog.tol *= 1e-2;
            if prog.tol < 1e-17 {
                return Check::Exhausted;
            }
        }
        return Check::NotYet(r);
    }
    out.timings[2] += t0.elapsed().as_secs_f64();
    Check::NotYet(r)
}

/// Hands the candidate of `r` to `accept` when the iteration is about to
/// stop without convergence; on acceptance stores it in `out` (with
/// `out.stalled = Some(worst)`) and returns `true`.
#[allow(clippy::too_many_arguments)]
fn final_candidate(
    v: MatRef<'_, f64>,
    r: &Ritz,
    m: usize,
    k: usize,
    worst: f64,
    out: &mut KsOutput,
    accept: &mut impl FnMut(&[f64], &mut Mat<f64>) -> bool,
    par: Par,
) -> bool {
    match try_accept(v, r, m, k, accept, par) {
        Some(phi) => {
            out.theta = r.theta[..k].to_vec();
            out.vectors = phi;
            out.stalled = Some(worst);
            true
        }
        None => false,
    }
}

/// The failure value after the work in `out` (counters, timings, the
/// convergence of the last check).
fn failure(out: KsOutput, multiplet: Option<usize>) -> KsFailure {
    let (converged, max_estimate) = out.last;
    KsFailure {
        converged,
        max_estimate,
        multiplet,
        spent: Box::new(out),
    }
}

/// Runs the iteration. `accept(θ, Φ)` (which may modify `Φ`, e.g. polish
/// it; the accepted `Φ` is returned) performs the a-posteriori check of a
/// candidate result and returns `true` to stop; otherwise the Krylov
/// tolerance is tightened by 100× and the iteration continues. Before
/// giving up (stalled estimates, or `max_restarts`), the current
/// candidate is handed to `accept` once more, so that the caller has seen
/// the last iterate and may keep the best candidate it was shown.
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
    let mut prog = Progress {
        tol: prm.tol,
        history: Vec::new(),
        stall_tried: f64::INFINITY,
        reference: f64::INFINITY,
        stuck_cycles: 0,
    };
    let mut out = KsOutput {
        theta: vec![],
        vectors: Mat::zeros(0, 0),
        restarts: 0,
        iterations: 0,
        n_solves: 0,
        replaced_columns: 0,
        last: (0, f64::INFINITY),
        stalled: None,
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
    // The iteration of the next mid-cycle check (none in the first cycle).
    let mut check_at: Option<usize> = None;

    loop {
        // Expand the basis by one block.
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
            if let Some(r) = ritz(&h, e, b, par) {
                let cluster = hiding_cluster(&r.theta, |j| r.est[j] <= PROBE_TOL, k);
                out.timings[2] += t_p.elapsed().as_secs_f64();
                if cluster >= limit {
                    return Err(failure(out, Some(cluster)));
                }
            }
        }
        // Convergence check at the end of every cycle (the basis is full)
        // and mid-cycle at the iteration where the estimates are predicted
        // to meet `tol` (saves the rest of a cycle once the last wanted
        // pairs converge).
        let cycle_end = nb > m_max;
        if !cycle_end && check_at != Some(out.iterations) {
            continue;
        }
        let m = e;
        let r = match check(
            &h,
            v.as_ref(),
            m,
            cycle_end,
            &mut prog,
            prm,
            &mut out,
            &mut accept,
        ) {
            Check::Accepted => return Ok(out),
            Check::Multiplet(size) => return Err(failure(out, Some(size))),
            Check::Exhausted => break,
            Check::EvdFailed if cycle_end => return Err(failure(out, None)),
            Check::EvdFailed => {
                check_at = None;
                continue;
            }
            Check::NotYet(r) => r,
        };
        if !cycle_end {
            check_at = next_check(&prog.history, prog.tol);
            continue;
        }
        if out.restarts >= prm.max_restarts {
            let t_f = clock();
            let worst = out.last.1;
            let accepted = final_candidate(v.as_ref(), &r, m, k, worst, &mut out, &mut accept, par);
            out.timings[2] += t_f.elapsed().as_secs_f64();
            if accepted {
                return Ok(out);
            }
            break;
        }
        let Ritz { theta, y, by, .. } = r;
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
        check_at = next_check(&prog.history, prog.tol);
        out.timings[3] += t_rs.elapsed().as_secs_f64();
    }
    Err(failure(out, None))
}

#[cfg(test)]
mod tests {
    use super::{hiding_cluster, next_check, RATE_ACCELERATION};

    #[test]
    fn next_check_extrapolates_the_accelerated_rate() {
        // No prediction from fewer than two checks or without progress.
        assert_eq!(next_check(&[], 1e-14), None);
        assert_eq!(next_check(&[(38, 1e-3)], 1e-14), None);
        assert_eq!(next_check(&[(38, 1e-3), (49, 1e-3)], 1e-14), None);
        assert_eq!(next_check(&[(38, 1e-6), (49, 1e-3)], 1e-14), None);
        // 1e-3 → 1e-8 over 10 iterations: 1.15 e-folds per iteration,
        // ×1.5; from 1e-8 to 5e-15 needs ln(2e6) = 14.5 e-folds → 9 more.
        let rate = RATE_ACCELERATION * (1e5f64).ln() / 10.0;
        let expect = 50 + ((1e-8f64 / 5e-15).ln() / rate).ceil() as usize;
        assert_eq!(next_check(&[(40, 1e-3), (50, 1e-8)], 1e-14), Some(expect));
        assert_eq!(expect, 59);
        // Already below the target: the very next iteration.
        assert_eq!(next_check(&[(40, 1e-3), (50, 1e-16)], 1e-14), Some(51));
    }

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
