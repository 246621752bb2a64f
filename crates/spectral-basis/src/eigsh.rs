//! [`eigsh()`]: the `k` smallest eigenpairs of `W φ = λ A φ` for sparse
//! symmetric `W` and SPD `A`.

use crate::dense::eigs_dense_general;
use crate::error::SpectralError;
use crate::krylov_schur::{krylov_schur, KsParams};
use crate::mass::MassRef;
use crate::options::{BasisOptions, ShiftRule, AUTO_BLOCK_SMALL_K};
use crate::report::{Acceptance, ConvergenceReport};
use crate::shift_invert::ShiftInvert;
use crate::sign_rule::{apply_sign_rule, SignFix};
use crate::verify::{check_pairs, orthonormality_error, Conditioning, PairCheck};
use faer::sparse::SparseColMat;
use faer::Mat;
use std::time::Instant;

/// Maximum `A`-orthonormality defect `max |ΦᵀAΦ − I|` accepted.
pub const ORTHONORMALITY_TOL: f64 = 1e-10;
/// Eigenvalues with `|λ| ≤ NEAR_ZERO · (1/area)` count as zero.
pub const NEAR_ZERO: f64 = 1e-6;
/// The Krylov iteration stops expanding once every wanted Ritz estimate
/// `‖Sφ − θφ‖_A / |θ|` is below `max(KRYLOV_TOL_FACTOR · opts.tol,`
/// [`KRYLOV_TOL_MIN`]`)`; the polished vectors are then checked against
/// `opts.tol` itself. Why tighter: polishing removes the high-frequency
/// rounding error but the final residual still follows the Krylov
/// estimate (SCAPE mesh000, k = 60: estimates 1e-11 → max residual 2.4e-10,
/// 1e-14 → 2.8e-11; scipy/ARPACK, which iterates to machine precision,
/// 2.7e-10). With the default `opts.tol = 1e-10` the estimates go to 1e-14,
/// and the residuals on the FAUST/SCAPE/TOSCA and sphere benchmarks are at
/// or below ARPACK's (`docs/BENCHMARKS.md`); mid-cycle convergence checks
/// keep the extra accuracy cheap.
pub const KRYLOV_TOL_FACTOR: f64 = 1e-4;
/// Floor of the Krylov tolerance (the estimates bottom out near 1e-16).
pub const KRYLOV_TOL_MIN: f64 = 1e-14;
/// A shift more than this factor away from the default rule's (either
/// way) that does not converge is retried once with the default: with
/// `|σ| ≪ λ_k` rounding bounds the attainable residuals (FAUST tr_reg_000
/// at `σ = −10⁻⁴`, k = 60: 57 of 60 pairs reach 1e-10), with `|σ| ≫ λ_k`
/// convergence is slow. The eigenpairs do not depend on the shift.
pub const FALLBACK_SHIFT_RATIO: f64 = 10.0;
/// How many times the shift is multiplied by 10 when `W − σA` fails to factor.
pub const MAX_SHIFT_RETRIES: usize = 4;

/// Eigenpairs from [`eigsh()`].
#[derive(Clone, Debug)]
pub struct EigResult {
    /// `λ_0 ≤ … ≤ λ_{k−1}` (Rayleigh quotients of the returned vectors).
    pub eigenvalues: Vec<f64>,
    /// `Φ`, `n × k`, `ΦᵀAΦ = I`, signs fixed by [`crate::sign_rule`].
    pub vectors: Mat<f64>,
    /// Diagnostics.
    pub report: ConvergenceReport,
}

fn check_finite_sparse(
    m: &SparseColMat<usize, f64>,
    what: &'static str,
) -> Result<(), SpectralError> {
    if m.val().iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SpectralError::NonFinite { what })
    }
}

