//! Exact nearest-point queries in 3-D with a uniform bucket grid.

use crate::topology::bbox;
use std::collections::HashMap;

/// Bucket grid over a point set for exact Euclidean nearest-neighbour
/// queries (ties: lowest index).
pub struct NearestPoints<'a> {
    points: &'a [[f64; 3]],
    cell: f64,
    lo: [f64; 3],
    buckets: HashMap<[i64; 3], Vec<u32>>,
    /// Largest bucket key per axis (keys run from 0 to this).
    key_hi: [i64; 3],
}

impl<'a> NearestPoints<'a> {
    /// Index `points` (non-empty) with about 2 points per occupied bucket
    /// for surface samples.
    ///
    /// # Panics
    /// If `points` is empty.
    pub fn new(points: &'a [[f64; 3]]) -> Self {
        assert!(!points.is_empty(), "NearestPoints needs at least one point");
        let (lo, hi) = bbox(points);
        let diag =
            ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt();
        // surface-like sets: n ≈ (extent / cell)², aim for ~2 points per cell
        // A degenerate set (all points equal) gets unit cells; the query
        // loop below also stops once its shells cover every bucket.
        let cell = if diag > 0.0 {
            (diag / (points.len() as f64 / 2.0).sqrt()).max(diag * 1e-9)
        } else {
            1.0
        };
        let mut buckets: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        let mut s = NearestPoints {
            points,
            cell,
            lo,
            buckets: HashMap::new(),
            key_hi: [0; 3],
        };
        for (i, p) in points.iter().enumerate() {
            buckets.entry(s.key(*p)).or_default().push(i as u32);
        }
        for k in buckets.keys() {
            for (hi, &v) in s.key_hi.iter_mut().zip(k) {
                *hi = (*hi).max(v);
            }
        }
        s.buckets = buckets;
        s
    }

    fn key(&self, p: [f64; 3]) -> [i64; 3] {
        [0, 1, 2].map(|a| ((p[a] - self.lo[a]) / self.cell).floor() as i64)
    }

    /// Index of the point nearest to `q` (exact).
    pub fn nearest(&self, q: [f64; 3]) -> u32 {
        let k = self.key(q);
        let km = self.key_hi;
        // shell radius beyond which every bucket has been visited
        let r_all = (0..3)
            .map(|a| k[a].abs().max((k[a] - km[a]).abs()))
            .max()
            .unwrap_or(0);
        let mut best = (f64::INFINITY, u32::MAX);
        let mut r: i64 = 0;
        loop {
            for dz in -r..=r {
                for dy in -r..=r {
                    for dx in -r..=r {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                            continue; // only the shell of radius r
                        }
                        if let Some(list) = self.buckets.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                            for &i in list {
                                let p = self.points[i as usize];
                                let d = (p[0] - q[0]).powi(2)
                                    + (p[1] - q[1]).powi(2)
                                    + (p[2] - q[2]).powi(2);
                                if d < best.0 || (d == best.0 && i < best.1) {
                                    best = (d, i);
                                }
                            }
                        }
                    }
                }
            }
            // every point outside shells 0..=r is farther than r·cell
            if best.1 != u32::MAX && ((r as f64 * self.cell).powi(2) >= best.0 || r >= r_all) {
                return best.1;
            }
            r += 1;
        }
    }
}
