//! One-call evaluation of a pointwise map and its serialisable report.

use super::{
    accuracy_curve, coverage, edge_distortion, geodesic_error_bounds, is_flipped,
    round_trip_fraction, surjectivity, symmetric_tolerant_errors, DistortionMetric, GroundTruth,
};
use crate::error::FmapError;
use crate::geodesic::{fps, DistanceSolver, ExactGeodesic, Metric};
use crate::PointMap;
use faer::Par;
use mesh_io::TriMesh;
use serde::Serialize;
use std::time::Instant;

/// What is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct EvalInput<'a> {
    /// X: the shape the map lands on (errors are measured here).
    pub mesh_x: &'a TriMesh,
    /// Y: the shape the map starts from.
    pub mesh_y: &'a TriMesh,
    /// `T : Y → X` (`target[y] = x`).
    pub map: &'a PointMap,
    /// Ground truth `T*`.
    pub gt: &'a GroundTruth,
    /// Symmetric ground truth `S ∘ T*` (same `y` order as `gt`), e.g. from
    /// `.sym.vts`; enables the symmetry-tolerant error and flip detection.
    pub sym_gt: Option<&'a GroundTruth>,
    /// Optional map back `T' : X → Y` for the round-trip bijectivity.
    pub back_map: Option<&'a PointMap>,
}

/// Which vertices of Y are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalSampling {
    /// Every ground-truth pair.
    All,
    /// The pairs whose `y` is among `n_samples` farthest-point samples of Y
    /// (seeded at vertex 0, in `metric`), like the paper's code (300 or 1000
    /// samples).
    Fps {
        /// Number of samples of Y.
        n_samples: usize,
        /// Metric of the sampling.
        metric: Metric,
    },
}

/// Evaluation parameters.
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct EvalParams {
    /// Largest curve threshold θ_max in √area(X) units. Default 0.25.
    pub max_threshold: f64,
    /// Number of thresholds of the curve. Default 101.
    pub n_thresholds: usize,
    /// Evaluated subset. Default [`EvalSampling::All`].
    pub sampling: EvalSampling,
    /// Image edge lengths for the smoothness measure. Default Euclidean.
    pub distortion: DistortionMetric,
    /// Parallelism over ground-truth groups. Default `Par::Seq`.
    pub par: Par,
    /// Largest error computed exactly (√area(X) units); larger ones, and
    /// for bad maps those beyond the radius the cost budget allows, are
    /// bounded ([`super::geodesic_error_bounds`]), so the cost does not
    /// grow with the map's errors. Default `None` = `max_threshold` (a
    /// good map's curve and AUC stay exact); `Some(f64::INFINITY)` with a
    /// full-row or table solver = every error exact.
    pub exact_cutoff: Option<f64>,
    /// Area of X for the `√area(X)` unit of the errors. Default `None` =
    /// the surface area of `mesh_x`; set it when `mesh_x` only stands in
    /// for the surface (a point cloud's proxy triangulation, whose
    /// overlapping triangles overstate the area).
    pub area_x: Option<f64>,
}

impl Default for EvalParams {
    fn default() -> Self {
        Self {
            max_threshold: 0.25,
            n_thresholds: 101,
            sampling: EvalSampling::All,
            distortion: DistortionMetric::Euclidean,
            par: Par::Seq,
            exact_cutoff: None,
            area_x: None,
        }
    }
}

impl EvalParams {
    /// Sets the evaluated subset.
    pub fn with_sampling(mut self, sampling: EvalSampling) -> Self {
        self.sampling = sampling;
        self
    }
    /// Sets the area of X ([`EvalParams::area_x`]).
    pub fn with_area_x(mut self, area_x: Option<f64>) -> Self {
        self.area_x = area_x;
        self
    }
    /// Sets the parallelism.
    pub fn with_par(mut self, par: Par) -> Self {
        self.par = par;
        self
    }
    /// Sets the smoothness metric.
    pub fn with_distortion(mut self, distortion: DistortionMetric) -> Self {
        self.distortion = distortion;
        self
    }
    /// Sets the curve range `[0, max_threshold]` and its number of points.
    pub fn with_curve(mut self, max_threshold: f64, n_thresholds: usize) -> Self {
        self.max_threshold = max_threshold;
        self.n_thresholds = n_thresholds;
        self
    }
    /// Sets [`EvalParams::exact_cutoff`].
    pub fn with_exact_cutoff(mut self, cutoff: f64) -> Self {
        self.exact_cutoff = Some(cutoff);
        self
    }
}

