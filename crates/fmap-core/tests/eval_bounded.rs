//! Evaluation of a bad map in bounded time: `geodesic_error_bounds` /
//! `evaluate` are exact up to the reported cutoff, and elsewhere bracket
//! the exact errors of `geodesic_errors` (which explores as far as the
//! errors reach).

use faer::Par;
use fmap_core::eval::{
    accuracy_curve, evaluate, geodesic_error_bounds, geodesic_errors, EvalInput, EvalParams,
    GroundTruth, LandmarkRows, FIRST_RADIUS,
};
use fmap_core::geodesic::ExactGeodesic;
use fmap_core::PointMap;
use rand::{Rng, SeedableRng};

fn tiny_faust() -> mesh_io::TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny/faust/tr_reg_000.off");
    mesh_io::read_mesh(&path).unwrap()
}

/// A good map: every vertex to a mesh neighbour (errors of one edge).
fn neighbour_map(mesh: &mesh_io::TriMesh) -> PointMap {
    let mut t: Vec<u32> = (0..mesh.n_vertices() as u32).collect();
    for f in &mesh.faces {
        t[f[0] as usize] = f[1];
    }
    PointMap::new(t, mesh.n_vertices())
}

/// Every 8th vertex against itself (keeps the exact reference cheap).
fn sparse_identity(n: usize) -> GroundTruth {
    GroundTruth::Pairs((0..n as u32).step_by(8).map(|v| (v, v)).collect())
}

fn random_map(n: usize, seed: u64) -> PointMap {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    PointMap::new((0..n).map(|_| rng.random_range(0..n as u32)).collect(), n)
}

#[test]
fn good_map_errors_are_all_exact() {
    let mesh = tiny_faust();
    let n = mesh.n_vertices();
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let area = mesh.surface_area();
    let gt = GroundTruth::Dense((0..n as u32).collect());
    let map = neighbour_map(&mesh);
    let exact = geodesic_errors(&solver, area, &map, &gt, Par::Seq).unwrap();
    let mut lm = None;
    let b =
        geodesic_error_bounds(&solver, &mesh, area, &map, &gt, 0.25, &mut lm, Par::Seq).unwrap();
    assert_eq!(b.n_bounded, 0);
    assert_eq!(b.exact_cutoff, 0.25);
    assert!(lm.is_none(), "no landmark rows needed");
    let differ = |v: &[f64]| v.iter().zip(&exact).filter(|(a, b)| a != b).count();
    assert_eq!(differ(&b.lower), 0);
    assert_eq!(differ(&b.upper), 0);
}

/// A random map of the tiny FAUST shape against every 8th vertex, with the
/// exact errors `geodesic_errors` finds (exploring as far as they reach).
struct RandomCase {
    mesh: mesh_io::TriMesh,
    solver: ExactGeodesic,
    area: f64,
    map: PointMap,
    gt: GroundTruth,
    exact: Vec<f64>,
}

fn random_case() -> RandomCase {
    let mesh = tiny_faust();
    let n = mesh.n_vertices();
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let area = mesh.surface_area();
    let map = random_map(n, 3);
    let gt = sparse_identity(n);
    let exact = geodesic_errors(&solver, area, &map, &gt, Par::Seq).unwrap();
    RandomCase {
        mesh,
        solver,
        area,
        map,
        gt,
        exact,
    }
}

