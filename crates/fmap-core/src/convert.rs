//! Conversions between pointwise maps and functional maps.
//!
//! Direction grammar: `pointwise_to_fmap` turns `T : Y → X`
//! (`target[y] = x`) into `C_{X,Y} : L²(X) → L²(Y)` (`k_Y × k_X`);
//! `fmap_to_pointwise` goes back from `C_{X,Y}` to `T : Y → X`.

use crate::error::{check_finite_mat, FmapError};
use crate::nn_search::{NnBackend, NnIndex};
use crate::types::{FunctionalMap, PointMap};
use faer::linalg::solvers::SolveLstsq;
use faer::{Mat, MatRef, Par};
use spectral_basis::LbBasis;

/// Area-weighted pull-back `C_{X,Y} = Φ_Yᵀ A_Y Π Φ_X` of `T : Y → X`.
///
/// `Π` is the `n_Y × n_X` matrix with `Π[y, T(y)] = 1`; `Φ_X`, `Φ_Y` are the
/// first `k_x`, `k_y` basis columns. Output `k_y × k_x`. This is the `L²`
/// projection of the pulled-back basis functions (pyFM's `spatial_to_spectral`
/// with the mass matrix), exact for functions in the span when `T` is a
/// bijection between identical meshes.
///
/// # Panics
/// If `k_x > basis_x.k()` or `k_y > basis_y.k()`.
///
/// # Errors
/// [`FmapError::SizeMismatch`] if `t` does not start on Y (`n_source ≠ n_Y`)
/// or land on X (`n_target ≠ n_X`).
///
/// # Performance
/// `O(n_Y·k_y·k_x)` (one GEMM), memory `n_Y × k_x`.
pub fn pointwise_to_fmap(
    t: &PointMap,
    basis_x: &LbBasis,
    k_x: usize,
    basis_y: &LbBasis,
    k_y: usize,
    par: Par,
) -> Result<FunctionalMap, FmapError> {
    check_map(t, basis_x.n_vertices(), basis_y.n_vertices())?;
    let phi_x = basis_x.truncated(k_x);
    let phi_y = basis_y.truncated(k_y);
    let n_y = t.n_source();
    let pulled = Mat::<f64>::from_fn(n_y, k_x, |y, j| {
        basis_y.mass[y] * phi_x[(t.target[y] as usize, j)]
    });
    let mut c = Mat::<f64>::zeros(k_y, k_x);
    faer::linalg::matmul::matmul(
        c.as_mut(),
        faer::Accum::Replace,
        phi_y.transpose(),
        pulled.as_ref(),
        1.0,
        par,
    );
    Ok(FunctionalMap::new(c))
}

/// Least-squares pull-back `C_{X,Y} = Φ_Y[S,:]⁺ Φ_X[T(S),:]` from a map
/// known only on a subset `S` of the vertices of Y.
///
/// `samples_y[i]` is a vertex `s` of Y and `targets_x[i] = T(s)` a vertex
/// of X. Solves `min_C ‖Φ_Y[S, :k_y] C − Φ_X[T(S), :k_x]‖_F` by Householder
/// QR (the `|S| × k_y` matrix must have full column rank). Output `k_y × k_x`.
/// This is what ZoomOut with subsampling uses.
///
/// # Panics
/// If `k_x > basis_x.k()` or `k_y > basis_y.k()`.
///
/// # Errors
/// Mismatched slice lengths, out-of-range vertices, or
/// [`FmapError::TooFewSamples`] if `|S| < k_y`.
///
/// # Performance
/// `O(|S|·k_y²  + |S|·k_y·k_x)`.
pub fn pointwise_to_fmap_lstsq(
    samples_y: &[u32],
    targets_x: &[u32],
    basis_x: &LbBasis,
    k_x: usize,
    basis_y: &LbBasis,
    k_y: usize,
) -> Result<FunctionalMap, FmapError> {
    if samples_y.len() != targets_x.len() {
        return Err(FmapError::SizeMismatch {
            what: "samples_y vs targets_x",
            expected: samples_y.len(),
            got: targets_x.len(),
        });
    }
    check_indices("samples_y", samples_y, basis_y.n_vertices())?;
    check_indices("targets_x", targets_x, basis_x.n_vertices())?;
    let phi_x = basis_x.truncated(k_x);
    let phi_y = basis_y.truncated(k_y);
    let a = gather_rows(phi_y, samples_y);
    let b = gather_rows(phi_x, targets_x);
    lstsq(a.as_ref(), b.as_ref()).map(FunctionalMap::new)
}

