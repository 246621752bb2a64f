//! Intrinsic metric distortion of a pointwise map, independent of the
//! descriptors that produced it.
//!
//! For `T : Y → X` (`target[y] = x`, the crate's direction) and `s`
//! farthest-point samples `y_1 … y_s` of Y, the **distortion** is the mean
//! over sample pairs of the normalised distance change
//!
//! `D(T) = mean_{i<j} | d_Y(y_i, y_j)/√area(Y) − d_X(T y_i, T y_j)/√area(X) |`
//!
//! with `d` the edge-graph (Dijkstra) distance of each mesh. An isometry has
//! `D ≈ 0` (up to the graph metric's bias, which is similar on two meshes of
//! similar resolution); a map that swaps two limbs or folds a region onto
//! another moves far-apart points together and has a large `D` (0.1–0.3 on
//! human bodies against 0.01–0.03 for a good map). A global mirror image of
//! an intrinsically symmetric shape is an isometry, so `D` cannot see it:
//! pair it with [`crate::map_orientation`], which sees exactly that.
//!
//! # Conventions
//! Both distances are divided by `√area` of their own mesh, so `D` is scale
//! invariant and unitless. The samples are Euclidean farthest-point samples
//! of Y seeded at the vertex farthest from the vertex centroid, so `D` does
//! not depend on the vertex order or a rigid motion of Y.
//!
//! # Example
//! The identity of a sphere has no distortion; a map that sends every
//! vertex to vertex 0 has a large one:
//! ```
//! use fmap_core::map_distortion::{map_distortion, DistortionOptions};
//! use fmap_core::PointMap;
//!
//! let s = mesh_gen::icosphere(3);
//! let n = s.n_vertices();
//! let opts = DistortionOptions::default();
//! let id = PointMap::new((0..n as u32).collect(), n);
//! assert!(map_distortion(&s, &s, &id, &opts).unwrap().mean < 1e-12);
//! let collapse = PointMap::new(vec![0; n], n);
//! assert!(map_distortion(&s, &s, &collapse, &opts).unwrap().mean > 0.3);
//! ```

use crate::error::FmapError;
use crate::geodesic::distance_rows;
use crate::geodesic::{canonical_seed, fps, EdgeGraph, Metric};
use crate::types::PointMap;
use faer::Par;
use mesh_io::TriMesh;

/// Options of [`map_distortion`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DistortionOptions {
    /// Sample points on Y (`s`; `s(s−1)/2` pairs, `2s` Dijkstra rows).
    /// Default 32.
    pub samples: usize,
    /// Threads for the distance rows (results identical for every value).
    pub par: Par,
}

impl Default for DistortionOptions {
    fn default() -> Self {
        Self {
            samples: 32,
            par: Par::Seq,
        }
    }
}

/// Output of [`map_distortion`].
#[derive(Clone, Debug, PartialEq)]
pub struct DistortionReport {
    /// `D(T)`, the mean normalised distance change over sample pairs.
    pub mean: f64,
    /// Largest normalised distance change over sample pairs.
    pub max: f64,
    /// Sample points used (`min(samples, n_Y)`).
    pub samples: usize,
}

/// The precomputed part of [`map_distortion`] for one pair of meshes: the
/// samples of Y with their pairwise distances and the edge graph of X, so
/// that many maps `Y → X` (e.g. the candidates of the matching pipeline) are
/// scored at `samples` Dijkstra rows each instead of `2·samples`.
#[derive(Clone, Debug)]
pub struct MapDistortion {
    graph_x: EdgeGraph,
    n_y: usize,
    samples_y: Vec<u32>,
    /// `d_Y(y_i, y_j)/√area(Y)`, row-major `s × s`.
    dist_y: Vec<f64>,
    sqrt_area_x: f64,
    par: Par,
}

