//! Shared fixtures for the `descriptors_*` integration tests: generated
//! meshes, dense reference bases and a dense matrix exponential oracle.
#![allow(dead_code)]

use faer::Mat;
use mesh_io::TriMesh;
use spectral_basis::dense::eigs_dense;
use spectral_basis::LbBasis;

/// Dense reference basis: the `k` smallest eigenpairs of `W φ = λ A φ`
/// (cotangent W, lumped A).
pub fn dense_basis(mesh: &TriMesh, k: usize) -> LbBasis {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    let m = dec_operators::lumped_mass(mesh);
    eigs_dense(&w, &m, k)
}

/// Deterministic pseudo-random number in `[-1, 1)` (splitmix64 of `i`).
pub fn noise(seed: u64, i: u64) -> f64 {
    let mut z = seed
        .wrapping_add(i.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Icosphere with radial noise of relative amplitude `amp` (breaks all
/// symmetries, so the spectrum is simple).
pub fn bumpy_sphere(level: u32, amp: f64, seed: u64) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    for (i, p) in m.positions.iter_mut().enumerate() {
        let r = 1.0 + amp * noise(seed, i as u64);
        *p = p.map(|c| c * r);
    }
    m
}

/// The mesh scaled uniformly by `s` about the origin.
pub fn scaled(mesh: &TriMesh, s: f64) -> TriMesh {
    let mut m = mesh.clone();
    for p in &mut m.positions {
        *p = p.map(|c| c * s);
    }
    m
}

/// The first `k` eigenpairs of `basis` as a new basis.
pub fn truncate(basis: &LbBasis, k: usize) -> LbBasis {
    LbBasis {
        eigenvalues: basis.eigenvalues[..k].to_vec(),
        vectors: basis.truncated(k).to_owned(),
        mass: basis.mass.clone(),
    }
}

/// Dense `exp(M)` by scaling and squaring with a degree-24 Taylor polynomial
/// (relative accuracy ~1e-15 for the moderate norms used in tests). No
/// eigendecomposition: an independent oracle for spectral formulas.
pub fn expm(m: &Mat<f64>) -> Mat<f64> {
    let n = m.nrows();
    let norm1 = (0..n)
        .map(|j| (0..n).map(|i| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let s = if norm1 > 0.25 {
        (norm1 / 0.25).log2().ceil() as i32
    } else {
        0
    };
    let scale = 0.5f64.powi(s);
    let a = Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)] * scale);
    let mut result = Mat::<f64>::identity(n, n);
    let mut term = Mat::<f64>::identity(n, n);
    for p in 1..=24 {
        term = &term * &a;
        let inv = 1.0 / p as f64;
        term = Mat::<f64>::from_fn(n, n, |i, j| term[(i, j)] * inv);
        result = &result + &term;
    }
    for _ in 0..s {
        result = &result * &result;
    }
    result
}

/// Dense discrete heat kernel `exp(−t A⁻¹W) A⁻¹` (`n × n`), computed with
/// [`expm`] (no eigensolver).
pub fn dense_heat_kernel(mesh: &TriMesh, t: f64) -> Mat<f64> {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    let a = dec_operators::lumped_mass(mesh);
    let n = a.len();
    let m = Mat::<f64>::from_fn(n, n, |i, j| -t * w[(i, j)] / a[i]);
    let e = expm(&m);
    Mat::<f64>::from_fn(n, n, |i, j| e[(i, j)] / a[j])
}

/// Largest absolute entry.
pub fn max_abs(m: &Mat<f64>) -> f64 {
    let mut best = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            best = best.max(m[(i, j)].abs());
        }
    }
    best
}

/// Index of the largest entry of column `j`.
pub fn argmax_col(m: &Mat<f64>, j: usize) -> usize {
    (0..m.nrows())
        .max_by(|&a, &b| m[(a, j)].total_cmp(&m[(b, j)]))
        .expect("non-empty column")
}
