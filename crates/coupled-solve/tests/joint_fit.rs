//! The adjoint-coupled fit on fmap-core problems (descriptor, Laplacian,
//! commutativity and orientation terms): exactness and reductions.

mod common;

use common::synthetic;
use coupled_solve::joint::{joint_energy, solve_adjoint_fit};
use coupled_solve::Coupling;
use faer::Mat;
use fmap_core::{EstimateOptions, FmapProblem, FmapSolver};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A forward problem with `n_ops` random commutativity and orientation
/// pairs, and its role-swapped reverse.
fn problems(k: usize, d: usize, n_ops: usize, seed: u64) -> (FmapProblem, FmapProblem) {
    let s = synthetic(k, k, d, 0.05, seed);
    let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let mut rand_mat = |anti: bool| {
        let a = Mat::from_fn(k, k, |_, _| 2.0 * r.random::<f64>() - 1.0);
        if anti {
            &a - a.transpose()
        } else {
            &a + a.transpose()
        }
    };
    let ops = |r: &mut dyn FnMut(bool) -> Mat<f64>, anti| -> Vec<(Mat<f64>, Mat<f64>)> {
        (0..n_ops).map(|_| (r(anti), r(anti))).collect()
    };
    let comm = ops(&mut rand_mat, false);
    let orient = ops(&mut rand_mat, true);
    let fwd = FmapProblem {
        evals_x: s.lambda_x.clone(),
        evals_y: s.lambda_y.clone(),
        area_x: 1.3,
        area_y: 0.8,
        const_sign: 1.0,
        descr_x: s.f.clone(),
        descr_y: s.g.clone(),
        comm_ops: comm.clone(),
        orient_ops: orient.clone(),
    };
    let swap = |v: &[(Mat<f64>, Mat<f64>)]| v.iter().map(|(a, b)| (b.clone(), a.clone())).collect();
    let rev = FmapProblem {
        evals_x: s.lambda_y,
        evals_y: s.lambda_x,
        area_x: 0.8,
        area_y: 1.3,
        const_sign: 1.0,
        descr_x: s.g,
        descr_y: s.f,
        comm_ops: swap(&comm),
        orient_ops: swap(&orient),
    };
    (fwd, rev)
}

fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// β = γ = 0: the coupled fit is the two independent fmap-core fits.
    #[test]
    fn zero_coupling_gives_the_two_fmap_core_solutions(seed in 0u64..100_000, k in 3usize..9, ops in 0usize..3) {
        let (fwd, rev) = problems(k, 2 * k, ops, seed);
        let est = EstimateOptions::default();
        let fit = solve_adjoint_fit(&fwd, &rev, &est, &Coupling::new(0.0, 0.0)).unwrap();
        let a = FmapSolver::new(&fwd, &est).unwrap().solve().unwrap().map.c;
        let b = FmapSolver::new(&rev, &est).unwrap().solve().unwrap().map.c;
        prop_assert!(rel(&fit.c_xy.c, &a) < 1e-7, "forward {}", rel(&fit.c_xy.c, &a));
        prop_assert!(rel(&fit.c_yx.c, &b) < 1e-7, "reverse {}", rel(&fit.c_yx.c, &b));
    }

    /// The returned pair minimises the coupled energy: every perturbation of
    /// the free entries raises it, and the guarantee was checked.
    #[test]
    fn the_fit_is_the_minimiser(seed in 0u64..100_000, k in 3usize..8, beta in 0.0f64..2.0, gamma in 0.0f64..2.0) {
        let (fwd, rev) = problems(k, k + 3, 2, seed);
        let est = EstimateOptions::default();
        let o = Coupling::new(beta, gamma);
        let fit = solve_adjoint_fit(&fwd, &rev, &est, &o).unwrap();
        prop_assert!(fit.relative_residual <= 1e-8);
        let e0 = joint_energy(&fwd, &rev, &est, &o, fit.c_xy.c.as_ref(), fit.c_yx.c.as_ref()).unwrap();
        prop_assert!((e0 - fit.energy).abs() <= 1e-9 * e0.abs().max(1.0));
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..6 {
            let mut dp = Mat::from_fn(k, k, |_, _| 1e-3 * (2.0 * r.random::<f64>() - 1.0));
            let mut dq = Mat::from_fn(k, k, |_, _| 1e-3 * (2.0 * r.random::<f64>() - 1.0));
            dp.col_mut(0).fill(0.0); // fixed constant columns
            dq.col_mut(0).fill(0.0);
            let e = joint_energy(&fwd, &rev, &est, &o, (&fit.c_xy.c + &dp).as_ref(), (&fit.c_yx.c + &dq).as_ref()).unwrap();
            prop_assert!(e >= e0 - 1e-12 * e0.abs().max(1.0), "{e} < {e0}");
        }
    }
}

