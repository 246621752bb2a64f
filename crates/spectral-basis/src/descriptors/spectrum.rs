//! Shared spectral helpers: zero-eigenvalue detection and small GEMMs.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Relative threshold below which an eigenvalue counts as zero:
/// `|λ_j| ≤ ZERO_EIGENVALUE_RTOL · max_i |λ_i|`.
///
/// Eigenvalues scale like `1 / area`, so the threshold is relative to the
/// largest one in the basis; `1e-8` separates the `O(ε)` values of the
/// constant eigenfunctions (about `1e-14 · λ_max` from a converged solver)
/// from the first genuine eigenvalue of any mesh with fewer than `10⁸`
/// vertices.
pub const ZERO_EIGENVALUE_RTOL: f64 = 1e-8;

/// Indices `j` of the non-zero eigenvalues (see [`ZERO_EIGENVALUE_RTOL`]), in
/// input order.
pub(crate) fn nonzero_indices(eigenvalues: &[f64]) -> Vec<usize> {
    let max_abs = eigenvalues.iter().fold(0.0f64, |m, l| m.max(l.abs()));
    eigenvalues
        .iter()
        .enumerate()
        .filter(|(_, l)| l.abs() > ZERO_EIGENVALUE_RTOL * max_abs)
        .map(|(j, _)| j)
        .collect()
}

/// Smallest and largest `|λ_j|` over the non-zero eigenvalues, or `None` when
/// there is none.
pub(crate) fn nonzero_range(eigenvalues: &[f64]) -> Option<(f64, f64)> {
    let idx = nonzero_indices(eigenvalues);
    let mut it = idx.iter().map(|&j| eigenvalues[j].abs());
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), l| (lo.min(l), hi.max(l))))
}

/// `out = lhs · rhs` (sequential), `lhs: m × k`, `rhs: k × p`.
pub(crate) fn gemm(lhs: MatRef<'_, f64>, rhs: MatRef<'_, f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(lhs.nrows(), rhs.ncols());
    matmul(out.as_mut(), Accum::Replace, lhs, rhs, 1.0, Par::Seq);
    out
}

/// `Σ_x φ_j(x)²`-style helper: the `n × |cols|` matrix of squared entries of
/// the selected columns of `vectors`.
pub(crate) fn squared_columns(vectors: MatRef<'_, f64>, cols: &[usize]) -> Mat<f64> {
    Mat::<f64>::from_fn(vectors.nrows(), cols.len(), |i, c| {
        let v = vectors[(i, cols[c])];
        v * v
    })
}

/// Rows `cols` of `vectors` at row `landmark` scaled into a `|cols| × m`
/// right-hand side: `out[c, e] = φ_{cols[c]}(landmark) · coefs[e][c]`.
pub(crate) fn landmark_weighted(
    vectors: MatRef<'_, f64>,
    landmark: usize,
    cols: &[usize],
    coefs: &Mat<f64>,
) -> Mat<f64> {
    Mat::<f64>::from_fn(cols.len(), coefs.nrows(), |c, e| {
        vectors[(landmark, cols[c])] * coefs[(e, c)]
    })
}

/// Selected columns of `vectors` as an owned `n × |cols|` matrix.
pub(crate) fn select_columns(vectors: MatRef<'_, f64>, cols: &[usize]) -> Mat<f64> {
    Mat::<f64>::from_fn(vectors.nrows(), cols.len(), |i, c| vectors[(i, cols[c])])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_detection_is_relative_to_spectrum() {
        let l = [-1e-15, 1e-12, 0.5, 2.0];
        assert_eq!(nonzero_indices(&l), vec![2, 3]);
        let scaled: Vec<f64> = l.iter().map(|x| x * 1e6).collect();
        assert_eq!(nonzero_indices(&scaled), vec![2, 3]);
        assert_eq!(nonzero_range(&l), Some((0.5, 2.0)));
        assert_eq!(nonzero_range(&[0.0, 0.0]), None);
    }
}
