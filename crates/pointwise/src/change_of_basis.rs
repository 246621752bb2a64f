//! Pointwise recovery through the adjoint-driven change of basis (Section 7).
//!
//! # Directions
//! Recovers `T : Y → X` from `C_{X,Y} : L²(X) → L²(Y)` (`k_Y × k_X`, a
//! [`FunctionalMap`]); the recovered [`PointMap`] stores `target[y] = x`
//! (`y ∈ Y`, `x ∈ X`). The paper's M is X and its N is Y (crate docs,
//! "Direction convention"). The approximate inverse `C_{Y,X} : L²(Y) → L²(X)` is a
//! `k_X' × k_Y` matrix (any `k_X'`, e.g. the full basis on X).
//!
//! # Method
//! 1. New inner product on Y: `H̃_Y = C_{Y,X}ᵀ H_X C_{Y,X}` with `H_X = I`
//!    (Φ_X is A-orthonormal) — or, without `C_{Y,X}`, the PSD fit
//!    `H̃ = argmin_{H ⪰ 0} ‖X^A_{X,Y} − H C_{X,Y}‖_F` with `X^A` estimated
//!    through the κ identity (Prop. 3.2), see [`recover_from_fmap`].
//! 2. `e` from `Δ_Y φ = μ H̃_Y φ` ([`crate::basis_change()`]),
//!    `Φ̃_Y = Φ_Y e`, `C̃_{X,Y} = e⁻¹ C_{X,Y}`.
//! 3. \[OBCS*12\] search in the new basis: rows of `Φ̃_Y` (`n_Y × k_Y`)
//!    against rows of `Φ_X[:, :k'] C̃[:, :k']ᵀ` (`n_X × k_Y`), using the
//!    first `k'` columns of `C̃` (`search_columns`, paper: 20 or 40).
//!
//! When `C̃` has orthonormal columns (the aim of the construction) this
//! search has the same minimiser as comparing `C̃[:, :k']ᵀ Φ̃_Y` rows with
//! `Φ_X[:, :k']` rows, which is the form used in the proof of Prop. 7.1.

use crate::adjoint_estimate::{estimate_adjoint, AdjointEstimate};
use crate::basis_change::{basis_change, BasisChange, BasisChangeParams};
use crate::checks::check_fmap_and_bases;
use crate::dense::{cholesky_seq, mul, mul_seq};
use crate::error::{check_finite, PointwiseError};
use crate::psd_fit::{fit_psd, PsdFitInfo, PsdFitParams};
use crate::search::nearest_rows;
use faer::{Mat, Par};
use fmap_core::{FunctionalMap, PointMap};
use spectral_basis::LbBasis;

/// Parameters of the change-of-basis recovery.
#[derive(Clone, Debug)]
pub struct ChangeOfBasisParams {
    /// Regularisation of `H̃` for the generalised eigenproblem.
    pub basis: BasisChangeParams,
    /// `k'`: number of leading columns of `C̃_{X,Y}` (basis functions on X)
    /// used in the search. `None` = all `k_X`. Paper: 20 (spheres), 40
    /// (non-isometric pairs). Default `None`.
    pub search_columns: Option<usize>,
    /// FISTA settings for the PSD fit (only [`recover_from_fmap`]).
    pub psd_fit: PsdFitParams,
    /// Parallelism of the nearest-neighbour GEMMs. Default `Par::Seq`.
    pub par: Par,
}

impl Default for ChangeOfBasisParams {
    fn default() -> Self {
        Self {
            basis: BasisChangeParams::default(),
            search_columns: None,
            psd_fit: PsdFitParams::default(),
            par: Par::Seq,
        }
    }
}

