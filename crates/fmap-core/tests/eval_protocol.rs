//! The evaluation protocol on generated meshes with closed-form answers.

use faer::Par;
use fmap_core::eval::{
    accuracy_curve, coverage, evaluate, evaluate_with, geodesic_errors, is_flipped,
    round_trip_fraction, surjectivity, symmetric_tolerant_errors, EvalInput, EvalParams,
    EvalSampling, GroundTruth,
};
use fmap_core::geodesic::{ExactGeodesic, HeatSolver, Metric};
use fmap_core::PointMap;
use proptest::prelude::*;

#[test]
fn identity_map_is_perfect() {
    let mesh = mesh_gen::icosphere(2);
    let n = mesh.n_vertices();
    let id = PointMap::identity(n);
    let gt = GroundTruth::Dense((0..n as u32).collect());
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &id,
        gt: &gt,
        sym_gt: Some(&gt),
        back_map: Some(&id),
    };
    let r = evaluate(&input, &EvalParams::default()).unwrap();
    assert_eq!(r.n_evaluated, n);
    assert_eq!(r.mean_geodesic_error, 0.0);
    assert!((r.auc - 1.0).abs() < 1e-15);
    assert!((r.coverage - 1.0).abs() < 1e-12);
    assert_eq!(r.bijectivity, 1.0);
    assert_eq!(r.round_trip, Some(1.0));
    assert!((r.smoothness - 1.0).abs() < 1e-12);
    assert_eq!(r.flipped, Some(false));
    assert_eq!(r.curve.len(), 101);
    assert!(r.curve.iter().all(|p| p[1] == 1.0));
}

/// Shifting every vertex of a flat grid by `k` columns has the analytic
/// error `k·h / √area` (flat: geodesic = Euclidean).
#[test]
fn constant_offset_on_grid_has_analytic_error() {
    let (nx, ny, a, b) = (20usize, 10usize, 2.0, 1.0);
    let mesh = mesh_gen::grid(nx, ny, a, b);
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let k = 3usize;
    let mut target = Vec::new();
    let mut pairs = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            if i + k <= nx {
                target.push(id(i + k, j));
                pairs.push((id(i, j), id(i, j)));
            } else {
                target.push(id(i, j));
            }
        }
    }
    let map = PointMap::new(target, mesh.n_vertices());
    let gt = GroundTruth::Pairs(pairs.clone());
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let area = mesh.surface_area();
    let expect = k as f64 * (a / nx as f64) / area.sqrt();
    for par in [Par::Seq, Par::rayon(2)] {
        let e = geodesic_errors(&solver, area, &map, &gt, par).unwrap();
        assert_eq!(e.len(), pairs.len());
        for x in &e {
            assert!((x - expect).abs() < 1e-10, "{x} vs {expect}");
        }
    }
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &map,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    // Every error (0.21) is above the first-tier radius: by default they
    // are bracketed, exactly here (flat: the chord is the lower bound).
    let bounded = evaluate(&input, &EvalParams::default()).unwrap();
    assert_eq!(bounded.n_bounded, pairs.len());
    assert!((bounded.mean_geodesic_error - expect).abs() < 1e-10);
    assert!(bounded.mean_geodesic_error_upper >= expect - 1e-12);
    let r = evaluate(
        &input,
        &EvalParams::default().with_exact_cutoff(f64::INFINITY),
    )
    .unwrap();
    assert_eq!(r.n_bounded, 0);
    assert!((r.mean_geodesic_error - expect).abs() < 1e-10);
    for (p, q) in bounded.curve.iter().zip(&r.curve) {
        assert!(
            p[1] <= q[1],
            "bounded curve above the exact one at {}",
            p[0]
        );
    }
    // the curve is a step at `expect`
    for p in &r.curve {
        let want = if p[0] >= expect + 1e-9 {
            1.0
        } else if p[0] < expect - 1e-9 {
            0.0
        } else {
            p[1]
        };
        assert_eq!(p[1], want, "threshold {}", p[0]);
    }
    // AUC of a step at e on [0, θ] is ≈ 1 − e/θ (trapezoid, 101 points)
    assert!((r.auc - (1.0 - expect / 0.25)).abs() < 0.01 + 1e-12);
    assert_eq!(r.flipped, None);
}

/// A left–right flipped map on a mirror-symmetric shape: large direct error,
/// zero error against the symmetric ground truth, detected as flipped.
#[test]
fn symmetric_ground_truth_recovers_a_flipped_map() {
    let (nx, ny) = (16usize, 8usize);
    let mut mesh = mesh_gen::grid(nx, ny, 2.0, 1.0);
    for p in &mut mesh.positions {
        p[0] -= 1.0; // [-1, 1] × [0, 1], symmetric under x → −x
        p[2] = 0.2 * (std::f64::consts::PI * p[1]).sin() * (1.0 - p[0] * p[0]); // keep the mirror symmetry
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let n = mesh.n_vertices();
    let mut sym = vec![0u32; n];
    for j in 0..=ny {
        for i in 0..=nx {
            sym[id(i, j) as usize] = id(nx - i, j);
        }
    }
    let flipped_map = PointMap::new(sym.clone(), n);
    let gt = GroundTruth::Dense((0..n as u32).collect());
    let sym_gt = gt.composed_with_symmetry(&sym).unwrap();
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &flipped_map,
        gt: &gt,
        sym_gt: Some(&sym_gt),
        back_map: Some(&flipped_map),
    };
    let r = evaluate(&input, &EvalParams::default()).unwrap();
    assert!(r.mean_geodesic_error > 0.3, "{}", r.mean_geodesic_error);
    assert!(r.mean_symmetric_error.unwrap() < 1e-12);
    assert!(r.mean_symmetry_tolerant_error.unwrap() < 1e-12);
    assert_eq!(r.flipped, Some(true));
    // the mirror is an involution: round trip is exact
    assert_eq!(r.round_trip, Some(1.0));
    // the identity on the same data is not flipped
    let idm = PointMap::identity(n);
    let r2 = evaluate(&EvalInput { map: &idm, ..input }, &EvalParams::default()).unwrap();
    assert_eq!(r2.flipped, Some(false));
}

