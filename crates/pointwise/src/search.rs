//! Exact Euclidean nearest-neighbour search between row sets (blocked GEMM).
//!
//! Single nearest neighbours use `fmap_core::NnIndex`; the `k` nearest
//! (needed by the sparse E-step of RMC15, which `fmap_core` does not offer)
//! use the blocked GEMM below.
//! Squared distances are evaluated as `‖q‖² + ‖t‖² − 2 q·t` with an f64 GEMM
//! per block of queries, so the result is exact up to f64 rounding of that
//! expansion (relative `~1e-16·‖q‖²`); ties go to the smallest target index.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

const BLOCK: usize = 256;

/// For every row of `queries` (`n_q × d`), the `k` nearest rows of
/// `targets` (`n_t × d`) in ascending squared distance: returns
/// `(indices, d2)`, both row-major `n_q × k`. Cost O(n_q·n_t·d) flops,
/// O(BLOCK·n_t) memory.
///
/// # Panics
/// If the column counts differ or `k == 0` or `k > n_t` (caller bugs).
pub(crate) fn knn_rows(
    targets: MatRef<'_, f64>,
    queries: MatRef<'_, f64>,
    k: usize,
    par: Par,
) -> (Vec<u32>, Vec<f64>) {
    assert_eq!(
        targets.ncols(),
        queries.ncols(),
        "embedding dimensions differ"
    );
    let nt = targets.nrows();
    let nq = queries.nrows();
    assert!(k >= 1 && k <= nt, "k = {k} out of 1..={nt}");
    let tnorm: Vec<f64> = (0..nt).map(|i| targets.row(i).squared_norm_l2()).collect();
    let mut idx = vec![0u32; nq * k];
    let mut dist = vec![0f64; nq * k];
    let mut g = Mat::<f64>::zeros(BLOCK.min(nq.max(1)), nt);
    let mut start = 0;
    while start < nq {
        let b = BLOCK.min(nq - start);
        let qb = queries.subrows(start, b);
        let gb_mut = g.as_mut().subrows_mut(0, b);
        matmul(gb_mut, Accum::Replace, qb, targets.transpose(), 1.0, par);
        let gb = g.as_ref().subrows(0, b);
        for r in 0..b {
            let qn = qb.row(r).squared_norm_l2();
            let out_i = &mut idx[(start + r) * k..(start + r + 1) * k];
            let out_d = &mut dist[(start + r) * k..(start + r + 1) * k];
            // Insertion into a sorted list of the k best (k is small).
            let mut filled = 0usize;
            for j in 0..nt {
                let d2 = (qn + tnorm[j] - 2.0 * gb[(r, j)]).max(0.0);
                if filled == k && d2 >= out_d[k - 1] {
                    continue;
                }
                let mut pos = if filled < k { filled } else { k - 1 };
                while pos > 0 && out_d[pos - 1] > d2 {
                    if pos < k {
                        out_d[pos] = out_d[pos - 1];
                        out_i[pos] = out_i[pos - 1];
                    }
                    pos -= 1;
                }
                out_d[pos] = d2;
                out_i[pos] = j as u32;
                if filled < k {
                    filled += 1;
                }
            }
        }
        start += b;
    }
    (idx, dist)
}

/// Index of the nearest row of `targets` for every row of `queries`:
/// `fmap_core`'s exact [`fmap_core::NnIndex`] (k-d tree in low dimension,
/// blocked GEMM above).
///
/// # Panics
/// If the column counts differ (caller bug).
pub(crate) fn nearest_rows(
    targets: MatRef<'_, f64>,
    queries: MatRef<'_, f64>,
    par: Par,
) -> Vec<u32> {
    fmap_core::NnIndex::new(targets, fmap_core::NnBackend::Auto).nearest(queries, par)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knn_matches_naive_sort() {
        let t = Mat::<f64>::from_fn(300, 4, |i, j| {
            ((i * 7 + j * 13) % 17) as f64 * 0.1 + (i as f64 * 0.37).sin()
        });
        let q = Mat::<f64>::from_fn(270, 4, |i, j| {
            ((i * 5 + j * 11) % 19) as f64 * 0.1 + (i as f64 * 0.91).cos()
        });
        let (idx, d2) = knn_rows(t.as_ref(), q.as_ref(), 3, Par::Seq);
        for r in 0..q.nrows() {
            let mut all: Vec<(f64, usize)> = (0..t.nrows())
                .map(|j| {
                    (
                        (0..4).map(|c| (q[(r, c)] - t[(j, c)]).powi(2)).sum::<f64>(),
                        j,
                    )
                })
                .collect();
            all.sort_by(|a, b| a.partial_cmp(b).unwrap());
            for s in 0..3 {
                assert!((d2[r * 3 + s] - all[s].0).abs() < 1e-12);
            }
            assert_eq!(idx[r * 3] as usize, all[0].1);
        }
    }
}