/// Result of a change-of-basis recovery.
#[derive(Clone, Debug)]
pub struct ChangeOfBasisRecovery {
    /// Recovered `T̂ : Y → X` (`target[y] = x`, `n_target = n_X`).
    pub map: PointMap,
    /// `H̃_Y` (`k_Y × k_Y`) that defined the new basis.
    pub h_tilde: Mat<f64>,
    /// The basis change `Φ̃_Y = Φ_Y e`.
    pub change: BasisChange,
    /// `C̃_{X,Y} = e⁻¹ C_{X,Y}` (`k_Y × k_X`).
    pub c_tilde: Mat<f64>,
    /// The adjoint estimate (only [`recover_from_fmap`]).
    pub adjoint: Option<AdjointEstimate>,
    /// Convergence report of the PSD fit (only [`recover_from_fmap`]).
    pub fit: Option<PsdFitInfo>,
}

/// Setting 1 of Section 7: recovery of `T : Y → X` from `C_{X,Y}` given an
/// approximate inverse `C_{Y,X}`.
///
/// - `c_xy`: `C_{X,Y}`, `k_Y × k_X`.
/// - `c_yx`: `C_{Y,X} : L²(Y) → L²(X)`, `k_X' × k_Y` (same `k_Y`; `k_X'`
///   free, e.g. the full basis of X in Prop. 7.1).
///
/// # Errors
/// Size mismatches, NaN, and the errors of [`basis_change`].
///
/// # Performance
/// O(k_X'·k_Y² + k_Y³) for `H̃` and `e`, then O(n_Y·n_X·k_Y) for the search.
pub fn recover_with_inverse(
    c_xy: &FunctionalMap,
    c_yx: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    check_fmap_and_bases(c_xy.c.as_ref(), basis_x, basis_y)?;
    let k_y = c_xy.c.nrows();
    if c_yx.c.ncols() != k_y {
        return Err(PointwiseError::DimensionMismatch {
            what: "C_{Y,X} columns vs C_{X,Y} rows (k_Y)",
            expected: k_y,
            got: c_yx.c.ncols(),
        });
    }
    check_finite(c_yx.c.as_ref(), "C_{Y,X}")?;
    let h_tilde = crate::dense::mul(c_yx.c.transpose(), c_yx.c.as_ref(), params.par);
    finish(c_xy, h_tilde, None, None, basis_x, basis_y, params)
}

/// Setting 2 of Section 7: recovery of `T : Y → X` from `C_{X,Y}` alone.
///
/// 1. `X^A_{X,Y} ≈` [`estimate_adjoint`] (κ identity, Prop. 3.2);
/// 2. `H̃ = argmin_{H ⪰ 0} ‖X^A − H C‖_F` by FISTA ([`fit_psd`]);
/// 3. the basis change and search as in [`recover_with_inverse`].
///
/// # Errors
/// As [`recover_with_inverse`], plus those of [`estimate_adjoint`] and
/// [`fit_psd`] (non-convergence is an error).
///
/// # Performance
/// O(n_X·k_X²) for κ, O(iterations·k_Y³) for the fit, then the search
/// O(n_Y·n_X·k_Y).
pub fn recover_from_fmap(
    c_xy: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    check_fmap_and_bases(c_xy.c.as_ref(), basis_x, basis_y)?;
    let adj = estimate_adjoint(c_xy, basis_x, basis_y)?;
    let (h, info) = fit_psd(adj.x_adjoint.as_ref(), c_xy.c.as_ref(), &params.psd_fit)?;
    finish(c_xy, h, Some(adj), Some(info), basis_x, basis_y, params)
}

fn finish(
    c_xy: &FunctionalMap,
    h_tilde: Mat<f64>,
    adjoint: Option<AdjointEstimate>,
    fit: Option<PsdFitInfo>,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    let k_y = c_xy.c.nrows();
    let change = basis_change(h_tilde.as_ref(), &basis_y.eigenvalues[..k_y], &params.basis)?;
    let c_tilde = mul_seq(change.e_inv.as_ref(), c_xy.c.as_ref());
    let map = nn_in_changed_basis(
        &change,
        c_tilde.as_ref(),
        basis_x,
        basis_y,
        params.search_columns,
        params.par,
    )?;
    Ok(ChangeOfBasisRecovery {
        map,
        h_tilde,
        change,
        c_tilde,
        adjoint,
        fit,
    })
}

