//! Row-separable closed form (descriptor + Laplacian terms only).
//!
//! Row `i` of `C` solves `(w_d' F Fᵀ + w_l' diag(d_i·) + ρI) c_i = B_iᵀ`
//! (`k_X × k_X`); with the first column fixed, `c_i0 = c_0 δ_i0` moves to the
//! right-hand side and the system shrinks to `(k_X − 1)²`. Each row is
//! solved by dense Cholesky plus one step of iterative refinement (raw
//! descriptor Gram matrices `F Fᵀ` are ill-conditioned; `coupled-solve`'s
//! standard estimate, which runs here, guarantees a relative residual of
//! 1e-10). Cost `O(k_Y·k_X³/3)`.

use super::normal_equations::NormalOperator;
use crate::error::FmapError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

pub(super) fn solve(
    op: &NormalOperator,
    fixed: Option<f64>,
    ridge_rel: f64,
) -> Result<Mat<f64>, FmapError> {
    let (kx, ky) = (op.k_x(), op.k_y());
    let rho = op.absolute_ridge(ridge_rel);
    let fft = op.weighted_fft();
    let lap = op.weighted_lap();
    let b = op.rhs();
    let off = usize::from(fixed.is_some());
    let nf = kx - off;
    let mut c = Mat::<f64>::zeros(ky, kx);
    for i in 0..ky {
        let ci0 = match fixed {
            Some(c0) if i == 0 => c0,
            _ => 0.0,
        };
        if fixed.is_some() {
            c[(i, 0)] = ci0;
        }
        if nf == 0 {
            continue;
        }
        let sys = Mat::<f64>::from_fn(nf, nf, |a, bb| {
            let v = fft[(a + off, bb + off)];
            if a == bb {
                v + lap[(i, a + off)] + rho
            } else {
                v
            }
        });
        let rhs = Mat::<f64>::from_fn(nf, 1, |a, _| {
            let mut v = b[(i, a + off)];
            if off == 1 {
                v -= fft[(a + 1, 0)] * ci0;
            }
            v
        });
        let llt = sys
            .llt(Side::Lower)
            .map_err(|_| FmapError::NotPositiveDefinite {
                what: "row-wise system",
            })?;
        let mut x = llt.solve(rhs.as_ref());
        let res = &rhs - &sys * &x;
        x += llt.solve(res.as_ref());
        for a in 0..nf {
            c[(i, a + off)] = x[(a, 0)];
        }
    }
    Ok(c)
}
