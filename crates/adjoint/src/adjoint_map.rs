//! The adjoint `X` of a functional map with respect to two inner products
//! (paper Theorem 3.1, eqs. 6–10).
//!
//! # Identity (our direction convention)
//! For `C = C_{X,Y} : L²(X) → L²(Y)` (`k_Y × k_X`, induced by `T : Y → X`)
//! and Gram matrices `H_X` (`k_X × k_X`), `H_Y` (`k_Y × k_Y`), the adjoint
//! `X = X_{Y,X} : L²(Y) → L²(X)` (`k_X × k_Y`, same direction as `T`) is the
//! unique matrix with
//!
//! `⟨X g, f⟩_{H_X} = ⟨g, C f⟩_{H_Y}` for all `f` (on X), `g` (on Y),
//! i.e. `Xᵀ H_X = H_Y C`, i.e. **`X = H_X⁻¹ Cᵀ H_Y`**.
//!
//! (The paper's eq. 7 writes `C : L²(N) → L²(M)`, `X = H_N⁻¹ Cᵀ H_M`; our `X`
//! plays `N`, our `Y` plays `M`.) In the Laplace–Beltrami bases
//! (`Φᵀ A Φ = I`, `W Φ = A Φ Δ`) this is eq. 10: `X^A = Cᵀ`,
//! `X^C = Δ_X⁺ Cᵀ Δ_Y`.

use crate::pseudo_inverse::{diag_pseudo_inverse, psd_pseudo_inverse};
use crate::{check, AdjointError, InnerProduct};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use fmap_core::FunctionalMap;

/// An adjoint operator `X_{Y,X} : L²(Y) → L²(X)` (`k_X × k_Y` matrix) of a
/// functional map `C_{X,Y}`, with the inner product it was taken in.
///
/// Direction: it maps functions the **same way as the pointwise map**
/// `T : Y → X` that induces `C_{X,Y}`, i.e. opposite to `C_{X,Y}`; it is an
/// approximation of the inverse map `C_{Y,X}` (exact iff `T` is
/// area-preserving / conformal, paper §3.3).
#[derive(Clone, Debug)]
pub struct Adjoint {
    /// The `k_X × k_Y` matrix of the operator (the paper's `X`; columns:
    /// basis of Y, rows: basis of X).
    pub matrix: Mat<f64>,
    /// The inner product `X` is adjoint with respect to.
    pub inner_product: InnerProduct,
}

impl Adjoint {
    /// `k_Y`: dimension of the space `X` reads from (columns).
    pub fn k_from(&self) -> usize {
        self.matrix.ncols()
    }

    /// `k_X`: dimension of the space `X` writes to (rows).
    pub fn k_to(&self) -> usize {
        self.matrix.nrows()
    }

    /// Applies `X` to coefficient vectors on Y (`k_Y × m` in, `k_X × m` out).
    ///
    /// # Panics
    /// If `g.nrows() != self.k_from()` (caller bug).
    pub fn apply(&self, g: MatRef<'_, f64>) -> Mat<f64> {
        assert_eq!(g.nrows(), self.k_from(), "coefficient size mismatch");
        &self.matrix * g
    }

    /// The adjoint viewed as a functional map `L²(Y) → L²(X)`
    /// (a `k_X × k_Y` [`FunctionalMap`], i.e. `C_{Y,X}`-shaped).
    pub fn to_functional_map(&self) -> FunctionalMap {
        FunctionalMap::new(self.matrix.clone())
    }
}

fn check_c_h(
    c: MatRef<'_, f64>,
    h_x: MatRef<'_, f64>,
    h_y: MatRef<'_, f64>,
) -> Result<(), AdjointError> {
    check::dim("H_X rows (k_X = C.ncols())", c.ncols(), h_x.nrows())?;
    check::dim("H_X cols", c.ncols(), h_x.ncols())?;
    check::dim("H_Y rows (k_Y = C.nrows())", c.nrows(), h_y.nrows())?;
    check::dim("H_Y cols", c.nrows(), h_y.ncols())?;
    check::finite(c, "C")?;
    check::finite(h_x, "H_X")?;
    check::finite(h_y, "H_Y")
}

