//! Heat method and Dijkstra measured against exact geodesics.

use geodesic::{dijkstra_distances, ExactGeodesic, HeatSolver};

/// Mean and max of |approx − exact| / exact over vertices with exact > 0.1·max.
fn rel_errors(approx: &[f64], exact: &[f64]) -> (f64, f64) {
    let dmax = exact.iter().copied().fold(0.0, f64::max);
    let (mut sum, mut max, mut cnt) = (0.0, 0.0f64, 0);
    for (a, e) in approx.iter().zip(exact) {
        if *e > 0.1 * dmax {
            let r = (a - e).abs() / e;
            sum += r;
            max = max.max(r);
            cnt += 1;
        }
    }
    (sum / cnt as f64, max)
}

#[test]
fn heat_is_close_to_exact_on_the_sphere() {
    let mut means = Vec::new();
    for level in 2..=4 {
        let mesh = mesh_gen::icosphere(level);
        let exact = ExactGeodesic::new(&mesh).unwrap().distances(&[0]).unwrap();
        let heat = HeatSolver::new(&mesh).unwrap().distance(&[0]).unwrap();
        let dj = dijkstra_distances(&mesh, &[0]).unwrap();
        let (hm, hx) = rel_errors(&heat, &exact);
        let (dm, dx) = rel_errors(&dj, &exact);
        eprintln!(
            "icosphere {level}: heat rel err mean {hm:.3e} max {hx:.3e}; dijkstra mean {dm:.3e} max {dx:.3e}"
        );
        assert!(heat[0] == 0.0 && heat.iter().all(|d| d.is_finite() && *d >= 0.0));
        means.push(hm);
        if level == 4 {
            assert!(hm < 0.03, "heat mean rel error {hm}");
            assert!(dm > hm, "dijkstra should be worse than heat here");
        }
    }
    assert!(means[2] < means[0]);
}

#[test]
fn heat_on_flat_grid_approximates_euclidean() {
    let mesh = mesh_gen::grid(30, 30, 1.0, 1.0);
    let solver = HeatSolver::new(&mesh).unwrap();
    let src = 15 * 31 + 15; // centre: away from the Neumann boundary
    let heat = solver.distance(&[src]).unwrap();
    let exact: Vec<f64> = mesh
        .positions
        .iter()
        .map(|p| ((p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2)).sqrt())
        .collect();
    let (m, x) = rel_errors(&heat, &exact);
    eprintln!("flat grid 30×30: heat rel err mean {m:.3e} max {x:.3e}");
    assert!(m < 0.05, "{m}");
}

#[test]
fn heat_multi_source_is_near_min_of_single_sources() {
    let mesh = mesh_gen::icosphere(3);
    let solver = HeatSolver::new(&mesh).unwrap();
    let multi = solver.distance(&[0, 5]).unwrap();
    let a = solver.distance(&[0]).unwrap();
    let b = solver.distance(&[5]).unwrap();
    let mut worst: f64 = 0.0;
    for v in 0..mesh.n_vertices() {
        worst = worst.max((multi[v] - a[v].min(b[v])).abs());
    }
    assert!(worst < 0.05 * std::f64::consts::PI, "{worst}");
}

#[test]
fn heat_rejects_bad_sources() {
    let mesh = mesh_gen::icosphere(1);
    let s = HeatSolver::new(&mesh).unwrap();
    assert!(s.distance(&[]).is_err());
    assert!(s.distance(&[1000]).is_err());
    assert!(HeatSolver::with_time(&mesh, -1.0).is_err());
}

#[test]
fn heat_rejects_degenerate_and_malformed_meshes() {
    use geodesic::GeodesicError;
    // dec-operators gives a zero-area face zero weight and area; the heat
    // method must refuse it rather than factorise a singular system.
    let mut mesh = mesh_gen::grid(3, 3, 1.0, 1.0);
    let (a, b) = (mesh.positions[0], mesh.positions[1]);
    mesh.positions
        .push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0]);
    let mid = (mesh.positions.len() - 1) as u32;
    mesh.faces.push([0, 1, mid]);
    assert!(matches!(
        HeatSolver::new(&mesh),
        Err(GeodesicError::DegenerateMesh { .. })
    ));
    let mut bad = mesh_gen::grid(3, 3, 1.0, 1.0);
    bad.faces.push([0, 1, 999]);
    assert!(matches!(
        HeatSolver::with_time(&bad, 0.01),
        Err(GeodesicError::IndexOutOfRange { index: 999, .. })
    ));
    // `new` reads edge lengths first: it must check the corners too (it
    // panicked on them before)
    assert!(matches!(
        HeatSolver::new(&bad),
        Err(GeodesicError::IndexOutOfRange { index: 999, .. })
    ));
}
