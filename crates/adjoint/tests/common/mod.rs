//! Shared test helpers: perturbed icospheres, relabelled copies, dense
//! bases and pull-back functional maps built from first principles.
#![allow(dead_code)]

use faer::sparse::SparseColMat;
use faer::Mat;
use mesh_io::TriMesh;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spectral_basis::LbBasis;

/// A shape with its operators and a dense Laplace–Beltrami basis.
pub struct Shape {
    pub mesh: TriMesh,
    pub w: SparseColMat<usize, f64>,
    pub basis: LbBasis,
}

impl Shape {
    pub fn new(mesh: TriMesh, k: usize) -> Self {
        let w = dec_operators::cotan_laplacian(&mesh);
        let mass = dec_operators::lumped_mass(&mesh);
        let basis = spectral_basis::dense::eigs_dense(&w.to_dense(), &mass, k);
        Self { mesh, w, basis }
    }
    pub fn n(&self) -> usize {
        self.mesh.n_vertices()
    }
    pub fn lambda(&self, k: usize) -> Vec<f64> {
        self.basis.eigenvalues[..k].to_vec()
    }
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Icosphere with every vertex moved radially by a factor in `[1-amp, 1+amp]`.
pub fn bumpy_sphere(level: u32, amp: f64, seed: u64) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    let mut r = rng(seed);
    for p in &mut m.positions {
        let s = 1.0 + amp * (2.0 * r.random::<f64>() - 1.0);
        for c in p.iter_mut() {
            *c *= s;
        }
    }
    m
}

/// A random permutation `sigma` of `0..n`.
pub fn permutation(n: usize, seed: u64) -> Vec<u32> {
    let mut r = rng(seed);
    let mut p: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        let j = r.random_range(0..=i);
        p.swap(i, j);
    }
    p
}

/// A copy Y of `x` with vertex `y` of Y placed at `g(x.positions[sigma[y]])`:
/// the bijection `T : Y → X` is `T(y) = sigma[y]`.
pub fn relabelled(x: &TriMesh, sigma: &[u32], g: impl Fn([f64; 3]) -> [f64; 3]) -> TriMesh {
    let n = x.n_vertices();
    let mut inv = vec![0u32; n];
    for (y, &s) in sigma.iter().enumerate() {
        inv[s as usize] = y as u32;
    }
    let positions = sigma.iter().map(|&s| g(x.positions[s as usize])).collect();
    let faces = x
        .faces
        .iter()
        .map(|f| [inv[f[0] as usize], inv[f[1] as usize], inv[f[2] as usize]])
        .collect();
    TriMesh::new(positions, faces)
}

/// The inverse of a permutation.
pub fn inverse(sigma: &[u32]) -> Vec<u32> {
    let mut inv = vec![0u32; sigma.len()];
    for (y, &s) in sigma.iter().enumerate() {
        inv[s as usize] = y as u32;
    }
    inv
}

/// Pull-back `C_{X,Y} = Φ_Yᵀ A_Y P Φ_X` (`k_Y × k_X`) of `T : Y → X`
/// given as `target[y] = x` (`P[y, T(y)] = 1`).
pub fn pullback(target: &[u32], bx: &LbBasis, kx: usize, by: &LbBasis, ky: usize) -> Mat<f64> {
    let phix = bx.truncated(kx);
    let pf = Mat::<f64>::from_fn(target.len(), kx, |y, j| phix[(target[y] as usize, j)]);
    by.project(pf.as_ref(), ky)
}

/// Dense pull-back matrix `P` (`n_Y × n_X`).
pub fn pullback_matrix(target: &[u32], n_x: usize) -> Mat<f64> {
    Mat::from_fn(target.len(), n_x, |y, x| {
        if target[y] as usize == x {
            1.0
        } else {
            0.0
        }
    })
}

/// A random `n × m` matrix with entries in `[-1, 1]`.
pub fn random_mat(n: usize, m: usize, seed: u64) -> Mat<f64> {
    let mut r = rng(seed);
    Mat::from_fn(n, m, |_, _| 2.0 * r.random::<f64>() - 1.0)
}

/// A well-conditioned random invertible `k × k` matrix `I + 0.3·R`.
pub fn random_invertible(k: usize, seed: u64) -> Mat<f64> {
    let r = random_mat(k, k, seed);
    Mat::from_fn(k, k, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) + 0.3 * r[(i, j)] / (k as f64).sqrt()
    })
}

/// Relative Frobenius distance `‖a − b‖ / max(‖b‖, tiny)`.
pub fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    (a - b).norm_l2() / b.norm_l2().max(1e-300)
}

pub fn identity(k: usize) -> Mat<f64> {
    Mat::identity(k, k)
}

/// Dense inverse of a square matrix via LU.
pub fn inv(m: &Mat<f64>) -> Mat<f64> {
    use faer::linalg::solvers::Solve;
    m.partial_piv_lu().solve(identity(m.nrows()))
}
