//! Multi-right-hand-side solves `L Lᵀ y = r` with a sparse Cholesky factor
//! stored column-wise (CSC, diagonal separate) and a **row-major** block of
//! right-hand sides: the `B` values of row `i` are contiguous, so every
//! nonzero `l_ij` of `L` costs one `B`-wide fused multiply-add on one cache
//! line (`B = 8`: one 64-byte line) instead of `B` scalar updates on `B`
//! different lines, and `L` is streamed once per block instead of once per
//! four columns.
//!
//! Why not faer's solve: faer 0.24's simplicial solve walks four
//! column-major right-hand sides at a time with scalar arithmetic; for the
//! 8-column blocks of the Krylov iteration this kernel was measured 1.5×
//! (FAUST, 6.9k vertices), 2.0× (SCAPE, 12.5k) and 1.3× (TOSCA cat0, 28k,
//! supernodal factor) faster (see `docs/BENCHMARKS.md`). Splitting a block
//! over two threads was tried and gained nothing on the 2-core machine
//! (cat0, k = 60: solves 0.117 s → 0.121 s), so the kernels are sequential. The factor itself is
//! faer's (AMD ordering, simplicial or supernodal); supernodes are unpacked
//! to columns once after the numeric factorisation.
//!
//! Conventions: the factor is of the permuted matrix `P K Pᵀ = L Lᵀ` with
//! `(P r)_i = r_{fwd[i]}` (faer's `perm().arrays().0`); rows of the
//! row-major buffer are in permuted order.
//!
//! SIMD: the kernels are generic over `B` with `[f64; B]` rows and run
//! inside `pulp::Arch::dispatch`, which compiles them with AVX2/FMA when
//! the CPU has them (safe runtime dispatch, no `unsafe`). Results are
//! bitwise identical on every machine: the operation order is fixed and
//! multiply and subtract are separate (no FMA contraction), so the vector
//! width changes speed, not results.

use faer::sparse::linalg::cholesky::{supernodal, SymbolicCholesky, SymbolicCholeskyRaw};
use faer::{MatMut, MatRef};

/// `L` without its diagonal in CSC form (`u32` row indices), the inverse
/// diagonal, and the fill-reducing permutation.
pub(crate) struct CscFactor {
    n: usize,
    /// `n + 1` offsets into `row_idx` / `val`.
    col_ptr: Vec<usize>,
    /// Strictly-lower row indices, column by column.
    row_idx: Vec<u32>,
    /// Values matching `row_idx`.
    val: Vec<f64>,
    /// `1 / L_jj`.
    inv_diag: Vec<f64>,
    /// `fwd[i]`: original row of permuted row `i`.
    fwd: Vec<usize>,
    arch: pulp::Arch,
}

