//! Cotangent stiffness W: closed forms on grids, linear precision, sphere
//! spectrum, degenerate triangles.

mod common;

use common::*;
use dec_operators::{cotan_laplacian, triangle_cotangents, voronoi_mass};
use mesh_io::TriMesh;

#[test]
fn regular_grid_gives_five_point_stencil() {
    // Right isosceles triangles: axis edges get cot 45° twice (W_ij = −1),
    // diagonals cot 90° (0); with the Voronoi mass (h² per interior vertex)
    // A⁻¹ W (x² + y²) = −Δ(x² + y²) = −4 exactly at interior vertices.
    let (nx, ny) = (6, 5);
    let mesh = mesh_gen::grid(nx, ny, 1.2, 1.0);
    let w = dense(&cotan_laplacian(&mesh));
    let a = voronoi_mass(&mesh);
    let f: Vec<f64> = mesh
        .positions
        .iter()
        .map(|p| p[0] * p[0] + p[1] * p[1])
        .collect();
    let n = mesh.n_vertices();
    for j in 1..ny {
        for i in 1..nx {
            let v = j * (nx + 1) + i;
            assert!((a[v] - 0.2 * 0.2).abs() < 1e-14);
            assert!((w[(v, v + 1)] + 1.0).abs() < 1e-12);
            assert!((w[(v, v + nx + 1)] + 1.0).abs() < 1e-12);
            let wf: f64 = (0..n).map(|u| w[(v, u)] * f[u]).sum();
            assert!((wf / a[v] + 4.0).abs() < 1e-9, "vertex {v}: {}", wf / a[v]);
        }
    }
}

#[test]
fn linear_functions_are_harmonic_at_interior_vertices_of_planar_meshes() {
    // Linear precision of the cotangent Laplacian, for any planar triangulation.
    let mesh = jittered_grid(7, 6, 0.4, 0.0, 99);
    let w = dense(&cotan_laplacian(&mesh));
    let boundary = dec_operators::boundary_vertices(&mesh).unwrap();
    let f: Vec<f64> = mesh
        .positions
        .iter()
        .map(|p| 0.3 * p[0] - 1.7 * p[1] + 0.5)
        .collect();
    for v in (0..mesh.n_vertices()).filter(|&v| !boundary[v]) {
        let wf: f64 = (0..mesh.n_vertices()).map(|u| w[(v, u)] * f[u]).sum();
        assert!(wf.abs() < 1e-12, "vertex {v}: {wf}");
    }
}

#[test]
fn icosphere_spectrum_approximates_spherical_harmonics() {
    // Unit sphere: eigenvalues l(l+1) with multiplicity 2l+1.
    let mesh = mesh_gen::icosphere(3);
    let w = dense(&cotan_laplacian(&mesh));
    let ev = generalized_eigenvalues(&w, &dec_operators::lumped_mass(&mesh));
    assert!(ev[0].abs() < 1e-10);
    for (range, exact, tol) in [(1..4, 2.0, 0.01), (4..9, 6.0, 0.02), (9..16, 12.0, 0.03)] {
        for k in range {
            assert!((ev[k] - exact).abs() <= tol * exact, "λ_{k} = {}", ev[k]);
        }
    }
}

#[test]
fn degenerate_triangles_get_zero_weight() {
    // collinear triangle and a repeated point: no NaN, no panic, zeros
    assert_eq!(
        triangle_cotangents([[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]),
        [0.0; 3]
    );
    assert_eq!(
        triangle_cotangents([[0.0; 3], [0.0; 3], [1.0, 1.0, 0.0]]),
        [0.0; 3]
    );
    let mesh = TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        vec![[0, 1, 2], [0, 1, 3]],
    );
    let w = dense(&cotan_laplacian(&mesh));
    let single = dense(&cotan_laplacian(&TriMesh::new(
        mesh.positions.clone(),
        vec![[0, 1, 3]],
    )));
    assert!(max_abs(&(&w - &single)) == 0.0);
    assert!(w
        .as_ref()
        .col_iter()
        .all(|c| c.iter().all(|v| v.is_finite())));
}

#[test]
fn equilateral_triangle_closed_form() {
    // cot 60° = 1/√3: W_ij = −1/(2√3), W_ii = 1/√3.
    let s = 3f64.sqrt();
    let mesh = TriMesh::new(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, s / 2.0, 0.0]],
        vec![[0, 1, 2]],
    );
    let w = dense(&cotan_laplacian(&mesh));
    for i in 0..3 {
        for j in 0..3 {
            let expect = if i == j { 1.0 / s } else { -0.5 / s };
            assert!((w[(i, j)] - expect).abs() < 1e-15);
        }
    }
}
