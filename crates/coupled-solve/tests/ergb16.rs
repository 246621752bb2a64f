//! The ERGB16 baseline: orthogonality, stationarity to `ergb16_grad_tol`
//! (trust-region and Wen–Yin solvers), energy no worse than MM, monotone
//! energy decrease (MM), recovery of an exact orthogonal map, honest
//! `converged = false` at the iteration cap, and (ignored) the FAUST_r
//! measurements of docs/ERGB16.md.

mod common;
use common::*;
use coupled_solve::*;
use faer::linalg::solvers::Solve;
use faer::Mat;
use proptest::prelude::*;

/// `(I − tΩ/2)⁻¹ (I + tΩ/2)`.
fn cayley(om: &Mat<f64>, t: f64) -> Mat<f64> {
    let eye = Mat::<f64>::identity(om.nrows(), om.ncols());
    (&eye - faer::Scale(0.5 * t) * om)
        .partial_piv_lu()
        .solve(&eye + faer::Scale(0.5 * t) * om)
}

fn orthogonality_error(c: &Mat<f64>) -> f64 {
    (c.transpose() * c - Mat::<f64>::identity(c.ncols(), c.ncols())).norm_l2()
}

fn ergb_params(solver: Ergb16Solver, diag: bool) -> Params {
    let mut p = Params::with_method(Method::Ergb16);
    p.ergb16_solver = solver;
    p.ergb16_diagonality = diag;
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, .. ProptestConfig::default() })]

    #[test]
    fn mm_outputs_orthogonal_maps_and_lowers_the_energy(seed in 0u64..1_000_000, k in 3usize..16, diag in any::<bool>()) {
        let s = synthetic(k, k, 8, 0.3, seed);
        let mut p = ergb_params(Ergb16Solver::Majorization, diag);
        p.ergb16_max_iter = 2000;
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = p.effective(&data).unwrap();
        let out = solve_ergb16(&data, &eff, &p).unwrap();
        prop_assert!(orthogonality_error(&out.c_xy) < 1e-10);
        prop_assert!(orthogonality_error(&out.c_yx) < 1e-10);
        // never worse than the orthogonal identity pair or the zero-iteration start
        let alpha = if diag { eff.weights.alpha } else { 0.0 };
        let eye = Mat::<f64>::identity(k, k);
        let mut p0 = p;
        p0.ergb16_max_iter = 0;
        let start = solve_ergb16(&data, &eff, &p0).unwrap();
        prop_assert!(out.energy <= start.energy * (1.0 + 1e-12));
        prop_assert!((out.energy - ergb16_energy(&data, &eff, alpha, out.c_xy.as_ref(), out.c_yx.as_ref())).abs() <= 1e-9 * out.energy.max(1e-12));
        let at_identity = ergb16_energy(&data, &eff, alpha, eye.as_ref(), eye.as_ref());
        prop_assert!(out.energy <= at_identity * (1.0 + 1e-12), "{} > identity pair {}", out.energy, at_identity);
        // more sweeps never increase the energy (MM is monotone)
        let mut p5 = p;
        p5.ergb16_max_iter = 5;
        p5.ergb16_tol = 0.0;
        let five = solve_ergb16(&data, &eff, &p5).unwrap();
        prop_assert!(five.energy <= start.energy * (1.0 + 1e-12));
        prop_assert!(out.energy <= five.energy * (1.0 + 1e-9) || out.iterations < 5);
        prop_assert_eq!(out.converged, out.relative_gradient <= p.ergb16_grad_tol);
    }

    // Mutation tried: W = Cᵀ∇E − ∇EᵀC negated (wrong gradient sign) -> the
    // trust region stalls uphill and `converged` is false: fails. (The Cayley
    // factor without its inverse, `I + Ω/2`, passes here: the polar
    // re-projection makes it a valid first-order retraction; the unit test
    // in ergb16.rs catches it.)
    #[test]
    fn trust_region_reaches_the_gradient_tolerance_on_orthogonal_maps(seed in 0u64..1_000_000, k in 3usize..16, diag in any::<bool>()) {
        let s = synthetic(k, k, 8, 0.3, seed);
        let p = ergb_params(Ergb16Solver::TrustRegion, diag);
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = p.effective(&data).unwrap();
        let out = solve_ergb16(&data, &eff, &p).unwrap();
        prop_assert!(orthogonality_error(&out.c_xy) <= 1e-10, "{}", orthogonality_error(&out.c_xy));
        prop_assert!(orthogonality_error(&out.c_yx) <= 1e-10, "{}", orthogonality_error(&out.c_yx));
        prop_assert!(out.converged, "rel. gradient {:.2e} after {} iterations", out.relative_gradient, out.iterations);
        prop_assert!(out.relative_gradient <= p.ergb16_grad_tol);
        prop_assert!(out.iterations < p.ergb16_max_iter);
        // the reported energy is the energy of the returned maps, and not
        // above the start
        let alpha = if diag { eff.weights.alpha } else { 0.0 };
        let e = ergb16_energy(&data, &eff, alpha, out.c_xy.as_ref(), out.c_yx.as_ref());
        prop_assert!((out.energy - e).abs() <= 1e-12 * e.max(1e-300));
        let mut p0 = p;
        p0.ergb16_max_iter = 0;
        let start = solve_ergb16(&data, &eff, &p0).unwrap();
        prop_assert!(out.energy <= start.energy);
    }

    // Mutation tried: the relative gradient under-reported 1e6× (so
    // convergence is declared early) -> dE/dt = −4.7e-3 against the bound
    // 1.7e-6: fails. (Dropping the coupling term from ∇₁₂E passes here — on
    // these problems it is ≈ 0 at the solution, C₂₁ ≈ C₁₂ᵀ —; the unit test
    // `gradient_matches_finite_differences` in ergb16.rs catches it.)
    #[test]
    fn trust_region_energy_is_not_above_mm_and_is_stationary(seed in 0u64..1_000_000, k in 3usize..16, diag in any::<bool>()) {
        let s = synthetic(k, k, 8, 0.3, seed);
        let p = ergb_params(Ergb16Solver::TrustRegion, diag);
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let eff = p.effective(&data).unwrap();
        let tr = solve_ergb16(&data, &eff, &p).unwrap();
        let mut pm = ergb_params(Ergb16Solver::Majorization, diag);
        pm.ergb16_tol = 0.0; // run MM until the gradient tolerance or the cap
        let mm = solve_ergb16(&data, &eff, &pm).unwrap();
        prop_assert!(tr.energy <= mm.energy * (1.0 + 1e-9),
            "trust region {} ({} it, rel. grad {:.1e}) > MM {} ({} sweeps, rel. grad {:.1e})",
            tr.energy, tr.iterations, tr.relative_gradient, mm.energy, mm.iterations, mm.relative_gradient);
        // stationarity checked without the solver's gradient: dE/dt of the
        // true energy along (C₁₂R(tΩ₁), C₂₁R(tΩ₂)) by central differences
        let alpha = if diag { eff.weights.alpha } else { 0.0 };
        let e = |a: &Mat<f64>, b: &Mat<f64>| ergb16_energy(&data, &eff, alpha, a.as_ref(), b.as_ref());
        for dir in 0..3u64 {
            let om = |salt: u64| {
                let a = Mat::<f64>::from_fn(k, k, |i, j| {
                    ((((i * 7 + j * 13) as u64 + seed + dir * 5 + salt) % 17) as f64) / 17.0 - 0.5
                });
                &a - a.transpose()
            };
            let (o1, o2) = (om(1), om(2));
            let h = 1e-5;
            let at = |t: f64| e(&(&tr.c_xy * cayley(&o1, t)), &(&tr.c_yx * cayley(&o2, t)));
            let slope = (at(h) - at(-h)) / (2.0 * h);
            let scale = tr.energy * (o1.norm_l2() + o2.norm_l2());
            prop_assert!(slope.abs() <= 1e-6 * scale, "dE/dt = {slope:.3e} (scale {scale:.3e})");
        }
    }
}

