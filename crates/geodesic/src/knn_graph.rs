//! Graph geodesics of a point cloud: shortest paths in its symmetrised
//! k-nearest-neighbour graph, edges weighted by Euclidean length.
//!
//! **Approximate**, and in one direction only on a good sampling: a path
//! through the samples is never shorter than the straight segments it
//! follows, so on a dense clean sampling the graph distance is an upper
//! bound of the surface geodesic up to the sampling's chord error, with a
//! zig-zag (metrication) excess of a few per cent; on a noisy sampling the
//! noise adds length; a `k` too large for the sampling lets paths jump
//! between nearby sheets (two sides of a thin part), which makes them
//! shorter than the surface's. It is what evaluates maps between point
//! clouds when no mesh exists (`adjmap match`/`eval` on point clouds).

use super::dijkstra::dijkstra_within;
use super::topology::check_sources;
use crate::error::GeodesicError;

/// Default neighbours per point of [`KnnGraph`]: 8 (before
/// symmetrisation; each point then has 8–~14 edges). Fewer leaves a dense
/// sampling's graph disconnected at thin parts more often, more lets it
/// jump across them; not tuned on benchmark data.
pub const KNN_GRAPH_NEIGHBORS: usize = 8;

/// The symmetrised k-NN graph of a point cloud with Dijkstra queries.
///
/// # Performance
/// Construction `O(n k log n)` (one k-d tree query per point); each query
/// `O(E log n)` with `E ≤ 2nk`.
#[derive(Clone, Debug)]
pub struct KnnGraph {
    offsets: Vec<usize>,
    edges: Vec<(u32, f64)>,
}

impl KnnGraph {
    /// The graph of `points` (`n` entries) with `k` nearest neighbours per
    /// point (an edge when either end lists the other), lengths Euclidean.
    /// Deterministic (ties by index).
    ///
    /// # Errors
    /// [`GeodesicError::Empty`] for fewer than 2 points, [`GeodesicError::NonFinite`]
    /// for NaN/infinite coordinates, [`GeodesicError::SizeMismatch`] for
    /// `k = 0`.
    pub fn new(points: &[[f64; 3]], k: usize) -> Result<Self, GeodesicError> {
        let n = points.len();
        if n < 2 {
            return Err(GeodesicError::Empty {
                what: "point cloud (at least 2 points)",
            });
        }
        if points.iter().flatten().any(|x| !x.is_finite()) {
            return Err(GeodesicError::NonFinite {
                what: "point cloud positions",
            });
        }
        if k == 0 {
            return Err(GeodesicError::SizeMismatch {
                what: "k-NN graph neighbours (at least 1)",
                expected: 1,
                got: 0,
            });
        }
        let lists = dec_operators::nearest_neighbors(points, k).map_err(|_| {
            GeodesicError::DegenerateMesh {
                reason: "point cloud k-d tree cannot be built",
            }
        })?;
        let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for (i, found) in lists.iter().enumerate() {
            for &(d2, j) in found {
                let l = d2.sqrt();
                adj[i].push((j as u32, l));
                adj[j].push((i as u32, l));
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        let mut edges = Vec::new();
        offsets.push(0);
        for mut a in adj {
            a.sort_by_key(|e| e.0);
            a.dedup_by_key(|e| e.0);
            edges.extend(a);
            offsets.push(edges.len());
        }
        Ok(Self { offsets, edges })
    }

    /// Number of points `n`.
    pub fn n_vertices(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Graph distance from the nearest of `sources` to every point (`n`
    /// entries, `+∞` where unreachable).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    pub fn distances(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        check_sources(sources, self.n_vertices())?;
        Ok(dijkstra_within(
            self.n_vertices(),
            sources,
            f64::INFINITY,
            |v| &self.edges[self.offsets[v]..self.offsets[v + 1]],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On `n` equally spaced points of a circle with 2 neighbours the graph
    /// is the polygon: the distance is the shorter way round in chords,
    /// `min(s, n − s) · 2 sin(π/n)`, exactly (and below the arc length).
    #[test]
    fn circle_distances_are_chord_sums() {
        let n = 60;
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                [t.cos(), t.sin(), 0.0]
            })
            .collect();
        let g = KnnGraph::new(&pts, 2).unwrap();
        let d = g.distances(&[5]).unwrap();
        let chord = 2.0 * (std::f64::consts::PI / n as f64).sin();
        for (i, di) in d.iter().enumerate() {
            let s = (i as i64 - 5).unsigned_abs() as usize;
            let want = s.min(n - s) as f64 * chord;
            assert!((di - want).abs() < 1e-12, "{i}: {di} vs {want}");
        }
    }

    #[test]
    fn errors_are_typed() {
        assert!(matches!(
            KnnGraph::new(&[[0.0; 3]], 3),
            Err(GeodesicError::Empty { .. })
        ));
        assert!(KnnGraph::new(&[[0.0; 3], [f64::NAN, 0.0, 0.0]], 1).is_err());
        let g = KnnGraph::new(&[[0.0; 3], [1.0, 0.0, 0.0]], 1).unwrap();
        assert!(g.distances(&[2]).is_err());
        assert_eq!(g.distances(&[1]).unwrap(), vec![1.0, 0.0]);
    }
}