/// Result of [`evaluate`]. Errors are in units of √area(X), measured on X.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalReport {
    /// Number of evaluated ground-truth pairs.
    pub n_evaluated: usize,
    /// Mean of `d_X(T(y), T*(y)) / √area(X)` over evaluated pairs: exact
    /// when `n_bounded == 0`, otherwise with each error above
    /// `exact_cutoff` replaced by its lower bound (so a lower bound of the
    /// mean; the exact mean lies in
    /// `[mean_geodesic_error, mean_geodesic_error_upper]`).
    pub mean_geodesic_error: f64,
    /// The mean with upper bounds for the bounded errors (= the mean when
    /// `n_bounded == 0`).
    pub mean_geodesic_error_upper: f64,
    /// Errors at most this (√area(X) units) are exact (the requested
    /// [`EvalParams::exact_cutoff`] unless the cost budget of
    /// [`super::geodesic_error_bounds`] lowered it for a bad map); the
    /// curve is exact up to it and counts bounded errors by their upper
    /// bound above it (never more accuracy than achieved).
    pub exact_cutoff: f64,
    /// Evaluated pairs whose error is above `exact_cutoff` (bounded only).
    pub n_bounded: usize,
    /// Area under the accuracy curve on `[0, θ_max]`, normalised to `[0, 1]`.
    pub auc: f64,
    /// Fraction of the area of X hit by `T` (whole map, not only samples).
    pub coverage: f64,
    /// `[threshold, fraction ≤ threshold]` pairs.
    pub curve: Vec<[f64; 2]>,
    /// Fraction of the vertices of X hit by `T`.
    pub bijectivity: f64,
    /// Fraction of `y` with `T'(T(y)) = y`, if a back map was given.
    pub round_trip: Option<f64>,
    /// Mean edge-length ratio (1 = edges preserved); metric per params.
    pub smoothness: f64,
    /// Mean error against the symmetric ground truth `S ∘ T*` alone
    /// (lower bounds above `exact_cutoff`, as `mean_geodesic_error`).
    pub mean_symmetric_error: Option<f64>,
    /// Mean of the per-vertex `min(direct, symmetric)` error (lower
    /// bounds above `exact_cutoff`).
    pub mean_symmetry_tolerant_error: Option<f64>,
    /// Flip verdict ([`is_flipped`]), if a symmetric ground truth was given.
    pub flipped: Option<bool>,
    /// Wall-clock seconds of the whole evaluation.
    pub seconds: f64,
}