/// The \[OBCS*12\] search in the changed basis: rows of `Φ̃_Y = Φ_Y e`
/// (`n_Y × k_Y`) against rows of `Φ_X[:, :k'] C̃[:, :k']ᵀ` (`n_X × k_Y`).
///
/// - `c_tilde`: `C̃_{X,Y} = e⁻¹ C_{X,Y}`, `k_Y × k_X`.
/// - `search_columns`: `k' ≤ k_X` (`None` = `k_X`).
/// - returns `T̂ : Y → X`.
///
/// # Errors
/// [`PointwiseError::DimensionMismatch`] if `e` is not `k_Y × k_Y` or
/// `k' > k_X`; [`PointwiseError::BasisTooSmall`] if a basis is too short.
///
/// Implementation: with `QᵀQ = R Rᵀ` (`Q = C̃[:, :k']`, Cholesky), the
/// search is carried out exactly equivalently between rows of `Φ_X[:, :k'] R`
/// and rows of `Φ̃_Y Q R⁻ᵀ` in `k'` dimensions (same minimiser, the dropped
/// terms depend only on the query); if `QᵀQ` is numerically singular
/// (diagonal of `R` below `1e-6·max`) the direct `k_Y`-dimensional search is
/// used.
///
/// # Performance
/// O(n_Y·k_Y² + n_X·k'²) to embed, O(n_Y·n_X·k') to search.
pub fn nn_in_changed_basis(
    change: &BasisChange,
    c_tilde: faer::MatRef<'_, f64>,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    search_columns: Option<usize>,
    par: Par,
) -> Result<PointMap, PointwiseError> {
    check_fmap_and_bases(c_tilde, basis_x, basis_y)?;
    let (k_y, k_x) = (c_tilde.nrows(), c_tilde.ncols());
    if change.e.nrows() != k_y || change.e.ncols() != k_y {
        return Err(PointwiseError::DimensionMismatch {
            what: "e vs C̃ rows (k_Y)",
            expected: k_y,
            got: change.e.nrows(),
        });
    }
    let kp = search_columns.unwrap_or(k_x);
    if kp == 0 || kp > k_x {
        return Err(PointwiseError::DimensionMismatch {
            what: "search columns k' (≤ k_X)",
            expected: k_x,
            got: kp,
        });
    }
    let q = c_tilde.subcols(0, kp); // Q = C̃[:, :k'], k_Y × k'
    let phi_tilde_y = mul(basis_y.truncated(k_y), change.e.as_ref(), par); // Φ̃_Y, n_Y × k_Y
                                                                           // ‖a − Q b‖² = ‖Rᵀ b − R⁻¹ Qᵀ a‖² + (terms independent of b) with
                                                                           // QᵀQ = R Rᵀ: the same minimiser in k' instead of k_Y dimensions.
    let gram = mul_seq(q.transpose(), q);
    let reduced = cholesky_seq(gram.as_ref()).filter(|l| {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for i in 0..kp {
            lo = lo.min(l[(i, i)].abs());
            hi = hi.max(l[(i, i)].abs());
        }
        lo > 1e-6 * hi
    });
    let target = match reduced {
        Some(l) => {
            let targets = mul(basis_x.truncated(kp), l.as_ref(), par); // rows: (Lᵀ b_x)ᵀ
            let mut qa = mul(q.transpose(), phi_tilde_y.transpose(), par); // k' × n_Y
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l.as_ref(),
                qa.as_mut(),
                par,
            );
            nearest_rows(targets.as_ref(), qa.transpose(), par)
        }
        None => {
            let targets = mul(basis_x.truncated(kp), q.transpose(), par);
            nearest_rows(targets.as_ref(), phi_tilde_y.as_ref(), par)
        }
    };
    Ok(PointMap {
        target,
        n_target: basis_x.n_vertices(),
    })
}
