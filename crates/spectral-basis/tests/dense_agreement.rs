//! The sparse Krylov–Schur solver against the dense O(n³) reference.

mod common;
use common::{bumpy_sphere, clusters, min_principal_cos};
use spectral_basis::dense::eigs_dense;
use spectral_basis::{eigsh, BasisOptions, MassRef};

fn compare(mesh: &mesh_io::TriMesh, k: usize, block: usize) {
    let w = dec_operators::cotan_laplacian(mesh);
    let mass = dec_operators::lumped_mass(mesh);
    let mut opts = BasisOptions::default();
    opts.dense_threshold = 0; // force the sparse path
    opts.block_size = Some(block);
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
}

#[test]
fn bumpy_sphere_matches_dense() {
    compare(&bumpy_sphere(3, 0.15), 30, 8);
}

#[test]
fn icosphere_multiplets_match_dense_subspaces() {
    compare(&mesh_gen::icosphere(3), 25, 8);
}

#[test]
fn grid_with_boundary_matches_dense_small_block() {
    compare(&mesh_gen::grid(24, 18, 1.3, 1.0), 20, 4);
}
