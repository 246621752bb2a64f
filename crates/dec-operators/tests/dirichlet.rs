//! Dirichlet restriction: square spectrum, index maps, errors.

mod common;

use common::*;
use dec_operators::*;
use mesh_io::TriMesh;

#[test]
fn dirichlet_spectrum_of_square_approximates_m2_plus_n2() {
    // [0,π]², u = 0 on the boundary: λ = m² + n², m, n ≥ 1.
    let pi = std::f64::consts::PI;
    let mesh = mesh_gen::grid(24, 24, pi, pi);
    let d = dirichlet_laplacian(&mesh).unwrap();
    assert_eq!(d.interior.len(), 23 * 23);
    let ev = generalized_eigenvalues(&dense(&d.stiffness), &d.mass);
    let exact = [2.0, 5.0, 5.0, 8.0, 10.0, 10.0];
    for (k, &e) in exact.iter().enumerate() {
        assert!((ev[k] - e).abs() <= 0.03 * e, "λ_{k} = {} vs {e}", ev[k]);
    }
    assert!(ev[0] > 0.0, "Dirichlet W_II must be positive definite");
}

#[test]
fn index_maps_are_consistent() {
    let mesh = mesh_gen::grid(4, 3, 1.0, 1.0);
    let d = dirichlet_laplacian(&mesh).unwrap();
    assert_eq!(d.interior.len(), 3 * 2);
    assert_eq!(d.stiffness.nrows(), 6);
    let boundary = boundary_vertices(&mesh).unwrap();
    for (v, m) in d.vertex_to_interior.iter().enumerate() {
        assert_eq!(m.is_some(), !boundary[v]);
        if let Some(k) = m {
            assert_eq!(d.interior[*k], v);
        }
    }
    let w = dense(&cotan_laplacian(&mesh));
    let wi = dense(&d.stiffness);
    for (a, &va) in d.interior.iter().enumerate() {
        for (b, &vb) in d.interior.iter().enumerate() {
            assert_eq!(wi[(a, b)], w[(va, vb)]);
        }
    }
    let ext = d.extend_by_zero(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(ext.len(), mesh.n_vertices());
    assert!(ext
        .iter()
        .enumerate()
        .all(|(v, &x)| boundary[v] == (x == 0.0)));
}

#[test]
fn closed_mesh_keeps_every_vertex() {
    let mesh = mesh_gen::icosphere(1);
    let d = dirichlet_laplacian(&mesh).unwrap();
    assert_eq!(d.interior.len(), mesh.n_vertices());
}

#[test]
fn errors_for_no_interior_and_non_manifold() {
    let tri = TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2]],
    );
    assert_eq!(
        dirichlet_laplacian(&tri).unwrap_err(),
        DecError::NoInteriorVertices { n_vertices: 3 }
    );
    let fin = TriMesh::new(
        vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    assert!(matches!(
        dirichlet_laplacian(&fin),
        Err(DecError::NonManifoldEdge {
            a: 0,
            b: 1,
            count: 3
        })
    ));
}
