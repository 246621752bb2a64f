//! The matrix-free PCG solve of the adjoint-coupled problem against a dense
//! direct solve of the full (2k₁k₂)² normal equations, and its optimality.

mod common;
use common::*;
use coupled_solve::*;
use proptest::prelude::*;

fn raw(alpha: f64, beta: f64, gamma: f64) -> Params {
    let mut p = Params::paper();
    p.weights = Weights {
        alpha,
        beta,
        gamma,
        mu: 1.0,
    };
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn pcg_matches_dense_direct_solve(
        seed in 0u64..1_000_000, k1 in 2usize..9, k2 in 2usize..9, d in 1usize..12,
        la in -4.0f64..1.0, lb in -3.0f64..4.0, lg in -3.0f64..3.0,
    ) {
        let s = synthetic(k1, k2, d, 0.3, seed);
        let params = raw(10f64.powf(la), 10f64.powf(lb), 10f64.powf(lg));
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = params.effective(&data).unwrap();
        // The solution error is bounded by κ · (relative residual); with
        // weights down to 1e-4 and one descriptor κ reaches ~1e3, so the
        // residual tolerance is 1e-11 (PCG stagnates near 2e-12) for a 1e-7
        // solution check.
        let (c12, c21, info) = solve_raw(&data, &eff, Backend::Pcg, 1e-11, 1e-11, 20_000).unwrap();
        // the oracle: the dense backend on the same problem (assembled from
        // fmap-core's dense normal matrices, independently of the CG's
        // Kronecker operator)
        let (d12, d21, dense) = solve_raw(&data, &eff, Backend::Dense, 1e-11, 1e-6, 0).unwrap();
        prop_assert_eq!(info.backend, Backend::Pcg);
        prop_assert_eq!(dense.backend, Backend::Dense);
        prop_assert!(info.relative_residual <= 1e-11);
        prop_assert!(rel(&c12, &d12) < 1e-7, "C12 {}", rel(&c12, &d12));
        prop_assert!(rel(&c21, &d21) < 1e-7, "C21 {}", rel(&c21, &d21));
        // the problem's energy is half the paper's E₁ + E₂ + E₃ (evaluated
        // term by term from F, G at the dense optimum)
        let e_dense = adjoint_energy(&data, &eff, d12.as_ref(), d21.as_ref());
        prop_assert!((2.0 * info.energy - e_dense).abs() <= 1e-8 * e_dense.abs().max(1e-12));
    }

    #[test]
    fn operator_is_half_the_energy_gradient(seed in 0u64..1_000_000, k in 2usize..7) {
        // central differences of the energy vs 2(𝒜z − b): the operator
        // really is the normal equation of the stated energy
        let s = synthetic(k, k + 1, 4, 0.5, seed);
        let params = raw(0.3, 2.0, 0.7);
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = params.effective(&data).unwrap();
        let sys = pcg_system(&data, &eff);
        let p = faer::Mat::from_fn(k + 1, k, |i, j| ((i * 3 + j * 5) % 7) as f64 / 7.0 - 0.4);
        let q = faer::Mat::from_fn(k + 1, k, |i, j| ((i * 2 + j) % 5) as f64 / 5.0 - 0.3);
        let (ap, aq) = sys.apply(p.as_ref(), q.as_ref());
        let h = 1e-5;
        for (i, j) in [(0, 0), (k, k - 1), (1, 0)] {
            for which in 0..2 {
                let mut pp = p.clone();
                let mut qq = q.clone();
                let mut pm = p.clone();
                let mut qm = q.clone();
                if which == 0 { pp[(i, j)] += h; pm[(i, j)] -= h; } else { qq[(i, j)] += h; qm[(i, j)] -= h; }
                let ep = adjoint_energy(&data, &eff, pp.as_ref(), qq.transpose().to_owned().as_ref());
                let em = adjoint_energy(&data, &eff, pm.as_ref(), qm.transpose().to_owned().as_ref());
                let fd = (ep - em) / (2.0 * h);
                let an = 2.0 * (if which == 0 { ap[(i, j)] } else { aq[(i, j)] } - if which == 0 { sys.rhs().0[(i, j)] } else { sys.rhs().1[(i, j)] });
                prop_assert!((fd - an).abs() < 1e-5 * (1.0 + an.abs()), "{fd} vs {an}");
            }
        }
    }
}