// Synthetic problems whose polar-factor start lies in the wrong connected
// component of O(k) × O(k) (a sign of det C₁₂ or det C₂₁), which Cayley steps
// cannot leave. Mutation tried: no MM warm-up sweeps and no component check
// -> seed 1015 (k = 15, diagonality) ends in the start's component at
// energy 5.08 against MM's 2.33: fails.
#[test]
fn trust_region_energy_is_not_above_mm_from_wrong_component_starts() {
    let det_signs = |o: &Ergb16Output| (o.c_xy.determinant() > 0.0, o.c_yx.determinant() > 0.0);
    let mut switched = 0;
    for (seed, k, diag) in [
        (1015u64, 15usize, true),
        (1015, 15, false),
        (2010, 10, false),
        (3010, 10, true),
        (4010, 10, false),
        (6010, 10, true),
    ] {
        let s = synthetic(k, k, 8, 0.3, seed);
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
        let p = ergb_params(Ergb16Solver::TrustRegion, diag);
        let eff = p.effective(&data).unwrap();
        let tr = solve_ergb16(&data, &eff, &p).unwrap();
        let mut pm = ergb_params(Ergb16Solver::Majorization, diag);
        pm.ergb16_max_iter = 2000;
        let mm = solve_ergb16(&data, &eff, &pm).unwrap();
        let mut p0 = p;
        p0.ergb16_max_iter = 0;
        let start = solve_ergb16(&data, &eff, &p0).unwrap();
        switched += usize::from(det_signs(&start) != det_signs(&tr));
        assert!(
            tr.energy <= mm.energy * (1.0 + 1e-9),
            "seed {seed} k {k} diag {diag}: trust region {} > MM {}",
            tr.energy,
            mm.energy
        );
        assert!(tr.converged, "seed {seed}: {:.1e}", tr.relative_gradient);
    }
    // the cases do exercise the component change
    assert!(switched >= 3, "{switched}");
}

