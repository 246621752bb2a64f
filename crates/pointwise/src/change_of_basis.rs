//! Pointwise recovery through the adjoint-driven change of basis (Section 7).
//!
//! # Roles of M and N (paper → this crate)
//! The paper recovers `T : N → M` from `C_{M,N} : L²(M) → L²(N)`
//! (`k_N × k_M`). In this workspace's convention `C_{X,Y}` is induced by
//! `T : Y → X`, so the paper's `C_{M,N}` is a [`FunctionalMap`] with
//! `X = M`, `Y = N`, and the recovered [`PointMap`] stores `target[y] = x`
//! (`y ∈ N`, `x ∈ M`). The approximate inverse `C_{N,M} : L²(N) → L²(M)` is a
//! `k_M' × k_N` matrix (any `k_M'`, e.g. the full basis on M).
//!
//! # Method
//! 1. New inner product on N: `H̃_N = C_{N,M}ᵀ H_M C_{N,M}` with `H_M = I`
//!    (Φ_M is A-orthonormal) — or, without `C_{N,M}`, the PSD fit
//!    `H̃ = argmin_{H ⪰ 0} ‖X^A_{M,N} − H C_{M,N}‖_F` with `X^A` estimated
//!    through the κ identity (Prop. 3.2), see [`recover_from_fmap`].
//! 2. `e` from `Δ_N φ = μ H̃_N φ` ([`crate::basis_change()`]),
//!    `Φ̃_N = Φ_N e`, `C̃_{M,N} = e⁻¹ C_{M,N}`.
//! 3. \[OBCS*12\] search in the new basis: rows of `Φ̃_N` (`n_N × k_N`)
//!    against rows of `Φ_M[:, :k'] C̃[:, :k']ᵀ` (`n_M × k_N`), using the
//!    first `k'` columns of `C̃` (`search_columns`, paper: 20 or 40).
//!
//! When `C̃` has orthonormal columns (the aim of the construction) this
//! search has the same minimiser as comparing `C̃[:, :k']ᵀ Φ̃_N` rows with
//! `Φ_M[:, :k']` rows, which is the form used in the proof of Prop. 7.1.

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
    /// `k'`: number of leading columns of `C̃_{M,N}` (basis functions on M)
    /// used in the search. `None` = all `k_M`. Paper: 20 (spheres), 40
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
    /// Recovered `T̂ : N → M` (`target[y] = x`, `n_target = n_M`).
    pub map: PointMap,
    /// `H̃_N` (`k_N × k_N`) that defined the new basis.
    pub h_tilde: Mat<f64>,
    /// The basis change `Φ̃_N = Φ_N e`.
    pub change: BasisChange,
    /// `C̃_{M,N} = e⁻¹ C_{M,N}` (`k_N × k_M`).
    pub c_tilde: Mat<f64>,
    /// The adjoint estimate (only [`recover_from_fmap`]).
    pub adjoint: Option<AdjointEstimate>,
    /// Convergence report of the PSD fit (only [`recover_from_fmap`]).
    pub fit: Option<PsdFitInfo>,
}

/// Setting 1 of Section 7: recovery of `T : N → M` from `C_{M,N}` given an
/// approximate inverse `C_{N,M}`.
///
/// - `c_mn`: `C_{M,N}`, `k_N × k_M` (`X = M`, `Y = N` in [`FunctionalMap`]).
/// - `c_nm`: `C_{N,M} : L²(N) → L²(M)`, `k_M' × k_N` (same `k_N`; `k_M'`
///   free, e.g. the full basis of M in Prop. 7.1).
///
/// # Errors
/// Size mismatches, NaN, and the errors of [`basis_change`].
///
/// # Performance
/// O(k_M'·k_N² + k_N³) for `H̃` and `e`, then O(n_N·n_M·k_N) for the search.
pub fn recover_with_inverse(
    c_mn: &FunctionalMap,
    c_nm: &FunctionalMap,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    check_fmap_and_bases(c_mn.c.as_ref(), basis_m, basis_n)?;
    let k_n = c_mn.c.nrows();
    if c_nm.c.ncols() != k_n {
        return Err(PointwiseError::DimensionMismatch {
            what: "C_{N,M} columns vs C_{M,N} rows (k_N)",
            expected: k_n,
            got: c_nm.c.ncols(),
        });
    }
    check_finite(c_nm.c.as_ref(), "C_{N,M}")?;
    let h_tilde = crate::dense::mul(c_nm.c.transpose(), c_nm.c.as_ref(), params.par);
    finish(c_mn, h_tilde, None, None, basis_m, basis_n, params)
}

