//! Cycle-consistency errors of maps and adjoints (Proposition 6.1).

use crate::collection::ShapeCollection;
use crate::quadratic::{adjoint_table, InnerProduct};
use crate::ConsistencyError;
use faer::Mat;

/// Consistency errors of a collection, normalised by `‖I_m‖_F = √m`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CycleReport {
    /// `pair[i][j] = ‖C_ji C_ij − I‖_F / √m` (round trip `S_i → S_j → S_i`).
    pub map_pairs: Vec<Vec<f64>>,
    /// The same for the adjoints, `‖X_ji X_ij − I‖_F / √m` (eq. 13).
    pub adjoint_pairs: Vec<Vec<f64>>,
    /// Mean over triplets `i, j, k` distinct of `‖C_ki C_jk C_ij − I‖_F / √m`.
    pub map_triplet_mean: f64,
    /// Mean over triplets of `‖X_ki X_jk X_ij − I‖_F / √m` (eq. 14).
    pub adjoint_triplet_mean: f64,
    /// Worst triplet `(i, j, k, error)` for the maps.
    pub map_triplet_worst: Option<(usize, usize, usize, f64)>,
    /// Worst triplet for the adjoints.
    pub adjoint_triplet_worst: Option<(usize, usize, usize, f64)>,
    /// Number of triplets evaluated (all ordered distinct triplets up to
    /// `max_triplets`, then a deterministic stride through them).
    pub n_triplets: usize,
}

fn dev_from_identity(p: &Mat<f64>) -> f64 {
    let m = p.nrows();
    let mut s = 0.0;
    for a in 0..m {
        for b in 0..m {
            let d = p[(a, b)] - if a == b { 1.0 } else { 0.0 };
            s += d * d;
        }
    }
    (s / m as f64).sqrt()
}

/// Computes the pair and triplet cycle errors of the maps `C` and of their
/// adjoints `X` (for `ip`). At most `max_triplets` triplets are evaluated.
///
/// # Errors
/// Adjoint failures (NaN).
///
/// # Performance
/// O((n² + min(n³, max_triplets)) m³).
pub fn cycle_report(
    col: &ShapeCollection,
    ip: InnerProduct,
    max_triplets: usize,
) -> Result<CycleReport, ConsistencyError> {
    let n = col.len();
    let m = col.m;
    let evals: Vec<&[f64]> = (0..n).map(|i| col.eigenvalues(i)).collect();
    let x = adjoint_table(&col.maps, &evals, ip)?;
    let c = &col.maps;
    let pair = |t: &Vec<Vec<Mat<f64>>>| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| dev_from_identity(&(&t[j][i] * &t[i][j])))
                    .collect()
            })
            .collect()
    };
    let all: Vec<(usize, usize, usize)> = (0..n)
        .flat_map(|i| (0..n).flat_map(move |j| (0..n).map(move |k| (i, j, k))))
        .filter(|&(i, j, k)| i != j && j != k && i != k)
        .collect();
    let stride = all.len().div_ceil(max_triplets.max(1)).max(1);
    let chosen: Vec<_> = all.iter().copied().step_by(stride).collect();
    let trip = |t: &Vec<Vec<Mat<f64>>>| {
        let mut sum = 0.0;
        let mut worst: Option<(usize, usize, usize, f64)> = None;
        for &(i, j, k) in &chosen {
            let e = dev_from_identity(&(&t[k][i] * (&t[j][k] * &t[i][j])));
            sum += e;
            if worst.is_none_or(|w| e > w.3) {
                worst = Some((i, j, k, e));
            }
        }
        let mean = if chosen.is_empty() {
            0.0
        } else {
            sum / chosen.len() as f64
        };
        (mean, worst)
    };
    let (mt, mw) = trip(c);
    let (xt, xw) = trip(&x);
    let _ = m;
    Ok(CycleReport {
        map_pairs: pair(c),
        adjoint_pairs: pair(&x),
        map_triplet_mean: mt,
        adjoint_triplet_mean: xt,
        map_triplet_worst: mw,
        adjoint_triplet_worst: xw,
        n_triplets: chosen.len(),
    })
}
