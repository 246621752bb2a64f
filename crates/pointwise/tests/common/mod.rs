//! Shared helpers for the integration tests (dense eigenbases, ground-truth maps).
#![allow(dead_code)]

use faer::Mat;
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;
use spectral_basis::LbBasis;

/// Dense LB eigenbasis with `k` functions (O(n³): small meshes only).
pub fn dense_basis(mesh: &TriMesh, k: usize) -> LbBasis {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    let mass = dec_operators::lumped_mass(mesh);
    spectral_basis::dense::eigs_dense(&w, &mass, k)
}

/// `C_{X,Y} = Φ_Yᵀ A_Y Π Φ_X` (`k_Y × k_X`) induced by `T : Y → X`.
pub fn gt_fmap(
    t: &PointMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    k_x: usize,
    k_y: usize,
) -> FunctionalMap {
    let phi_x = basis_x.truncated(k_x);
    let pulled = Mat::<f64>::from_fn(t.n_source(), k_x, |y, j| phi_x[(t.target[y] as usize, j)]);
    FunctionalMap::new(basis_y.project(pulled.as_ref(), k_y))
}

/// Mean Euclidean distance on `mesh` between `found[y]` and `truth[y]`.
pub fn mean_euclidean_error(mesh: &TriMesh, found: &PointMap, truth: &PointMap) -> f64 {
    let n = found.target.len();
    let mut acc = 0.0;
    for y in 0..n {
        let a = mesh.positions[found.target[y] as usize];
        let b = mesh.positions[truth.target[y] as usize];
        acc += mesh_io::mesh::norm(mesh_io::mesh::sub(a, b));
    }
    acc / n as f64
}

/// Fraction of vertices mapped exactly to the ground truth.
pub fn exact_fraction(found: &PointMap, truth: &PointMap) -> f64 {
    let hits = found
        .target
        .iter()
        .zip(&truth.target)
        .filter(|(a, b)| a == b)
        .count();
    hits as f64 / found.target.len() as f64
}

/// LB basis with `k` functions: the sparse `spectral_basis::compute_basis`,
/// retried at tol 1e-8 and then replaced by the dense solver if it reports
/// non-convergence (seen on one 1922-vertex sphere: 57/60 pairs at residual
/// 3.5e-10 for the default tol 1e-10).
pub fn basis(mesh: &TriMesh, k: usize) -> LbBasis {
    match spectral_basis::compute_basis(mesh, k, &spectral_basis::BasisOptions::default()) {
        Ok((b, _)) => b,
        Err(e) => {
            eprintln!("compute_basis failed ({e}); retrying at tol 1e-8");
            let mut opts = spectral_basis::BasisOptions::default();
            opts.tol = 1e-8;
            spectral_basis::compute_basis(mesh, k, &opts)
                .map(|r| r.0)
                .unwrap_or_else(|e| {
                    eprintln!("compute_basis failed again ({e}); using the dense solver");
                    dense_basis(mesh, k)
                })
        }
    }
}