/// Setting 2 of Section 7: recovery of `T : N → M` from `C_{M,N}` alone.
///
/// 1. `X^A_{M,N} ≈` [`estimate_adjoint`] (κ identity, Prop. 3.2);
/// 2. `H̃ = argmin_{H ⪰ 0} ‖X^A − H C‖_F` by FISTA ([`fit_psd`]);
/// 3. the basis change and search as in [`recover_with_inverse`].
///
/// # Errors
/// As [`recover_with_inverse`], plus those of [`estimate_adjoint`] and
/// [`fit_psd`] (non-convergence is an error).
///
/// # Performance
/// O(n_M·k_M²) for κ, O(iterations·k_N³) for the fit, then the search
/// O(n_N·n_M·k_N).
pub fn recover_from_fmap(
    c_mn: &FunctionalMap,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    check_fmap_and_bases(c_mn.c.as_ref(), basis_m, basis_n)?;
    let adj = estimate_adjoint(c_mn, basis_m, basis_n)?;
    let (h, info) = fit_psd(adj.x_adjoint.as_ref(), c_mn.c.as_ref(), &params.psd_fit)?;
    finish(c_mn, h, Some(adj), Some(info), basis_m, basis_n, params)
}

fn finish(
    c_mn: &FunctionalMap,
    h_tilde: Mat<f64>,
    adjoint: Option<AdjointEstimate>,
    fit: Option<PsdFitInfo>,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
    params: &ChangeOfBasisParams,
) -> Result<ChangeOfBasisRecovery, PointwiseError> {
    let k_n = c_mn.c.nrows();
    let change = basis_change(h_tilde.as_ref(), &basis_n.eigenvalues[..k_n], &params.basis)?;
    let c_tilde = mul_seq(change.e_inv.as_ref(), c_mn.c.as_ref());
    let map = nn_in_changed_basis(
        &change,
        c_tilde.as_ref(),
        basis_m,
        basis_n,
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

/// The \[OBCS*12\] search in the changed basis: rows of `Φ̃_N = Φ_N e`
/// (`n_N × k_N`) against rows of `Φ_M[:, :k'] C̃[:, :k']ᵀ` (`n_M × k_N`).
///
/// - `c_tilde`: `C̃_{M,N} = e⁻¹ C_{M,N}`, `k_N × k_M`.
/// - `search_columns`: `k' ≤ k_M` (`None` = `k_M`).
/// - returns `T̂ : N → M`.
///
/// # Errors
/// [`PointwiseError::DimensionMismatch`] if `e` is not `k_N × k_N` or
/// `k' > k_M`; [`PointwiseError::BasisTooSmall`] if a basis is too short.
///
/// Implementation: with `QᵀQ = R Rᵀ` (`Q = C̃[:, :k']`, Cholesky), the
/// search is carried out exactly equivalently between rows of `Φ_M[:, :k'] R`
/// and rows of `Φ̃_N Q R⁻ᵀ` in `k'` dimensions (same minimiser, the dropped
/// terms depend only on the query); if `QᵀQ` is numerically singular
/// (diagonal of `R` below `1e-6·max`) the direct `k_N`-dimensional search is
/// used.
///
/// # Performance
/// O(n_N·k_N² + n_M·k'²) to embed, O(n_N·n_M·k') to search.
pub fn nn_in_changed_basis(
    change: &BasisChange,
    c_tilde: faer::MatRef<'_, f64>,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
    search_columns: Option<usize>,
    par: Par,
) -> Result<PointMap, PointwiseError> {
    check_fmap_and_bases(c_tilde, basis_m, basis_n)?;
    let (k_n, k_m) = (c_tilde.nrows(), c_tilde.ncols());
    if change.e.nrows() != k_n || change.e.ncols() != k_n {
        return Err(PointwiseError::DimensionMismatch {
            what: "e vs C̃ rows (k_N)",
            expected: k_n,
            got: change.e.nrows(),
        });
    }
    let kp = search_columns.unwrap_or(k_m);
    if kp == 0 || kp > k_m {
        return Err(PointwiseError::DimensionMismatch {
            what: "search columns k' (≤ k_M)",
            expected: k_m,
            got: kp,
        });
    }
    let q = c_tilde.subcols(0, kp); // Q = C̃[:, :k'], k_N × k'
    let phi_tilde_n = mul(basis_n.truncated(k_n), change.e.as_ref(), par); // Φ̃_N, n_N × k_N
                                                                           // ‖a − Q b‖² = ‖Rᵀ b − R⁻¹ Qᵀ a‖² + (terms independent of b) with
                                                                           // QᵀQ = R Rᵀ: the same minimiser in k' instead of k_N dimensions.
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
            let targets = mul(basis_m.truncated(kp), l.as_ref(), par); // rows: (Lᵀ b_x)ᵀ
            let mut qa = mul(q.transpose(), phi_tilde_n.transpose(), par); // k' × n_N
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l.as_ref(),
                qa.as_mut(),
                par,
            );
            nearest_rows(targets.as_ref(), qa.transpose(), par)
        }
        None => {
            let targets = mul(basis_m.truncated(kp), q.transpose(), par);
            nearest_rows(targets.as_ref(), phi_tilde_n.as_ref(), par)
        }
    };
    Ok(PointMap {
        target,
        n_target: basis_m.n_vertices(),
    })
}