/// The `k` smallest eigenpairs of `W φ = λ A φ`.
///
/// `W` is `n × n` sparse symmetric (both triangles stored), positive
/// semi-definite in the intended use; `A` is `n × n` SPD (diagonal or
/// sparse). Shift-invert with `σ` from `opts.shift` (total area `1ᵀA1`),
/// faer's sparse Cholesky (AMD, supernodal) of `W − σA`, and block
/// Krylov–Schur on `S = (W − σA)⁻¹A` in the `A`-inner product.
/// Problems with `n ≤ opts.dense_threshold` (or too small for the Krylov
/// basis) use a dense O(n³) solve.
///
/// # Scale
/// The solve runs on the area-normalised pencil `(W, A/area)`
/// (`area = 1ᵀA1`) and the result is mapped back: `λ = λ'/area`,
/// `φ = φ'/√area`; residuals, `σ` and the failed shifts in the report are
/// in the original units, `ρ_i` is the same in both. For a mesh scaled by
/// `s` (`W` unchanged, `A → s²A`) the eigenvalues therefore scale by
/// exactly `1/s²` and the vectors by `1/s` up to rounding of the input,
/// and the solver takes the same path at every scale.
///
/// # Guarantees
/// On `Ok`, `max |ΦᵀAΦ − I| ≤ 1e-10`, eigenvalues are ascending Rayleigh
/// quotients, each column follows the sign rule, and every pair satisfies
/// `ρ_i ≤ opts.usable_tol` (see [`ConvergenceReport`]). The requested
/// `opts.tol` is met unless the report says otherwise
/// ([`ConvergenceReport::tolerance_met`], [`ConvergenceReport::acceptance`]
/// and a warning): when rounding does not allow it on this problem
/// (`ρ_i` within [`ATTAINABLE_FACTOR`] × the pair's attainable residual,
/// [`ConvergenceReport::attainable_residuals`]) the result is accepted as
/// soon as it gets there; otherwise the best candidate seen is returned
/// when the iteration stops. Within a (numerically) repeated eigenvalue the
/// returned vectors are some `A`-orthonormal basis of the eigenspace:
/// deterministic for identical input and options, but not canonical.
///
/// # Errors
/// - [`SpectralError::InvalidK`] if `k == 0` or `k > n`;
/// - [`SpectralError::DimensionMismatch`] for inconsistent sizes;
/// - [`SpectralError::NonFinite`] for NaN/∞ entries;
/// - [`SpectralError::SingularMass`] if a diagonal mass entry is `≤ 0`;
/// - [`SpectralError::FactorizationFailed`] if `W − σ·10^j A` fails for
///   `j = 0..=4`;
/// - [`SpectralError::NotConverged`] when no candidate with every
///   `ρ_i ≤ opts.usable_tol` was found after every fallback (a genuinely
///   unusable result), [`SpectralError::NotOrthonormal`] when the final
///   orthonormality check fails.
///
/// # Performance
/// One symbolic + numeric sparse Cholesky; per restart cycle about
/// `(ncv − p)/b` multi-RHS solves with `b` columns and O(n·ncv²) dense work.
/// Memory `n·(ncv + b)` doubles for the Krylov basis plus the factor, and
/// `n·k` more for the best rejected candidate.
pub fn eigsh(
    w: &SparseColMat<usize, f64>,
    a: MassRef<'_>,
    k: usize,
    opts: &BasisOptions,
) -> Result<EigResult, SpectralError> {
    let n = w.nrows();
    if w.ncols() != n {
        return Err(SpectralError::DimensionMismatch {
            what: "W must be square",
            expected: n,
            got: w.ncols(),
        });
    }
    if a.n() != n {
        return Err(SpectralError::DimensionMismatch {
            what: "A and W sizes",
            expected: n,
            got: a.n(),
        });
    }
    if k == 0 || k > n {
        return Err(SpectralError::InvalidK { k, n });
    }
    check_finite_sparse(w, "W")?;
    match a {
        MassRef::Diagonal(d) => {
            if d.iter().any(|v| !v.is_finite()) {
                return Err(SpectralError::NonFinite { what: "A" });
            }
            if let Some((i, &m)) = d.iter().enumerate().find(|(_, &m)| m <= 0.0) {
                return Err(SpectralError::SingularMass { vertex: i, mass: m });
            }
        }
        MassRef::Sparse(m) => {
            if m.val().iter().any(|v| !v.is_finite()) {
                return Err(SpectralError::NonFinite { what: "A" });
            }
        }
    }
    let area: f64 = a.total();
    if area.is_nan() || area <= 0.0 || !area.is_finite() {
        return Err(SpectralError::SingularMass {
            vertex: 0,
            mass: area,
        });
    }
    // Area normalisation (see `# Scale`).
    let unit_diag: Vec<f64>;
    let unit_sparse: SparseColMat<usize, f64>;
    let a_unit = match a {
        MassRef::Diagonal(d) => {
            unit_diag = d.iter().map(|v| v / area).collect();
            MassRef::Diagonal(&unit_diag)
        }
        MassRef::Sparse(m) => {
            let sym = m
                .symbolic()
                .to_owned()
                .map_err(|_| SpectralError::Unsupported("out of memory copying A".into()))?;
            unit_sparse = SparseColMat::new(sym, m.val().iter().map(|v| v / area).collect());
            MassRef::Sparse(unit_sparse.as_ref())
        }
    };
    let sigma0 = opts.shift.sigma_unit_area(area, k);
    let mut res = eigsh_unit_area(w, a_unit, k, opts, sigma0, area).map_err(|e| match e {
        SpectralError::FactorizationFailed { last_sigma } => SpectralError::FactorizationFailed {
            last_sigma: last_sigma / area,
        },
        e => e,
    })?;
    for l in &mut res.eigenvalues {
        *l /= area;
    }
    let s = 1.0 / area.sqrt();
    for j in 0..k {
        for v in res.vectors.col_as_slice_mut(j) {
            *v *= s;
        }
    }
    let rep = &mut res.report;
    for r in &mut rep.residuals {
        *r /= area;
    }
    rep.max_residual /= area;
    rep.sigma /= area;
    for f in &mut rep.failed_shifts {
        *f /= area;
    }
    Ok(res)
}

