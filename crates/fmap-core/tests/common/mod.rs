//! Shared test helpers: dense bases on small generated meshes.
#![allow(dead_code)]

use faer::Mat;
use mesh_io::TriMesh;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spectral_basis::LbBasis;

/// Dense reference basis with `k` eigenpairs (O(n³); small meshes only).
pub fn dense_basis(mesh: &TriMesh, k: usize) -> LbBasis {
    let wd = dec_operators::cotan_laplacian(mesh).to_dense();
    let mass = dec_operators::lumped_mass(mesh);
    spectral_basis::dense::eigs_dense(&wd, &mass, k)
}

/// A smooth, non-isometric deformation of a sphere-like mesh.
pub fn deformed(mesh: &TriMesh, amp: f64) -> TriMesh {
    let positions = mesh
        .positions
        .iter()
        .map(|p| {
            let s = 1.0 + amp * (2.0 * p[0]).sin() * (1.5 * p[1]).cos() + 0.5 * amp * p[2];
            [p[0] * s * 1.1, p[1] * s, p[2] * s * 0.9]
        })
        .collect();
    TriMesh::new(positions, mesh.faces.clone())
}

/// Scales every coordinate by `s`.
pub fn scaled(mesh: &TriMesh, s: f64) -> TriMesh {
    TriMesh::new(
        mesh.positions.iter().map(|p| p.map(|x| x * s)).collect(),
        mesh.faces.clone(),
    )
}

/// A random permutation `perm` (seeded) and the mesh `Y` with
/// `Y.positions[y] = X.positions[perm[y]]`, so `T: Y → X`, `T(y) = perm[y]`.
pub fn permuted(mesh: &TriMesh, seed: u64) -> (TriMesh, Vec<u32>) {
    let n = mesh.n_vertices();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut perm: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = rng.random_range(0..=i);
        perm.swap(i, j);
    }
    let mut inv = vec![0u32; n];
    for (y, &x) in perm.iter().enumerate() {
        inv[x as usize] = y as u32;
    }
    let positions = perm.iter().map(|&x| mesh.positions[x as usize]).collect();
    let faces = mesh
        .faces
        .iter()
        .map(|f| f.map(|x| inv[x as usize]))
        .collect();
    (TriMesh::new(positions, faces), perm)
}

/// Seeded matrix with entries uniform in [-1, 1).
pub fn random_mat(r: usize, c: usize, seed: u64) -> Mat<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0))
}

/// Max absolute entry difference.
pub fn max_abs_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    m
}

/// Simple HKS-like per-vertex descriptors `Σ_l exp(−λ_l t A) φ_l²·A`
/// (dimensionless, area-normalised times), `n × n_t`.
pub fn test_descriptors(basis: &LbBasis, area: f64, n_t: usize) -> Mat<f64> {
    let n = basis.n_vertices();
    Mat::from_fn(n, n_t, |i, t| {
        let time = 0.005 * 2f64.powi(t as i32);
        (1..basis.k())
            .map(|l| {
                (-basis.eigenvalues[l] * area * time).exp() * basis.vectors[(i, l)].powi(2) * area
            })
            .sum()
    })
}
