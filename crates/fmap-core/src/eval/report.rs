//! One-call evaluation of a pointwise map and its serialisable report.

use super::{
    accuracy_curve, coverage, edge_distortion, geodesic_errors, is_flipped, round_trip_fraction,
    surjectivity, symmetric_tolerant_errors, DistortionMetric, GroundTruth,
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
}

impl Default for EvalParams {
    fn default() -> Self {
        Self {
            max_threshold: 0.25,
            n_thresholds: 101,
            sampling: EvalSampling::All,
            distortion: DistortionMetric::Euclidean,
            par: Par::Seq,
        }
    }
}

impl EvalParams {
    /// Sets the evaluated subset.
    pub fn with_sampling(mut self, sampling: EvalSampling) -> Self {
        self.sampling = sampling;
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
}

/// Result of [`evaluate`]. Errors are in units of √area(X), measured on X.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalReport {
    /// Number of evaluated ground-truth pairs.
    pub n_evaluated: usize,
    /// Mean of `d_X(T(y), T*(y)) / √area(X)` over evaluated pairs.
    pub mean_geodesic_error: f64,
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
    /// Mean error against the symmetric ground truth `S ∘ T*` alone.
    pub mean_symmetric_error: Option<f64>,
    /// Mean of the per-vertex `min(direct, symmetric)` error.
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
    let area_x = input.mesh_x.surface_area();
    let errors = geodesic_errors(
        solver_x,
        area_x,
        input.map,
        &GroundTruth::Pairs(pairs),
        params.par,
    )?;
    let curve = accuracy_curve(&errors, params.max_threshold, params.n_thresholds);
    let mean_err = mean(&errors);
    let (mean_sym, mean_tol, flipped) = match sym_pairs {
        Some(sp) => {
            let es = geodesic_errors(
                solver_x,
                area_x,
                input.map,
                &GroundTruth::Pairs(sp),
                params.par,
            )?;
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