/// [`eigsh()`] on an area-normalised pencil (`1ᵀA1 = 1` up to rounding)
/// with the normalised start shift `sigma0`; `area` (the original one) only
/// converts the shifts quoted in warnings back to the caller's units.
fn eigsh_unit_area(
    w: &SparseColMat<usize, f64>,
    a: MassRef<'_>,
    k: usize,
    opts: &BasisOptions,
    sigma0: f64,
    area: f64,
) -> Result<EigResult, SpectralError> {
    let n = w.nrows();
    let weights = a.lumped_weights();
    let lambda_floor = 1.0 / weights.iter().sum::<f64>();
    // A shift in the caller's units (for messages).
    let orig = |s: f64| s / area;
    let auto_block = opts.block_size.is_none();
    let mut b = opts
        .block_size
        .unwrap_or(if k <= AUTO_BLOCK_SMALL_K { 4 } else { 8 })
        .max(1);
    let ncv_for = |b: usize| {
        opts.ncv
            .unwrap_or((2 * k + 32).max(k + 4 * b))
            .max(k + 2 * b)
            .min(n.saturating_sub(b))
    };
    let mut report = ConvergenceReport {
        n,
        k,
        block_size: b,
        ncv: ncv_for(b),
        tol: opts.tol,
        ..Default::default()
    };
    let par = opts.par;
    let mut cond = Conditioning::of(w.as_ref(), a);

    // The dense O(n³) path: small problems, or a block grown beyond what
    // the Krylov basis holds; `t0` starts the reported iteration time.
    let dense = |mut report: ConvergenceReport, t0: Instant| {
        report.method = "dense".into();
        let (_, mut phi) = eigs_dense_general(w, a, k)?;
        report.iteration_seconds = t0.elapsed().as_secs_f64();
        let cond = Conditioning::of(w.as_ref(), a);
        finish(
            w,
            a,
            &weights,
            lambda_floor,
            &cond,
            &mut phi,
            opts,
            report,
            None,
        )
    };
    if n <= opts.dense_threshold || report.ncv < k + 2 * b {
        return dense(report, Instant::now());
    }
    report.method = "krylov-schur".into();
    let t0 = Instant::now();
    let mut op = ShiftInvert::new(w.as_ref(), a, sigma0, MAX_SHIFT_RETRIES, par)?;
    let measure_eta = |op: &ShiftInvert, cond: &mut Conditioning| {
        cond.sigma = op.sigma;
        let k_norm = cond.w_norm + op.sigma.abs() * cond.a_norm;
        cond.eta = op.backward_error(w.as_ref(), a, k_norm, par);
    };
    measure_eta(&op, &mut cond);
    report.factorization_seconds = t0.elapsed().as_secs_f64();
    report.sigma = op.sigma;
    report.failed_shifts = op.failed_shifts.clone();
    report.retries = op.failed_shifts.len();
    if report.retries > 0 {
        report.warnings.push(format!(
            "Cholesky of W - sigma*A failed for sigma in {:?} (W indefinite?); used sigma = {:e}; \
             eigenvalues below sigma, if any, are not found",
            op.failed_shifts
                .iter()
                .map(|&s| orig(s))
                .collect::<Vec<_>>(),
            orig(op.sigma)
        ));
    }
    // A non-default shift that does not converge is retried once with the
    // default rule (see `FALLBACK_SHIFT_RATIO`).
    let sigma_default = ShiftRule::default().sigma_unit_area(area, k);
    let mut fallback = (op.failed_shifts.is_empty()
        && !(1.0 / FALLBACK_SHIFT_RATIO..=FALLBACK_SHIFT_RATIO)
            .contains(&(op.sigma / sigma_default)))
    .then_some(sigma_default);
    // The best rejected candidate of all attempts: `(Φ, its check, max ρ)`.
    let mut best: Option<(Mat<f64>, PairCheck, f64)> = None;
    let t1 = Instant::now();
    let (mut phi, chk) = loop {
        let ncv = ncv_for(b);
        if ncv < k + 2 * b {
            // The grown block no longer fits the Krylov basis: solve densely.
            return dense(report, t1);
        }
        report.block_size = b;
        report.ncv = ncv;
        let prm = KsParams {
            k,
            block: b,
            ncv,
            tol: (KRYLOV_TOL_FACTOR * opts.tol).max(KRYLOV_TOL_MIN),
            accept_tol: opts.usable_tol.max(opts.tol),
            give_up_on_stall: fallback.is_some(),
            max_restarts: opts.max_restarts,
            seed: opts.seed,
            par,
            multiplet_limit: auto_block.then_some(b),
        };
        // Acceptance = polish (one inverse-iteration + Rayleigh–Ritz step in
        // the original pencil) followed by the explicit residual check of
        // the polished vectors against `opts.tol` or, where rounding does
        // not allow that, the attainable level ([`accepts`]); the accepted
        // vectors and their check go straight to `finish`.
        let mut worst = f64::INFINITY;
        let mut nconv_true = 0;
        let mut accepted: Option<PairCheck> = None;
        let mut polish_seconds = 0.0;
        let mut polish_failed = false;
        let res = krylov_schur(&op, a, &prm, |_theta, phi| {
            if opts.polish {
                let t2 = Instant::now();
                let ok = crate::polish::polish(&op, w.as_ref(), a, phi, par);
                polish_seconds += t2.elapsed().as_secs_f64();
                if !ok {
                    // `phi` now holds the inverse-iteration images: reject
                    // and let the iteration go on.
                    polish_failed = true;
                    return false;
                }
            }
            let mut chk = check_pairs(w.as_ref(), a, phi.as_ref(), lambda_floor, par);
            if opts.polish {
                let t2 = Instant::now();
                crate::polish::repolish_outliers(
                    &op,
                    w.as_ref(),
                    a,
                    phi,
                    &mut chk,
                    lambda_floor,
                    par,
                );
                polish_seconds += t2.elapsed().as_secs_f64();
            }
            let cand_worst = max_of(&chk.relative);
            worst = worst.min(cand_worst);
            nconv_true = chk.relative.iter().filter(|r| **r <= opts.tol).count();
            let ok = accepts(&chk, &cond, lambda_floor, opts);
            if ok {
                accepted = Some(chk);
            } else if cand_worst < best.as_ref().map_or(f64::INFINITY, |b| b.2) {
                best = Some((phi.clone(), chk, cand_worst));
            }
            ok
        });
        {
            // Work of this attempt, including an abandoned one.
            let spent = match &res {
                Ok(out) => out,
                Err(fail) => &fail.spent,
            };
            report.restarts += spent.restarts;
            report.iterations += spent.iterations;
            report.n_solves += spent.n_solves;
            report.solve_seconds += spent.timings[0];
            report.orthogonalization_seconds += spent.timings[1];
            report.rayleigh_ritz_seconds += (spent.timings[2] - polish_seconds).max(0.0);
            report.restart_seconds += spent.timings[3];
            report.polish_seconds += polish_seconds;
        }
        if polish_failed {
            report.warnings.push(
                "a polishing step failed (projected mass not SPD); the iteration went on".into(),
            );
        }
        match res {
            Ok(out) => {
                if let Some(est) = out.stalled {
                    report.warnings.push(format!(
                        "the Krylov residual estimates stalled at {est:.1e}, above the Krylov \
                         tolerance {:.0e} (shift {:e}); accepted on the residual check of the \
                         polished vectors",
                        prm.tol,
                        orig(op.sigma)
                    ));
                }
                if out.replaced_columns > 0 {
                    report.warnings.push(format!(
                        "{} Krylov directions were linearly dependent and replaced by random ones",
                        out.replaced_columns
                    ));
                }
                let phi = out.vectors;
                let Some(chk) = accepted else {
                    return Err(SpectralError::NotConverged {
                        requested: k,
                        converged: nconv_true,
                        max_residual: worst,
                    });
                };
                report.iteration_seconds = t1.elapsed().as_secs_f64();
                if !auto_block {
                    // Ascending λ ↔ descending θ = 1/(λ − σ).
                    let mut theta: Vec<f64> =
                        chk.lambda.iter().map(|l| 1.0 / (l - op.sigma)).collect();
                    theta.sort_by(|x, y| y.total_cmp(x));
                    let cluster = crate::krylov_schur::hiding_cluster(&theta, |_| true, k);
                    if cluster >= b {
                        report.warnings.push(format!(
                            "an eigenvalue of multiplicity >= {cluster} was found with the fixed \
                             block size {b}: copies beyond {b} may be missing (use the automatic \
                             block size)"
                        ));
                    }
                }
                break (phi, chk);
            }
            Err(fail) => {
                if let Some(size) = fail.multiplet {
                    let grown = (2 * b).max(2 * size);
                    report.warnings.push(format!(
                        "a converged cluster of {size} equal eigenvalues reached the block size \
                         {b}: re-solved with block size {grown}"
                    ));
                    b = grown;
                    continue;
                }
                // From the true-residual check when a candidate was
                // checked, else from the Krylov estimates.
                let (converged, max_residual) = if worst.is_finite() {
                    (nconv_true, worst)
                } else {
                    (fail.converged, fail.max_estimate)
                };
                if let Some(sigma) = fallback.take() {
                    report.warnings.push(format!(
                        "no convergence with the shift {:e} ({converged} of {k} pairs met the \
                         tolerance); re-solved with the default shift {:e}",
                        orig(op.sigma),
                        orig(sigma),
                    ));
                    let t2 = Instant::now();
                    op = ShiftInvert::new(w.as_ref(), a, sigma, MAX_SHIFT_RETRIES, par)?;
                    measure_eta(&op, &mut cond);
                    report.factorization_seconds += t2.elapsed().as_secs_f64();
                    report.sigma = op.sigma;
                    report.failed_shifts.extend_from_slice(&op.failed_shifts);
                    report.retries = report.failed_shifts.len();
                    continue;
                }
                // Every attempt stopped short of the acceptance test: the
                // best candidate seen is returned if it is usable.
                match best.take() {
                    Some((phi, chk, cand_worst)) if cand_worst <= opts.usable_tol => {
                        report.iteration_seconds = t1.elapsed().as_secs_f64();
                        break (phi, chk);
                    }
                    _ => {
                        return Err(SpectralError::NotConverged {
                            requested: k,
                            converged,
                            max_residual,
                        })
                    }
                }
            }
        }
    };
    finish(
        w,
        a,
        &weights,
        lambda_floor,
        &cond,
        &mut phi,
        opts,
        report,
        Some(chk),
    )
}

