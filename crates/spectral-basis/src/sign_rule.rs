//! The eigenvector sign rule (mesh-intrinsic where possible).
//!
//! Each eigenvector `φ` is multiplied by `±1` so that its third moment
//! `m₃(φ) = Σ_i a_i φ_i³` is positive, where `a_i` are the lumped mass
//! weights. The third moment is intrinsic (invariant under vertex
//! re-ordering and rigid motions). When it is tiny —
//! `|m₃| ≤ 1e-6 · Σ_i a_i |φ_i|³`, which happens for odd functions on
//! symmetric shapes — the rule falls back to making the entry of largest
//! absolute value positive (the lowest vertex index among entries within
//! a relative `1e-6` of the maximum, so rounding-level ties on symmetric
//! meshes resolve consistently); that fallback depends on the vertex order.

use faer::Mat;

/// Relative size below which the third moment is considered zero.
pub const THIRD_MOMENT_RTOL: f64 = 1e-6;
/// Entries within this relative distance of the largest magnitude count as
/// tied in the fallback; the lowest index among them decides.
pub const MAX_ENTRY_RTOL: f64 = 1e-6;

/// Which functional fixed the sign of one eigenvector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignFix {
    /// `Σ a_i φ_i³ > 0` (intrinsic).
    ThirdMoment,
    /// Largest-magnitude entry positive (fallback, order dependent).
    MaxEntry,
}

/// Applies the sign rule to every column of `phi` (`n × k`) in place, with
/// mass weights `weights` (`n` entries). Returns which rule decided each column.
///
/// # Panics
/// If `weights.len() != phi.nrows()`.
pub fn apply_sign_rule(phi: &mut Mat<f64>, weights: &[f64]) -> Vec<SignFix> {
    assert_eq!(weights.len(), phi.nrows(), "weights must have n entries");
    let n = phi.nrows();
    (0..phi.ncols())
        .map(|j| {
            let col = phi.col_as_slice_mut(j);
            let (mut m3, mut abs3) = (0.0, 0.0);
            for i in 0..n {
                let c = col[i] * col[i] * col[i] * weights[i];
                m3 += c;
                abs3 += c.abs();
            }
            let (flip, fix) = if m3.abs() > THIRD_MOMENT_RTOL * abs3 {
                (m3 < 0.0, SignFix::ThirdMoment)
            } else {
                // First entry within a relative MAX_ENTRY_RTOL of the largest
                // magnitude, so that rounding-level ties (symmetric meshes)
                // resolve the same way for every solver.
                let vmax = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let best = col
                    .iter()
                    .copied()
                    .find(|v| v.abs() >= (1.0 - MAX_ENTRY_RTOL) * vmax)
                    .unwrap_or(0.0);
                (best < 0.0, SignFix::MaxEntry)
            };
            if flip {
                for v in col.iter_mut() {
                    *v = -*v;
                }
            }
            fix
        })
        .collect()
}
