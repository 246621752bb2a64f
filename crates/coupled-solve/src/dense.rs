//! The dense backend of [`CoupledProblem`]: Cholesky of the assembled
//! `2k_Xk_Y` normal equations, for any problem (operator terms, fixed
//! constant columns). Exact up to rounding, so it is also the test oracle of
//! the CG backend ([`crate::pcg`]).
//!
//! Unknowns `P = C_{X,Y}` at `i + k_Y j` and `Q = C_{Y,X}` at
//! `k_Xk_Y + a + k_X b` (column-major), minus the fixed first columns.
//! The forward and reverse blocks are fmap-core's dense normal matrices
//! ([`fmap_core::estimate::NormalOperator::assemble_dense`]) and the
//! coupling only touches the pairs `(P_ij, Q_ji)`.

use crate::problem::{CoupledProblem, Coupling};
use crate::CoupledError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// Largest number of unknowns `2 k_X k_Y` the dense backend accepts
/// (memory `8·N²` bytes ≈ 1.3 GB at the limit, `k ≈ 80`).
pub const MAX_DENSE_UNKNOWNS: usize = 12_800;

/// The assembled, coupling-free part of the normal equations; reusable for
/// several [`Coupling`]s.
pub struct DenseSystem<'a> {
    problem: &'a CoupledProblem,
    /// Dense `blockdiag(H_f + ρ_f, H_r + ρ_r)`.
    h: Mat<f64>,
    rhs: Vec<f64>,
}

impl<'a> DenseSystem<'a> {
    /// Assembles the two directions' normal matrices.
    ///
    /// # Errors
    /// [`CoupledError::TooLarge`] if `2 k_X k_Y >` [`MAX_DENSE_UNKNOWNS`].
    ///
    /// # Performance
    /// `O(N₁²·(1 + #ops))` per direction (`N₁ = k_X k_Y`), memory `8(2N₁)²`
    /// bytes.
    pub fn new(problem: &'a CoupledProblem) -> Result<Self, CoupledError> {
        let (kx, ky) = (problem.k_x(), problem.k_y());
        let n1 = kx * ky;
        let n = 2 * n1;
        if n > MAX_DENSE_UNKNOWNS {
            return Err(CoupledError::TooLarge {
                what: "dense adjoint-coupled solve: unknowns 2 k_X k_Y",
                limit: MAX_DENSE_UNKNOWNS,
                got: n,
            });
        }
        let (opf, opr) = (
            problem.forward.normal_operator(),
            problem.reverse.normal_operator(),
        );
        let mut h = Mat::<f64>::zeros(n, n);
        h.as_mut()
            .submatrix_mut(0, 0, n1, n1)
            .copy_from(opf.assemble_dense(problem.rho.0));
        h.as_mut()
            .submatrix_mut(n1, n1, n1, n1)
            .copy_from(opr.assemble_dense(problem.rho.1));
        let mut rhs = vec![0.0; n];
        for j in 0..kx {
            for i in 0..ky {
                rhs[i + ky * j] = opf.rhs()[(i, j)];
            }
        }
        for b in 0..ky {
            for a in 0..kx {
                rhs[n1 + a + kx * b] = opr.rhs()[(a, b)];
            }
        }
        Ok(Self { problem, h, rhs })
    }

    /// Solves with the coupling `o`; returns `(P, Q)` in solver units and the
    /// recomputed relative residual.
    ///
    /// # Errors
    /// [`CoupledError::InvalidWeight`]; [`CoupledError::Singular`] if the
    /// system is not positive definite.
    ///
    /// # Performance
    /// Cholesky `O((2N₁)³/3)`.
    pub(crate) fn solve(&self, o: &Coupling) -> Result<(Mat<f64>, Mat<f64>, f64), CoupledError> {
        o.validate()?;
        let pb = self.problem;
        let (mu, nu) = (&pb.mu, &pb.nu);
        let (kx, ky) = (pb.k_x(), pb.k_y());
        let n1 = kx * ky;
        let n = 2 * n1;
        // Fixed first columns: P[:,0] = c_f e₀, Q[:,0] = c_r e₀.
        let mut x = vec![0.0; n];
        let mut free = vec![true; n];
        if let Some(c) = pb.forward.fixed_constant() {
            free[..ky].fill(false);
            x[0] = c;
        }
        if let Some(c) = pb.reverse.fixed_constant() {
            free[n1..n1 + kx].fill(false);
            x[n1] = c;
        }
        let idx: Vec<usize> = (0..n).filter(|&t| free[t]).collect();
        let mut pos = vec![usize::MAX; n];
        for (r, &t) in idx.iter().enumerate() {
            pos[t] = r;
        }
        let nf = idx.len();
        // H_ff plus the coupling (which only touches (u,u), (v,v), (u,v)).
        let mut hff = Mat::<f64>::from_fn(nf, nf, |r, c| self.h[(idx[r], idx[c])]);
        let mut hc = |t: usize, s: usize, v: f64| {
            if pos[t] != usize::MAX && pos[s] != usize::MAX {
                hff[(pos[t], pos[s])] += v;
            }
        };
        let mut coupling = Vec::with_capacity(3 * n1);
        for j in 0..kx {
            for i in 0..ky {
                let u = i + ky * j;
                let v = n1 + j + kx * i;
                let off = -(o.beta + o.gamma * mu[i] * nu[j]);
                hc(u, u, o.beta + o.gamma * mu[i] * mu[i]);
                hc(v, v, o.beta + o.gamma * nu[j] * nu[j]);
                hc(u, v, off);
                hc(v, u, off);
                coupling.push((u, v, off));
            }
        }
        // Right-hand side minus the fixed entries' columns (base and coupling).
        let mut b = Mat::<f64>::from_fn(nf, 1, |r, _| self.rhs[idx[r]]);
        for s in (0..n).filter(|&s| !free[s] && x[s] != 0.0) {
            for (r, &t) in idx.iter().enumerate() {
                b[(r, 0)] -= self.h[(t, s)] * x[s];
            }
        }
        for &(u, v, off) in &coupling {
            if !free[u] && free[v] {
                b[(pos[v], 0)] -= off * x[u];
            }
            if !free[v] && free[u] {
                b[(pos[u], 0)] -= off * x[v];
            }
        }
        let llt = hff.llt(Side::Lower).map_err(|_| CoupledError::Singular {
            what: "adjoint-coupled normal equations (dense Cholesky)",
        })?;
        let sol = llt.solve(b.as_ref());
        for (r, &t) in idx.iter().enumerate() {
            x[t] = sol[(r, 0)];
        }
        let p = Mat::<f64>::from_fn(ky, kx, |i, j| x[i + ky * j]);
        let q = Mat::<f64>::from_fn(kx, ky, |a, b| x[n1 + a + kx * b]);
        let res = pb.relative_residual(o, p.as_ref(), q.as_ref());
        Ok((p, q, res))
    }
}
