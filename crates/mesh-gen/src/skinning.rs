//! Skinning weights from the implicit primitives, and linear blend skinning.

use crate::implicit::Solid;
use crate::vec3::{add, scale, Affine};
use mesh_io::TriMesh;

/// Skinning weights, `n × n_bones`, row-major, each row non-negative and
/// summing to 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// Number of bones (row length).
    pub n_bones: usize,
    /// Row-major `n × n_bones` values.
    pub values: Vec<f64>,
}

impl Weights {
    /// Weights of vertex `v` (length `n_bones`).
    pub fn row(&self, v: usize) -> &[f64] {
        &self.values[v * self.n_bones..(v + 1) * self.n_bones]
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.values.len() / self.n_bones.max(1)
    }
}

/// Weights for `mesh` (lying on `solid`'s surface): bone `b` gets
/// `exp(−(d_b − d_min)/σ)` where `d_b` is the smallest distance to a
/// primitive of `b` and `d_min` the smallest over all primitives; weights
/// below 1e-2 of the row maximum are dropped, rows normalised, then
/// `smooth_iters` rounds of neighbour averaging (`w ← ½ w + ½ mean`) and
/// renormalisation.
///
/// # Performance
/// `O(n · #primitives + smooth_iters · nF · n_bones)`.
pub fn skinning_weights(
    mesh: &TriMesh,
    solid: &Solid,
    n_bones: usize,
    sigma: f64,
    smooth_iters: usize,
) -> Weights {
    let n = mesh.n_vertices();
    let mut values = vec![0.0f64; n * n_bones];
    let mut d = Vec::new();
    for (v, p) in mesh.positions.iter().enumerate() {
        solid.primitive_distances(*p, &mut d);
        let dmin = d.iter().copied().fold(f64::INFINITY, f64::min);
        let row = &mut values[v * n_bones..(v + 1) * n_bones];
        for (pr, &di) in solid.primitives.iter().zip(&d) {
            let w = (-(di - dmin) / sigma).exp();
            row[pr.bone] = row[pr.bone].max(w);
        }
        normalise_row(row);
    }
    // neighbour lists
    let mut nbrs: Vec<Vec<u32>> = vec![Vec::new(); n];
    for f in &mesh.faces {
        for e in 0..3 {
            let (a, b) = (f[e], f[(e + 1) % 3]);
            nbrs[a as usize].push(b);
            nbrs[b as usize].push(a);
        }
    }
    for l in &mut nbrs {
        l.sort_unstable();
        l.dedup();
    }
    for _ in 0..smooth_iters {
        let mut next = values.clone();
        for v in 0..n {
            if nbrs[v].is_empty() {
                continue;
            }
            let inv = 1.0 / nbrs[v].len() as f64;
            for b in 0..n_bones {
                let mean: f64 = nbrs[v]
                    .iter()
                    .map(|&u| values[u as usize * n_bones + b])
                    .sum::<f64>()
                    * inv;
                next[v * n_bones + b] = 0.5 * values[v * n_bones + b] + 0.5 * mean;
            }
            normalise_row(&mut next[v * n_bones..(v + 1) * n_bones]);
        }
        values = next;
    }
    Weights { n_bones, values }
}

fn normalise_row(row: &mut [f64]) {
    let max = row.iter().copied().fold(0.0, f64::max);
    for w in row.iter_mut() {
        if *w < 1e-2 * max {
            *w = 0.0;
        }
    }
    let s: f64 = row.iter().sum();
    if s > 0.0 {
        for w in row.iter_mut() {
            *w /= s;
        }
    }
}

/// Linear blend skinning `p'_v = Σ_b w_{vb} T_b(p_v)` with per-bone affine
/// maps `t` (length `n_bones`).
pub(crate) fn blend(points: &[[f64; 3]], weights: &Weights, t: &[Affine]) -> Vec<[f64; 3]> {
    points
        .iter()
        .enumerate()
        .map(|(v, &p)| {
            let mut acc = [0.0; 3];
            for (b, &w) in weights.row(v).iter().enumerate() {
                if w != 0.0 {
                    acc = add(acc, scale(t[b].apply(p), w));
                }
            }
            acc
        })
        .collect()
}
