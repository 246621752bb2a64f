//! Shortest paths along mesh edges (Dijkstra): an upper bound of the
//! geodesic distance, exact only along edge-aligned paths.

use super::topology::{check_sources, Topology};
use crate::error::GeodesicError;
use mesh_io::TriMesh;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Reusable edge graph of a mesh (vertices, edges weighted by Euclidean length).
///
/// # Performance
/// Construction O(n_faces); each query O(E log n).
#[derive(Clone, Debug)]
pub struct EdgeGraph {
    topo: Topology,
}

#[derive(PartialEq)]
struct Entry(f64, u32);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}

impl EdgeGraph {
    /// Builds the graph.
    ///
    /// # Errors
    /// As [`crate::ExactGeodesic::new`] (same mesh validation).
    pub fn new(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Ok(Self {
            topo: Topology::new(mesh)?,
        })
    }

    /// Number of vertices `n`.
    pub fn n_vertices(&self) -> usize {
        self.topo.n_vertices
    }

    /// Edge-path distance from the nearest of `sources` to every vertex
    /// (`n` entries, `+∞` where unreachable).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    pub fn distances(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distances_within(sources, f64::INFINITY)
    }

    /// As [`EdgeGraph::distances`] but stops at `radius` (farther vertices
    /// keep `+∞` or an upper bound `> radius`).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    pub fn distances_within(
        &self,
        sources: &[u32],
        radius: f64,
    ) -> Result<Vec<f64>, GeodesicError> {
        check_sources(sources, self.topo.n_vertices)?;
        Ok(dijkstra_within(
            self.topo.n_vertices,
            sources,
            radius,
            |v| self.topo.neighbors(v),
        ))
    }
}

/// Dijkstra from the (checked) `sources` over the graph whose edges out of
/// `v` are `neighbors(v)` (`(vertex, length)`), stopped at `radius`; the
/// one shortest-path loop of [`EdgeGraph`] and
/// [`KnnGraph`](super::KnnGraph). `n` entries, `+∞` where unreached.
pub(super) fn dijkstra_within<'a>(
    n: usize,
    sources: &[u32],
    radius: f64,
    neighbors: impl Fn(usize) -> &'a [(u32, f64)],
) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s as usize] = 0.0;
        heap.push(Entry(0.0, s));
    }
    while let Some(Entry(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        if d > radius {
            break;
        }
        for &(u, l) in neighbors(v as usize) {
            let nd = d + l;
            if nd < dist[u as usize] {
                dist[u as usize] = nd;
                heap.push(Entry(nd, u));
            }
        }
    }
    dist
}

/// One-off Dijkstra distances along edges from `sources` (`n` entries).
///
/// # Errors
/// As [`EdgeGraph::new`] and [`EdgeGraph::distances`].
pub fn dijkstra_distances(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
    EdgeGraph::new(mesh)?.distances(sources)
}
