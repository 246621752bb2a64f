//! Coverage and bijectivity of pointwise maps.

use crate::error::FmapError;
use crate::PointMap;

/// Area coverage of `T : Y → X`: `Σ_{x ∈ T(Y)} A_x / Σ_x A_x`, the
/// fraction of the target shape's **area** hit by the map (the paper's
/// Figure 3). `mass_x` is the lumped vertex area of X (`n_X` entries).
///
/// # Errors
/// [`FmapError::SizeMismatch`] if `mass_x.len() != map.n_target`,
/// [`FmapError::DegenerateMesh`] if the total area is not positive.
pub fn coverage(map: &PointMap, mass_x: &[f64]) -> Result<f64, FmapError> {
    if mass_x.len() != map.n_target {
        return Err(FmapError::SizeMismatch {
            what: "vertex areas of X",
            expected: map.n_target,
            got: mass_x.len(),
        });
    }
    let total: f64 = mass_x.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return Err(FmapError::DegenerateMesh {
            reason: "target shape area must be positive",
        });
    }
    let mut hit = vec![false; map.n_target];
    for &x in &map.target {
        hit[x as usize] = true;
    }
    Ok(hit
        .iter()
        .zip(mass_x)
        .filter(|(h, _)| **h)
        .map(|(_, a)| a)
        .sum::<f64>()
        / total)
}

/// Fraction of the target vertices of `T : Y → X` that are hit,
/// `|T(Y)| / n_X` (1 for a surjective map).
pub fn surjectivity(map: &PointMap) -> f64 {
    if map.n_target == 0 {
        return 0.0;
    }
    let mut hit = vec![false; map.n_target];
    for &x in &map.target {
        hit[x as usize] = true;
    }
    hit.iter().filter(|&&h| h).count() as f64 / map.n_target as f64
}

/// For `T : Y → X` and `T' : X → Y`, the fraction of `y` with
/// `T'(T(y)) = y` (1 when `T' = T⁻¹`).
///
/// # Errors
/// [`FmapError::SizeMismatch`] unless `back` goes `X → Y` with matching sizes.
pub fn round_trip_fraction(map: &PointMap, back: &PointMap) -> Result<f64, FmapError> {
    if back.n_source() != map.n_target || back.n_target != map.n_source() {
        return Err(FmapError::SizeMismatch {
            what: "back map must go X → Y",
            expected: map.n_target,
            got: back.n_source(),
        });
    }
    let n = map.n_source();
    if n == 0 {
        return Ok(0.0);
    }
    let ok = (0..n)
        .filter(|&y| back.target[map.target[y] as usize] as usize == y)
        .count();
    Ok(ok as f64 / n as f64)
}
