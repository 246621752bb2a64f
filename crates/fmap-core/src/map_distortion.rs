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

fn total_area(mesh: &TriMesh) -> f64 {
    mesh.faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| mesh.positions[v as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let x = [
                u[1] * w[2] - u[2] * w[1],
                u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0],
            ];
            0.5 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
        })
        .sum()
}

/// Metric distortion `D(T)` of `T : Y → X` (module docs).
///
/// Unreachable sample pairs (disconnected shapes) count with the larger of
/// the two normalised distances set to 1 (a full-size change).
///
/// # Errors
/// `t` not of length `n_Y` or pointing outside X
/// ([`FmapError::SizeMismatch`], [`FmapError::IndexOutOfRange`]), meshes
/// the edge graph rejects, zero-area meshes ([`FmapError::NonFinite`]).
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
    let (ny, nx) = (mesh_y.n_vertices(), mesh_x.n_vertices());
    if t.target.len() != ny {
        return Err(FmapError::SizeMismatch {
            what: "point map entries vs vertices of Y",
            expected: ny,
            got: t.target.len(),
        });
    }
    if let Some(&x) = t.target.iter().find(|&&x| x as usize >= nx) {
        return Err(FmapError::IndexOutOfRange {
            what: "point map image",
            index: x as usize,
            bound: nx,
        });
    }
    let (sy, sx) = (total_area(mesh_y).sqrt(), total_area(mesh_x).sqrt());
    if !(sy.is_finite() && sy > 0.0 && sx.is_finite() && sx > 0.0) {
        return Err(FmapError::NonFinite {
            what: "mesh area in map_distortion",
        });
    }
    let s = opts.samples.clamp(2, ny.max(2)).min(ny);
    if s < 2 {
        return Ok(DistortionReport {
            mean: 0.0,
            max: 0.0,
            samples: s,
        });
    }
    let samples_y = fps(mesh_y, s, canonical_seed(mesh_y), Metric::Euclidean)?;
    let images: Vec<u32> = samples_y.iter().map(|&y| t.target[y as usize]).collect();
    let rows_y = distance_rows(&EdgeGraph::new(mesh_y)?, &samples_y, opts.par)?;
    let rows_x = distance_rows(&EdgeGraph::new(mesh_x)?, &images, opts.par)?;
    let (mut sum, mut max, mut pairs) = (0.0, 0.0f64, 0usize);
    for i in 0..s {
        for j in i + 1..s {
            let dy = rows_y[i][samples_y[j] as usize] / sy;
            let dx = rows_x[i][images[j] as usize] / sx;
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
