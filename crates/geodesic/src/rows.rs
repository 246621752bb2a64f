//! Many distance rows at once, in parallel over sources.

use super::{EdgeGraph, ExactGeodesic, HeatSolver};
use crate::error::GeodesicError;
use faer::{Mat, Par};
use rayon::prelude::*;

/// A geodesic distance solver usable from several threads.
pub trait DistanceSolver: Sync {
    /// Number of vertices `n` (length of every row).
    fn n_vertices(&self) -> usize;
    /// Distance from the nearest of `sources` to every vertex (`n` entries).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError>;
    /// Distance from the nearest of `sources` to each of `targets` (one entry
    /// per target). The default computes a full row; [`ExactGeodesic`] stops
    /// as soon as all targets are settled.
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n` (sources or targets).
    fn distances_to_targets(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, GeodesicError> {
        let n = self.n_vertices();
        if let Some(&t) = targets.iter().find(|&&t| t as usize >= n) {
            return Err(GeodesicError::IndexOutOfRange {
                what: "geodesic target",
                index: t as usize,
                bound: n,
            });
        }
        let row = self.distances_from(sources)?;
        Ok(targets.iter().map(|&t| row[t as usize]).collect())
    }
    /// As [`DistanceSolver::distances_to_targets`], but a solver may stop
    /// at `radius`: `Some(d)` for targets it settled (every target with
    /// `d ≤ radius` must be settled), `None` for targets beyond the radius
    /// it did not compute. The default settles every target (full rows or
    /// a table lookup are not cheaper with a radius); [`ExactGeodesic`]
    /// stops, which bounds its cost by the area of the ball.
    ///
    /// # Errors
    /// As [`DistanceSolver::distances_to_targets`].
    fn distances_to_targets_within(
        &self,
        sources: &[u32],
        targets: &[u32],
        radius: f64,
    ) -> Result<Vec<Option<f64>>, GeodesicError> {
        let _ = radius;
        Ok(self
            .distances_to_targets(sources, targets)?
            .into_iter()
            .map(Some)
            .collect())
    }
    /// Whether a full row costs far more than a Dijkstra (`O(n log n)`)
    /// on large meshes: true for [`ExactGeodesic`] (window propagation,
    /// ~`n^1.5`), false by default. Callers that only need upper bounds
    /// from full rows may then take them from the edge graph.
    fn expensive_full_rows(&self) -> bool {
        false
    }
}

impl DistanceSolver for ExactGeodesic {
    fn n_vertices(&self) -> usize {
        ExactGeodesic::n_vertices(self)
    }
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distances(sources)
    }
    fn distances_to_targets(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, GeodesicError> {
        self.distances_to(sources, targets)
    }
    fn distances_to_targets_within(
        &self,
        sources: &[u32],
        targets: &[u32],
        radius: f64,
    ) -> Result<Vec<Option<f64>>, GeodesicError> {
        self.distances_to_within(sources, targets, radius)
    }
    fn expensive_full_rows(&self) -> bool {
        true
    }
}

impl DistanceSolver for HeatSolver {
    fn n_vertices(&self) -> usize {
        HeatSolver::n_vertices(self)
    }
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distance(sources)
    }
}

impl DistanceSolver for super::KnnGraph {
    fn n_vertices(&self) -> usize {
        super::KnnGraph::n_vertices(self)
    }
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distances(sources)
    }
}

impl DistanceSolver for EdgeGraph {
    fn n_vertices(&self) -> usize {
        EdgeGraph::n_vertices(self)
    }
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distances(sources)
    }
}

/// Runs `f(i)` for `i in 0..count` sequentially or on a rayon pool of the
/// requested size, keeping the output order (the same results for every
/// `par` when `f` is deterministic).
pub fn map_par<T: Send>(count: usize, par: Par, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    match par {
        Par::Seq => (0..count).map(f).collect(),
        Par::Rayon(nt) => {
            let run = || (0..count).into_par_iter().map(&f).collect();
            match rayon::ThreadPoolBuilder::new()
                .num_threads(nt.get())
                .build()
            {
                Ok(pool) => pool.install(run),
                Err(_) => run(),
            }
        }
    }
}

/// One single-source distance row per entry of `sources`
/// (`sources.len()` rows of `n` entries), computed in parallel over sources.
///
/// Results are identical for every `par` (each row is computed
/// independently and deterministically).
///
/// # Errors
/// Empty `sources` or an index `≥ n`.
///
/// # Performance
/// `sources.len()` solver queries; memory `sources.len() × n` f64.
pub fn distance_rows<S: DistanceSolver + ?Sized>(
    solver: &S,
    sources: &[u32],
    par: Par,
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    if sources.is_empty() {
        return Err(GeodesicError::Empty {
            what: "geodesic sources",
        });
    }
    map_par(sources.len(), par, |i| {
        solver.distances_from(&sources[i..i + 1])
    })
    .into_iter()
    .collect()
}

/// The `sources.len() × n` matrix `D[i, v] = d(sources[i], v)` (pass
/// `0..n` for the full `n × n` matrix — only for small meshes).
///
/// # Errors
/// As [`distance_rows`].
pub fn distance_matrix<S: DistanceSolver + ?Sized>(
    solver: &S,
    sources: &[u32],
    par: Par,
) -> Result<Mat<f64>, GeodesicError> {
    let rows = distance_rows(solver, sources, par)?;
    let n = solver.n_vertices();
    Ok(Mat::from_fn(rows.len(), n, |i, j| rows[i][j]))
}
