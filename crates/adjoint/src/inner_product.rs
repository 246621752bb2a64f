//! Inner-product (Gram) matrices `H = Bᵀ A B` and `H = Bᵀ W B` of a basis.

use crate::{check, AdjointError};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::SparseColMat;
use faer::{Accum, Mat, MatRef, Par};
use serde::Serialize;

/// Which inner product an adjoint is taken with (paper Definition 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum InnerProduct {
    /// Area-based `h^A(f, g) = ∫ f g dV`; matrix `A` (lumped mass), Gram `Bᵀ A B`.
    Area,
    /// Conformal `h^C(f, g) = ∫ ∇f·∇g dV` on `H¹₀` (modulo constants);
    /// matrix `W` (cotangent), Gram `Bᵀ W B`, PSD with the constants as kernel.
    Conformal,
    /// Caller-supplied SPD (or PSD) Gram matrices.
    Custom,
}

/// Area Gram matrix `H^A = Bᵀ A B` (`k × k`) of a basis `B` (`n × k`, any
/// basis, not necessarily orthonormal) with lumped mass diagonal `a` (`n`).
///
/// # Errors
/// [`AdjointError::DimensionMismatch`] if `a.len() != B.nrows()`,
/// [`AdjointError::NonFinite`] for NaN input.
///
/// # Performance
/// O(n·k²).
pub fn area_gram(b: MatRef<'_, f64>, a: &[f64]) -> Result<Mat<f64>, AdjointError> {
    check::dim("mass A", b.nrows(), a.len())?;
    check::finite(b, "B")?;
    check::finite_slice(a, "mass A")?;
    let ab = Mat::<f64>::from_fn(b.nrows(), b.ncols(), |i, j| a[i] * b[(i, j)]);
    Ok(b.transpose() * &ab)
}

/// Conformal Gram matrix `H^C = Bᵀ W B` (`k × k`, PSD) of a basis `B`
/// (`n × k`) with the cotangent matrix `W` (`n × n`, PSD, `W·1 = 0`).
///
/// # Errors
/// [`AdjointError::DimensionMismatch`] if `W` is not `n × n`,
/// [`AdjointError::NonFinite`] for NaN input.
///
/// # Performance
/// O(nnz(W)·k + n·k²).
pub fn conformal_gram(
    b: MatRef<'_, f64>,
    w: &SparseColMat<usize, f64>,
) -> Result<Mat<f64>, AdjointError> {
    check::dim("W rows", b.nrows(), w.nrows())?;
    check::dim("W cols", b.nrows(), w.ncols())?;
    check::finite(b, "B")?;
    check::finite_slice(w.val(), "W")?;
    let mut wb = Mat::<f64>::zeros(b.nrows(), b.ncols());
    sparse_dense_matmul(wb.as_mut(), Accum::Replace, w.as_ref(), b, 1.0, Par::Seq);
    let h = b.transpose() * &wb;
    // symmetrise against round-off
    let k = h.nrows();
    Ok(Mat::from_fn(k, k, |i, j| 0.5 * (h[(i, j)] + h[(j, i)])))
}
