//! The shift-invert operator `S = (W − σA)⁻¹ A` via faer's sparse Cholesky.
//!
//! `S` is self-adjoint in the `A`-inner product; its eigenvalues are
//! `θ = 1 / (λ − σ)`, so the largest `θ` belong to the smallest `λ ≥ σ`.
//! faer computes the factor (AMD, simplicial or supernodal); the solves run
//! on an unpacked copy with the row-major kernels of [`crate::row_solve`].

use crate::error::SpectralError;
use crate::mass::MassRef;
use crate::row_solve::{CscFactor, RowScratch};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::reborrow::ReborrowMut;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use faer::{Conj, MatMut, MatRef, Par, Side};

/// Factor of `K = W − σA` (AMD ordering, supernodal; unpacked for the
/// row-major solves of [`crate::row_solve`]) and the shift that was
/// finally used.
pub(crate) struct ShiftInvert {
    symbolic: SymbolicCholesky<usize>,
    /// faer's numeric factor; emptied once `csc` holds the unpacked copy.
    values: Vec<f64>,
    /// The shift `σ` actually factorised.
    pub sigma: f64,
    /// Shifts that failed before `sigma` succeeded.
    pub failed_shifts: Vec<f64>,
    /// Dimension.
    n: usize,
    /// The same factor unpacked for the row-major multi-RHS kernels
    /// (`None` only when it does not fit `u32` indices: faer's solve is used).
    csc: Option<CscFactor>,
}

/// Workspace for [`ShiftInvert::apply`] / [`ShiftInvert::solve_in_place`].
pub(crate) struct SolveWork {
    mem: Option<MemBuffer>,
    rows: RowScratch,
}

