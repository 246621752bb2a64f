//! Heat kernel signature (Sun, Ovsjanikov & Guibas 2009) and the landmark
//! heat kernel map.

use super::spectrum::{gemm, landmark_weighted, nonzero_range, squared_columns};
use crate::LbBasis;
use faer::Mat;

/// `exp(-t_i λ_j)` as an `n_t × k` matrix.
fn heat_coefficients(eigenvalues: &[f64], times: &[f64]) -> Mat<f64> {
    Mat::<f64>::from_fn(times.len(), eigenvalues.len(), |i, j| {
        (-times[i] * eigenvalues[j]).exp()
    })
}

/// Heat kernel signature, `n × n_t` (row = vertex, column = time).
///
/// ```text
/// HKS(x, t) = k_t(x, x) = Σ_{j<k} exp(−t λ_j) φ_j(x)²
/// ```
///
/// over all `k = basis.k()` eigenpairs, including the constant ones
/// (`λ_0 ≈ 0`), without any normalisation: with the full basis (`k = n`) this
/// is exactly the diagonal of the discrete heat kernel
/// `exp(−t A⁻¹W) A⁻¹ = Φ e^{−tΛ} Φᵀ`. pyFM's `scaled=True` variant equals this
/// divided column-wise by [`heat_trace`].
///
/// Under a uniform scaling of the mesh by `s`, `HKS_s(x, s² t) = HKS(x, t) / s²`.
///
/// # Performance
/// O(n·k·n_t) time, one `n × k` temporary.
///
/// # Example
/// ```
/// use spectral_basis::descriptors::{heat_trace, hks, hks_default_times};
/// let mesh = mesh_gen::icosphere(1);
/// let w = dec_operators::cotan_laplacian(&mesh).to_dense();
/// let basis = spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(&mesh), 16);
/// let times = hks_default_times(&basis, 5);
/// let h = hks(&basis, &times); // 42 × 5
/// // Σ_x A_x HKS(x, t) is the heat trace Σ_j exp(−t λ_j)
/// let integral: f64 = (0..42).map(|x| basis.mass[x] * h[(x, 0)]).sum();
/// assert!((integral - heat_trace(&basis, &times)[0]).abs() < 1e-10 * integral);
/// ```
///
/// # See also
/// [`hks_default_times`], [`heat_kernel_map`], [`heat_trace`].
pub fn hks(basis: &LbBasis, times: &[f64]) -> Mat<f64> {
    let all: Vec<usize> = (0..basis.k()).collect();
    let phi2 = squared_columns(basis.vectors.as_ref(), &all);
    let coefs = heat_coefficients(&basis.eigenvalues, times);
    gemm(phi2.as_ref(), coefs.as_ref().transpose())
}

/// Sun et al.'s default time range: `n_times` values log-spaced (geometric
/// progression) from `t_min = 4 ln 10 / λ_max` to `t_max = 4 ln 10 / λ_min`,
/// where `λ_min`, `λ_max` are the smallest and largest non-zero `|λ_j|` of the
/// basis (zero eigenvalues skipped, see
/// [`ZERO_EIGENVALUE_RTOL`](super::ZERO_EIGENVALUE_RTOL)). Same as pyFM's
/// `auto_HKS`. Ascending; `n_times = 1` gives `[t_min]`, `0` gives `[]`.
///
/// # Panics
/// If the basis has no non-zero eigenvalue (caller bug: `k` too small).
pub fn hks_default_times(basis: &LbBasis, n_times: usize) -> Vec<f64> {
    let (lmin, lmax) = nonzero_range(&basis.eigenvalues)
        .expect("hks_default_times: the basis has no non-zero eigenvalue");
    let c = 4.0 * std::f64::consts::LN_10;
    geomspace(c / lmax, c / lmin, n_times)
}

/// `n` values `a·(b/a)^{i/(n−1)}`; `[a]` for `n = 1`.
fn geomspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![a],
        _ => {
            let (la, lb) = (a.ln(), b.ln());
            (0..n)
                .map(|i| {
                    if i == n - 1 {
                        b
                    } else {
                        (la + (lb - la) * i as f64 / (n - 1) as f64).exp()
                    }
                })
                .collect()
        }
    }
}

/// Heat trace `Z(t) = Σ_{j<k} exp(−t λ_j)` for each time (`n_t` entries); the
/// per-time normaliser of pyFM's scaled HKS. Note `Σ_x A_x HKS(x, t) = Z(t)`.
/// Cost O(k·n_t).
pub fn heat_trace(basis: &LbBasis, times: &[f64]) -> Vec<f64> {
    times
        .iter()
        .map(|t| basis.eigenvalues.iter().map(|l| (-t * l).exp()).sum())
        .collect()
}

/// Heat kernel map of one landmark, `n × n_t`: column `i` is the heat kernel
/// `k_{t_i}(·, l)` centred at vertex `l = landmark`,
///
/// ```text
/// K(x, t) = Σ_{j<k} exp(−t λ_j) φ_j(x) φ_j(l),
/// ```
///
/// unnormalised, so `K(l, t) = HKS(l, t)` ([`hks`]) and, with the full basis,
/// column `t` is `exp(−t A⁻¹W)` applied to the unit-mass spike `δ_l / A_l`.
/// This is pyFM's `lm_HKS` for a single landmark with `scaled=False`.
///
/// # Panics
/// If `landmark >= basis.n_vertices()`.
///
/// # Performance
/// O(n·k·n_t) time.
pub fn heat_kernel_map(basis: &LbBasis, landmark: usize, times: &[f64]) -> Mat<f64> {
    assert!(
        landmark < basis.n_vertices(),
        "landmark {landmark} out of range for {} vertices",
        basis.n_vertices()
    );
    let all: Vec<usize> = (0..basis.k()).collect();
    let coefs = heat_coefficients(&basis.eigenvalues, times);
    let rhs = landmark_weighted(basis.vectors.as_ref(), landmark, &all, &coefs);
    gemm(basis.vectors.as_ref(), rhs.as_ref())
}

#[cfg(test)]
mod tests {
    use super::geomspace;

    #[test]
    fn geomspace_endpoints_and_ratio() {
        let g = geomspace(0.1, 10.0, 5);
        assert_eq!(g.len(), 5);
        assert!((g[0] - 0.1).abs() < 1e-15 && g[4] == 10.0);
        for w in g.windows(2) {
            assert!((w[1] / w[0] - 10f64.sqrt()).abs() < 1e-12);
        }
        assert_eq!(geomspace(2.0, 3.0, 1), vec![2.0]);
        assert!(geomspace(2.0, 3.0, 0).is_empty());
    }
}
