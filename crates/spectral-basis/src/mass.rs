//! The mass matrix `A` as a borrowed operator: diagonal (fast path) or sparse SPD.

use faer::reborrow::ReborrowMut;
use faer::sparse::SparseColMatRef;
use faer::{MatMut, MatRef, Par};

/// A borrowed mass matrix `A` (`n × n`, symmetric positive definite).
#[derive(Clone, Copy, Debug)]
pub enum MassRef<'a> {
    /// Diagonal `A = diag(a)` (`n` entries), e.g. lumped or Voronoi mass.
    Diagonal(&'a [f64]),
    /// General sparse SPD `A` (both triangles stored), e.g. the Galerkin mass.
    Sparse(SparseColMatRef<'a, usize, f64>),
}

impl MassRef<'_> {
    /// Dimension `n`.
    pub fn n(&self) -> usize {
        match self {
            MassRef::Diagonal(d) => d.len(),
            MassRef::Sparse(a) => a.nrows(),
        }
    }

    /// `out = A x` for a block `x` (`n × m`). Cost O(n·m) diagonal, O(nnz·m) sparse.
    pub(crate) fn apply(&self, mut out: MatMut<'_, f64>, x: MatRef<'_, f64>, par: Par) {
        match self {
            MassRef::Diagonal(d) => {
                for j in 0..x.ncols() {
                    let xc = x.col(j);
                    let mut oc = out.rb_mut().col_mut(j);
                    for (i, di) in d.iter().enumerate() {
                        oc[i] = di * xc[i];
                    }
                }
            }
            MassRef::Sparse(a) => {
                faer::sparse::linalg::matmul::sparse_dense_matmul(
                    out,
                    faer::Accum::Replace,
                    *a,
                    x,
                    1.0,
                    par,
                );
            }
        }
    }

    /// Per-vertex weights used by the sign rule and stored in
    /// [`crate::LbBasis::mass`]: the diagonal for a diagonal `A`, the row sums
    /// (lumping) for a sparse `A`.
    pub fn lumped_weights(&self) -> Vec<f64> {
        match self {
            MassRef::Diagonal(d) => d.to_vec(),
            MassRef::Sparse(a) => {
                let mut w = vec![0.0; a.nrows()];
                for j in 0..a.ncols() {
                    let rows = a.symbolic().row_idx_of_col_raw(j);
                    let vals = a.val_of_col(j);
                    for (r, v) in rows.iter().zip(vals) {
                        w[*r] += v;
                    }
                }
                w
            }
        }
    }

    /// Total area `1ᵀ A 1`.
    pub fn total(&self) -> f64 {
        self.lumped_weights().iter().sum()
    }
}