impl MapDistortion {
    /// Samples Y and computes their distances.
    ///
    /// # Errors
    /// Meshes the edge graph rejects, zero-area meshes
    /// ([`FmapError::NonFinite`]).
    ///
    /// # Performance
    /// `samples` Dijkstra rows on Y (`O(samples · n_Y log n_Y)`), memory
    /// `samples · n_Y` f64 while building, `samples²` kept.
    pub fn new(
        mesh_y: &TriMesh,
        mesh_x: &TriMesh,
        opts: &DistortionOptions,
    ) -> Result<Self, FmapError> {
        let (sy, sx) = (mesh_y.surface_area().sqrt(), mesh_x.surface_area().sqrt());
        if !(sy.is_finite() && sy > 0.0 && sx.is_finite() && sx > 0.0) {
            return Err(FmapError::NonFinite {
                what: "mesh area in map_distortion",
            });
        }
        let graph_x = EdgeGraph::new(mesh_x)?;
        let n_y = mesh_y.n_vertices();
        let s = opts.samples.clamp(2, n_y.max(2)).min(n_y);
        let (samples_y, dist_y) = if s < 2 {
            (Vec::new(), Vec::new())
        } else {
            let samples_y = fps(mesh_y, s, canonical_seed(mesh_y), Metric::Euclidean)?;
            let rows_y = distance_rows(&EdgeGraph::new(mesh_y)?, &samples_y, opts.par)?;
            let dist_y = rows_y
                .iter()
                .flat_map(|row| samples_y.iter().map(move |&v| row[v as usize] / sy))
                .collect();
            (samples_y, dist_y)
        };
        Ok(Self {
            graph_x,
            n_y,
            samples_y,
            dist_y,
            sqrt_area_x: sx,
            par: opts.par,
        })
    }

    /// `D(T)` of `T : Y → X` given as `target[y] = x` (module docs).
    ///
    /// Unreachable sample pairs (disconnected shapes) count as a change of
    /// at least 1 (a full-size change).
    ///
    /// # Errors
    /// `target` not of length `n_Y` or pointing outside X
    /// ([`FmapError::SizeMismatch`], [`FmapError::IndexOutOfRange`]).
    ///
    /// # Performance
    /// `samples` Dijkstra rows on X (`O(samples · n_X log n_X)`), memory
    /// `samples · n_X` f64.
    pub fn evaluate(&self, target: &[u32]) -> Result<DistortionReport, FmapError> {
        let nx = self.graph_x.n_vertices();
        if target.len() != self.n_y {
            return Err(FmapError::SizeMismatch {
                what: "point map entries vs vertices of Y",
                expected: self.n_y,
                got: target.len(),
            });
        }
        if let Some(&x) = target.iter().find(|&&x| x as usize >= nx) {
            return Err(FmapError::IndexOutOfRange {
                what: "point map image",
                index: x as usize,
                bound: nx,
            });
        }
        let s = self.samples_y.len();
        if s < 2 {
            return Ok(DistortionReport {
                mean: 0.0,
                max: 0.0,
                samples: s,
            });
        }
        let images: Vec<u32> = self.samples_y.iter().map(|&y| target[y as usize]).collect();
        let rows_x = distance_rows(&self.graph_x, &images, self.par)?;
        let (mut sum, mut max, mut pairs) = (0.0, 0.0f64, 0usize);
        for (i, row_x) in rows_x.iter().enumerate() {
            for j in i + 1..s {
                let dy = self.dist_y[i * s + j];
                let dx = row_x[images[j] as usize] / self.sqrt_area_x;
                let e = match (dy.is_finite(), dx.is_finite()) {
                    (true, true) => (dy - dx).abs(),
                    (false, false) => 0.0,
                    (true, false) => (1.0 - dy).abs().max(1.0),
                    (false, true) => (1.0 - dx).abs().max(1.0),
                };
                sum += e;
                max = max.max(e);
                pairs += 1;
            }
        }
        Ok(DistortionReport {
            mean: sum / pairs as f64,
            max,
            samples: s,
        })
    }
}

/// Metric distortion `D(T)` of `T : Y → X` (module docs): builds a
/// [`MapDistortion`] and evaluates `t` once.
///
/// # Errors
/// As [`MapDistortion::new`] and [`MapDistortion::evaluate`].
///
/// # Performance
/// `2·samples` Dijkstra rows (`O(samples · n log n)`), memory
/// `samples · (n_X + n_Y)` f64.
pub fn map_distortion(
    mesh_y: &TriMesh,
    mesh_x: &TriMesh,
    t: &PointMap,
    opts: &DistortionOptions,
) -> Result<DistortionReport, FmapError> {
    MapDistortion::new(mesh_y, mesh_x, opts)?.evaluate(&t.target)
}