/// `min_C ‖A C − B‖_F` for tall `A` (`s × k`), `B` (`s × m`); returns `k × m`.
pub(crate) fn lstsq(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Mat<f64>, FmapError> {
    if a.nrows() < a.ncols() {
        return Err(FmapError::TooFewSamples {
            needed: a.ncols(),
            got: a.nrows(),
        });
    }
    let qr = a.qr();
    let c = qr.solve_lstsq(b);
    check_finite_mat(
        "least-squares solution (rank-deficient samples?)",
        c.as_ref(),
    )?;
    Ok(c)
}

/// Rows `rows` of `m`, as a new `rows.len() × m.ncols()` matrix.
pub(crate) fn gather_rows(m: MatRef<'_, f64>, rows: &[u32]) -> Mat<f64> {
    Mat::from_fn(rows.len(), m.ncols(), |i, j| m[(rows[i] as usize, j)])
}

/// How [`fmap_to_pointwise`] compares the two spectral embeddings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Recovery {
    /// \[OBCS*12\]: for each row of `Φ_Y` (`n_Y × k_Y`) find the nearest row of
    /// `Φ_X Cᵀ` (`n_X × k_Y`). Compares heat kernels of vanishing time:
    /// `C` applied to the delta at `x` against the delta at `y`.
    #[default]
    Spectral,
    /// The paper's Section 7 "Dirac" variant: rows of `A_Y Φ_Y` against rows
    /// of `A_X Φ_X Cᵀ`. (The paper prints `A_M Φ_M C`, which only typechecks
    /// with `Cᵀ`.) Row `x` of `A_X Φ_X Cᵀ` is the coefficient vector of the
    /// image under `C` of the lumped hat (indicator) function of `x`; row `y`
    /// of `A_Y Φ_Y` is that of the hat function at `y`.
    Dirac,
    /// The adjoint embedding: for each row of `Φ_Y C` (`n_Y × k_X`) find the
    /// nearest row of `Φ_X` (`n_X × k_X`). Row `y` of `Φ_Y C` is the
    /// coefficient vector on X of the delta at `y` carried by the area
    /// adjoint `Cᵀ` of `C` (in LB bases, eq. 6–10 of the paper), compared
    /// with the delta at `x` — pyFM's `FM_to_p2p(..., use_adj=True)`. It
    /// equals [`Recovery::Spectral`] when `C` is orthogonal (area
    /// preserving) and differs from it otherwise: it compares in X's
    /// coefficient space, so `C`'s failure to be orthogonal on a
    /// non-isometric pair does not stretch the target's embedding.
    Adjoint,
}

/// Recovers `T : Y → X` (`target[y] = x`) from `C_{X,Y}` (`k_Y × k_X`) by
/// nearest neighbours in the spectral embedding (see [`Recovery`]).
///
/// # Panics
/// If `c` is larger than the bases (`k_Y > basis_y.k()` or
/// `k_X > basis_x.k()`).
///
/// # Errors
/// [`FmapError::NonFinite`] if `c` has NaN/inf.
///
/// # Performance
/// `O(n_X·k_X·k_Y)` for `Φ_X Cᵀ`, then the [`NnIndex`] search (k-d tree for
/// `k_Y ≤` [`crate::nn_search::KD_TREE_MAX_DIM`], blocked GEMM above:
/// `O(n_X·n_Y·k_Y)`).
pub fn fmap_to_pointwise(
    c: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    recovery: Recovery,
    par: Par,
) -> Result<PointMap, FmapError> {
    check_finite_mat("functional map", c.c.as_ref())?;
    let (k_y, k_x) = (c.k_to(), c.k_from());
    let phi_x = basis_x.truncated(k_x);
    let phi_y = basis_y.truncated(k_y);
    let masses = (recovery == Recovery::Dirac).then_some((&basis_x.mass[..], &basis_y.mass[..]));
    let target = recover_rows(phi_x, phi_y, c.c.as_ref(), recovery, masses, par);
    Ok(PointMap {
        target,
        n_target: basis_x.n_vertices(),
    })
}

