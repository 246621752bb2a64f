//! The sparse Krylov–Schur solver against the dense O(n³) reference.

mod common;
use common::{bumpy_sphere, clusters, min_principal_cos};
use spectral_basis::dense::eigs_dense;
use spectral_basis::{eigsh, BasisOptions, MassRef};

fn compare(
    mesh: &mesh_io::TriMesh,
    k: usize,
    block: Option<usize>,
) -> spectral_basis::ConvergenceReport {
    let w = dec_operators::cotan_laplacian(mesh);
    let mass = dec_operators::lumped_mass(mesh);
    let mut opts = BasisOptions::default();
    opts.dense_threshold = 0; // force the sparse path
    opts.block_size = block;
    let ours = eigsh(&w, MassRef::Diagonal(&mass), k, &opts).unwrap();
    assert_eq!(ours.report.method, "krylov-schur");
    let reference = eigs_dense(&w.to_dense(), &mass, k + 1);
    let scale = reference.eigenvalues[k - 1];
    for i in 0..k {
        let d = (ours.eigenvalues[i] - reference.eigenvalues[i]).abs();
        assert!(
            d <= 1e-8 * scale.max(reference.eigenvalues[i].abs()),
            "λ_{i}: {} vs {}",
            ours.eigenvalues[i],
            reference.eigenvalues[i]
        );
    }
    // Subspaces per cluster (clusters cut at k are skipped: incomplete).
    for c in clusters(&reference.eigenvalues, 1e-9) {
        if c.end > k {
            break;
        }
        let cos = min_principal_cos(
            ours.vectors.as_ref().subcols(c.start, c.len()),
            reference.vectors.as_ref().subcols(c.start, c.len()),
            &mass,
        );
        assert!(cos > 1.0 - 1e-8, "cluster {c:?}: min cos {cos}");
        // Simple eigenvalues: same sign rule → same vector.
        if c.len() == 1 {
            let j = c.start;
            let diff = (0..mesh.n_vertices())
                .map(|i| (ours.vectors[(i, j)] - reference.vectors[(i, j)]).abs())
                .fold(0.0, f64::max);
            let nrm = (0..mesh.n_vertices())
                .map(|i| reference.vectors[(i, j)].abs())
                .fold(0.0, f64::max);
            assert!(diff < 1e-6 * nrm, "vector {j} differs by {diff}");
        }
    }
    ours.report
}

#[test]
fn bumpy_sphere_matches_dense() {
    compare(&bumpy_sphere(3, 0.15), 30, Some(8));
}

#[test]
fn icosphere_multiplets_match_dense_subspaces() {
    compare(&mesh_gen::icosphere(3), 25, Some(8));
}

#[test]
fn grid_with_boundary_matches_dense_small_block() {
    compare(&mesh_gen::grid(24, 18, 1.3, 1.0), 20, Some(4));
}

/// The automatic block size starts at 4; the icosphere's 5-fold
/// (icosahedral) multiplets must make it re-solve with a larger block, and
/// the result must still match the dense reference eigenvalue by
/// eigenvalue and eigenspace by eigenspace.
#[test]
fn automatic_block_size_grows_for_icosphere_multiplets() {
    let report = compare(&mesh_gen::icosphere(3), 40, None);
    assert!(report.block_size >= 8, "block size {}", report.block_size);
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.contains("re-solved with block size")),
        "{:?}",
        report.warnings
    );
}

/// On a mesh without repeated eigenvalues the automatic block size stays
/// at 4 for k ≤ 120 and nothing is re-solved.
#[test]
fn automatic_block_size_is_four_without_multiplets() {
    let report = compare(&bumpy_sphere(3, 0.15), 30, None);
    assert_eq!(report.block_size, 4);
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
}
