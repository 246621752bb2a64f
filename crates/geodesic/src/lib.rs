//! `geodesic`: geodesic distances on triangle meshes (exact, heat method,
//! Dijkstra), graph distances on point clouds, and farthest-point sampling.
//! The layer between `dec-operators` and `fmap-core` (which re-exports it as
//! `fmap_core::geodesic` and evaluates maps with it).
//!
//! Every solver takes a multi-source list `sources: &[u32]` and returns the
//! distance from the *nearest* source to every vertex (`Vec<f64>`, `n`
//! entries, in the mesh's length unit — not normalised by area).
//!
//! | method | accuracy | cost per source (n vertices) |
//! |---|---|---|
//! | [`ExactGeodesic`] (window propagation, improved Chen–Han) | exact polyhedral distance (≤ 1e-11 rel.) | ~O(n^1.5) |
//! | [`HeatSolver`] (Crane et al. 2013) | O(h) approximation, smooth | two sparse solves after one factorisation |
//! | [`EdgeGraph`] (Dijkstra) | upper bound, metrication error (≈ 2–8 %) | O(n log n) |
//! | [`KnnGraph`] (Dijkstra on a point cloud's k-NN graph) | approximate (module docs of `knn_graph`) | O(n log n) |
//!
//! [`distance_rows`] computes many rows in parallel over sources (never an
//! `n × n` matrix unless asked via [`distance_matrix`]); [`fps`] is
//! farthest-point sampling in any of these metrics or Euclidean distance.
//!
//! # Example
//! ```
//! use geodesic::{fps, ExactGeodesic, HeatSolver, Metric};
//! let mesh = mesh_gen::grid(10, 10, 1.0, 1.0); // flat unit square, 11 × 11 vertices
//! // corner (0, 0) to the opposite corner (1, 1): the straight line, √2
//! let d = ExactGeodesic::new(&mesh).unwrap().distances(&[0]).unwrap();
//! assert!((d[120] - 2f64.sqrt()).abs() < 1e-12);
//! let h = HeatSolver::new(&mesh).unwrap().distance(&[0]).unwrap();
//! assert!((h[120] - 2f64.sqrt()).abs() < 0.1); // O(h) approximation
//! let s = fps(&mesh, 4, 0, Metric::Euclidean).unwrap();
//! assert_eq!(s.len(), 4);
//! ```

mod dijkstra;
mod error;
mod exact;
mod fps;
mod heat;
mod knn_graph;
mod radix_heap;
pub mod rows;
mod topology;

pub use dijkstra::{dijkstra_distances, EdgeGraph};
pub use error::GeodesicError;
pub use exact::{exact_geodesic_distances, ExactGeodesic, ExactInfo};
pub use fps::{canonical_seed, fps, Metric};
pub use heat::{heat_geodesic_distances, HeatSolver};
pub use knn_graph::{KnnGraph, KNN_GRAPH_NEIGHBORS};
pub use rows::{distance_matrix, distance_rows, DistanceSolver};
