//! The robust and point-cloud Laplacians behind `compute_basis`: the robust
//! basis equals the cotangent one on a Delaunay mesh, exists on a
//! non-manifold one, a faceless mesh is solved as a point cloud, and the
//! cache tells the Laplacians apart.

use mesh_io::TriMesh;
use spectral_basis::{compute_basis, compute_point_cloud_basis, BasisOptions, Laplacian};

fn robust() -> BasisOptions {
    let mut o = BasisOptions::default();
    o.laplacian = Laplacian::Robust;
    o
}

#[test]
fn robust_equals_cotan_on_a_delaunay_mesh() {
    let mesh = mesh_gen::icosphere(3);
    let (a, _) = compute_basis(&mesh, 12, &BasisOptions::default()).unwrap();
    let (b, rep) = compute_basis(&mesh, 12, &robust()).unwrap();
    for (x, y) in a.eigenvalues.iter().zip(&b.eigenvalues) {
        assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{x} vs {y}");
    }
    assert!(
        rep.warnings.iter().any(|w| w.contains("robust Laplacian")),
        "{:?}",
        rep.warnings
    );
}

#[test]
fn robust_basis_of_a_non_manifold_mesh() {
    // an icosphere with an obtuse fin on one edge: 3 faces on that edge
    let mut mesh = mesh_gen::icosphere(2);
    let [a, b, _] = mesh.faces[0];
    let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
    let mid = [
        (pa[0] + pb[0]) / 2.0 * 1.05,
        (pa[1] + pb[1]) / 2.0 * 1.05,
        (pa[2] + pb[2]) / 2.0 * 1.05,
    ];
    mesh.positions.push(mid);
    let apex = (mesh.positions.len() - 1) as u32;
    mesh.faces.push([a, b, apex]);
    let (basis, rep) = compute_basis(&mesh, 8, &robust()).unwrap();
    assert!(basis.eigenvalues[0].abs() < 1e-8, "{:?}", basis.eigenvalues);
    assert!(basis.eigenvalues.windows(2).all(|w| w[0] <= w[1] + 1e-12));
    assert!(
        rep.warnings
            .iter()
            .any(|w| w.contains("1 non-manifold edge")),
        "{:?}",
        rep.warnings
    );
}

#[test]
fn a_faceless_mesh_is_a_point_cloud_and_cache_keys_differ() {
    let sphere = mesh_gen::icosphere(3);
    let cloud = TriMesh::new(sphere.positions.clone(), Vec::new());
    let (a, rep) = compute_basis(&cloud, 6, &BasisOptions::default()).unwrap();
    let (b, _) = compute_point_cloud_basis(&cloud.positions, 6, &BasisOptions::default()).unwrap();
    assert_eq!(a.eigenvalues, b.eigenvalues);
    assert!((a.eigenvalues[1] - 2.0).abs() < 0.05, "{:?}", a.eigenvalues);
    assert!(
        rep.warnings[0].starts_with("point-cloud Laplacian"),
        "{:?}",
        rep.warnings
    );
    assert_eq!(a.mass.len(), cloud.n_vertices());
    let k0 = spectral_basis::cache::cache_key(&sphere, 6, &BasisOptions::default());
    let k1 = spectral_basis::cache::cache_key(&sphere, 6, &robust());
    assert_ne!(k0, k1);
    assert_eq!(
        k0,
        spectral_basis::cache::cache_key(&sphere, 6, &BasisOptions::default())
    );
}