/// Adjoint for SPD inner products (eq. 7 / 8): `X = H_X⁻¹ Cᵀ H_Y`
/// (`k_X × k_Y`) of `C = C_{X,Y}` (`k_Y × k_X`), by Cholesky of `H_X`.
///
/// `kind` is recorded in the result (use [`InnerProduct::Area`] for
/// `H = Bᵀ A B`, [`InnerProduct::Custom`] otherwise).
///
/// # Errors
/// Size mismatches, NaN, or `H_X` not SPD ([`AdjointError::NotPositiveDefinite`];
/// use [`adjoint_psd`] for PSD inner products such as the conformal one).
///
/// # Performance
/// O(k_X³ + k_X²·k_Y + k_X·k_Y²).
pub fn adjoint_spd(
    c: MatRef<'_, f64>,
    h_x: MatRef<'_, f64>,
    h_y: MatRef<'_, f64>,
    kind: InnerProduct,
) -> Result<Adjoint, AdjointError> {
    check_c_h(c, h_x, h_y)?;
    let llt = h_x
        .llt(Side::Lower)
        .map_err(|_| AdjointError::NotPositiveDefinite { what: "H_X" })?;
    let rhs = c.transpose() * h_y;
    let x = llt.solve(&rhs);
    Ok(Adjoint {
        matrix: x,
        inner_product: kind,
    })
}

/// Adjoint for PSD inner products (eq. 9): `X = H_X⁺ Cᵀ H_Y` with the
/// pseudo-inverse of [`psd_pseudo_inverse`] (threshold `rel_tol`, usually
/// [`crate::PINV_REL_TOL`]).
///
/// The defining identity `⟨X g, f⟩_{H_X} = ⟨g, C f⟩_{H_Y}` then holds for all
/// `f, g` exactly when `C` maps `ker H_X` into `ker H_Y` (for the conformal
/// inner product: constants to constants, true for every pull-back of a
/// pointwise map when the constants lie in the span of the bases); otherwise
/// it holds modulo constants (on `H¹₀`).
///
/// # Errors
/// Size mismatches, NaN, EVD failure.
///
/// # Performance
/// O(k_X³ + k_X²·k_Y + k_X·k_Y²).
pub fn adjoint_psd(
    c: MatRef<'_, f64>,
    h_x: MatRef<'_, f64>,
    h_y: MatRef<'_, f64>,
    kind: InnerProduct,
    rel_tol: f64,
) -> Result<Adjoint, AdjointError> {
    check_c_h(c, h_x, h_y)?;
    let hp = psd_pseudo_inverse(h_x, rel_tol)?;
    let x = &hp * (c.transpose() * h_y);
    Ok(Adjoint {
        matrix: x,
        inner_product: kind,
    })
}

/// Area adjoint in Laplace–Beltrami (or any `A`-orthonormal) bases,
/// eq. 10: `X^A = Cᵀ` (`k_X × k_Y`) for `C = C_{X,Y}` (`k_Y × k_X`).
///
/// # Errors
/// [`AdjointError::NonFinite`] for NaN entries.
///
/// # Performance
/// O(k_X·k_Y) (a transpose copy).
pub fn area_adjoint_lb(c: &FunctionalMap) -> Result<Adjoint, AdjointError> {
    check::finite(c.c.as_ref(), "C")?;
    Ok(Adjoint {
        matrix: c.c.transpose().to_owned(),
        inner_product: InnerProduct::Area,
    })
}

/// Conformal adjoint in Laplace–Beltrami bases, eq. 10:
/// `X^C = Δ_X⁺ Cᵀ Δ_Y` (`k_X × k_Y`) for `C = C_{X,Y}` (`k_Y × k_X`),
/// `lambda_x` = the `k_X` eigenvalues of X, `lambda_y` = the `k_Y` of Y.
///
/// `Δ_X⁺` zeroes eigenvalues `|λ| ≤ rel_tol · max|λ_X|` (the constant mode;
/// pass [`crate::PINV_REL_TOL`]). So row 0 of `X^C` (the constant on X) is 0:
/// the conformal adjoint lives on `H¹₀`, functions modulo constants.
///
/// # Errors
/// Size mismatch of the eigenvalue lists, NaN.
///
/// # Performance
/// O(k_X·k_Y).
pub fn conformal_adjoint_lb(
    c: &FunctionalMap,
    lambda_x: &[f64],
    lambda_y: &[f64],
    rel_tol: f64,
) -> Result<Adjoint, AdjointError> {
    check::dim("lambda_x (k_X = C.ncols())", c.k_from(), lambda_x.len())?;
    check::dim("lambda_y (k_Y = C.nrows())", c.k_to(), lambda_y.len())?;
    check::finite(c.c.as_ref(), "C")?;
    check::finite_slice(lambda_x, "lambda_x")?;
    check::finite_slice(lambda_y, "lambda_y")?;
    let inv_x = diag_pseudo_inverse(lambda_x, rel_tol);
    let x = Mat::from_fn(c.k_from(), c.k_to(), |i, j| {
        inv_x[i] * c.c[(j, i)] * lambda_y[j]
    });
    Ok(Adjoint {
        matrix: x,
        inner_product: InnerProduct::Conformal,
    })
}