/// How many times the rounding estimate of [`Conditioning::floor`] a pair's
/// residual may be and still count as attainable: the estimate has no
/// safety margin of its own, and the Ritz vectors also carry the Krylov
/// iteration's error (measured: see `docs/BENCHMARKS.md`, "Attainable
/// residuals"). A pair with `ρ_i ≤ max(tol, ATTAINABLE_FACTOR · floor_i /
/// λ_ref)` passes the acceptance test.
pub const ATTAINABLE_FACTOR: f64 = 10.0;

/// `max` of non-negative values (NaN → ∞).
fn max_of(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0,
        |m: f64, r| if r.is_nan() { f64::INFINITY } else { m.max(*r) },
    )
}

/// Per pair, the attainable scale-free residual
/// `ATTAINABLE_FACTOR · floor_i / λ_ref` ([`Conditioning::floor`]), in
/// the order of `chk`. Cost O(k).
fn attainable(chk: &PairCheck, cond: &Conditioning, lambda_floor: f64) -> Vec<f64> {
    let lref = chk.lambda.iter().fold(lambda_floor, |m, l| m.max(l.abs()));
    chk.lambda
        .iter()
        .zip(&chk.norm_ratio)
        .map(|(&l, &q)| ATTAINABLE_FACTOR * cond.floor(l, q) / lref)
        .collect()
}

