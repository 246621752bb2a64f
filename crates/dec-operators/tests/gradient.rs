//! Gradient and divergence: exactness on linear functions, sums, signs.

mod common;

use common::*;
use dec_operators::*;
use faer::Mat;

#[test]
fn gradient_of_linear_function_is_exact_on_planar_mesh() {
    let mesh = jittered_grid(5, 4, 0.4, 0.0, 7);
    let g = dense(&gradient(&mesh));
    assert_eq!(
        (g.nrows(), g.ncols()),
        (3 * mesh.n_faces(), mesh.n_vertices())
    );
    let a = [0.7, -1.3, 0.0];
    let f = Mat::<f64>::from_fn(mesh.n_vertices(), 1, |i, _| {
        let p = mesh.positions[i];
        a[0] * p[0] + a[1] * p[1] + 4.0
    });
    let gf = &g * &f;
    for fi in 0..mesh.n_faces() {
        for d in 0..3 {
            assert!((gf[(3 * fi + d, 0)] - a[d]).abs() < 1e-12);
        }
    }
}

#[test]
fn gradient_is_tangent_and_kills_constants_on_curved_mesh() {
    let mesh = perturbed_icosphere(2, 0.05, 2);
    let g = dense(&gradient(&mesh));
    let normals = face_normals(&mesh);
    let ones = Mat::<f64>::from_fn(mesh.n_vertices(), 1, |_, _| 1.0);
    let g1 = &g * &ones;
    assert!(max_abs(&g1) < 1e-12 * max_abs(&g));
    let f = Mat::<f64>::from_fn(mesh.n_vertices(), 1, |i, _| mesh.positions[i][2].powi(2));
    let gf = &g * &f;
    for (fi, n) in normals.iter().enumerate() {
        let dot: f64 = (0..3).map(|d| gf[(3 * fi + d, 0)] * n[d]).sum();
        assert!(dot.abs() < 1e-12);
    }
}

#[test]
fn divergence_of_gradient_is_minus_w() {
    let mesh = perturbed_icosphere(1, 0.1, 5);
    let div = dense(&divergence(&mesh));
    let g = dense(&gradient(&mesh));
    let w = dense(&cotan_laplacian(&mesh));
    assert_eq!(
        (div.nrows(), div.ncols()),
        (mesh.n_vertices(), 3 * mesh.n_faces())
    );
    assert!(max_abs(&(&(&div * &g) + &w)) < 1e-12 * max_abs(&w));
}

#[test]
fn divergence_integrates_to_zero() {
    // Σ_i ∇φ_i = 0 on every face, so Σ_i (Div X)_i = 0 for any field X.
    let mesh = perturbed_icosphere(1, 0.1, 8);
    let div = dense(&divergence(&mesh));
    let x = Mat::<f64>::from_fn(3 * mesh.n_faces(), 1, |r, _| noise(4, r as u64));
    let dx = &div * &x;
    let total: f64 = (0..mesh.n_vertices()).map(|i| dx[(i, 0)]).sum();
    assert!(total.abs() < 1e-12 * max_abs(&dx));
}

#[test]
fn degenerate_face_has_zero_gradient_rows() {
    let mesh = mesh_io::TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2], [0, 1, 3]],
    );
    let g = dense(&gradient(&mesh));
    for r in 0..3 {
        for c in 0..4 {
            assert_eq!(g[(r, c)], 0.0);
        }
    }
    assert!(g[(3, 0)] != 0.0);
}
