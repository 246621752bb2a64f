//! Intrinsic Delaunay Laplacian: no flips on Delaunay meshes, non-negative
//! weights after flips, metric invariants, better spectra on slivers, errors.

mod common;

use common::*;
use dec_operators::*;
use mesh_io::TriMesh;

#[test]
fn delaunay_meshes_need_no_flips_and_keep_w() {
    for mesh in [mesh_gen::icosphere(2), mesh_gen::grid(5, 4, 1.0, 1.0)] {
        let (w, report) = intrinsic_delaunay_laplacian(&mesh).unwrap();
        assert_eq!(report.n_flips, 0);
        assert_eq!(report.n_non_delaunay_before, 0);
        let w0 = dense(&cotan_laplacian(&mesh));
        assert!(max_abs(&(&dense(&w) - &w0)) <= 1e-12 * max_abs(&w0));
    }
}

#[test]
fn sheared_grid_becomes_nonnegative_after_flips() {
    let mesh = sheared_grid(12, 6, 2.0, 1.0, 4);
    let w0 = dense(&cotan_laplacian(&mesh));
    let n = mesh.n_vertices();
    let positive_before = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .filter(|&(i, j)| i != j && w0[(i, j)] > 1e-12)
        .count();
    assert!(
        positive_before > 0,
        "fixture should have negative cotan weights"
    );

    let (tri, report) = intrinsic_delaunay(&mesh).unwrap();
    eprintln!("sheared 12x6 grid: {report:?}");
    assert!(report.n_flips > 0);
    assert!(report.n_non_delaunay_before > 0);
    assert!(report.min_interior_cot_sum_before < 0.0);
    assert!(report.min_interior_cot_sum_after >= -DELAUNAY_TOL);
    assert_eq!(report.n_negative_boundary_edges, 0);
    let w = dense(&tri.cotan_laplacian());
    let scale = max_abs(&w);
    for i in 0..n {
        let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
        assert!(row.abs() <= 1e-12 * scale, "row {i} sums to {row}");
        for j in 0..n {
            assert!((w[(i, j)] - w[(j, i)]).abs() <= 1e-14 * scale);
            if i != j {
                assert!(w[(i, j)] <= 1e-12, "W[{i},{j}] = {}", w[(i, j)]);
            }
        }
    }
    // flips keep the flat metric: total area unchanged, every face valid
    let mass = tri.lumped_mass();
    let total: f64 = mass.iter().sum();
    assert!((total - 2.0).abs() < 1e-12);
    assert!(mass.iter().all(|&m| m > 0.0));
    assert_eq!(tri.n_edges(), report.n_edges);
    assert_eq!(tri.n_faces(), mesh.n_faces());
}

/// Nonzero Neumann eigenvalues of `[0,a]×[0,b]`: π²(m²/a² + n²/b²), sorted.
fn rectangle_neumann(a: f64, b: f64, count: usize) -> Vec<f64> {
    let pi2 = std::f64::consts::PI.powi(2);
    let mut v: Vec<f64> = (0..20)
        .flat_map(|m| (0..20).map(move |n| (m, n)))
        .filter(|&(m, n)| m + n > 0)
        .map(|(m, n)| pi2 * ((m * m) as f64 / (a * a) + (n * n) as f64 / (b * b)))
        .collect();
    v.sort_by(f64::total_cmp);
    v.truncate(count);
    v
}

