//! Cumulative accuracy curves.

use serde::Serialize;

/// Cumulative accuracy curve `F(θ_i) = #{k : e_k ≤ θ_i} / N` at evenly
/// spaced thresholds `θ_i = i · θ_max / (m − 1)`, `i = 0..m`.
///
/// Non-decreasing in `θ` by construction; errors that are NaN count as
/// misses everywhere.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AccuracyCurve {
    /// Thresholds (units of √area of the target shape), `m` entries.
    pub thresholds: Vec<f64>,
    /// Fraction of evaluated vertices with error `≤` threshold, `m` entries.
    pub fractions: Vec<f64>,
}

impl AccuracyCurve {
    /// Area under the curve normalised to `[0, 1]` (trapezoid rule divided
    /// by `θ_max`; 1 for a perfect map).
    pub fn auc(&self) -> f64 {
        let m = self.thresholds.len();
        if m < 2 {
            return self.fractions.first().copied().unwrap_or(0.0);
        }
        let span = self.thresholds[m - 1] - self.thresholds[0];
        if span <= 0.0 {
            return self.fractions[0];
        }
        let mut area = 0.0;
        for i in 1..m {
            area += 0.5
                * (self.fractions[i] + self.fractions[i - 1])
                * (self.thresholds[i] - self.thresholds[i - 1]);
        }
        area / span
    }

    /// `[threshold, fraction]` pairs.
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.thresholds
            .iter()
            .zip(&self.fractions)
            .map(|(&t, &f)| [t, f])
            .collect()
    }
}

/// Builds the curve of `errors` on `[0, max_threshold]` with `n_thresholds`
/// points (the paper uses `θ_max = 0.25`; we default to 101 points).
///
/// # Panics
/// If `n_thresholds == 0` or `max_threshold` is negative or NaN (caller bugs).
///
/// # Performance
/// O(N log N + m).
///
/// # Example
/// ```
/// use fmap_core::eval::accuracy_curve;
/// let c = accuracy_curve(&[0.0, 0.1, 0.3], 0.25, 6); // θ = 0, 0.05, …, 0.25
/// assert_eq!(c.fractions, vec![1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0]);
/// assert!(c.auc() > 0.5 && c.auc() < 2.0 / 3.0);
/// ```
pub fn accuracy_curve(errors: &[f64], max_threshold: f64, n_thresholds: usize) -> AccuracyCurve {
    assert!(n_thresholds > 0, "need at least one threshold");
    assert!(max_threshold >= 0.0, "max_threshold must be ≥ 0");
    let mut sorted: Vec<f64> = errors.iter().copied().filter(|e| !e.is_nan()).collect();
    sorted.sort_by(f64::total_cmp);
    let total = errors.len().max(1) as f64;
    let thresholds: Vec<f64> = if n_thresholds == 1 {
        vec![max_threshold]
    } else {
        (0..n_thresholds)
            .map(|i| max_threshold * i as f64 / (n_thresholds - 1) as f64)
            .collect()
    };
    let fractions = thresholds
        .iter()
        .map(|&t| sorted.partition_point(|&e| e <= t) as f64 / total)
        .collect();
    AccuracyCurve {
        thresholds,
        fractions,
    }
}