/// Evaluates with exact geodesics on X (builds an [`ExactGeodesic`]).
///
/// # Errors
/// Mesh validation, size mismatches and out-of-range indices ([`FmapError`]).
pub fn evaluate(input: &EvalInput<'_>, params: &EvalParams) -> Result<EvalReport, FmapError> {
    let t0 = Instant::now();
    let solver = ExactGeodesic::new(input.mesh_x)?;
    let mut r = evaluate_with(input, &solver, params)?;
    r.seconds = t0.elapsed().as_secs_f64();
    Ok(r)
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// As [`evaluate`] with a caller-provided distance solver on X (reuse it
/// across many pairs landing on the same shape, or pass a heat solver to
/// reproduce approximate protocols).
///
/// # Errors
/// As [`evaluate`].
pub fn evaluate_with(
    input: &EvalInput<'_>,
    solver_x: &dyn DistanceSolver,
    params: &EvalParams,
) -> Result<EvalReport, FmapError> {
    let t0 = Instant::now();
    let n_y = input.mesh_y.n_vertices();
    let n_x = input.mesh_x.n_vertices();
    if input.map.n_source() != n_y || input.map.n_target != n_x || solver_x.n_vertices() != n_x {
        return Err(FmapError::SizeMismatch {
            what: "map / meshes / solver sizes (n_Y → n_X)",
            expected: n_x,
            got: input.map.n_target,
        });
    }
    input.gt.check(n_y, n_x)?;
    let mut pairs = input.gt.pairs();
    let mut sym_pairs = match input.sym_gt {
        Some(s) => {
            s.check(n_y, n_x)?;
            let sp = s.pairs();
            if sp.len() != pairs.len() || sp.iter().zip(&pairs).any(|(a, b)| a.0 != b.0) {
                return Err(FmapError::SizeMismatch {
                    what: "symmetric ground truth must list the same y as the ground truth",
                    expected: pairs.len(),
                    got: sp.len(),
                });
            }
            Some(sp)
        }
        None => None,
    };
    if let EvalSampling::Fps { n_samples, metric } = params.sampling {
        let samples = fps(input.mesh_y, n_samples.min(n_y), 0, metric)?;
        let mut keep = vec![false; n_y];
        for s in samples {
            keep[s as usize] = true;
        }
        let mask: Vec<bool> = pairs.iter().map(|p| keep[p.0 as usize]).collect();
        let filt = |v: Vec<(u32, u32)>| -> Vec<(u32, u32)> {
            v.into_iter()
                .zip(&mask)
                .filter(|(_, m)| **m)
                .map(|(p, _)| p)
                .collect()
        };
        sym_pairs = sym_pairs.map(filt);
        pairs = filt(pairs);
    }
    if pairs.is_empty() {
        return Err(FmapError::Empty {
            what: "evaluated ground-truth pairs",
        });
    }
    let area_x = params.area_x.unwrap_or_else(|| input.mesh_x.surface_area());
    let cutoff = params.exact_cutoff.unwrap_or(params.max_threshold);
    let mut landmarks = None;
    let mut errors_of = |pairs: Vec<(u32, u32)>| {
        geodesic_error_bounds(
            solver_x,
            input.mesh_x,
            area_x,
            input.map,
            &GroundTruth::Pairs(pairs),
            cutoff,
            &mut landmarks,
            params.par,
        )
    };
    let bounds = errors_of(pairs)?;
    // Bounded errors (> exact_cutoff) enter the curve with their upper
    // bound: exact up to the cutoff, a lower bound of the fractions above.
    let curve = accuracy_curve(&bounds.upper, params.max_threshold, params.n_thresholds);
    let errors = bounds.lower.clone();
    let mean_err = mean(&errors);
    let (mean_sym, mean_tol, flipped) = match sym_pairs {
        Some(sp) => {
            let es = errors_of(sp)?.lower;
            let tol = symmetric_tolerant_errors(&errors, &es)?;
            let ms = mean(&es);
            (Some(ms), Some(mean(&tol)), Some(is_flipped(mean_err, ms)))
        }
        None => (None, None, None),
    };
    let mass_x = dec_operators::lumped_mass(input.mesh_x);
    let cov = coverage(input.map, &mass_x)?;
    let round_trip = match input.back_map {
        Some(b) => Some(round_trip_fraction(input.map, b)?),
        None => None,
    };
    let smooth = edge_distortion(
        input.mesh_y,
        input.mesh_x,
        input.map,
        params.distortion,
        Some(solver_x),
        params.par,
    )?;
    Ok(EvalReport {
        n_evaluated: errors.len(),
        mean_geodesic_error: mean_err,
        mean_geodesic_error_upper: mean(&bounds.upper),
        exact_cutoff: bounds.exact_cutoff,
        n_bounded: bounds.n_bounded,
        auc: curve.auc(),
        coverage: cov,
        curve: curve.points(),
        bijectivity: surjectivity(input.map),
        round_trip,
        smoothness: smooth,
        mean_symmetric_error: mean_sym,
        mean_symmetry_tolerant_error: mean_tol,
        flipped,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
