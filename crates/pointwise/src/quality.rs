//! Quality figures of a recovered map, computed by `fmap_core::eval`
//! (geodesic errors, accuracy curve, coverage, surjectivity) — this module
//! only bundles the calls.

use crate::error::PointwiseError;
use faer::Par;
use fmap_core::eval::{
    accuracy_curve, coverage, geodesic_errors, surjectivity, AccuracyCurve, GroundTruth,
};
use fmap_core::geodesic::ExactGeodesic;
use fmap_core::PointMap;
use mesh_io::TriMesh;

/// Quality of a recovered `T̂ : Y → X` against a ground truth `T* : Y → X`.
#[derive(Clone, Debug)]
pub struct MapQuality {
    /// Per ground-truth pair: `d_X(T̂(y), T*(y)) / √area(X)` (exact geodesics).
    pub errors: Vec<f64>,
    /// Mean of `errors`.
    pub mean_error: f64,
    /// Cumulative accuracy curve on `[0, 0.25]`, 101 thresholds.
    pub curve: AccuracyCurve,
    /// Area fraction of X hit by `T̂`.
    pub coverage: f64,
    /// Vertex fraction of X hit by `T̂`.
    pub surjectivity: f64,
}

/// Evaluates `map` (`T̂ : Y → X`) on the target mesh `mesh_x` with lumped
/// vertex areas `mass_x` (`n_X`).
///
/// # Errors
/// [`PointwiseError::Fmap`] for size mismatches or a degenerate `mesh_x`.
///
/// # Performance
/// One exact geodesic query per distinct ground-truth target, each stopping
/// at its farthest requested vertex (cheap for small errors).
pub fn map_quality(
    mesh_x: &TriMesh,
    mass_x: &[f64],
    map: &PointMap,
    gt: &GroundTruth,
    par: Par,
) -> Result<MapQuality, PointwiseError> {
    let solver = ExactGeodesic::new(mesh_x).map_err(fmap_core::FmapError::from)?;
    let errors = geodesic_errors(&solver, mesh_x.surface_area(), map, gt, par)?;
    let mean_error = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
    Ok(MapQuality {
        curve: accuracy_curve(&errors, 0.25, 101),
        coverage: coverage(map, mass_x)?,
        surjectivity: surjectivity(map),
        mean_error,
        errors,
    })
}
