//! The area-corrected adjoint of Proposition 3.2.
//!
//! # Statement in our convention
//! Let `C_{X,Y}` (`k_Y × k_X`) be induced by a bijection `T : Y → X` and
//! `C_{Y,X}` by `T⁻¹`. Define the density
//! `κ = X^A_{Y,X}(1_Y) = C_{X,Y}ᵀ 1_Y`, a function on **X**
//! (pointwise `κ(x) = a_Y(T⁻¹x) / a_X(x)`, the local area ratio). Then
//!
//! `X^A_{X,Y}(κ · f) = C_{X,Y}(f)` for all `f` on X,
//!
//! where `X^A_{X,Y} = C_{Y,X}ᵀ` is the area adjoint of the inverse map. In
//! reduced bases multiplication by `κ` is the `k_X × k_X` matrix
//! `M_κ = Φ_Xᵀ A_X diag(κ) Φ_X`, and the identity reads
//! `C_{Y,X}ᵀ M_κ = C_{X,Y}` (exact in full bases, approximate when truncated).
//! (Paper: `M = Y`, `N = X`.)

use crate::{check, Adjoint, AdjointError, InnerProduct};
use faer::{Mat, MatRef};
use fmap_core::FunctionalMap;
use spectral_basis::LbBasis;

/// Spectral coefficients (`k_X`) of `κ = C_{X,Y}ᵀ 1_Y`, where `1_Y` is
/// projected onto the first `k_Y` basis functions of Y (`Φ_Yᵀ A_Y 1`).
///
/// # Errors
/// [`AdjointError::DimensionMismatch`] if `C.nrows() > basis_y.k()`, NaN in C.
///
/// # Performance
/// O(n_Y·k_Y + k_X·k_Y).
pub fn kappa_coefficients(
    c_xy: &FunctionalMap,
    basis_y: &LbBasis,
) -> Result<Vec<f64>, AdjointError> {
    let k_y = c_xy.k_to();
    if k_y > basis_y.k() {
        return Err(AdjointError::DimensionMismatch {
            what: "basis of Y (needs k_Y = C.nrows() functions)",
            expected: k_y,
            got: basis_y.k(),
        });
    }
    check::finite(c_xy.c.as_ref(), "C")?;
    let one = Mat::<f64>::from_fn(basis_y.n_vertices(), 1, |_, _| 1.0);
    let one_y = basis_y.project(one.as_ref(), k_y);
    let kap = c_xy.c.transpose() * &one_y;
    Ok((0..kap.nrows()).map(|i| kap[(i, 0)]).collect())
}

/// The per-vertex density `κ = Φ_X C_{X,Y}ᵀ Φ_Yᵀ A_Y 1` on X (`n_X` values):
/// the reduced-basis estimate of the local area ratio `a_Y(T⁻¹x)/a_X(x)`.
///
/// # Errors
/// As [`kappa_coefficients`], plus `C.ncols() > basis_x.k()`.
///
/// # Performance
/// O(n·k).
pub fn kappa(
    c_xy: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
) -> Result<Vec<f64>, AdjointError> {
    let k_x = c_xy.k_from();
    if k_x > basis_x.k() {
        return Err(AdjointError::DimensionMismatch {
            what: "basis of X (needs k_X = C.ncols() functions)",
            expected: k_x,
            got: basis_x.k(),
        });
    }
    let coef = kappa_coefficients(c_xy, basis_y)?;
    let c = Mat::<f64>::from_fn(k_x, 1, |i, _| coef[i]);
    let f = basis_x.reconstruct(c.as_ref());
    Ok((0..f.nrows()).map(|i| f[(i, 0)]).collect())
}

/// The area-corrected adjoint `X^A_{X,Y} ∘ M_κ = C_{Y,X}ᵀ M_κ`
/// (`k_Y × k_X`), which reproduces `C_{X,Y}` (Proposition 3.2).
///
/// `c_yx` is the inverse-direction map `C_{Y,X}` (`k_X × k_Y`), `m_kappa` is
/// `M_κ` (`k_X × k_X`) from [`crate::multiplication_operator`] with [`kappa`].
///
/// # Errors
/// `m_kappa` not `k_X × k_X`, NaN.
///
/// # Performance
/// O(k_X²·k_Y).
pub fn area_corrected_adjoint(
    c_yx: &FunctionalMap,
    m_kappa: MatRef<'_, f64>,
) -> Result<Adjoint, AdjointError> {
    check::dim(
        "M_kappa rows (k_X = C_{Y,X}.nrows())",
        c_yx.k_to(),
        m_kappa.nrows(),
    )?;
    check::dim("M_kappa cols", c_yx.k_to(), m_kappa.ncols())?;
    check::finite(c_yx.c.as_ref(), "C_{Y,X}")?;
    check::finite(m_kappa, "M_kappa")?;
    Ok(Adjoint {
        matrix: c_yx.c.transpose() * m_kappa,
        inner_product: InnerProduct::Area,
    })
}
