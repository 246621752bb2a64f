//! Shared helpers for the spectral-basis integration tests.
#![allow(dead_code)]

use faer::{Mat, MatRef};
use mesh_io::TriMesh;

/// Smallest cosine of the principal angles between `span(Φ1)` and `span(Φ2)`
/// (both `A`-orthonormal, diagonal `A = diag(mass)`): the smallest singular
/// value of `Φ1ᵀ A Φ2`. 1 means identical subspaces.
pub fn min_principal_cos(p1: MatRef<'_, f64>, p2: MatRef<'_, f64>, mass: &[f64]) -> f64 {
    let ap2 = Mat::<f64>::from_fn(p2.nrows(), p2.ncols(), |i, j| mass[i] * p2[(i, j)]);
    let g = p1.transpose() * &ap2;
    let sv = g.singular_values().expect("svd");
    sv.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// Groups of indices with relatively equal eigenvalues (`rtol` relative gap).
pub fn clusters(vals: &[f64], rtol: f64) -> Vec<std::ops::Range<usize>> {
    let scale = vals.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=vals.len() {
        if i == vals.len() || (vals[i] - vals[i - 1]).abs() > rtol * scale {
            out.push(start..i);
            start = i;
        }
    }
    out
}

/// A closed, non-symmetric genus-0 surface: the unit icosphere with a smooth
/// radial bump field `r = 1 + ε·f(x)` (no symmetries left).
pub fn bumpy_sphere(level: u32, eps: f64) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    for p in &mut m.positions {
        let f = (1.3 * p[0] + 0.4).sin() * (0.7 * p[1] - 0.2).cos()
            + 0.5 * (2.1 * p[2]).sin() * p[0]
            + 0.3 * p[1] * p[1];
        let r = 1.0 + eps * f;
        for c in p.iter_mut() {
            *c *= r;
        }
    }
    m
}

/// Two copies of `mesh`, the second translated by `offset` (two components).
pub fn two_copies(mesh: &TriMesh, offset: [f64; 3]) -> TriMesh {
    let n = mesh.n_vertices() as u32;
    let mut pos = mesh.positions.clone();
    pos.extend(
        mesh.positions
            .iter()
            .map(|p| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]]),
    );
    let mut faces = mesh.faces.clone();
    faces.extend(mesh.faces.iter().map(|f| [f[0] + n, f[1] + n, f[2] + n]));
    TriMesh::new(pos, faces)
}
