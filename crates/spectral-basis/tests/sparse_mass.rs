//! General sparse SPD `A` (Galerkin mass built here) against the dense
//! generalised reference.

use faer::sparse::{SparseColMat, Triplet};
use spectral_basis::dense::eigs_dense_general;
use spectral_basis::{eigsh, BasisOptions, MassRef};

/// Galerkin P1 mass: per face `area/12 · [[2,1,1],[1,2,1],[1,1,2]]`.
fn galerkin_mass(mesh: &mesh_io::TriMesh) -> SparseColMat<usize, f64> {
    let areas = dec_operators::face_areas(mesh);
    let mut t = Vec::new();
    for (f, a) in mesh.faces.iter().zip(areas) {
        for i in 0..3 {
            for j in 0..3 {
                let v = if i == j { a / 6.0 } else { a / 12.0 };
                t.push(Triplet::new(f[i] as usize, f[j] as usize, v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(mesh.n_vertices(), mesh.n_vertices(), &t).unwrap()
}

#[test]
fn galerkin_mass_matches_dense_general() {
    let mesh = mesh_gen::grid(26, 20, 1.3, 1.0);
    let w = dec_operators::cotan_laplacian(&mesh);
    let a = galerkin_mass(&mesh);
    let k = 16;
    let mut opts = BasisOptions::default();
    opts.dense_threshold = 0;
    let ours = eigsh(&w, MassRef::Sparse(a.as_ref()), k, &opts).unwrap();
    assert_eq!(ours.report.method, "krylov-schur");
    assert!(ours.report.orthonormality_error < 1e-10);
    let (vals, _) = eigs_dense_general(&w, MassRef::Sparse(a.as_ref()), k).unwrap();
    for i in 0..k {
        assert!(
            (ours.eigenvalues[i] - vals[i]).abs() < 1e-8 * vals[k - 1],
            "{i}: {} vs {}",
            ours.eigenvalues[i],
            vals[i]
        );
    }
    // Galerkin mass on the Neumann rectangle: λ_1 = (π/1.3)², from above.
    let exact = (std::f64::consts::PI / 1.3).powi(2);
    assert!(ours.eigenvalues[1] > exact && (ours.eigenvalues[1] - exact) / exact < 5e-3);
}

#[test]
fn dense_path_with_sparse_mass_is_checked_too() {
    let mesh = mesh_gen::icosphere(2);
    let w = dec_operators::cotan_laplacian(&mesh);
    let a = galerkin_mass(&mesh);
    let res = eigsh(&w, MassRef::Sparse(a.as_ref()), 9, &BasisOptions::default()).unwrap();
    assert_eq!(res.report.method, "dense");
    assert!(res.report.orthonormality_error < 1e-10);
    assert!(res.eigenvalues[0].abs() < 1e-9);
    for i in 1..4 {
        assert!((res.eigenvalues[i] - 2.0).abs() < 0.1);
    }
}
