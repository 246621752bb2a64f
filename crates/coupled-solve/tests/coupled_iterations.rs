//! The adjoint-coupled PCG converges within a modest number of iterations on
//! ill-conditioned synthetic problems (few descriptors, so `FFᵀ`, `GGᵀ` are
//! rank-deficient and only the tiny-α commutativity and the γ term constrain
//! most of the map), and still agrees with the dense direct solve there.
//! Iteration counts are deterministic, so these bounds are exact regression
//! checks of the preconditioner (no timing).

mod common;
use common::*;
use coupled_solve::*;

/// The weights these regression counts were measured at: the scale-free
/// `(β, γ) = (1, 0.1)` (the default before the training-split re-choice;
/// the preconditioner's behaviour at the current default `(0.1, 10)`, where
/// the γ term dominates, is checked by
/// `current_default_weights_converge_within_their_measured_count`).
fn reference_params() -> Params {
    let mut p = Params::default();
    p.weights.beta = 1.0;
    p.weights.gamma = 0.1;
    p
}

fn solve(s: &Synthetic, params: &Params) -> (faer::Mat<f64>, faer::Mat<f64>, CoupledSolution) {
    let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
    let eff = params.effective(&data).unwrap();
    solve_raw(
        &data,
        &eff,
        Backend::Pcg,
        params.tol,
        params.tol,
        params.max_iter,
    )
    .unwrap()
}

/// Smallest / largest eigenvalue of the (symmetric) normal-equation
/// operator, by dense EVD of its columns: proves the cases are
/// ill-conditioned.
fn condition_number(s: &Synthetic, params: &Params) -> f64 {
    let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
    let eff = params.effective(&data).unwrap();
    let sys = pcg_system(&data, &eff);
    let (k2, k1) = (data.k_y(), data.k_x());
    let h = k1 * k2;
    let mut a = faer::Mat::<f64>::zeros(2 * h, 2 * h);
    for col in 0..2 * h {
        let mut p = faer::Mat::<f64>::zeros(k2, k1);
        let mut q = faer::Mat::<f64>::zeros(k2, k1);
        let e = col % h;
        if col < h {
            p[(e / k1, e % k1)] = 1.0;
        } else {
            q[(e / k1, e % k1)] = 1.0;
        }
        let (ap, aq) = sys.apply(p.as_ref(), q.as_ref());
        for row in 0..2 * h {
            let e = row % h;
            a[(row, col)] = if row < h {
                ap[(e / k1, e % k1)]
            } else {
                aq[(e / k1, e % k1)]
            };
        }
    }
    let ev = a.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
    let lo = ev.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = ev.iter().cloned().fold(0.0f64, f64::max);
    hi / lo
}

#[test]
fn ill_conditioned_default_weights_converge_in_few_iterations() {
    // k = 40 with only 5 descriptors: 35-dimensional null spaces of FFᵀ, GGᵀ.
    let s = synthetic(40, 40, 5, 0.2, 11);
    let params = reference_params();
    let (_, _, info) = solve(&s, &params);
    assert!(info.relative_residual <= params.tol);
    // measured: 73
    assert!(info.iterations <= 110, "{} iterations", info.iterations);
}

#[test]
fn iterations_are_far_below_the_conditioning_bound() {
    // a half-size analogue whose condition number we can afford to compute:
    // unpreconditioned CG would need O(√κ · ln(1/tol)) iterations
    let s = synthetic(20, 20, 3, 0.2, 11);
    let params = reference_params();
    let kappa = condition_number(&s, &params);
    assert!(kappa > 1e5, "ill-conditioned: κ = {kappa:.2e}");
    let (_, _, info) = solve(&s, &params);
    assert!(info.relative_residual <= params.tol);
    // measured: 46 (√κ ≈ 436)
    assert!(
        (info.iterations as f64) < 0.25 * kappa.sqrt(),
        "{} iterations",
        info.iterations
    );
}

#[test]
fn tiny_alpha_converges_in_few_iterations() {
    let s = synthetic(40, 36, 4, 0.1, 5);
    let mut params = reference_params();
    params.weights.alpha = 1e-6;
    let (_, _, info) = solve(&s, &params);
    assert!(info.relative_residual <= params.tol);
    // measured: 68
    assert!(info.iterations <= 100, "{} iterations", info.iterations);
}

#[test]
fn current_default_weights_converge_within_their_measured_count() {
    // γ = 10 makes the conformal-adjoint term dominate: the same problem as
    // `ill_conditioned_default_weights_converge_in_few_iterations` needs ~10×
    // the iterations (real FAUST_r at k = 60: 1 300–2 500), still far below
    // the cap and to the full tolerance.
    let s = synthetic(40, 40, 5, 0.2, 11);
    let params = Params::default();
    let (_, _, info) = solve(&s, &params);
    assert!(info.relative_residual <= params.tol);
    // measured: 701
    assert!(info.iterations <= 850, "{} iterations", info.iterations);
}

#[test]
fn ill_conditioned_case_matches_the_dense_direct_solve() {
    for (seed, d) in [(1u64, 2usize), (2, 3), (3, 1)] {
        let s = synthetic(10, 11, d, 0.2, seed);
        let params = Params::default();
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = params.effective(&data).unwrap();
        let (c12, c21, info) = solve(&s, &params);
        let (d12, d21) = {
            let (a, b, _) = solve_raw(&data, &eff, Backend::Dense, 1e-11, 1e-6, 0).unwrap();
            (a, b)
        };
        assert!(info.relative_residual <= 1e-10);
        assert!(rel(&c12, &d12) < 1e-6, "C12 {}", rel(&c12, &d12));
        assert!(rel(&c21, &d21) < 1e-6, "C21 {}", rel(&c21, &d21));
    }
}

#[test]
fn a_missed_tolerance_within_accept_tol_returns_the_maps_flagged() {
    // The same ill-conditioned problem stopped after 10 CG iterations: the
    // residual is far above `tol`. Within `accept_tol` the maps come back
    // with `converged = false` (and are the iterate, not zeros); beyond it
    // the solve is an error. Through `estimate_pair` the flag reaches
    // `PairReport::converged`.
    let s = synthetic(40, 40, 5, 0.2, 11);
    let mut params = reference_params();
    params.max_iter = 10;
    let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
    let eff = params.effective(&data).unwrap();
    let (c12, _, info) = solve_raw(&data, &eff, Backend::Pcg, params.tol, 1.0, 10).unwrap();
    assert!(!info.converged);
    assert!(info.relative_residual > params.tol && info.relative_residual <= 1.0);
    assert!(c12.norm_l2() > 0.0);
    let tight = solve_raw(&data, &eff, Backend::Pcg, params.tol, 1e-12, 10);
    assert!(
        matches!(tight, Err(CoupledError::NotConverged { .. })),
        "{tight:?}"
    );
    params.accept_tol = 1.0;
    let run = |p: &Params| {
        estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, p)
            .map(|(_, _, rep)| rep)
    };
    let rep = run(&params).unwrap();
    assert!(!rep.converged && rep.relative_residual > params.tol);
    params.accept_tol = params.tol;
    assert!(run(&params).is_err());
    // and a full solve is flagged converged
    params.max_iter = 20_000;
    assert!(run(&params).unwrap().converged);
}