// Mutation tried: the retraction along −Ω (`C R(−Ω)`) -> the trust region
// and Wen–Yin stall: fails.
#[test]
fn ergb16_recovers_an_exact_orthogonal_map() {
    let s = synthetic(12, 12, 30, 0.0, 5);
    for solver in [
        Ergb16Solver::TrustRegion,
        Ergb16Solver::CayleyBb,
        Ergb16Solver::Majorization,
    ] {
        let (c12, c21, rep) = estimate_pair(
            s.f.as_ref(),
            s.g.as_ref(),
            &s.lambda_x,
            &s.lambda_y,
            &ergb_params(solver, true),
        )
        .unwrap();
        let e12 = rel(&c12.c, &s.c_true);
        let e21 = rel(&c21.c, &s.c_true.transpose().to_owned());
        assert!(e12 < 1e-3 && e21 < 1e-3, "{solver:?}: {e12:.1e} {e21:.1e}");
        assert!(rep.iterations >= 1, "{solver:?}");
        if solver != Ergb16Solver::Majorization {
            assert!(rep.converged, "{solver:?}: {:.1e}", rep.relative_residual);
        }
    }
}

// Mutation tried: `converged: true` unconditionally -> fails (as does
// `mm_outputs_orthogonal_maps_and_lowers_the_energy`).
#[test]
fn ergb16_reports_not_converged_at_the_iteration_cap() {
    let s = synthetic(12, 12, 8, 0.3, 11);
    for solver in [
        Ergb16Solver::TrustRegion,
        Ergb16Solver::CayleyBb,
        Ergb16Solver::Majorization,
    ] {
        for diag in [true, false] {
            let mut p = ergb_params(solver, diag);
            p.ergb16_max_iter = 3;
            let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
            let eff = p.effective(&data).unwrap();
            let out = solve_ergb16(&data, &eff, &p).unwrap();
            assert_eq!(out.iterations, 3, "{solver:?} diag {diag}");
            assert!(!out.converged, "{solver:?} diag {diag}");
            assert!(out.relative_gradient > p.ergb16_grad_tol);
            // not an error through the pipeline either
            let (_, _, rep) =
                estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &p).unwrap();
            assert!(
                !rep.converged && rep.iterations == 3,
                "{solver:?} diag {diag}"
            );
            // and the default cap is enough
            p.ergb16_max_iter = Params::default().ergb16_max_iter;
            if solver != Ergb16Solver::Majorization {
                let out = solve_ergb16(&data, &eff, &p).unwrap();
                assert!(out.converged, "{solver:?} diag {diag}");
            }
        }
    }
}

// Mutation tried: the Standard arm reports `false` -> fails.
#[test]
fn standard_and_adjoint_report_converged() {
    let s = synthetic(10, 10, 12, 0.1, 3);
    for m in [Method::Standard, Method::Adjoint] {
        let (_, _, rep) = estimate_pair(
            s.f.as_ref(),
            s.g.as_ref(),
            &s.lambda_x,
            &s.lambda_y,
            &Params::with_method(m),
        )
        .unwrap();
        assert!(rep.converged, "{m:?}");
    }
}

