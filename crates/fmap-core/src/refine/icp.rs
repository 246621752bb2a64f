//! Spectral ICP \[OBCS*12\].

use crate::convert::{fmap_to_pointwise, pointwise_to_fmap, Recovery};
use crate::error::FmapError;
use crate::types::{FunctionalMap, PointMap};
use faer::{Mat, MatRef, Par};
use spectral_basis::LbBasis;

/// Options of [`icp_refine`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct IcpOptions {
    /// Maximum number of NN ↔ Procrustes rounds. Default 10.
    pub max_iter: usize,
    /// Stop when the pointwise map no longer changes. Default true.
    pub stop_when_stable: bool,
    /// Kabsch determinant fix (square maps only): if `det(U Vᵀ) < 0`, flip
    /// the singular direction of the smallest singular value so that `C` is
    /// a rotation (`det = +1`). Default false (keep the determinant sign of
    /// the pull-back, which can legitimately be −1 for flips).
    pub force_rotation: bool,
    /// Parallelism of the NN searches and products. Default `Par::Seq`.
    pub par: Par,
}

impl Default for IcpOptions {
    fn default() -> Self {
        Self {
            max_iter: 10,
            stop_when_stable: true,
            force_rotation: false,
            par: Par::Seq,
        }
    }
}

/// Output of [`icp_refine`].
#[derive(Clone, Debug)]
pub struct IcpResult {
    /// Refined orthogonal `C_{X,Y}` (`k_Y × k_X`; `C Cᵀ = I` if
    /// `k_Y ≤ k_X`, else `Cᵀ C = I`).
    pub map: FunctionalMap,
    /// The pointwise map `T : Y → X` recovered from the final `C`.
    pub point_map: PointMap,
    /// Rounds performed.
    pub iterations: usize,
}

/// Nearest (semi-)orthogonal matrix in Frobenius norm: `U I Vᵀ` for
/// `M = U Σ Vᵀ` (`k_Y × k_X` in and out). With `force_rotation` and a
/// square `M`, the last column of `U` is negated if `det(U Vᵀ) < 0`.
///
/// # Errors
/// [`FmapError::Decomposition`] if the SVD fails.
pub fn nearest_orthogonal(m: MatRef<'_, f64>, force_rotation: bool) -> Result<Mat<f64>, FmapError> {
    let svd = m.svd().map_err(|_| FmapError::Decomposition {
        what: "SVD (Procrustes)",
    })?;
    let (u, v) = (svd.U(), svd.V());
    let r = m.nrows().min(m.ncols());
    let mut uu = u.subcols(0, r).to_owned();
    let vv = v.subcols(0, r);
    if force_rotation && m.nrows() == m.ncols() && r > 0 {
        let det = (&uu * vv.transpose()).determinant();
        if det < 0.0 {
            // Singular values are sorted decreasingly: the last is smallest.
            let last = r - 1;
            for i in 0..uu.nrows() {
                uu[(i, last)] = -uu[(i, last)];
            }
        }
    }
    Ok(uu * vv.transpose())
}

/// Spectral ICP: alternate `T ← NN(Φ_Y, Φ_X Cᵀ)` and
/// `C ← nearest orthogonal(Φ_Yᵀ A_Y Π_T Φ_X)` — the area-weighted form of
/// the Procrustes problem `min_{C orthogonal} ‖A_Y^{1/2}(Π_T Φ_X Cᵀ − Φ_Y)‖`.
/// Shapes are those of `c0` (`k_Y × k_X`).
///
/// # Panics
/// If `c0` is larger than the bases.
///
/// # Errors
/// Non-finite `c0`, SVD failure.
///
/// # Performance
/// Per round one NN search (see [`crate::nn_search`]) and an `O(n_Y k_X k_Y)`
/// product plus a `k × k` SVD.
pub fn icp_refine(
    c0: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &IcpOptions,
) -> Result<IcpResult, FmapError> {
    let t0 = fmap_to_pointwise(c0, basis_x, basis_y, Recovery::Spectral, opts.par)?;
    icp_refine_from(c0, t0, basis_x, basis_y, opts)
}

/// [`icp_refine`] given the pointwise map `t0 : Y → X` it starts from; with
/// `t0 = fmap_to_pointwise(c0, basis_x, basis_y, Recovery::Spectral, ·)`
/// the result is identical, without that first search again (for callers
/// that already recovered `t0`, e.g. to score the unrefined map). `c0` is
/// returned when `max_iter == 0`.
///
/// # Errors
/// As [`icp_refine`], and [`FmapError::SizeMismatch`] /
/// [`FmapError::IndexOutOfRange`] when `t0` does not map Y into X.
///
/// # Performance
/// As [`icp_refine`], one nearest-neighbour search fewer.
pub fn icp_refine_from(
    c0: &FunctionalMap,
    t0: PointMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &IcpOptions,
) -> Result<IcpResult, FmapError> {
    crate::error::check_finite_mat("functional map", c0.c.as_ref())?;
    crate::convert::check_map(&t0, basis_x.n_vertices(), basis_y.n_vertices())?;
    let (k_y, k_x) = (c0.k_to(), c0.k_from());
    let mut c = c0.clone();
    let mut t = t0;
    let mut iterations = 0;
    for _ in 0..opts.max_iter {
        iterations += 1;
        let pulled = pointwise_to_fmap(&t, basis_x, k_x, basis_y, k_y, opts.par)?;
        c = FunctionalMap::new(nearest_orthogonal(pulled.c.as_ref(), opts.force_rotation)?);
        let t_new = fmap_to_pointwise(&c, basis_x, basis_y, Recovery::Spectral, opts.par)?;
        let stable = t_new == t;
        t = t_new;
        if stable && opts.stop_when_stable {
            break;
        }
    }
    Ok(IcpResult {
        map: c,
        point_map: t,
        iterations,
    })
}
