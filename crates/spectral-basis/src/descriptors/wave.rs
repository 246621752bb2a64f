//! Wave kernel signature (Aubry, Schlickewei & Cremers 2011) and the landmark
//! wave kernel map, with pyFM's automatic energy range.

use super::spectrum::{
    gemm, landmark_weighted, nonzero_indices, nonzero_range, select_columns, squared_columns,
};
use crate::LbBasis;
use faer::Mat;

/// Parameters of the automatic WKS ([`wks`], [`wks_energies`]).
///
/// Defaults reproduce pyFM's `mesh_WKS` / `auto_WKS` (and Aubry et al.'s
/// choice of a band width of several energy steps).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct WksOptions {
    /// Band width in units of the energy step:
    /// `σ = sigma_factor · (e_max − e_min) / n_e` with `e_min = ln λ_min`,
    /// `e_max = ln λ_max` (non-zero eigenvalues). Dimensionless. Default `7.0`.
    pub sigma_factor: f64,
    /// Margin trimmed from both ends of `[e_min, e_max]` before spacing the
    /// energies, in units of `σ`. Default `2.0` (pyFM). If the trimmed
    /// interval would be empty (`n_e < 2·margin_sigmas·sigma_factor`, i.e.
    /// fewer than 28 energies with the defaults) no margin is applied —
    /// pyFM would instead return a reversed energy list there.
    pub margin_sigmas: f64,
    /// Divide each energy column by `Σ_j C_e(λ_j)` (Aubry et al.; pyFM
    /// `scaled=True`). Default `true`.
    pub normalize_per_energy: bool,
    /// Multiply the result by the total area `Σ_x A_x`, making the WKS
    /// invariant under a uniform scaling of the mesh (see [`wks`]).
    /// Default `false` (no area scaling, as pyFM).
    pub area_scaled: bool,
}

impl Default for WksOptions {
    fn default() -> Self {
        Self {
            sigma_factor: 7.0,
            margin_sigmas: 2.0,
            normalize_per_energy: true,
            area_scaled: false,
        }
    }
}

/// The automatic WKS log-energies and band width: returns `(energies, σ)`.
///
/// With `λ_min`, `λ_max` the smallest and largest non-zero `|λ_j|` (zero
/// eigenvalues skipped, see
/// [`ZERO_EIGENVALUE_RTOL`](super::ZERO_EIGENVALUE_RTOL)):
///
/// ```text
/// e_min = ln λ_min,  e_max = ln λ_max,
/// σ     = sigma_factor · (e_max − e_min) / n_e,
/// e_i   = linspace(e_min + m·σ, e_max − m·σ, n_e),   m = margin_sigmas,
/// ```
///
/// exactly pyFM's `auto_WKS` (when the trimmed interval is non-empty; see
/// [`WksOptions::margin_sigmas`]). Energies are logarithms of eigenvalue
/// scales, ascending. `n_e = 1` gives the lower end.
///
/// # Panics
/// If `n_energies == 0`, if the basis has fewer than two distinct non-zero
/// eigenvalues (no energy range; caller bug: `k` too small), or if
/// `opts.sigma_factor` is not positive and finite.
pub fn wks_energies(basis: &LbBasis, n_energies: usize, opts: &WksOptions) -> (Vec<f64>, f64) {
    assert!(n_energies > 0, "wks_energies: n_energies must be ≥ 1");
    assert!(
        opts.sigma_factor.is_finite() && opts.sigma_factor > 0.0,
        "wks_energies: sigma_factor must be positive and finite, got {}",
        opts.sigma_factor
    );
    let (lmin, lmax) = nonzero_range(&basis.eigenvalues)
        .expect("wks_energies: the basis has no non-zero eigenvalue");
    let (mut e_min, mut e_max) = (lmin.ln(), lmax.ln());
    let range = e_max - e_min;
    assert!(
        range > 0.0,
        "wks_energies: need two distinct non-zero eigenvalues, got only λ = {lmin}"
    );
    let sigma = opts.sigma_factor * range / n_energies as f64;
    let margin = opts.margin_sigmas * sigma;
    if e_min + margin < e_max - margin {
        e_min += margin;
        e_max -= margin;
    }
    let energies = if n_energies == 1 {
        vec![e_min]
    } else {
        (0..n_energies)
            .map(|i| e_min + (e_max - e_min) * i as f64 / (n_energies - 1) as f64)
            .collect()
    };
    (energies, sigma)
}

/// Band-pass coefficients `C_e(λ_j) = exp(−(e − ln|λ_j|)² / (2σ²))`,
/// `n_e × |cols|`, optionally each row divided by its sum (a zero sum, i.e. an
/// energy far outside the spectrum, leaves the row zero).
fn wave_coefficients(
    eigenvalues: &[f64],
    cols: &[usize],
    energies: &[f64],
    sigma: f64,
    normalize: bool,
) -> Mat<f64> {
    assert!(
        sigma.is_finite() && sigma > 0.0,
        "WKS band width sigma must be positive and finite, got {sigma}"
    );
    let two_s2 = 2.0 * sigma * sigma;
    let mut c = Mat::<f64>::from_fn(energies.len(), cols.len(), |e, c| {
        let d = energies[e] - eigenvalues[cols[c]].abs().ln();
        (-d * d / two_s2).exp()
    });
    if normalize {
        for e in 0..c.nrows() {
            let s: f64 = (0..c.ncols()).map(|j| c[(e, j)]).sum();
            if s > 0.0 {
                for j in 0..c.ncols() {
                    c[(e, j)] /= s;
                }
            }
        }
    }
    c
}