/// Stronger area-adjoint coupling brings `C_{X,Y}` and `C_{Y,X}ᵀ` together
/// (in the area-normalised units the coupling acts on).
#[test]
fn beta_pulls_each_map_towards_the_adjoint_of_the_other() {
    let (fwd, rev) = problems(8, 10, 2, 7);
    let est = EstimateOptions::default();
    let s = (fwd.area_y / fwd.area_x).sqrt();
    let gap = |beta: f64| {
        let f = solve_adjoint_fit(&fwd, &rev, &est, &Coupling::new(beta, 0.0)).unwrap();
        let p = &f.c_xy.c * faer::Scale(1.0 / s);
        let q = &f.c_yx.c * faer::Scale(s);
        (&p - q.transpose()).norm_l2()
    };
    let g: Vec<f64> = [0.0, 0.1, 1.0, 100.0].iter().map(|&b| gap(b)).collect();
    assert!(g.windows(2).all(|w| w[1] < w[0]), "{g:?}");
    assert!(g[3] < 0.05 * g[0], "{g:?}");
}

#[test]
fn bad_weights_and_sizes_are_typed_errors() {
    use coupled_solve::CoupledError;
    let (fwd, rev) = problems(4, 6, 0, 1);
    let est = EstimateOptions::default();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let r = solve_adjoint_fit(&fwd, &rev, &est, &Coupling::new(bad, 0.0));
        assert!(
            matches!(r, Err(CoupledError::InvalidWeight { name: "beta", .. })),
            "{bad}: {r:?}"
        );
        let r = solve_adjoint_fit(&fwd, &rev, &est, &Coupling::new(0.0, bad));
        assert!(matches!(
            r,
            Err(CoupledError::InvalidWeight { name: "gamma", .. })
        ));
    }
    let (other, _) = problems(5, 6, 0, 1);
    assert!(matches!(
        solve_adjoint_fit(&fwd, &other, &est, &Coupling::none()),
        Err(CoupledError::DimensionMismatch { .. })
    ));
}

/// The adjoint pipeline's `(β, γ) = (0, 0)` start is fmap-core's own fit, so
/// its candidate set contains the standard pipeline's candidates.
#[test]
fn adjoint_pipeline_contains_the_standard_candidates() {
    use coupled_solve::joint::{default_fits, match_shapes_adjoint};
    use fmap_core::{match_shapes, PipelineOptions};
    use spectral_basis::{compute_basis, BasisOptions};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/tiny/faust");
    let mx = mesh_io::read_mesh(dir.join("tr_reg_000.off")).unwrap();
    let my = mesh_io::read_mesh(dir.join("tr_reg_001.off")).unwrap();
    let (bx, _) = compute_basis(&mx, 30, &BasisOptions::default()).unwrap();
    let (by, _) = compute_basis(&my, 30, &BasisOptions::default()).unwrap();
    let mut o = PipelineOptions::default();
    o.k_init = 10;
    o.k_final = 30;
    o.descriptors.k_descr = 30;
    o.zoomout_samples = Some(300);
    let std = match_shapes(&mx, &bx, &my, &by, &o).unwrap();
    let adj = match_shapes_adjoint(&mx, &bx, &my, &by, &o, &default_fits()).unwrap();
    // Fits × orientations, plus the twin of each orientation's first fit.
    let fits = |r: &fmap_core::MatchResult| r.candidates.iter().filter(|c| !c.twin).count();
    assert_eq!(fits(&adj), 3 * fits(&std));
    assert_eq!(adj.candidates.len() - fits(&adj), 2);
    assert_eq!(std.candidates.len() - fits(&std), 2);
    // Same first fits, hence the same twins.
    for c in &std.candidates {
        let same = adj
            .candidates
            .iter()
            .find(|a| a.fit_index == 0 && a.reversing == c.reversing && a.twin == c.twin)
            .unwrap();
        assert!(rel(&same.init.c, &c.init.c) < 1e-7);
        assert!((same.orientation_score - c.orientation_score).abs() < 1e-6);
    }
    // The winner is the refined candidate of highest mean conformality.
    let conf = |c: &fmap_core::pipeline::Candidate| {
        c.refined.as_ref().map(|r| r.orientation.mean_conformality)
    };
    let best = adj
        .candidates
        .iter()
        .filter_map(conf)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(conf(&adj.candidates[0]), Some(best));
}
