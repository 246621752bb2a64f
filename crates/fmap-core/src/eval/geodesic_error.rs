//! Per-vertex geodesic errors of a pointwise map.

use super::GroundTruth;
use crate::error::FmapError;
use crate::geodesic::rows::map_par;
use crate::geodesic::DistanceSolver;
use crate::PointMap;
use faer::Par;

/// Geodesic error of every ground-truth pair `(y, x*)`, in pair order:
///
/// `e_k = d_X(T(y_k), x*_k) / sqrt(area_x)`,
///
/// with `d_X` from `solver_x`, a solver **on X** (the shape the map lands
/// on) and `area_x` the surface area of X.
///
/// Pairs are grouped by `x*` (distinct ground-truth targets); each group is
/// one multi-target query `solver_x.distances_to_targets(&[x*], T(y)…)`, run
/// in parallel over groups. With [`crate::geodesic::ExactGeodesic`] each query
/// stops once its farthest target is settled, so the cost scales with the
/// errors themselves (small errors are cheap) and the result is exact.
///
/// # Errors
/// Size mismatches ([`FmapError::SizeMismatch`]: map target count vs
/// `solver_x`), out-of-range pairs, `area_x` not positive.
pub fn geodesic_errors<S: DistanceSolver + ?Sized>(
    solver_x: &S,
    area_x: f64,
    map: &PointMap,
    gt: &GroundTruth,
    par: Par,
) -> Result<Vec<f64>, FmapError> {
    let n_x = solver_x.n_vertices();
    if map.n_target != n_x {
        return Err(FmapError::SizeMismatch {
            what: "point map target shape (n_X)",
            expected: n_x,
            got: map.n_target,
        });
    }
    if !(area_x.is_finite() && area_x > 0.0) {
        return Err(FmapError::DegenerateMesh {
            reason: "target shape area must be positive",
        });
    }
    gt.check(map.n_source(), n_x)?;
    let pairs = gt.pairs();
    // group pair indices by x*
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by_key(|&k| (pairs[k].1, k));
    let mut groups: Vec<(u32, Vec<usize>)> = Vec::new();
    for k in order {
        let x = pairs[k].1;
        match groups.last_mut() {
            Some((gx, ks)) if *gx == x => ks.push(k),
            _ => groups.push((x, vec![k])),
        }
    }
    let scale = 1.0 / area_x.sqrt();
    let results = map_par(groups.len(), par, |g| {
        let (x, ks) = &groups[g];
        let targets: Vec<u32> = ks
            .iter()
            .map(|&k| map.target[pairs[k].0 as usize])
            .collect();
        solver_x.distances_to_targets(&[*x], &targets)
    });
    let mut errors = vec![0.0; pairs.len()];
    for ((_, ks), res) in groups.iter().zip(results) {
        let d = res?;
        for (&k, dk) in ks.iter().zip(d) {
            errors[k] = dk * scale;
        }
    }
    Ok(errors)
}