/// `K = W − σA` with both triangles (entries of `W` plus `−σ A`).
/// Cost O(nnz(W)) when `A` is diagonal and every column of `W` stores its
/// diagonal entry once (the pattern is reused); otherwise the union of
/// both patterns is assembled from triplets (O(nnz log nnz)).
pub(crate) fn shifted_matrix(
    w: SparseColMatRef<'_, usize, f64>,
    a: MassRef<'_>,
    sigma: f64,
) -> SparseColMat<usize, f64> {
    let n = w.nrows();
    if let MassRef::Diagonal(d) = a {
        let diag_pos: Option<Vec<usize>> = (0..n)
            .map(|j| {
                let rows = w.symbolic().row_idx_of_col_raw(j);
                let mut hits = rows.iter().enumerate().filter(|(_, r)| **r == j);
                match (hits.next(), hits.next()) {
                    (Some((p, _)), None) => Some(w.symbolic().col_range(j).start + p),
                    _ => None,
                }
            })
            .collect();
        if let (Some(pos), Ok(sym)) = (diag_pos, w.symbolic().to_owned()) {
            let mut vals = w.val().to_vec();
            for (j, p) in pos.into_iter().enumerate() {
                vals[p] -= sigma * d[j];
            }
            return SparseColMat::new(sym, vals);
        }
    }
    let mut trip = Vec::with_capacity(w.compute_nnz() + n);
    for j in 0..n {
        for (r, v) in w
            .symbolic()
            .row_idx_of_col_raw(j)
            .iter()
            .zip(w.val_of_col(j))
        {
            trip.push(Triplet::new(*r, j, *v));
        }
    }
    match a {
        MassRef::Diagonal(d) => {
            for (i, di) in d.iter().enumerate() {
                trip.push(Triplet::new(i, i, -sigma * di));
            }
        }
        MassRef::Sparse(m) => {
            for j in 0..n {
                for (r, v) in m
                    .symbolic()
                    .row_idx_of_col_raw(j)
                    .iter()
                    .zip(m.val_of_col(j))
                {
                    trip.push(Triplet::new(*r, j, -sigma * v));
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &trip).expect("indices are in range")
}

impl ShiftInvert {
    /// Factorises `W − σA`, retrying with `σ ← 10σ` (more negative) up to
    /// `max_retries` times when the factorisation fails (`W` indefinite, e.g.
    /// from negative cotangent weights). The symbolic analysis is done once.
    ///
    /// # Errors
    /// [`SpectralError::FactorizationFailed`] when every shift fails.
    pub fn new(
        w: SparseColMatRef<'_, usize, f64>,
        a: MassRef<'_>,
        sigma0: f64,
        max_retries: usize,
        par: Par,
    ) -> Result<Self, SpectralError> {
        let n = w.nrows();
        let mut sigma = sigma0;
        let mut failed = Vec::new();
        let k0 = shifted_matrix(w, a, sigma);
        let symbolic = factorize_symbolic_cholesky(
            k0.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                // Supernodal always: its numeric factorisation runs dense
                // kernels on the supernodes and the factor is unpacked for
                // the row-major solves anyway, so the solve cost does not
                // depend on the layout (TOSCA cat0: factorisation 61 → 51 ms,
                // solves unchanged; faer's automatic choice is simplicial
                // there; FAUST and SCAPE unchanged).
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|_| SpectralError::FactorizationFailed { last_sigma: sigma })?;
        let mut values = vec![0.0f64; symbolic.len_val()];
        let mut mem =
            MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
        let mut kmat = k0;
        for attempt in 0..=max_retries {
            let ok = symbolic
                .factorize_numeric_llt::<f64>(
                    &mut values,
                    kmat.as_ref(),
                    Side::Lower,
                    LltRegularization {
                        dynamic_regularization_delta: 0.0,
                        dynamic_regularization_epsilon: 0.0,
                    },
                    par,
                    MemStack::new(&mut mem),
                    Default::default(),
                )
                .is_ok();
            if ok {
                let csc = CscFactor::from_faer(&symbolic, &values);
                if csc.is_some() {
                    // The unpacked copy replaces faer's values (peak memory).
                    values = Vec::new();
                }
                return Ok(Self {
                    symbolic,
                    values,
                    sigma,
                    failed_shifts: failed,
                    n,
                    csc,
                });
            }
            failed.push(sigma);
            if attempt == max_retries {
                break;
            }
            sigma *= 10.0;
            kmat = shifted_matrix(w, a, sigma);
        }
        Err(SpectralError::FactorizationFailed { last_sigma: sigma })
    }

    /// Normwise backward error `η = ‖K y − b‖_∞ / (‖K‖_∞‖y‖_∞ + ‖b‖_∞)`
    /// of one solve `y = K̂⁻¹ b` with this factor (`K = W − σA`,
    /// `b = A x` for a seeded uniform random `x`): how accurately the
    /// factorisation solves, the input of
    /// [`Conditioning`](crate::verify::Conditioning). A backward-stable
    /// Cholesky gives a small multiple of `ε`. Cost: one solve and one
    /// `W·y` product (O(nnz(L) + nnz(W))).
    pub fn backward_error(
        &self,
        w: SparseColMatRef<'_, usize, f64>,
        a: MassRef<'_>,
        k_norm: f64,
        par: Par,
    ) -> f64 {
        use rand::{Rng, SeedableRng};
        let n = self.n;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0xBAC0);
        let x = faer::Mat::<f64>::from_fn(n, 1, |_, _| rng.random::<f64>() * 2.0 - 1.0);
        let mut b = faer::Mat::<f64>::zeros(n, 1);
        a.apply(b.as_mut(), x.as_ref(), par);
        let mut y = b.clone();
        let mut work = self.solve_buffer(1, par);
        self.solve_in_place(y.as_mut(), &mut work, par);
        let mut wy = faer::Mat::<f64>::zeros(n, 1);
        crate::sparse_mul::csc_tmul_dense(w, y.as_ref(), wy.as_mut());
        let mut ay = faer::Mat::<f64>::zeros(n, 1);
        a.apply(ay.as_mut(), y.as_ref(), par);
        let inf = |m: &faer::Mat<f64>| (0..n).fold(0.0f64, |s, i| s.max(m[(i, 0)].abs()));
        let r = (0..n).fold(0.0f64, |s, i| {
            s.max((wy[(i, 0)] - self.sigma * ay[(i, 0)] - b[(i, 0)]).abs())
        });
        let den = k_norm * inf(&y) + inf(&b);
        if den > 0.0 && r.is_finite() {
            (r / den).max(f64::EPSILON)
        } else {
            f64::INFINITY
        }
    }

    /// Scratch for solving with up to `m` right-hand sides at a time.
    pub fn solve_buffer(&self, m: usize, par: Par) -> SolveWork {
        match &self.csc {
            Some(_) => SolveWork {
                mem: None,
                rows: RowScratch::default(),
            },
            None => SolveWork {
                mem: Some(MemBuffer::new(
                    self.symbolic.solve_in_place_scratch::<f64>(m, par),
                )),
                rows: RowScratch::default(),
            },
        }
    }

    /// `out = S x = (W − σA)⁻¹ (A x)` for a block `x` (`n × m`).
    /// Cost: O(n·m) for a diagonal `A` (fused into the solve's gather) or
    /// O(nnz(A)·m), plus O(nnz(L)·m) for the solve.
    pub fn apply(
        &self,
        a: MassRef<'_>,
        mut out: MatMut<'_, f64>,
        x: MatRef<'_, f64>,
        work: &mut SolveWork,
        par: Par,
    ) {
        debug_assert_eq!(x.nrows(), self.n);
        match (&self.csc, a) {
            (Some(f), MassRef::Diagonal(d)) => {
                out.copy_from(x);
                f.solve_cols(out, Some(d), &mut work.rows);
            }
            _ => {
                a.apply(out.rb_mut(), x, par);
                self.solve_in_place(out, work, par);
            }
        }
    }

    /// `x ← S x = (W − σA)⁻¹ (A x)` in place (`n × m`); extra memory
    /// O(n) for a diagonal `A`, `n × 8` otherwise.
    pub fn apply_in_place(
        &self,
        a: MassRef<'_>,
        mut x: MatMut<'_, f64>,
        work: &mut SolveWork,
        par: Par,
    ) {
        match (&self.csc, a) {
            (Some(f), MassRef::Diagonal(d)) => f.solve_cols(x, Some(d), &mut work.rows),
            _ => {
                const CHUNK: usize = 8;
                let m = x.ncols();
                let mut tmp = faer::Mat::<f64>::zeros(self.n, CHUNK.min(m));
                for c0 in (0..m).step_by(CHUNK) {
                    let w = CHUNK.min(m - c0);
                    let mut t = tmp.as_mut().subcols_mut(0, w);
                    a.apply(t.rb_mut(), x.as_ref().subcols(c0, w), par);
                    self.solve_in_place(t.rb_mut(), work, par);
                    x.rb_mut().subcols_mut(c0, w).copy_from(t.as_ref());
                }
            }
        }
    }

    /// `rhs ← (W − σA)⁻¹ rhs` in place (`n × m`).
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>, work: &mut SolveWork, par: Par) {
        match (&self.csc, &mut work.mem) {
            (Some(f), _) => f.solve_cols(rhs, None, &mut work.rows),
            (None, mem) => {
                let m = rhs.ncols();
                let mem = mem.get_or_insert_with(|| {
                    MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(m, par))
                });
                LltRef::<'_, usize, f64>::new(&self.symbolic, &self.values)
                    .solve_in_place_with_conj(Conj::No, rhs, par, MemStack::new(mem))
            }
        }
    }
}
