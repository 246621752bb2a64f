//! Rigid, scale, noise and ordering perturbations: small pure functions,
//! seeded where random. None of them changes connectivity, so the vertex
//! map to the input is the identity (or, for [`permute_vertices`], the
//! returned permutation).

use super::quality::mean_edge_length;
use super::transport::vertex_normals;
use crate::vec3::{mat_vec, M3};
use mesh_io::TriMesh;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A rotation matrix drawn uniformly from SO(3) (Haar measure), from a
/// uniformly random unit quaternion (Shoemake 1992) of a ChaCha8 stream
/// seeded with `seed`. Row-major; `rotate(m, &r)` applies `x ↦ r x`.
///
/// ```
/// let r = mesh_gen::remesh::random_rotation(7);
/// // orthogonal with determinant +1
/// let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
///     - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
///     + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
/// assert!((det - 1.0).abs() < 1e-12);
/// ```
pub fn random_rotation(seed: u64) -> [[f64; 3]; 3] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (w, x, y, z) = (
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    );
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// `x ↦ r x` on every vertex (about the origin); normals are rotated too,
/// colours and texture coordinates kept. `r` should be a rotation (a
/// reflection would invert the face orientation). Cost `O(n)`.
pub fn rotate(mesh: &TriMesh, r: &[[f64; 3]; 3]) -> TriMesh {
    let r: M3 = *r;
    let mut out = mesh.clone();
    for p in &mut out.positions {
        *p = mat_vec(&r, *p);
    }
    if let Some(ns) = &mut out.normals {
        for n in ns {
            *n = mat_vec(&r, *n);
        }
    }
    out
}

/// `x ↦ s x` on every vertex, attributes kept. Cost `O(n)`.
///
/// # Panics
/// If `s` is not finite and positive (a caller bug: negative factors
/// would reflect the mesh).
pub fn scale(mesh: &TriMesh, s: f64) -> TriMesh {
    assert!(
        s.is_finite() && s > 0.0,
        "scale factor {s} must be finite and positive"
    );
    let mut out = mesh.clone();
    for p in &mut out.positions {
        *p = [p[0] * s, p[1] * s, p[2] * s];
    }
    out
}

/// `x ↦ x + t` on every vertex, attributes kept. Cost `O(n)`.
pub fn translate(mesh: &TriMesh, t: [f64; 3]) -> TriMesh {
    let mut out = mesh.clone();
    for p in &mut out.positions {
        *p = [p[0] + t[0], p[1] + t[1], p[2] + t[2]];
    }
    out
}

/// Moves every vertex along its unit area-weighted normal by an
/// independent Gaussian amount of standard deviation
/// `frac · mean edge length` (ChaCha8 seeded with `seed`, Box–Muller).
/// Vertices whose normal vanishes stay. Normals are dropped (no longer
/// valid), colours and texture coordinates kept. Large `frac` (≳ 0.3) can
/// fold triangles; the matcher's input checks will say so. Cost `O(n + F log F)`.
///
/// # Panics
/// If `frac` is negative or not finite.
pub fn normal_noise(mesh: &TriMesh, frac: f64, seed: u64) -> TriMesh {
    assert!(
        frac.is_finite() && frac >= 0.0,
        "noise fraction {frac} must be finite and ≥ 0"
    );
    let sigma = frac * mean_edge_length(mesh);
    let normals = vertex_normals(mesh);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = mesh.clone();
    out.normals = None;
    for (p, n) in out.positions.iter_mut().zip(&normals) {
        // Box–Muller: u1 ∈ (0, 1] so the logarithm is finite
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        let t = sigma * g;
        *p = [p[0] + t * n[0], p[1] + t * n[1], p[2] + t * n[2]];
    }
    out
}

/// Reorders the vertices by a uniformly random permutation (ChaCha8
/// seeded with `seed`) and renumbers the faces (faces keep their order and
/// orientation). Returns the mesh and `old_to_new` (`old_to_new[v]` is the
/// new index of input vertex `v`); every per-vertex attribute moves with
/// its vertex. Cost `O(n + F)`.
///
/// ```
/// let s = mesh_gen::icosphere(1);
/// let (p, map) = mesh_gen::remesh::permute_vertices(&s, 3);
/// for v in 0..s.n_vertices() {
///     assert_eq!(p.positions[map[v] as usize], s.positions[v]);
/// }
/// ```
pub fn permute_vertices(mesh: &TriMesh, seed: u64) -> (TriMesh, Vec<u32>) {
    let n = mesh.n_vertices();
    let mut new_to_old: Vec<u32> = (0..n as u32).collect();
    new_to_old.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let mut old_to_new = vec![0u32; n];
    for (new, &old) in new_to_old.iter().enumerate() {
        old_to_new[old as usize] = new as u32;
    }
    fn gather<T: Copy>(v: &[T], order: &[u32]) -> Vec<T> {
        order.iter().map(|&o| v[o as usize]).collect()
    }
    let out = TriMesh {
        positions: gather(&mesh.positions, &new_to_old),
        faces: mesh
            .faces
            .iter()
            .map(|f| f.map(|v| old_to_new[v as usize]))
            .collect(),
        normals: mesh.normals.as_ref().map(|x| gather(x, &new_to_old)),
        colors: mesh.colors.as_ref().map(|x| gather(x, &new_to_old)),
        uvs: mesh.uvs.as_ref().map(|x| gather(x, &new_to_old)),
    };
    (out, old_to_new)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vec3::{dot, norm, transpose};

    #[test]
    fn rotations_are_orthogonal_and_uniform() {
        // E[R] = 0 for the Haar measure; every entry's mean over 4000 draws
        // is within 4σ (σ² = 1/3 / 4000) of 0, and RᵀR = I
        let n = 4000;
        let mut mean = [[0.0; 3]; 3];
        for s in 0..n {
            let r = random_rotation(s);
            let rt = transpose(&r);
            for i in 0..3 {
                for j in 0..3 {
                    let e = dot(rt[i], rt[j]);
                    assert!((e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
                    mean[i][j] += r[i][j] / n as f64;
                }
            }
        }
        let bound = 4.0 * (1.0 / 3.0 / n as f64).sqrt();
        for row in mean {
            for x in row {
                assert!(x.abs() < bound, "{mean:?}");
            }
        }
        assert_eq!(random_rotation(5), random_rotation(5));
        assert_ne!(random_rotation(5), random_rotation(6));
    }

    #[test]
    fn noise_has_the_requested_spread_along_normals() {
        let s = crate::icosphere(4);
        let e = mean_edge_length(&s);
        let m = normal_noise(&s, 0.1, 1);
        // on the unit sphere the normal offset is the radius change
        let d: Vec<f64> = m.positions.iter().map(|p| norm(*p) - 1.0).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64).sqrt();
        // vertex normals of a level-4 icosphere are radial to ~1e-4
        assert!(
            (sd / (0.1 * e) - 1.0).abs() < 0.06,
            "sd {sd} vs {}",
            0.1 * e
        );
        assert!(mean.abs() < 4.0 * sd / (d.len() as f64).sqrt());
        assert_eq!(m.faces, s.faces);
    }

    #[test]
    fn scale_and_translate_are_exact() {
        let s = crate::icosphere(1);
        let t = translate(&scale(&s, 100.0), [1.0, 2.0, 3.0]);
        for (a, b) in s.positions.iter().zip(&t.positions) {
            for k in 0..3 {
                assert_eq!(b[k], a[k] * 100.0 + [1.0, 2.0, 3.0][k]);
            }
        }
    }
}