/// [`fmap_to_pointwise`] on explicit row sets (`phi_x`: `m_X × k_X`,
/// `phi_y`: `m_Y × k_Y`, `c`: `k_Y × k_X`) with the comparison of
/// `recovery`; `masses` (`w_x`, `w_y`, one per row) are used by
/// [`Recovery::Dirac`] only (`None`: unweighted). Returns indices into the
/// rows of `phi_x`. Cost: one `O(m·k_X·k_Y)` product and the
/// nearest-neighbour search.
pub(crate) fn recover_rows(
    phi_x: MatRef<'_, f64>,
    phi_y: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    recovery: Recovery,
    masses: Option<(&[f64], &[f64])>,
    par: Par,
) -> Vec<u32> {
    match recovery {
        Recovery::Spectral => nn_rows(phi_x, phi_y, c, None, None, par),
        Recovery::Dirac => nn_rows(
            phi_x,
            phi_y,
            c,
            masses.map(|m| m.0),
            masses.map(|m| m.1),
            par,
        ),
        Recovery::Adjoint => {
            let queries = phi_y * c;
            NnIndex::new(phi_x, NnBackend::Auto).nearest(queries.as_ref(), par)
        }
    }
}

/// Core of the spectral recovery on explicit row sets: for each row of
/// `phi_y` (`m_Y × k_Y`, optionally scaled by `w_y`) the nearest row of
/// `phi_x Cᵀ` (`m_X × k_Y`, optionally scaled by `w_x`). Returns indices into
/// the rows of `phi_x`.
pub(crate) fn nn_rows(
    phi_x: MatRef<'_, f64>,
    phi_y: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    w_x: Option<&[f64]>,
    w_y: Option<&[f64]>,
    par: Par,
) -> Vec<u32> {
    let mut emb_x = phi_x * c.transpose();
    if let Some(w) = w_x {
        for j in 0..emb_x.ncols() {
            for i in 0..emb_x.nrows() {
                emb_x[(i, j)] *= w[i];
            }
        }
    }
    let index = NnIndex::new(emb_x.as_ref(), NnBackend::Auto);
    match w_y {
        None => index.nearest(phi_y, par),
        Some(w) => {
            let q = Mat::from_fn(phi_y.nrows(), phi_y.ncols(), |i, j| w[i] * phi_y[(i, j)]);
            index.nearest(q.as_ref(), par)
        }
    }
}

pub(crate) fn check_map(t: &PointMap, n_x: usize, n_y: usize) -> Result<(), FmapError> {
    if t.n_source() != n_y {
        return Err(FmapError::SizeMismatch {
            what: "point map source (n_Y)",
            expected: n_y,
            got: t.n_source(),
        });
    }
    if t.n_target != n_x {
        return Err(FmapError::SizeMismatch {
            what: "point map target (n_X)",
            expected: n_x,
            got: t.n_target,
        });
    }
    check_indices("point map", &t.target, n_x)
}

pub(crate) fn check_indices(
    what: &'static str,
    idx: &[u32],
    bound: usize,
) -> Result<(), FmapError> {
    match idx.iter().find(|&&i| i as usize >= bound) {
        Some(&i) => Err(FmapError::IndexOutOfRange {
            what,
            index: i as usize,
            bound,
        }),
        None => Ok(()),
    }
}