impl CscFactor {
    /// Unpacks faer's numeric LLᵀ factor (`values` as filled by
    /// `factorize_numeric_llt`). Returns `None` when `n` does not fit the
    /// `u32` row indices (callers then use faer's solve). Cost O(nnz(L)),
    /// memory 12 bytes per off-diagonal nonzero.
    pub fn from_faer(symbolic: &SymbolicCholesky<usize>, values: &[f64]) -> Option<Self> {
        let n = symbolic.nrows();
        if n >= u32::MAX as usize {
            return None;
        }
        let fwd: Vec<usize> = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut val = Vec::new();
        let mut inv_diag = vec![0.0; n];
        col_ptr.push(0);
        match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let l = s.factor();
                row_idx.reserve(values.len().saturating_sub(n));
                val.reserve(values.len().saturating_sub(n));
                for (j, inv) in inv_diag.iter_mut().enumerate() {
                    let range = l.col_range(j);
                    let rows = &l.row_idx()[range.clone()];
                    let vals = &values[range];
                    // faer stores the diagonal first in every column.
                    if rows.first() != Some(&j) {
                        return None;
                    }
                    *inv = 1.0 / vals[0];
                    for (r, v) in rows[1..].iter().zip(&vals[1..]) {
                        row_idx.push(*r as u32);
                        val.push(*v);
                    }
                    col_ptr.push(row_idx.len());
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                // faer's value count bounds the off-diagonal count.
                row_idx.reserve(values.len().saturating_sub(n));
                val.reserve(values.len().saturating_sub(n));
                let lref = supernodal::SupernodalLltRef::<'_, usize, f64>::new(s, values);
                for sn in 0..s.n_supernodes() {
                    let node = lref.supernode(sn);
                    let (start, pattern, m) = (node.start(), node.pattern(), node.val());
                    let ncols = m.ncols();
                    for c in 0..ncols {
                        inv_diag[start + c] = 1.0 / m[(c, c)];
                        for r in c + 1..ncols {
                            let v = m[(r, c)];
                            if v != 0.0 {
                                row_idx.push((start + r) as u32);
                                val.push(v);
                            }
                        }
                        for (t, &r) in pattern.iter().enumerate() {
                            let v = m[(ncols + t, c)];
                            if v != 0.0 {
                                row_idx.push(r as u32);
                                val.push(v);
                            }
                        }
                        col_ptr.push(row_idx.len());
                    }
                }
            }
        }
        if col_ptr.len() != n + 1 {
            return None;
        }
        Some(Self {
            n,
            col_ptr,
            row_idx,
            val,
            inv_diag,
            fwd,
            arch: pulp::Arch::new(),
        })
    }

    /// `x ← (L Lᵀ)⁻¹ P (D x)` column block by column block, where `D` is
    /// `diag(scale)` when given (fuses a diagonal mass matrix into the
    /// gather) and the identity otherwise. `x` is `n × m` column-major.
    /// Cost O(nnz(L)·m) flops, streaming `L` once per 8 columns; the
    /// row-major buffers in `scratch` are sized on first use (at most
    /// `15·n` doubles in all).
    pub fn solve_cols(
        &self,
        mut x: MatMut<'_, f64>,
        scale: Option<&[f64]>,
        scratch: &mut RowScratch,
    ) {
        let m = x.ncols();
        let mut c0 = 0;
        while c0 < m {
            let w = block_width(m - c0);
            let blk = x.rb_mut().subcols_mut(c0, w);
            match w {
                8 => self.solve_block(blk, scale, &mut scratch.r8),
                4 => self.solve_block(blk, scale, &mut scratch.r4),
                2 => self.solve_block(blk, scale, &mut scratch.r2),
                _ => self.solve_block(blk, scale, &mut scratch.r1),
            }
            c0 += w;
        }
    }

    fn solve_block<const B: usize>(
        &self,
        x: MatMut<'_, f64>,
        scale: Option<&[f64]>,
        rows: &mut Vec<[f64; B]>,
    ) {
        rows.resize(self.n, [0.0; B]);
        gather::<B>(x.as_ref(), Some(&self.fwd), scale, rows);
        self.arch.dispatch(SolveOp::<B> { f: self, rows });
        scatter::<B>(rows, Some(&self.fwd), x);
    }
}

/// Width of the next row-major block when `left ≥ 1` columns remain: the
/// largest of 8, 4, 2, 1 that fits (shared by the solves and
/// [`crate::sparse_mul`]).
pub(crate) fn block_width(left: usize) -> usize {
    [8, 4, 2, 1].into_iter().find(|&b| b <= left).unwrap_or(1)
}

/// Row-major right-hand-side buffers of [`CscFactor::solve_cols`], one per
/// block width.
#[derive(Default)]
pub(crate) struct RowScratch {
    r8: Vec<[f64; 8]>,
    r4: Vec<[f64; 4]>,
    r2: Vec<[f64; 2]>,
    r1: Vec<[f64; 1]>,
}

use faer::reborrow::ReborrowMut;

/// Forward + backward substitution as a `pulp` operation, so that the
/// inlined kernels are compiled for the detected instruction set.
struct SolveOp<'a, const B: usize> {
    f: &'a CscFactor,
    rows: &'a mut [[f64; B]],
}