#[test]
fn idt_spectrum_of_sliver_grid_is_closer_to_analytic() {
    let (a, b) = (2.0, 1.0);
    let mesh = sheared_grid(16, 8, a, b, 5);
    let exact = rectangle_neumann(a, b, 12);
    let rel_err = |ev: &[f64]| -> f64 {
        exact
            .iter()
            .zip(&ev[1..])
            .map(|(e, l)| ((l - e) / e).abs())
            .sum::<f64>()
            / exact.len() as f64
    };
    let ev_cot = generalized_eigenvalues(&dense(&cotan_laplacian(&mesh)), &lumped_mass(&mesh));
    let (tri, _) = intrinsic_delaunay(&mesh).unwrap();
    let ev_idt = generalized_eigenvalues(&dense(&tri.cotan_laplacian()), &tri.lumped_mass());
    let (e_cot, e_idt) = (rel_err(&ev_cot), rel_err(&ev_idt));
    eprintln!("sheared 16x8 grid, first 12 nonzero Neumann eigenvalues, mean rel. error: cotan {e_cot:.4}, IDT {e_idt:.4}");
    assert!(ev_idt[0].abs() < 1e-9 && ev_idt[1] > 1.0);
    assert!(
        e_idt < 0.5 * e_cot,
        "mean relative error: cotan {e_cot:.4}, IDT {e_idt:.4}"
    );
}

#[test]
fn idt_on_obtuse_sphere_preserves_spectrum_roughly() {
    // strongly perturbed sphere: IDT fixes all interior weights (closed mesh)
    let mesh = perturbed_icosphere(2, 0.1, 31);
    let (tri, report) = intrinsic_delaunay(&mesh).unwrap();
    eprintln!("perturbed icosphere(2): {report:?}");
    assert!(report.n_non_delaunay_before > 0);
    assert_eq!(report.n_negative_boundary_edges, 0);
    let w = dense(&tri.cotan_laplacian());
    let n = mesh.n_vertices();
    for i in 0..n {
        for j in 0..n {
            if i != j {
                assert!(w[(i, j)] <= 1e-12);
            }
        }
    }
    let total: f64 = tri.lumped_mass().iter().sum();
    assert!((total - mesh.surface_area()).abs() < 1e-12 * total);
    let ev = generalized_eigenvalues(&w, &tri.lumped_mass());
    assert!(ev[0].abs() < 1e-9 && ev[1] > 0.0);
}

#[test]
fn rejects_non_manifold_and_inconsistent_orientation() {
    let p = vec![
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let fin = TriMesh::new(p.clone(), vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
    assert!(matches!(
        intrinsic_delaunay_laplacian(&fin),
        Err(DecError::NonManifoldEdge { count: 3, .. })
    ));
    let flipped = TriMesh::new(p.clone(), vec![[0, 1, 2], [0, 1, 3]]);
    assert!(matches!(
        intrinsic_delaunay_laplacian(&flipped),
        Err(DecError::InconsistentOrientation { a: 0, b: 1, .. })
    ));
    let repeated = TriMesh::new(p.clone(), vec![[0, 1, 1]]);
    assert_eq!(
        intrinsic_delaunay_laplacian(&repeated).unwrap_err(),
        DecError::RepeatedVertexInFace { face: 0 }
    );
    let mut nan = mesh_gen::icosphere(0);
    nan.positions[0][0] = f64::NAN;
    assert!(matches!(
        intrinsic_delaunay_laplacian(&nan),
        Err(DecError::NonFiniteCoordinate { vertex: 0 })
    ));
}

#[test]
fn collinear_sliver_is_flipped_away() {
    // quad whose diagonal 0–2 makes a zero-area face (0, 1, 2) with vertex 1
    // on the diagonal's line: flipping gives two proper triangles.
    let mesh = TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    );
    let (tri, report) = intrinsic_delaunay(&mesh).unwrap();
    assert_eq!(report.n_flips, 1);
    let mass = tri.lumped_mass();
    assert!(mass.iter().all(|m| m.is_finite()));
    assert!((mass.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    let w = dense(&tri.cotan_laplacian());
    assert!(w
        .as_ref()
        .col_iter()
        .all(|c| c.iter().all(|v| v.is_finite())));
}

#[test]
fn two_collinear_faces_are_left_alone() {
    // four points on a line, two zero-area faces: no flip can create area
    let mesh = TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]],
        vec![[0, 1, 2], [0, 2, 3]],
    );
    let (w, report) = intrinsic_delaunay_laplacian(&mesh).unwrap();
    assert_eq!(report.n_flips, 0);
    assert!(max_abs(&dense(&w)) == 0.0);
}