#[test]
fn random_map_errors_are_exact_below_the_cutoff_and_bracketed_above() {
    let RandomCase {
        mesh,
        solver,
        area,
        map,
        gt,
        exact,
    } = random_case();
    let n = gt.len();
    let mut lm = None;
    let b =
        geodesic_error_bounds(&solver, &mesh, area, &map, &gt, 0.25, &mut lm, Par::Seq).unwrap();
    // Most errors of a random map are far beyond the budgeted radius.
    assert!(b.n_bounded > n / 2, "{} bounded", b.n_bounded);
    assert!(b.exact_cutoff >= FIRST_RADIUS && b.exact_cutoff < 0.25);
    let tol = 1e-12;
    for (k, &e) in exact.iter().enumerate() {
        if b.exact[k] {
            assert_eq!(b.lower[k], e, "pair {k}");
            assert!(e <= b.exact_cutoff + tol);
        } else {
            // Every error at most the cutoff was computed exactly.
            assert!(e > b.exact_cutoff - tol, "pair {k}: {e} bounded");
            assert!(b.lower[k] <= e + tol && e <= b.upper[k] + tol, "pair {k}");
            assert!(b.lower[k] >= b.exact_cutoff - tol);
        }
    }
    // The bounds are informative: the mean lies in a bracket within a
    // factor 2 of itself.
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (lo, hi, ex) = (mean(&b.lower), mean(&b.upper), mean(&exact));
    assert!(
        lo <= ex && ex <= hi && hi < 2.0 * lo,
        "[{lo}, {hi}] vs {ex}"
    );
}

/// The rows of large meshes (edge-graph distances, `d_G ≥ d`) still
/// bracket every bounded error: from below by the radius and the chord
/// only, from above through the landmarks.
#[test]
fn edge_graph_landmark_rows_still_bracket_the_exact_errors() {
    let c = random_case();
    let bounds = |rows: LandmarkRows| {
        let mut lm = Some(rows);
        let (mesh, map) = (&c.mesh, &c.map);
        geodesic_error_bounds(&c.solver, mesh, c.area, map, &c.gt, 0.25, &mut lm, Par::Seq).unwrap()
    };
    let graph_rows = LandmarkRows::edge_graph(&c.mesh, Par::Seq).unwrap();
    assert!(!graph_rows.is_exact());
    let g = bounds(graph_rows);
    let x = bounds(LandmarkRows::new(&c.solver, &c.mesh, Par::Seq).unwrap());
    assert!(g.n_bounded > 0 && g.n_bounded == x.n_bounded);
    let tol = 1e-12;
    let mut looser = 0;
    for (k, &e) in c.exact.iter().enumerate() {
        assert_eq!(g.exact[k], x.exact[k], "pair {k}");
        assert!(g.lower[k] <= e + tol && e <= g.upper[k] + tol, "pair {k}");
        // graph rows can only loosen the exact rows' bracket
        assert!(g.lower[k] <= x.lower[k] + tol && g.upper[k] >= x.upper[k] - tol);
        looser += usize::from(g.lower[k] < x.lower[k] - tol);
    }
    assert!(
        looser > 0,
        "the exact rows' lower bounds were never tighter"
    );
}

#[test]
fn evaluate_reports_the_bracket_and_an_exact_curve_up_to_the_cutoff() {
    let mesh = tiny_faust();
    let n = mesh.n_vertices();
    let gt = sparse_identity(n);
    let map = random_map(n, 5);
    let input = EvalInput {
        mesh_x: &mesh,
        mesh_y: &mesh,
        map: &map,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    let r = evaluate(&input, &EvalParams::default()).unwrap();
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let exact = geodesic_errors(&solver, mesh.surface_area(), &map, &gt, Par::Seq).unwrap();
    let ex_mean = exact.iter().sum::<f64>() / exact.len() as f64;
    assert!(r.n_bounded > 0);
    assert!(r.mean_geodesic_error <= ex_mean && ex_mean <= r.mean_geodesic_error_upper);
    let ex_curve = accuracy_curve(&exact, 0.25, 101).points();
    for (p, q) in r.curve.iter().zip(&ex_curve) {
        if p[0] <= r.exact_cutoff {
            assert_eq!(p[1], q[1], "θ = {}", p[0]);
        } else {
            assert!(p[1] <= q[1], "θ = {}: never claims more accuracy", p[0]);
        }
    }
    // With an infinite cutoff every error is exact (the old behaviour).
    let full = evaluate(
        &input,
        &EvalParams::default().with_exact_cutoff(f64::INFINITY),
    )
    .unwrap();
    assert_eq!(full.n_bounded, 0);
    assert!((full.mean_geodesic_error - ex_mean).abs() <= 1e-12);
}