#[test]
fn coverage_surjectivity_round_trip_closed_forms() {
    let mesh = mesh_gen::icosphere(1);
    let n = mesh.n_vertices();
    let mass = dec_operators::lumped_mass(&mesh);
    let total: f64 = mass.iter().sum();
    let constant = PointMap::new(vec![7; n], n);
    assert!((coverage(&constant, &mass).unwrap() - mass[7] / total).abs() < 1e-15);
    assert!((surjectivity(&constant) - 1.0 / n as f64).abs() < 1e-15);
    // a cyclic shift is a bijection; its inverse round-trips, itself does not
    let shift = PointMap::new((0..n as u32).map(|i| (i + 1) % n as u32).collect(), n);
    let inv = PointMap::new(
        (0..n as u32)
            .map(|i| (i + n as u32 - 1) % n as u32)
            .collect(),
        n,
    );
    assert_eq!(round_trip_fraction(&shift, &inv).unwrap(), 1.0);
    assert_eq!(round_trip_fraction(&shift, &shift).unwrap(), 0.0);
    assert!((coverage(&shift, &mass).unwrap() - 1.0).abs() < 1e-12);
    assert!(coverage(&shift, &mass[1..]).is_err());
}

#[test]
fn flip_rule_thresholds() {
    assert!(is_flipped(0.4, 0.05));
    assert!(!is_flipped(0.05, 0.0)); // direct error too small to call a flip
    assert!(!is_flipped(0.4, 0.3)); // not far below
    assert_eq!(
        symmetric_tolerant_errors(&[1.0, 0.0], &[0.5, 2.0]).unwrap(),
        vec![0.5, 0.0]
    );
    assert!(symmetric_tolerant_errors(&[1.0], &[]).is_err());
}

#[test]
fn sampled_evaluation_uses_fps_samples_and_heat_solver_is_close() {
    let mesh = mesh_gen::icosphere(3);
    let n = mesh.n_vertices();
    // a map that moves each vertex to its FPS-independent neighbour: take the
    // first entry of each face as a deterministic perturbation
    let mut target: Vec<u32> = (0..n as u32).collect();
    for f in &mesh.faces {
        target[f[1] as usize] = f[0];
    }
    let map = PointMap::new(target, n);
    let gt = GroundTruth::Dense((0..n as u32).collect());
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &map,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    let params = EvalParams::default().with_sampling(EvalSampling::Fps {
        n_samples: 100,
        metric: Metric::Dijkstra,
    });
    let sampled = evaluate(&input, &params).unwrap();
    assert_eq!(sampled.n_evaluated, 100);
    let full = evaluate(&input, &EvalParams::default()).unwrap();
    assert_eq!(full.n_evaluated, n);
    assert!(full.mean_geodesic_error > 0.0);
    // sampled mean is an estimate of the full mean
    assert!(
        (sampled.mean_geodesic_error - full.mean_geodesic_error).abs()
            < 0.5 * full.mean_geodesic_error
    );
    let heat = HeatSolver::new(&mesh).unwrap();
    let rh = evaluate_with(&input, &heat, &EvalParams::default()).unwrap();
    let rel = (rh.mean_geodesic_error - full.mean_geodesic_error).abs() / full.mean_geodesic_error;
    assert!(rel < 0.2, "heat vs exact evaluation differ by {rel}");
}

#[test]
fn bad_inputs_are_errors() {
    let mesh = mesh_gen::icosphere(1);
    let n = mesh.n_vertices();
    let id = PointMap::identity(n);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let bad_gt = GroundTruth::Pairs(vec![(0, n as u32)]);
    assert!(geodesic_errors(&solver, 1.0, &id, &bad_gt, Par::Seq).is_err());
    let short = GroundTruth::Dense(vec![0; n - 1]);
    assert!(geodesic_errors(&solver, 1.0, &id, &short, Par::Seq).is_err());
    let gt = GroundTruth::Dense((0..n as u32).collect());
    assert!(geodesic_errors(&solver, 0.0, &id, &gt, Par::Seq).is_err());
    let other = PointMap::identity(n + 1);
    assert!(geodesic_errors(&solver, 1.0, &other, &gt, Par::Seq).is_err());
    assert!(GroundTruth::from_index_lists(&[1, 2], &[3]).is_err());
}

proptest! {
    #[test]
    fn curve_is_monotone_and_bounded(errors in prop::collection::vec(0.0f64..0.5, 1..200), m in 2usize..150) {
        let c = accuracy_curve(&errors, 0.25, m);
        prop_assert_eq!(c.thresholds.len(), m);
        prop_assert!(c.fractions.windows(2).all(|w| w[0] <= w[1]));
        prop_assert!(c.fractions.iter().all(|&f| (0.0..=1.0).contains(&f)));
        let below = errors.iter().filter(|&&e| e <= 0.25).count() as f64 / errors.len() as f64;
        prop_assert!((c.fractions[m - 1] - below).abs() < 1e-15);
        let auc = c.auc();
        prop_assert!((0.0..=1.0).contains(&auc));
        // the AUC is bounded by the curve's extremes
        prop_assert!(auc >= c.fractions[0] - 1e-15 && auc <= c.fractions[m - 1] + 1e-15);
    }
}