impl<const B: usize> pulp::WithSimd for SolveOp<'_, B> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        forward::<B>(self.f, self.rows);
        backward::<B>(self.f, self.rows);
    }
}

/// `rows[i][l] = s_{p(i)} · x[p(i), l]` with `p = fwd` (the identity for
/// `None`): one pass over the rows for all `B` columns (each source row is
/// read once, each row of `rows` written once). Also the row-major
/// conversion of [`crate::sparse_mul`].
pub(crate) fn gather<const B: usize>(
    x: MatRef<'_, f64>,
    fwd: Option<&[usize]>,
    scale: Option<&[f64]>,
    rows: &mut [[f64; B]],
) {
    match fwd {
        Some(p) => gather_from(x, p.iter().copied(), scale, rows),
        None => gather_from(x, 0..x.nrows(), scale, rows),
    }
}

#[inline(always)]
fn gather_from<const B: usize>(
    x: MatRef<'_, f64>,
    fwd: impl Iterator<Item = usize>,
    scale: Option<&[f64]>,
    rows: &mut [[f64; B]],
) {
    let slices: [Option<&[f64]>; B] =
        std::array::from_fn(|l| x.col(l).try_as_col_major().map(|c| c.as_slice()));
    if slices.iter().any(Option::is_none) {
        // Strided columns (not produced by this crate's callers).
        for (row, src) in rows.iter_mut().zip(fwd) {
            let f = scale.map_or(1.0, |s| s[src]);
            for (l, v) in row.iter_mut().enumerate() {
                *v = f * x[(src, l)];
            }
        }
        return;
    }
    let cols: [&[f64]; B] = std::array::from_fn(|l| slices[l].unwrap_or(&[]));
    match scale {
        Some(s) => {
            for (row, src) in rows.iter_mut().zip(fwd) {
                let f = s[src];
                for l in 0..B {
                    row[l] = f * cols[l][src];
                }
            }
        }
        None => {
            for (row, src) in rows.iter_mut().zip(fwd) {
                for l in 0..B {
                    row[l] = cols[l][src];
                }
            }
        }
    }
}

/// `x[p(i), l] = rows[i][l]` (inverse of [`gather`] without scaling).
pub(crate) fn scatter<const B: usize>(
    rows: &[[f64; B]],
    fwd: Option<&[usize]>,
    x: MatMut<'_, f64>,
) {
    match fwd {
        Some(p) => scatter_to(rows, p.iter().copied(), x),
        None => scatter_to(rows, 0..x.nrows(), x),
    }
}

#[inline(always)]
fn scatter_to<const B: usize>(
    rows: &[[f64; B]],
    fwd: impl Iterator<Item = usize>,
    mut x: MatMut<'_, f64>,
) {
    if (0..B).any(|l| x.as_ref().col(l).try_as_col_major().is_none()) {
        // Strided columns (not produced by this crate's callers).
        for (row, src) in rows.iter().zip(fwd) {
            for (l, v) in row.iter().enumerate() {
                x[(src, l)] = *v;
            }
        }
        return;
    }
    // The `B` columns as slices, without a heap allocation.
    let mut it = x.col_iter_mut();
    let mut cols: [&mut [f64]; B] = std::array::from_fn(|_| {
        it.next()
            .and_then(|c| c.try_as_col_major_mut())
            .map_or(&mut [][..], |c| c.as_slice_mut())
    });
    for (row, src) in rows.iter().zip(fwd) {
        for (l, col) in cols.iter_mut().enumerate() {
            col[src] = row[l];
        }
    }
}

