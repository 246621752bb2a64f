//! Dense direct solve of the full `(2k₁k₂) × (2k₁k₂)` normal equations of
//! the adjoint-coupled problem: the test oracle for [`crate::coupled`].

use crate::params::Effective;
use crate::problem::{commutator_weights, PairData};
use crate::CoupledError;
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// Assembles the full normal-equation matrix of `E₁ + E₂ + E₃` (halved:
/// `∇E = 2(N z − b)`) in the unknowns `z = (vec_r C₁₂, vec_r C₂₁ᵀ)`
/// (row-major, entry `(i, j)` of the `k₂ × k₁` matrices at `i·k₁ + j`) and
/// solves it by dense Cholesky. Returns `C₁₂` (`k₂ × k₁`), `C₂₁` (`k₁ × k₂`).
///
/// Built term by term from the energy, independently of the matrix-free
/// operator, so it can serve as an oracle.
///
/// # Errors
/// [`CoupledError::Singular`] if the system is not SPD.
///
/// # Performance
/// O((k₁k₂)³) time, O((k₁k₂)²) memory: only for k ≲ 20.
pub fn solve_adjoint_dense(
    data: &PairData<'_>,
    eff: &Effective,
) -> Result<(Mat<f64>, Mat<f64>), CoupledError> {
    let (k1, k2) = (data.k1(), data.k2());
    let w = eff.weights;
    let (l1, l2) = (&eff.lambda_1, &eff.lambda_2);
    let h = k1 * k2;
    let n = 2 * h;
    let ip = |i: usize, j: usize| i * k1 + j;
    let iq = |i: usize, j: usize| h + i * k1 + j;
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, 1);
    // ‖C₁₂F − G‖² = Σ_i ‖p_i F − g_i‖²  (row i of P times F)
    for i in 0..k2 {
        for j in 0..k1 {
            for jj in 0..k1 {
                let mut s = 0.0;
                for c in 0..data.f.ncols() {
                    s += data.f[(j, c)] * data.f[(jj, c)];
                }
                a[(ip(i, j), ip(i, jj))] += s;
            }
            let mut s = 0.0;
            for c in 0..data.f.ncols() {
                s += data.g[(i, c)] * data.f[(j, c)];
            }
            b[(ip(i, j), 0)] += s;
        }
    }
    // ‖C₂₁G − F‖², C₂₁[j][i] = Q[i][j]: Σ_j ‖Σ_i Q_ij g_i − f_j‖²
    for j in 0..k1 {
        for i in 0..k2 {
            for ii in 0..k2 {
                let mut s = 0.0;
                for c in 0..data.g.ncols() {
                    s += data.g[(i, c)] * data.g[(ii, c)];
                }
                a[(iq(i, j), iq(ii, j))] += s;
            }
            let mut s = 0.0;
            for c in 0..data.g.ncols() {
                s += data.g[(i, c)] * data.f[(j, c)];
            }
            b[(iq(i, j), 0)] += s;
        }
    }
    let d = commutator_weights(l1, l2);
    for i in 0..k2 {
        for j in 0..k1 {
            let (p, q) = (ip(i, j), iq(i, j));
            // α terms
            a[(p, p)] += w.alpha * d[(i, j)];
            a[(q, q)] += w.alpha * d[(i, j)];
            // β (P − Q)²
            a[(p, p)] += w.beta;
            a[(q, q)] += w.beta;
            a[(p, q)] -= w.beta;
            a[(q, p)] -= w.beta;
            // γ (λ₂ᵢ P − λ₁ⱼ Q)²
            a[(p, p)] += w.gamma * l2[i] * l2[i];
            a[(q, q)] += w.gamma * l1[j] * l1[j];
            a[(p, q)] -= w.gamma * l2[i] * l1[j];
            a[(q, p)] -= w.gamma * l2[i] * l1[j];
        }
    }
    let llt = a.llt(Side::Lower).map_err(|_| CoupledError::Singular {
        what: "dense adjoint normal equations",
    })?;
    let z = llt.solve(&b);
    let c12 = Mat::from_fn(k2, k1, |i, j| z[(ip(i, j), 0)]);
    let c21 = Mat::from_fn(k1, k2, |j, i| z[(iq(i, j), 0)]);
    Ok((c12, c21))
}
