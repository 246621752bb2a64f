//! Kernel maps of several landmarks stacked side by side (pyFM's
//! `lm_HKS` / `lm_WKS` layout).

use super::{heat_kernel_map, wave_kernel_map};
use crate::LbBasis;
use faer::Mat;

/// Concatenates per-landmark `n × m` blocks landmark-major:
/// column `p·m + i` is block `p`, column `i`.
fn stack(n: usize, m: usize, blocks: Vec<Mat<f64>>) -> Mat<f64> {
    Mat::<f64>::from_fn(n, m * blocks.len(), |x, c| blocks[c / m][(x, c % m)])
}

/// Heat kernel maps of several landmarks, `n × (p·n_t)`: column `q·n_t + i`
/// is [`heat_kernel_map`]`(basis, landmarks[q], times)` column `i`
/// (landmark-major, pyFM's `lm_HKS(..., scaled=False)` layout).
///
/// # Panics
/// If a landmark is out of range.
///
/// # Performance
/// O(p·n·k·n_t).
pub fn heat_kernel_maps(basis: &LbBasis, landmarks: &[usize], times: &[f64]) -> Mat<f64> {
    let blocks = landmarks
        .iter()
        .map(|&l| heat_kernel_map(basis, l, times))
        .collect();
    stack(basis.n_vertices(), times.len(), blocks)
}

/// Wave kernel maps of several landmarks, `n × (p·n_e)`: column `q·n_e + i`
/// is [`wave_kernel_map`]`(basis, landmarks[q], energies, sigma)` column `i`
/// (landmark-major, pyFM's `lm_WKS(..., scaled=True)` layout).
///
/// # Panics
/// If a landmark is out of range or `sigma` is not positive and finite.
///
/// # Performance
/// O(p·n·k·n_e).
pub fn wave_kernel_maps(
    basis: &LbBasis,
    landmarks: &[usize],
    energies: &[f64],
    sigma: f64,
) -> Mat<f64> {
    let blocks = landmarks
        .iter()
        .map(|&l| wave_kernel_map(basis, l, energies, sigma))
        .collect();
    stack(basis.n_vertices(), energies.len(), blocks)
}
