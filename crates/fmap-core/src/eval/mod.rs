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
//! Cost: errors are exact; each distinct `T*(y)` runs one window
//! propagation that stops once its farthest `T(y)` is settled, so the cost
//! grows with the errors (FAUST_r, 5k pairs, 2 threads, release: 0.3 s for a
//! map with small local errors, ~5 s with 3 % random outliers, ~10 s for a
//! 3-D nearest-neighbour map; a symmetric ground truth roughly doubles it or
//! more because `d(T(y), S(T*(y)))` is large for a good map).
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
pub use geodesic_error::geodesic_errors;
pub use ground_truth::GroundTruth;
pub use report::{evaluate, evaluate_with, EvalInput, EvalParams, EvalReport, EvalSampling};
pub use smoothness::{edge_distortion, DistortionMetric};
pub use symmetry::{is_flipped, symmetric_tolerant_errors, FLIP_MIN_DIRECT_ERROR, FLIP_RATIO};
