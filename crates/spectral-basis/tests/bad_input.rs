//! Bad or awkward input: each case gives a correct basis with a warning, or
//! a typed error — never a panic.

mod common;
use common::two_copies;
use faer::sparse::{SparseColMat, Triplet};
use mesh_io::TriMesh;
use spectral_basis::{compute_basis, eigsh, BasisOptions, MassRef, SpectralError};

#[test]
fn zero_area_triangle_gives_basis_with_warning() {
    let mut mesh = mesh_gen::icosphere(3);
    // Append a degenerate triangle on three existing (collinear-free but
    // repeated) vertices: zero area, zero cotangent weights.
    let f0 = mesh.faces[0];
    mesh.faces.push([f0[0], f0[1], f0[1]]);
    let (basis, report) = compute_basis(&mesh, 10, &BasisOptions::default()).unwrap();
    assert!(
        report.warnings.iter().any(|w| w.contains("zero-area")),
        "{:?}",
        report.warnings
    );
    assert!(report.max_relative_residual <= 1e-10);
    assert!((basis.eigenvalues[1] - 2.0).abs() < 0.05);
}

#[test]
fn two_components_have_two_zero_eigenvalues() {
    let s = mesh_gen::icosphere(3);
    let mesh = two_copies(&s, [3.0, 0.0, 0.0]);
    let (basis, report) = compute_basis(&mesh, 12, &BasisOptions::default()).unwrap();
    assert_eq!(report.connected_components, Some(2));
    assert_eq!(report.near_zero_eigenvalues, 2);
    // The automatic block size starts at 4, sees four converged copies of
    // the 6-fold l = 1 eigenvalue (which could hide more) and re-solves
    // with 8; nothing else is worth a warning.
    assert!(
        report
            .warnings
            .iter()
            .all(|w| w.contains("re-solved with block size 8")),
        "{:?}",
        report.warnings
    );
    assert_eq!(report.block_size, 8);
    assert!(basis.eigenvalues[0].abs() < 1e-9 && basis.eigenvalues[1].abs() < 1e-9);
    // the l = 1 triplet appears twice (once per sphere): a 6-fold multiplet
    for i in 2..8 {
        assert!(
            (basis.eigenvalues[i] - basis.eigenvalues[2]).abs() < 1e-8,
            "{:?}",
            basis.eigenvalues
        );
    }
    // the zero eigenspace is spanned by the two component indicators
    let n = s.n_vertices();
    for j in 0..2 {
        let v = basis.vectors.col(j);
        let a = v[0];
        let b = v[n];
        for i in 0..n {
            assert!((v[i] - a).abs() < 1e-8 * a.abs().max(b.abs()));
            assert!((v[n + i] - b).abs() < 1e-8 * a.abs().max(b.abs()));
        }
    }
}

#[test]
fn boundary_grid_is_fine() {
    let mesh = mesh_gen::grid(30, 20, 1.5, 1.0);
    let (_, report) = compute_basis(&mesh, 12, &BasisOptions::default()).unwrap();
    assert_eq!(report.near_zero_eigenvalues, 1);
    assert!(report.max_relative_residual <= 1e-10);
}

#[test]
fn nan_coordinates_are_a_typed_error() {
    let mut mesh = mesh_gen::icosphere(2);
    mesh.positions[5][1] = f64::NAN;
    assert!(matches!(
        compute_basis(&mesh, 5, &BasisOptions::default()),
        Err(SpectralError::NonFinite { .. })
    ));
}

#[test]
fn unreferenced_vertex_is_singular_mass() {
    let mut mesh = mesh_gen::icosphere(2);
    mesh.positions.push([5.0, 5.0, 5.0]);
    assert!(matches!(
        compute_basis(&mesh, 5, &BasisOptions::default()),
        Err(SpectralError::SingularMass { vertex: 162, .. })
    ));
}

#[test]
fn bad_sizes_and_k_are_typed_errors() {
    let mesh = mesh_gen::icosphere(1);
    let opts = BasisOptions::default();
    assert!(matches!(
        compute_basis(&mesh, 0, &opts),
        Err(SpectralError::InvalidK { .. })
    ));
    assert!(matches!(
        compute_basis(&mesh, 43, &opts),
        Err(SpectralError::InvalidK { .. })
    ));
    let empty = TriMesh::new(vec![], vec![]);
    assert!(matches!(
        compute_basis(&empty, 1, &opts),
        Err(SpectralError::EmptyMesh)
    ));
    let bad = TriMesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 7]]);
    assert!(matches!(
        compute_basis(&bad, 1, &opts),
        Err(SpectralError::BadFaceIndex { .. })
    ));
    let w = dec_operators::cotan_laplacian(&mesh);
    let mass = vec![1.0; 10];
    assert!(matches!(
        eigsh(&w, MassRef::Diagonal(&mass), 3, &opts),
        Err(SpectralError::DimensionMismatch { .. })
    ));
}

/// Cycle-graph Laplacian minus `delta·I`: one negative eigenvalue `−delta`.
fn shifted_cycle(n: usize, delta: f64) -> SparseColMat<usize, f64> {
    let mut t = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        t.push(Triplet::new(i, j, -1.0));
        t.push(Triplet::new(j, i, -1.0));
        t.push(Triplet::new(i, i, 2.0 - delta));
    }
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

#[test]
fn indefinite_w_retries_the_shift_and_says_so() {
    let n = 600;
    let delta = 0.02;
    let w = shifted_cycle(n, delta);
    let mass = vec![1.0; n];
    // area = n, k = 5: sigma0 = -0.05·4π·5/600 ≈ -5.2e-3 > -delta, so the first
    // factorisation fails; 10·sigma0 ≈ -0.052 works.
    let res = eigsh(&w, MassRef::Diagonal(&mass), 5, &BasisOptions::default()).unwrap();
    assert!(res.report.retries >= 1, "{:?}", res.report);
    assert!(res.report.sigma < -delta);
    assert!(res.report.warnings.iter().any(|w| w.contains("failed")));
    assert!(
        (res.eigenvalues[0] + delta).abs() < 1e-10,
        "{:?}",
        res.eigenvalues
    );
    // cycle spectrum 2 - 2cos(2πj/n) (double for j ≥ 1) minus delta
    let l1 = 2.0 - 2.0 * (2.0 * std::f64::consts::PI / n as f64).cos() - delta;
    assert!(
        (res.eigenvalues[1] - l1).abs() < 1e-9,
        "{} vs {l1}",
        res.eigenvalues[1]
    );
    assert!(
        (res.eigenvalues[2] - l1).abs() < 1e-9,
        "{} vs {l1}",
        res.eigenvalues[2]
    );
}

#[test]
fn nan_in_matrix_is_a_typed_error() {
    let n = 500;
    let mut t = vec![Triplet::new(0, 0, f64::NAN)];
    for i in 1..n {
        t.push(Triplet::new(i, i, 1.0));
    }
    let w = SparseColMat::try_new_from_triplets(n, n, &t).unwrap();
    let mass = vec![1.0; n];
    assert!(matches!(
        eigsh(&w, MassRef::Diagonal(&mass), 3, &BasisOptions::default()),
        Err(SpectralError::NonFinite { .. })
    ));
}