/// The acceptance test: every `ρ_i ≤ max(tol, min(attainable_i,
/// usable_tol))`.
fn accepts(chk: &PairCheck, cond: &Conditioning, lambda_floor: f64, opts: &BasisOptions) -> bool {
    let att = attainable(chk, cond, lambda_floor);
    chk.relative
        .iter()
        .zip(&att)
        .all(|(&r, &f)| r <= opts.tol.max(f.min(opts.usable_tol)))
}

/// Shared tail: Rayleigh quotients, sort, sign rule, final checks, and the
/// verdict on the tolerance (met / not attainable / only usable).
#[allow(clippy::too_many_arguments)]
fn finish(
    w: &SparseColMat<usize, f64>,
    a: MassRef<'_>,
    weights: &[f64],
    lambda_floor: f64,
    cond: &Conditioning,
    phi: &mut Mat<f64>,
    opts: &BasisOptions,
    mut report: ConvergenceReport,
    checked: Option<PairCheck>,
) -> Result<EigResult, SpectralError> {
    let t0 = Instant::now();
    let par = opts.par;
    let chk =
        checked.unwrap_or_else(|| check_pairs(w.as_ref(), a, phi.as_ref(), lambda_floor, par));
    let k = phi.ncols();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| chk.lambda[i].total_cmp(&chk.lambda[j]));
    permute_cols_in_place(phi, &order);
    let fixes = apply_sign_rule(phi, weights);
    report.sign_fallbacks = fixes.iter().filter(|f| **f == SignFix::MaxEntry).count();
    let eigenvalues: Vec<f64> = order.iter().map(|&i| chk.lambda[i]).collect();
    let att = attainable(&chk, cond, lambda_floor);
    report.residuals = order.iter().map(|&i| chk.residuals[i]).collect();
    report.relative_residuals = order.iter().map(|&i| chk.relative[i]).collect();
    report.attainable_residuals = order.iter().map(|&i| att[i]).collect();
    report.solve_backward_error = cond.eta;
    report.max_residual = report.residuals.iter().cloned().fold(0.0, f64::max);
    report.max_relative_residual = max_of(&chk.relative);
    report.orthonormality_error = orthonormality_error(a, phi.as_ref(), par);
    report.near_zero_eigenvalues = eigenvalues
        .iter()
        .filter(|l| l.abs() <= NEAR_ZERO * lambda_floor)
        .count();
    report.iteration_seconds += t0.elapsed().as_secs_f64();
    let worst = report.max_relative_residual;
    let nconv = chk.relative.iter().filter(|r| **r <= opts.tol).count();
    if worst.is_nan() || worst > opts.usable_tol.max(opts.tol) {
        return Err(SpectralError::NotConverged {
            requested: k,
            converged: nconv,
            max_residual: worst,
        });
    }
    report.tolerance_met = worst <= opts.tol;
    let max_att = max_of(&report.attainable_residuals);
    report.acceptance = if report.tolerance_met {
        Acceptance::Tolerance
    } else if accepts(&chk, cond, lambda_floor, opts) {
        report.warnings.push(format!(
            "the requested residual tolerance {:.0e} is not attainable in floating point for \
             {} of {k} pairs on this mesh (attainable up to {max_att:.1e}: ||W|| = {:.2e}, \
             ||A|| = {:.2e}, solve backward error {:.1e}); returned with max residual \
             {worst:.2e}",
            opts.tol,
            k - nconv,
            cond.w_norm,
            cond.a_norm,
            cond.eta,
        ));
        Acceptance::Attainable
    } else {
        report.warnings.push(format!(
            "the iteration stopped before {} of {k} pairs reached the residual tolerance \
             {:.0e} (attainable estimate {max_att:.1e}); returned the best candidate, max \
             residual {worst:.2e} (usable: <= {:.0e})",
            k - nconv,
            opts.tol,
            opts.usable_tol,
        ));
        Acceptance::Usable
    };
    if report.orthonormality_error > ORTHONORMALITY_TOL {
        return Err(SpectralError::NotOrthonormal {
            deviation: report.orthonormality_error,
        });
    }
    Ok(EigResult {
        eigenvalues,
        vectors: std::mem::replace(phi, Mat::zeros(0, 0)),
        report,
    })
}
/// Column `j` of `phi` becomes the old column `order[j]` (`order` a
/// permutation of `0..k`), by at most `k − 1` column swaps (no `n × k`
/// copy; the common identity order costs nothing).
fn permute_cols_in_place(phi: &mut Mat<f64>, order: &[usize]) {
    // `at[c]`: current position of old column `c`; `held[p]`: old column
    // now at position `p`.
    let mut at: Vec<usize> = (0..order.len()).collect();
    let mut held = at.clone();
    for (j, &want) in order.iter().enumerate() {
        let pos = at[want];
        if pos != j {
            faer::perm::swap_cols_idx(phi.as_mut(), j, pos);
            let moved = held[j];
            held.swap(j, pos);
            at[want] = j;
            at[moved] = pos;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::permute_cols_in_place;
    use faer::Mat;

    #[test]
    fn column_permutation_in_place_matches_a_gather() {
        let orders: [&[usize]; 5] = [
            &[0, 1, 2, 3, 4, 5],
            &[5, 4, 3, 2, 1, 0],
            &[1, 2, 0, 4, 5, 3],
            &[3, 0, 5, 1, 2, 4],
            &[2, 5, 1, 0, 3, 4],
        ];
        for order in orders {
            let orig = Mat::<f64>::from_fn(4, 6, |i, j| (10 * j + i) as f64);
            let mut phi = orig.clone();
            permute_cols_in_place(&mut phi, order);
            let expect = Mat::<f64>::from_fn(4, 6, |i, j| orig[(i, order[j])]);
            assert_eq!(phi, expect, "order {order:?}");
        }
    }
}
