//! Generated fixtures and dense helpers shared by the integration tests.
#![allow(dead_code)]

use faer::sparse::SparseColMat;
use faer::{Mat, Side};
use mesh_io::TriMesh;

/// Deterministic pseudo-random number in `[-1, 1)` (splitmix64).
pub fn noise(seed: u64, i: u64) -> f64 {
    let mut z = seed
        .wrapping_add(i.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Icosphere whose vertices are moved by `amp` × (random vector in the cube).
pub fn perturbed_icosphere(level: u32, amp: f64, seed: u64) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    for (i, p) in m.positions.iter_mut().enumerate() {
        for (d, c) in p.iter_mut().enumerate() {
            *c += amp * noise(seed, 3 * i as u64 + d as u64);
        }
    }
    m
}

/// `nx × ny` grid of `[0,a]×[0,b]` with interior vertices jittered in the
/// plane by up to `jitter` × the cell size (keep `< 0.5` to avoid folds) and
/// every vertex lifted by up to `lift` in z.
pub fn jittered_grid(nx: usize, ny: usize, jitter: f64, lift: f64, seed: u64) -> TriMesh {
    let (a, b) = (1.0, 0.8);
    let mut m = mesh_gen::grid(nx, ny, a, b);
    let (hx, hy) = (a / nx as f64, b / ny as f64);
    for j in 0..=ny {
        for i in 0..=nx {
            let v = j * (nx + 1) + i;
            let p = &mut m.positions[v];
            if i > 0 && i < nx && j > 0 && j < ny {
                p[0] += jitter * hx * noise(seed, 3 * v as u64);
                p[1] += jitter * hy * noise(seed, 3 * v as u64 + 1);
            }
            p[2] += lift * noise(seed, 3 * v as u64 + 2);
        }
    }
    m
}

/// Flat `[0,a]×[0,b]` grid with the same vertices as `mesh_gen::grid(nx, ny,
/// a, b)` but each row strip triangulated with diagonals sheared by `shift`
/// columns: long sliver triangles with obtuse angles up to
/// `π − atan(1/shift)·…`, while every angle opposite a boundary edge stays
/// acute.
///
/// # Panics
/// If `shift == 0` or `shift >= nx`.
pub fn sheared_grid(nx: usize, ny: usize, a: f64, b: f64, shift: usize) -> TriMesh {
    assert!(shift > 0 && shift < nx);
    let base = mesh_gen::grid(nx, ny, a, b);
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut faces = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        let bot = |i| id(i, j);
        let top = |i| id(i, j + 1);
        for m in 0..shift {
            faces.push([bot(0), top(m + 1), top(m)]);
        }
        for i in 0..nx - shift {
            faces.push([bot(i), bot(i + 1), top(i + shift)]);
            faces.push([bot(i + 1), top(i + shift + 1), top(i + shift)]);
        }
        for i in nx - shift..nx {
            faces.push([bot(i), bot(i + 1), top(nx)]);
        }
    }
    TriMesh::new(base.positions, faces)
}

/// Dense copy of a sparse matrix.
pub fn dense(m: &SparseColMat<usize, f64>) -> Mat<f64> {
    m.to_dense()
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

/// Ascending eigenvalues of `W φ = λ diag(mass) φ` (dense, all of them).
pub fn generalized_eigenvalues(w: &Mat<f64>, mass: &[f64]) -> Vec<f64> {
    let n = mass.len();
    let s: Vec<f64> = mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let t = Mat::<f64>::from_fn(n, n, |i, j| s[i] * 0.5 * (w[(i, j)] + w[(j, i)]) * s[j]);
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .expect("dense EVD converges");
    let d = evd.S().column_vector();
    let mut v: Vec<f64> = (0..n).map(|i| d[i]).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Largest relative error of the eigenvalues `ev[1..9]` (ascending, `ev[0]`
/// the zero mode) against the unit sphere's `l(l+1)`: 2 (×3), 6 (×5).
pub fn unit_sphere_spectrum_error(ev: &[f64]) -> f64 {
    let exact = [2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0];
    exact
        .iter()
        .zip(&ev[1..])
        .map(|(e, l)| (l - e).abs() / e)
        .fold(0.0, f64::max)
}

/// Cotangent of the angle between `u` and `v` via `atan2` (independent of the
/// dot/cross formula used by the crate).
pub fn cot_by_angle(u: [f64; 3], v: [f64; 3]) -> f64 {
    let d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let c = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let s = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let theta = s.atan2(d);
    1.0 / theta.tan()
}