/// FAUST_r measurements of docs/ERGB16.md (the bench-faust setting: WKS with
/// 100 energies, every 5th kept = 20 descriptors, k = 60, bases of 100
/// eigenpairs, scale-free default weights, with and without diagonality —
/// the latter with α = 0 as `bench-faust --no-diagonality`). Per pair: MM at
/// its old 2000-sweep cap, Wen–Yin at the defaults, the trust region at
/// tolerances 1e-4 … 1e-8 (1e-6 is the default) and a reference trust-region
/// solve at 1e-10 (cap 2000); for each the distance to the reference
/// (relative Frobenius of C₁₂, and the fraction of vertices whose
/// nearest-neighbour pointwise map differs) and the mean geodesic error of
/// the nearest-neighbour map (no ICP; 300 farthest-point samples, direct
/// ground truth), plus the adjoint method for comparison. Prints a markdown
/// table. Needs `$ADJMAP_DATA` (default `/work/shared/data`)`/FAUST_r`:
///
/// ```text
/// CARGO_TARGET_DIR=... cargo test --release -p coupled-solve --test ergb16 \
///     -- --ignored --nocapture faust_r_measurements
/// ```
/// `ERGB16_PAIRS=n` (default 5) takes the first n pairs of
/// `test_pairs_in_this_split.txt`.
#[test]
#[ignore = "needs the FAUST_r data and a few minutes in release; prints the docs/ERGB16.md table"]
fn faust_r_measurements() {
    use faer::Par;
    use fmap_core::convert::{fmap_to_pointwise, Recovery};
    use fmap_core::eval::{evaluate, EvalInput, EvalParams, EvalSampling, GroundTruth};
    use fmap_core::geodesic::Metric;
    use fmap_core::pipeline::{compute_descriptors, DescriptorKind, DescriptorOptions};
    use fmap_core::FunctionalMap;
    use spectral_basis::{compute_basis, BasisOptions};
    use std::time::Instant;

    let root = std::path::PathBuf::from(
        std::env::var("ADJMAP_DATA").unwrap_or_else(|_| "/work/shared/data".into()),
    )
    .join("FAUST_r");
    let Ok(pairs) = mesh_io::read_pair_list(root.join("test_pairs_in_this_split.txt")) else {
        eprintln!("FAUST_r not found under {}: skipped", root.display());
        return;
    };
    let n: usize = std::env::var("ERGB16_PAIRS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let dir = root.join("vtx_5k");
    let k = 60;
    println!("| pair | diag. | solver | iterations | Hessian products | seconds | energy | rel. gradient | converged | ‖C₁₂ − C₁₂ʳᵉᶠ‖/‖C₁₂ʳᵉᶠ‖ | NN map ≠ ref. | NN geodesic error |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (a, b) in pairs.iter().take(n) {
        // bench-faust direction: shape 1 / X = target b, shape 2 / Y = source a
        let my = mesh_io::read_mesh(dir.join(format!("{a}.off"))).unwrap();
        let mx = mesh_io::read_mesh(dir.join(format!("{b}.off"))).unwrap();
        let (bx, _) = compute_basis(&mx, 100, &BasisOptions::default()).unwrap();
        let (by, _) = compute_basis(&my, 100, &BasisOptions::default()).unwrap();
        let mut dopts = DescriptorOptions::default();
        dopts.kind = DescriptorKind::Wks { n: 100 };
        dopts.k_descr = k;
        dopts.subsample = 5;
        let (dx, dy) = compute_descriptors(&bx, &by, &dopts).unwrap();
        let f = bx.project(dx.as_ref(), k);
        let g = by.project(dy.as_ref(), k);
        let (l1, l2) = (&bx.eigenvalues[..k], &by.eigenvalues[..k]);
        let vts = |s: &str, n| mesh_io::read_vts(dir.join("corres").join(s), Some(n)).unwrap();
        let gt = GroundTruth::from_index_lists(
            &vts(&format!("{a}.vts"), my.n_vertices()),
            &vts(&format!("{b}.vts"), mx.n_vertices()),
        )
        .unwrap();
        let eval = EvalParams::default().with_sampling(EvalSampling::Fps {
            n_samples: 300,
            metric: Metric::Euclidean,
        });
        let nn = |c: &Mat<f64>| {
            fmap_to_pointwise(
                &FunctionalMap::new(c.clone()),
                &bx,
                &by,
                Recovery::Spectral,
                Par::Seq,
            )
            .unwrap()
        };
        let geo = |m: &fmap_core::PointMap| {
            let input = EvalInput {
                mesh_x: &mx,
                mesh_y: &my,
                map: m,
                gt: &gt,
                sym_gt: None,
                back_map: None,
            };
            evaluate(&input, &eval).unwrap().mean_geodesic_error
        };
        let data = PairData::new(f.as_ref(), g.as_ref(), l1, l2).unwrap();
        for diag in [true, false] {
            let params = |solver: Ergb16Solver, cap: usize, tol: f64| {
                let mut p = ergb_params(solver, diag);
                if !diag {
                    p.weights.alpha = 0.0; // as bench-faust --no-diagonality
                }
                p.ergb16_max_iter = cap;
                p.ergb16_grad_tol = tol;
                p
            };
            let run = |p: Params| {
                let eff = p.effective(&data).unwrap();
                let t = Instant::now();
                let out = solve_ergb16(&data, &eff, &p).unwrap();
                (out, t.elapsed().as_secs_f64())
            };
            let (reference, t_ref) = run(params(Ergb16Solver::TrustRegion, 2000, 1e-10));
            let ref_map = nn(&reference.c_xy);
            let d = if diag { "yes" } else { "no" };
            let row = |name: &str, c: &Mat<f64>, cols: String| {
                let m = nn(c);
                let differ = m
                    .target
                    .iter()
                    .zip(&ref_map.target)
                    .filter(|(x, y)| x != y)
                    .count() as f64
                    / m.target.len() as f64;
                println!(
                    "| {a}→{b} | {d} | {name} | {cols} | {:.1e} | {:.4} | {:.4} |",
                    rel(c, &reference.c_xy),
                    differ,
                    geo(&m)
                );
            };
            let cols = |o: &Ergb16Output, t: f64| {
                format!(
                    "{} | {} | {t:.3} | {:.7e} | {:.1e} | {}",
                    o.iterations, o.hessian_products, o.energy, o.relative_gradient, o.converged
                )
            };
            let (o, t) = run(params(Ergb16Solver::Majorization, 2000, 1e-6));
            row("MM, cap 2000", &o.c_xy, cols(&o, t));
            let (o, t) = run(params(Ergb16Solver::CayleyBb, 20_000, 1e-6));
            row("Wen–Yin BB", &o.c_xy, cols(&o, t));
            for tol in [1e-4, 1e-5, 1e-6, 1e-8] {
                let (o, t) = run(params(Ergb16Solver::TrustRegion, 20_000, tol));
                row(&format!("TR, tol {tol:.0e}"), &o.c_xy, cols(&o, t));
            }
            row(
                "TR reference, tol 1e-10",
                &reference.c_xy,
                cols(&reference, t_ref),
            );
            let mut pa = Params::default();
            if !diag {
                pa.weights.alpha = 0.0;
            }
            let (c, _, r) = estimate_pair(f.as_ref(), g.as_ref(), l1, l2, &pa).unwrap();
            row(
                "(adjoint)",
                &c.c,
                format!(
                    "{} | – | {:.3} | {:.7e} | {:.1e} | {}",
                    r.iterations, r.seconds, r.energy, r.relative_residual, r.converged
                ),
            );
        }
    }
}

// Mutation tried: the Wen–Yin curve along +W (ascent) -> the line search
// stalls at once and `converged` is false: fails.
#[test]
fn wen_yin_reaches_the_gradient_tolerance_on_small_problems() {
    for (seed, k) in [(1u64, 5usize), (2, 8), (3, 8)] {
        for diag in [true, false] {
            let s = synthetic(k, k, 8, 0.3, seed);
            let p = ergb_params(Ergb16Solver::CayleyBb, diag);
            let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y).unwrap();
            let eff = p.effective(&data).unwrap();
            let out = solve_ergb16(&data, &eff, &p).unwrap();
            assert!(orthogonality_error(&out.c_xy) <= 1e-10);
            assert!(orthogonality_error(&out.c_yx) <= 1e-10);
            assert!(
                out.converged,
                "seed {seed} k {k} diag {diag}: {:.1e}",
                out.relative_gradient
            );
            let mut p0 = p;
            p0.ergb16_max_iter = 0;
            assert!(out.energy <= solve_ergb16(&data, &eff, &p0).unwrap().energy);
        }
    }
}
