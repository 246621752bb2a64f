//! Evaluation of pointwise maps: geodesic errors, accuracy curves, coverage, bijectivity.
//!
//! The protocol of Kim, Lipman & Funkhouser 2011, as used by the paper:
//! for a pointwise map `T : Y → X` ([`crate::PointMap`], `target[y] = x`)
//! and a ground truth `T* : Y → X`, the error of vertex `y` is
//!
//! `e(y) = d_X(T(y), T*(y)) / sqrt(area(X))`,
//!
//! the exact geodesic distance **on the shape where the map lands (X)**,
//! in units of `√area(X)` (so a unit-area shape measures in its own length
//! unit). The cumulative accuracy curve is `F(θ) = #{y : e(y) ≤ θ} / N`
//! on `θ ∈ [0, 0.25]` (101 thresholds by default), its area is normalised
//! to `[0, 1]`.
//!
//! Cost: [`evaluate`] is exact up to the curve's largest threshold
//! (`θ_max = 0.25`, [`EvalParams::exact_cutoff`]): each distinct `T*(y)`
//! runs one window propagation that stops once its farthest `T(y)` is
//! settled or at a geodesic radius: 0.05·√area for every pair, then the
//! radius a fixed budget allows (up to `θ_max`) for the pairs left;
//! errors beyond get rigorous bounds from 8 landmark rows (exact, or
//! edge-graph rows for upper bounds only on meshes above
//! [`LANDMARK_EXACT_MAX_VERTICES`]; [`geodesic_error_bounds`]), the report's mean uses their lower bounds
//! and says how many and up to where errors are exact (`n_bounded`,
//! `exact_cutoff`, `mean_geodesic_error_upper`). A good map stays exact on
//! the whole curve; a bad one is exact up to `exact_cutoff` (≥ 0.05), and
//! the cost no longer grows with how bad the map is (before: FAUST_r tr_reg_002 → 003, 1000 samples, 38 s for a flipped
//! map, 105 s for a random one, against ~0.3 s for a good map;
//! `docs/BENCHMARKS.md`, "Evaluation of bad maps"). [`geodesic_errors`]
//! stays exact for every error (cost grows with them).
//!
//! Modules: [`GroundTruth`] (dense or sparse `(y, x*)` pairs),
//! [`geodesic_errors`] (exact, grouped by `T*(y)`, parallel),
//! [`AccuracyCurve`], [`coverage`] / [`surjectivity`] /
//! [`round_trip_fraction`], [`edge_distortion`] (smoothness),
//! [`symmetric_tolerant_errors`] / [`is_flipped`], and the one-call
//! [`evaluate`] producing an [`EvalReport`].

mod bijectivity;
mod curve;
mod geodesic_error;
mod ground_truth;
mod report;
mod smoothness;
mod symmetry;

pub use bijectivity::{coverage, round_trip_fraction, surjectivity};
pub use curve::{accuracy_curve, AccuracyCurve};
pub use geodesic_error::{
    geodesic_error_bounds, geodesic_errors, ErrorBounds, LandmarkRows, BOUND_LANDMARKS,
    FIRST_RADIUS, LANDMARK_EXACT_MAX_VERTICES, SECOND_TIER_BUDGET,
};
pub use ground_truth::GroundTruth;
pub use report::{evaluate, evaluate_with, EvalInput, EvalParams, EvalReport, EvalSampling};
pub use smoothness::{edge_distortion, DistortionMetric};
pub use symmetry::{is_flipped, symmetric_tolerant_errors, FLIP_MIN_DIRECT_ERROR, FLIP_RATIO};