fn wks_impl(basis: &LbBasis, energies: &[f64], sigma: f64, normalize: bool) -> Mat<f64> {
    let cols = nonzero_indices(&basis.eigenvalues);
    let coefs = wave_coefficients(&basis.eigenvalues, &cols, energies, sigma, normalize);
    let phi2 = squared_columns(basis.vectors.as_ref(), &cols);
    gemm(phi2.as_ref(), coefs.as_ref().transpose())
}

/// Wave kernel signature with the automatic energies of [`wks_energies`],
/// `n × n_e` (row = vertex, column = energy).
///
/// ```text
/// WKS(x, e) = Σ_{j: λ_j≠0} C_e(λ_j) φ_j(x)² / Σ_{j: λ_j≠0} C_e(λ_j),
/// C_e(λ)    = exp(−(e − ln λ)² / (2σ²)),
/// ```
///
/// (the normalisation only if `opts.normalize_per_energy`, the default), then
/// multiplied by the total area if `opts.area_scaled`. This is pyFM's
/// `mesh_WKS(mesh, n_e)` for `opts = WksOptions::default()`.
///
/// With per-energy normalisation, `Σ_x A_x WKS(x, e) = 1` for every energy.
///
/// # Scale behaviour
/// Scaling the mesh uniformly by `s` maps `λ_j → λ_j / s²` and
/// `φ_j → φ_j / s`, so the automatic energies shift by `−2 ln s`, `σ` and
/// all `C_e(λ_j)` are unchanged, and the normalised WKS becomes `WKS / s²`.
/// With `opts.area_scaled` (multiplying by the area, `∝ s²`) it is exactly
/// invariant.
///
/// # Panics
/// As [`wks_energies`].
///
/// # Performance
/// O(n·k·n_e) time, one `n × k` temporary.
///
/// # Example
/// ```
/// use spectral_basis::descriptors::{wks, WksOptions};
/// let mesh = mesh_gen::icosphere(2);
/// let w = dec_operators::cotan_laplacian(&mesh).to_dense();
/// let basis = spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(&mesh), 30);
/// let d = wks(&basis, 40, &WksOptions::default()); // 162 × 40
/// assert_eq!((d.nrows(), d.ncols()), (162, 40));
/// // per-energy normalisation: Σ_x A_x WKS(x, e) = 1
/// let integral: f64 = (0..162).map(|x| basis.mass[x] * d[(x, 7)]).sum();
/// assert!((integral - 1.0).abs() < 1e-10);
/// ```
pub fn wks(basis: &LbBasis, n_energies: usize, opts: &WksOptions) -> Mat<f64> {
    let (energies, sigma) = wks_energies(basis, n_energies, opts);
    let mut out = wks_impl(basis, &energies, sigma, opts.normalize_per_energy);
    if opts.area_scaled {
        let area: f64 = basis.mass.iter().sum();
        for j in 0..out.ncols() {
            for i in 0..out.nrows() {
                out[(i, j)] *= area;
            }
        }
    }
    out
}

/// Wave kernel signature at given log-energies `e_i` (natural logarithms of
/// eigenvalue scales) and band width `sigma`, `n × n_e`, normalised per
/// energy:
///
/// ```text
/// WKS(x, e) = Σ_{j: λ_j≠0} C_e(λ_j) φ_j(x)² / Σ_{j: λ_j≠0} C_e(λ_j),
/// C_e(λ)    = exp(−(e − ln|λ|)² / (2σ²)).
/// ```
///
/// Zero eigenvalues are skipped. A column whose normaliser underflows to 0
/// (energy many `σ` away from the spectrum) is zero. Equals pyFM's
/// `WKS(evals, evecs, energies, sigma, scaled=True)`.
///
/// # Panics
/// If `sigma` is not positive and finite.
///
/// # Performance
/// O(n·k·n_e) time.
pub fn wks_at(basis: &LbBasis, energies: &[f64], sigma: f64) -> Mat<f64> {
    wks_impl(basis, energies, sigma, true)
}

/// Wave kernel map of one landmark, `n × n_e`: column `i` is the band-pass
/// (wave) kernel centred at vertex `l = landmark` at log-energy `e_i`,
///
/// ```text
/// K(x, e) = Σ_{j: λ_j≠0} C_e(λ_j) φ_j(x) φ_j(l) / Σ_{j: λ_j≠0} C_e(λ_j),
/// ```
///
/// with `C_e` as in [`wks_at`], so `K(l, e) = WKS(l, e)` and, by
/// Cauchy–Schwarz, `|K(x, e)| ≤ √(WKS(x, e)·WKS(l, e))`. Equals pyFM's
/// `lm_WKS(…, [landmark], energies, sigma, scaled=True)`; use
/// [`wks_energies`] for the automatic energies of `mesh_WKS`.
///
/// # Panics
/// If `landmark >= basis.n_vertices()` or `sigma` is not positive and finite.
///
/// # Performance
/// O(n·k·n_e) time.
pub fn wave_kernel_map(basis: &LbBasis, landmark: usize, energies: &[f64], sigma: f64) -> Mat<f64> {
    assert!(
        landmark < basis.n_vertices(),
        "landmark {landmark} out of range for {} vertices",
        basis.n_vertices()
    );
    let cols = nonzero_indices(&basis.eigenvalues);
    let coefs = wave_coefficients(&basis.eigenvalues, &cols, energies, sigma, true);
    let rhs = landmark_weighted(basis.vectors.as_ref(), landmark, &cols, &coefs);
    let phi = select_columns(basis.vectors.as_ref(), &cols);
    gemm(phi.as_ref(), rhs.as_ref())
}
