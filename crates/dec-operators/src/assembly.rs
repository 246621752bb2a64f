//! Sparse assembly from triplets in O(nnz) (counting sort by column), used by
//! every operator of the crate.

use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};

/// CSC matrix from triplets, duplicates summed in input order (deterministic).
///
/// Same result as `SparseColMat::try_new_from_triplets` up to round-off in the
/// summation order, but O(nnz + ncols) with a per-column sort of the (few)
/// entries instead of a global sort.
///
/// # Panics
/// If an index is out of range (caller bug: operators validate first).
pub fn csc_from_triplets(
    nrows: usize,
    ncols: usize,
    trip: &[Triplet<usize, usize, f64>],
) -> SparseColMat<usize, f64> {
    let mut start = vec![0usize; ncols + 1];
    for t in trip {
        assert!(
            t.row < nrows && t.col < ncols,
            "triplet ({}, {}) out of range for {nrows} × {ncols}",
            t.row,
            t.col
        );
        start[t.col + 1] += 1;
    }
    for j in 0..ncols {
        start[j + 1] += start[j];
    }
    let mut fill = start.clone();
    let mut rows = vec![0usize; trip.len()];
    let mut vals = vec![0.0f64; trip.len()];
    for t in trip {
        let p = fill[t.col];
        rows[p] = t.row;
        vals[p] = t.val;
        fill[t.col] += 1;
    }
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    let mut row_idx = Vec::with_capacity(trip.len());
    let mut val = Vec::with_capacity(trip.len());
    let mut perm: Vec<usize> = Vec::new();
    col_ptr.push(0);
    for j in 0..ncols {
        let (a, b) = (start[j], start[j + 1]);
        perm.clear();
        perm.extend(a..b);
        perm.sort_by_key(|&p| rows[p]); // stable: keeps input order per row
        let mut last = usize::MAX;
        for &p in &perm {
            if rows[p] == last {
                *val.last_mut().expect("an entry was pushed") += vals[p];
            } else {
                last = rows[p];
                row_idx.push(rows[p]);
                val.push(vals[p]);
            }
        }
        col_ptr.push(row_idx.len());
    }
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx);
    SparseColMat::new(symbolic, val)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_faer_triplet_assembly() {
        let trip: Vec<Triplet<usize, usize, f64>> = (0..200)
            .map(|i| Triplet::new((i * 7) % 13, (i * 3) % 11, (i as f64).sin()))
            .collect();
        let a = csc_from_triplets(13, 11, &trip).to_dense();
        let b = SparseColMat::<usize, f64>::try_new_from_triplets(13, 11, &trip)
            .unwrap()
            .to_dense();
        for i in 0..13 {
            for j in 0..11 {
                assert!((a[(i, j)] - b[(i, j)]).abs() < 1e-14);
            }
        }
        let empty = csc_from_triplets(3, 2, &[]);
        assert_eq!(
            (empty.nrows(), empty.ncols(), empty.compute_nnz()),
            (3, 2, 0)
        );
    }
}