/// `y ← L⁻¹ y` (column-oriented: scale row `j`, then axpy into the rows
/// below it).
#[inline(always)]
fn forward<const B: usize>(f: &CscFactor, y: &mut [[f64; B]]) {
    for j in 0..f.n {
        let d = f.inv_diag[j];
        let mut yj = y[j];
        for v in yj.iter_mut() {
            *v *= d;
        }
        y[j] = yj;
        let (s, e) = (f.col_ptr[j], f.col_ptr[j + 1]);
        for (&r, &v) in f.row_idx[s..e].iter().zip(&f.val[s..e]) {
            let yi = &mut y[r as usize];
            for l in 0..B {
                yi[l] -= v * yj[l];
            }
        }
    }
}

/// `y ← L⁻ᵀ y` (dot-product form: row `j` gathers from the rows below it).
#[inline(always)]
fn backward<const B: usize>(f: &CscFactor, y: &mut [[f64; B]]) {
    for j in (0..f.n).rev() {
        let mut acc = y[j];
        let (s, e) = (f.col_ptr[j], f.col_ptr[j + 1]);
        for (&r, &v) in f.row_idx[s..e].iter().zip(&f.val[s..e]) {
            let yi = &y[r as usize];
            for l in 0..B {
                acc[l] -= v * yi[l];
            }
        }
        let d = f.inv_diag[j];
        for v in acc.iter_mut() {
            *v *= d;
        }
        y[j] = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::cholesky::llt::factor::LltRegularization;
    use faer::sparse::linalg::cholesky::{
        factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymmetricOrdering,
    };
    use faer::sparse::linalg::SupernodalThreshold;
    use faer::sparse::SparseColMat;
    use faer::{Conj, Mat, Par, Side};

    /// `W + 0.1·diag(a)` of an icosphere: SPD, with fill under AMD.
    fn shifted_laplacian(level: u32) -> (SparseColMat<usize, f64>, Vec<f64>) {
        let mesh = mesh_gen::icosphere(level);
        let w = dec_operators::cotan_laplacian(&mesh);
        let a = dec_operators::lumped_mass(&mesh);
        let k = crate::shift_invert::shifted_matrix(w.as_ref(), crate::MassRef::Diagonal(&a), -0.1);
        (k, a)
    }

    /// The row-major kernels reproduce faer's own solve for both factor
    /// layouts and every block width (8, 4, 2, 1 and their remainders).
    #[test]
    fn matches_faer_solve_simplicial_and_supernodal() {
        let (k, a) = shifted_laplacian(3);
        let n = a.len();
        for threshold in [
            SupernodalThreshold::FORCE_SIMPLICIAL,
            SupernodalThreshold::FORCE_SUPERNODAL,
        ] {
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            };
            let sym = factorize_symbolic_cholesky(
                k.symbolic(),
                Side::Lower,
                SymmetricOrdering::Amd,
                params,
            )
            .unwrap();
            let mut vals = vec![0.0; sym.len_val()];
            let mut mem = MemBuffer::new(
                sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            );
            sym.factorize_numeric_llt::<f64>(
                &mut vals,
                k.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .unwrap();
            let csc = CscFactor::from_faer(&sym, &vals).unwrap();
            let mut scratch = RowScratch::default();
            for m in [1, 2, 3, 4, 5, 7, 8, 11, 16] {
                let x = Mat::<f64>::from_fn(n, m, |i, j| ((i * 31 + j * 17) % 23) as f64 - 11.0);
                // Ours, with the diagonal mass fused into the gather.
                let mut ours = x.clone();
                csc.solve_cols(ours.as_mut(), Some(&a), &mut scratch);
                // faer's, on A x.
                let mut reference = Mat::<f64>::from_fn(n, m, |i, j| a[i] * x[(i, j)]);
                let mut smem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(m, Par::Seq));
                LltRef::<'_, usize, f64>::new(&sym, &vals).solve_in_place_with_conj(
                    Conj::No,
                    reference.as_mut(),
                    Par::Seq,
                    MemStack::new(&mut smem),
                );
                let scale = reference.norm_max();
                let err = (&ours - &reference).norm_max() / scale;
                assert!(err < 1e-12, "{threshold:?} m = {m}: relative error {err:e}");
            }
        }
    }
}