#[test]
fn huge_beta_forces_adjoint_consistency_and_still_converges() {
    let s = synthetic(12, 12, 5, 0.5, 3);
    let params = raw(1e-3, 1e6, 10.0);
    let (c12, c21, rep) = estimate_pair(
        s.f.as_ref(),
        s.g.as_ref(),
        &s.lambda_x,
        &s.lambda_y,
        &params,
    )
    .unwrap();
    assert!(rep.relative_residual <= 1e-10);
    let gap = rel(&c12.c, &c21.c.transpose().to_owned());
    assert!(gap < 1e-4, "C12 vs C21ᵀ: {gap}");
}

/// The CG backend on a normalised (fmap-core `ScaleFree`) problem without
/// operator terms or fixed entries: its Kronecker form uses the Laplacian
/// weight in coupling-spectrum units (`w_l σ²`) and the solvers' ridges;
/// the dense backend on the same problem is the oracle.
#[test]
fn pcg_matches_dense_on_a_scale_free_problem() {
    use fmap_core::estimate::{EstimateOptions, FmapProblem, WeightPreset};
    let s = synthetic(7, 6, 5, 0.3, 11);
    let problem =
        |f: &faer::Mat<f64>, g: &faer::Mat<f64>, lx: &[f64], ly: &[f64], ax: f64, ay: f64| {
            FmapProblem {
                evals_x: lx.to_vec(),
                evals_y: ly.to_vec(),
                area_x: ax,
                area_y: ay,
                const_sign: 1.0,
                descr_x: f.clone(),
                descr_y: g.clone(),
                comm_ops: Vec::new(),
                orient_ops: Vec::new(),
            }
        };
    let fwd = problem(&s.f, &s.g, &s.lambda_x, &s.lambda_y, 2.0, 0.7);
    let rev = problem(&s.g, &s.f, &s.lambda_y, &s.lambda_x, 0.7, 2.0);
    let mut est = EstimateOptions::preset(WeightPreset::ScaleFree);
    est.fix_constant = false;
    est.ridge = 1e-6; // large enough to matter at the checked accuracy
    let pb = CoupledProblem::new(&fwd, &rev, &est).unwrap();
    assert!(pb.is_structured());
    for coupling in [Coupling::new(0.3, 2.0), Coupling::new(10.0, 0.1)] {
        let run = |backend| {
            let o = SolveOptions {
                backend,
                tol: 1e-11,
                ..SolveOptions::default()
            };
            solve_coupled(&pb, &coupling, &o).unwrap()
        };
        let (cg, dense) = (run(Backend::Auto), run(Backend::Dense));
        assert_eq!(cg.backend, Backend::Pcg);
        let e_xy = rel(&cg.c_xy.c, &dense.c_xy.c);
        let e_yx = rel(&cg.c_yx.c, &dense.c_yx.c);
        assert!(e_xy < 1e-7 && e_yx < 1e-7, "{e_xy:e} {e_yx:e}");
        // the energies agree too (both in solver units)
        assert!((cg.energy - dense.energy).abs() <= 1e-9 * dense.energy.abs());
    }
    // with a fixed constant column only the dense backend applies
    est.fix_constant = true;
    let fixed = CoupledProblem::new(&fwd, &rev, &est).unwrap();
    assert!(!fixed.is_structured());
    let o = SolveOptions {
        backend: Backend::Pcg,
        ..SolveOptions::default()
    };
    assert!(matches!(
        solve_coupled(&fixed, &Coupling::none(), &o),
        Err(CoupledError::Unsupported { .. })
    ));
}
