//! `Y = Wᵀ X` (`= W X` for the symmetric `W` of this crate) for a sparse
//! CSC `W` and a column-major dense `X`, through row-major blocks of
//! `B ∈ {8, 4, 2, 1}` columns: every nonzero `w_ij` costs one `B`-wide
//! multiply-add on one contiguous row instead of `B` scalar updates on `B`
//! columns. Column `j` of `W` is row `j` of `Wᵀ`, so each output row is a
//! gather (dot-product form, accumulated in registers) rather than a
//! scatter of read-modify-writes into random rows (FAUST tr_reg_000, a
//! 28-column block of the polish: 1.0 → 0.6 ms).
//!
//! Why not faer's `sparse_dense_matmul`: it runs one column of `X` at a
//! time, re-reading `W`'s indices for each; for the `k`-column products of
//! the polishing step and the residual check this kernel was measured
//! ≈ 4× faster (SCAPE mesh000, 12.5k vertices, k = 60: 5.6 → 1.4 ms, see
//! `docs/BENCHMARKS.md`). Same SIMD dispatch and the same determinism
//! rule as [`crate::row_solve`]: fixed operation order, no FMA contraction.

use faer::reborrow::ReborrowMut;
use faer::sparse::SparseColMatRef;
use faer::{MatMut, MatRef};

/// `y ← Wᵀ x` (`W` `nr × nc` CSC with any pattern, `x` `nr × m`, `y`
/// `nc × m`, both column-major; for symmetric `W` this is `W x`). Cost O(nnz(W)·m) flops, streaming `W`
/// once per 8 columns; temporary row-major buffers of at most
/// `(nr + nc)·15` doubles, allocated once per call.
///
/// # Panics
/// If the shapes do not match (an internal caller error).
pub(crate) fn csc_tmul_dense(
    w: SparseColMatRef<'_, usize, f64>,
    x: MatRef<'_, f64>,
    mut y: MatMut<'_, f64>,
) {
    assert!(
        w.nrows() == x.nrows() && w.ncols() == y.nrows() && x.ncols() == y.ncols(),
        "csc_tmul_dense: shapes"
    );
    let arch = pulp::Arch::new();
    let m = x.ncols();
    // Row-major buffers, allocated once per call and shared by all blocks
    // of a width (a fresh n × 8 buffer per block costs page faults).
    let mut bufs = Buffers::default();
    let mut c0 = 0;
    while c0 < m {
        let b = crate::row_solve::block_width(m - c0);
        let (xs, ys) = (x.subcols(c0, b), y.rb_mut().subcols_mut(c0, b));
        match b {
            8 => block::<8>(arch, w, xs, ys, &mut bufs.b8),
            4 => block::<4>(arch, w, xs, ys, &mut bufs.b4),
            2 => block::<2>(arch, w, xs, ys, &mut bufs.b2),
            _ => block::<1>(arch, w, xs, ys, &mut bufs.b1),
        }
        c0 += b;
    }
}

/// `(x, y)` row-major buffers per block width.
#[derive(Default)]
struct Buffers {
    b8: (Vec<[f64; 8]>, Vec<[f64; 8]>),
    b4: (Vec<[f64; 4]>, Vec<[f64; 4]>),
    b2: (Vec<[f64; 2]>, Vec<[f64; 2]>),
    b1: (Vec<[f64; 1]>, Vec<[f64; 1]>),
}

fn block<const B: usize>(
    arch: pulp::Arch,
    w: SparseColMatRef<'_, usize, f64>,
    x: MatRef<'_, f64>,
    mut y: MatMut<'_, f64>,
    (xr, yr): &mut (Vec<[f64; B]>, Vec<[f64; B]>),
) {
    xr.resize(x.nrows(), [0.0; B]);
    crate::row_solve::gather::<B>(x, None, None, xr);
    yr.resize(y.nrows(), [0.0; B]);
    arch.dispatch(MulOp::<B> { w, x: xr, y: yr });
    crate::row_solve::scatter::<B>(yr, None, y.rb_mut());
}

struct MulOp<'a, const B: usize> {
    w: SparseColMatRef<'a, usize, f64>,
    x: &'a [[f64; B]],
    y: &'a mut [[f64; B]],
}

impl<const B: usize> pulp::WithSimd for MulOp<'_, B> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let (col_ptr, row_idx, val) = (self.w.col_ptr(), self.w.row_idx(), self.w.val());
        for (c, yc) in self.y.iter_mut().enumerate() {
            let range = match self.w.col_nnz() {
                Some(nnz) => col_ptr[c]..col_ptr[c] + nnz[c],
                None => col_ptr[c]..col_ptr[c + 1],
            };
            let mut acc = [0.0; B];
            for (&r, &v) in row_idx[range.clone()].iter().zip(&val[range]) {
                let xr = &self.x[r];
                for l in 0..B {
                    acc[l] += v * xr[l];
                }
            }
            *yc = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::csc_tmul_dense;
    use faer::sparse::linalg::matmul::sparse_dense_matmul;
    use faer::{Accum, Mat, Par};

    /// Agrees with faer's product for every block width and remainder, on
    /// a non-symmetric pattern.
    #[test]
    fn matches_faer_product() {
        let mesh = mesh_gen::icosphere(2);
        let w = dec_operators::cotan_laplacian(&mesh);
        let n = w.nrows();
        // Make it non-symmetric: scale column j by (1 + j/n).
        let mut w = w;
        {
            let cp = w.col_ptr().to_vec();
            let vals = w.val_mut();
            for j in 0..n {
                for v in &mut vals[cp[j]..cp[j + 1]] {
                    *v *= 1.0 + j as f64 / n as f64;
                }
            }
        }
        for m in [1usize, 3, 7, 8, 15, 21] {
            let x = Mat::<f64>::from_fn(n, m, |i, j| ((i * 7 + j * 13) % 17) as f64 - 8.0);
            let mut ours = Mat::<f64>::zeros(n, m);
            csc_tmul_dense(w.as_ref(), x.as_ref(), ours.as_mut());
            let mut reference = Mat::<f64>::zeros(n, m);
            sparse_dense_matmul(
                reference.as_mut(),
                Accum::Replace,
                w.as_ref().transpose(),
                x.as_ref(),
                1.0,
                Par::Seq,
            );
            let scale = reference.norm_max();
            let diff = (&ours - &reference).norm_max();
            assert!(
                diff <= 1e-14 * scale,
                "m = {m}: diff {diff:e} (scale {scale:e})"
            );
        }
    }
}
