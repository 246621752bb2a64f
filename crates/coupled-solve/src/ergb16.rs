//! Baseline: Coupled Functional Maps \[ERGB16\] (Eynard, Rodolà, Glashoff,
//! Bronstein, 3DV 2016), implemented from the description in Huang &
//! Ovsjanikov §5 (no public code exists). See `docs/ERGB16.md`.
//!
//! # Problem (square `k × k` maps)
//! ```text
//! min  ‖C₁₂F − G‖² + ‖C₂₁G − F‖²
//!    + α (‖Δ₂C₁₂ − C₁₂Δ₁‖² + ‖Δ₁C₂₁ − C₂₁Δ₂‖²)      (diagonality, optional)
//!    + μ ‖C₁₂C₂₁ − I‖²
//! s.t. C₁₂ᵀC₁₂ = I,  C₂₁ᵀC₂₁ = I
//! ```
//! Non-convex (orthogonality constraints and the bilinear coupling).
//!
//! # Algorithm: alternating Procrustes with majorisation (MM)
//! On the orthogonal group `‖CF‖`, `‖C‖`, `‖CC₂₁‖` are constant, so with the
//! other map fixed the descriptor and coupling terms are linear in `C`. The
//! diagonality term `Σ D_{ij}C_{ij}²` is majorised at the current iterate
//! `C₀` by its tangent plus `D_max‖C − C₀‖²` (also linear on O(k)). Each
//! half-step therefore maximises `⟨C, M⟩` over O(k):
//! `C = UVᵀ` for `M = UΣVᵀ` (Procrustes), with
//! `M₁₂ = GFᵀ + μC₂₁ᵀ + α(D_max − D)∘C₁₂`, and symmetrically for `C₂₁`.
//! Every half-step does not increase the energy (MM), so the energy
//! converges monotonically; we stop when one sweep lowers it by less than
//! `ergb16_tol` (relative) or after `ergb16_max_iter` sweeps, and report the
//! relative Riemannian gradient norm. Cost: two `k × k` SVDs per sweep.
//! Initialisation: orthogonal polar factors of the standard solutions.

use crate::params::{Effective, Params};
use crate::problem::{commutator_weights, PairData};
use crate::standard::solve_one_direction;
use crate::CoupledError;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

/// Result of [`solve_ergb16`].
#[derive(Clone, Debug)]
pub struct Ergb16Output {
    /// `C₁₂` (`k × k`, orthogonal).
    pub c12: Mat<f64>,
    /// `C₂₁` (`k × k`, orthogonal).
    pub c21: Mat<f64>,
    /// Sweeps used.
    pub iterations: usize,
    /// Final objective.
    pub energy: f64,
    /// `(‖skew(C₁₂ᵀ∇₁₂)‖² + ‖skew(C₂₁ᵀ∇₂₁)‖²)^½ / (‖∇₁₂‖² + ‖∇₂₁‖²)^½`:
    /// relative Riemannian gradient on O(k) × O(k) (0 at a critical point).
    pub relative_gradient: f64,
}

/// Orthogonal polar factor `U Vᵀ` of `m = U Σ Vᵀ` (the Procrustes solution
/// `argmax_{C ∈ O(k)} ⟨C, m⟩`). faer's SVD can report non-convergence on
/// some well-scaled matrices near the end of a long MM run (seen on FAUST
/// 017 → 001 without diagonality after ~3000 sweeps); then the scaled Newton
/// iteration `X ← ½(γX + (γX)⁻ᵀ)` (Higham 1986) gives the same factor for a
/// nonsingular `m`, and its orthogonality is checked (`‖XᵀX − I‖ ≤ 1e-10`).
fn procrustes(m: MatRef<'_, f64>) -> Result<Mat<f64>, CoupledError> {
    if let Ok(svd) = m.svd() {
        return Ok(svd.U() * svd.V().transpose());
    }
    polar_newton(m).ok_or(CoupledError::Svd)
}

fn polar_newton(m: MatRef<'_, f64>) -> Option<Mat<f64>> {
    use faer::linalg::solvers::DenseSolveCore;
    let k = m.nrows();
    if k != m.ncols() || !m.is_all_finite() {
        return None;
    }
    let mut x = m.to_owned();
    for _ in 0..100 {
        let inv = x.partial_piv_lu().inverse();
        if !inv.is_all_finite() {
            return None;
        }
        let (nx, ni) = (x.norm_l2(), inv.norm_l2());
        let g = if nx > 0.0 && ni > 0.0 {
            (ni / nx).sqrt()
        } else {
            1.0
        };
        let next = faer::Scale(0.5 * g) * &x + faer::Scale(0.5 / g) * inv.transpose();
        let delta = (&next - &x).norm_l2() / next.norm_l2().max(f64::MIN_POSITIVE);
        x = next;
        if delta < 1e-15 {
            break;
        }
    }
    let err = (x.transpose() * &x - Mat::<f64>::identity(k, k)).norm_l2();
    (err <= 1e-10).then_some(x)
}

/// Minimum-norm least squares `C = G F⁺` of `C F = G` (`F`: k₁ × q,
/// `G`: k₂ × q), computed as `G Fᵀ (F Fᵀ + εI)⁻¹` with `ε = 1e-12·tr(F Fᵀ)/k₁`.
/// Cost O(k₁²q + k₁³).
fn min_norm_solution(f: MatRef<'_, f64>, g: MatRef<'_, f64>) -> Result<Mat<f64>, CoupledError> {
    let k1 = f.nrows();
    let mut s = f * f.transpose();
    let tr: f64 = (0..k1).map(|i| s[(i, i)]).sum();
    let eps = 1e-12 * tr.max(f64::MIN_POSITIVE) / k1.max(1) as f64;
    for i in 0..k1 {
        s[(i, i)] += eps;
    }
    let llt = s
        .llt(faer::Side::Lower)
        .map_err(|_| CoupledError::Singular {
            what: "F Fᵀ + εI (ERGB16 initialisation)",
        })?;
    // C = G Fᵀ S⁻¹  ⇔  Cᵀ = S⁻¹ F Gᵀ (S symmetric)
    Ok(llt.solve(f * g.transpose()).transpose().to_owned())
}

/// ERGB16 energy at `(C₁₂, C₂₁)` with diagonality weight `alpha`.
pub fn ergb16_energy(
    data: &PairData<'_>,
    eff: &Effective,
    alpha: f64,
    c12: MatRef<'_, f64>,
    c21: MatRef<'_, f64>,
) -> f64 {
    let k = c12.nrows();
    let d = commutator_weights(&eff.lambda_1, &eff.lambda_2);
    let mut diag = 0.0;
    for i in 0..k {
        for j in 0..k {
            diag += d[(i, j)] * (c12[(i, j)].powi(2) + c21[(j, i)].powi(2));
        }
    }
    let inv = c12 * c21 - Mat::<f64>::identity(k, k);
    (c12 * data.f - data.g).norm_l2().powi(2)
        + (c21 * data.g - data.f).norm_l2().powi(2)
        + alpha * diag
        + eff.weights.mu * inv.norm_l2().powi(2)
}

/// Runs the ERGB16 baseline (module docs) with `params.ergb16_*` settings.
/// The diagonality term uses `eff.weights.alpha` if
/// `params.ergb16_diagonality`, else 0.
///
/// # Errors
/// [`CoupledError::NotSquare`] unless `k₁ = k₂`; [`CoupledError::Svd`].
///
/// # Performance
/// O(k³) per sweep (two SVDs, four GEMMs).
pub fn solve_ergb16(
    data: &PairData<'_>,
    eff: &Effective,
    params: &Params,
) -> Result<Ergb16Output, CoupledError> {
    let (k1, k2) = (data.k1(), data.k2());
    if k1 != k2 {
        return Err(CoupledError::NotSquare {
            method: "ERGB16",
            k1,
            k2,
        });
    }
    let k = k1;
    let alpha = if params.ergb16_diagonality {
        eff.weights.alpha
    } else {
        0.0
    };
    let mu = eff.weights.mu;
    let (l1, l2) = (&eff.lambda_1, &eff.lambda_2);
    let d12 = commutator_weights(l1, l2); // k2 × k1
    let d21 = commutator_weights(l2, l1); // k1 × k2
    let dmax = d12.norm_max();
    let gf = data.g * data.f.transpose();
    let fg = gf.transpose().to_owned();

    // Initialisation: the polar factor of the one-directional least squares
    // with the diagonality weight in use. Without diagonality (α = 0, the
    // paper's Figure 10) `F Fᵀ` is singular for fewer descriptors than basis
    // functions, so the minimum-norm solution `G F⁺` (ridge 1e-12·tr(F Fᵀ)/k)
    // is used; any non-finite or failed solve falls back to the identity.
    let init = |a: MatRef<'_, f64>,
                b: MatRef<'_, f64>,
                la: &[f64],
                lb: &[f64]|
     -> Result<Mat<f64>, CoupledError> {
        let c = if alpha > 0.0 {
            solve_one_direction(a, b, la, lb, alpha).map(|(c, _)| c)
        } else {
            min_norm_solution(a, b)
        };
        match c {
            Ok(c) if c.is_all_finite() => procrustes(c.as_ref()),
            _ => Ok(Mat::identity(k, k)),
        }
    };
    let mut c12 = init(data.f, data.g, l1, l2)?;
    let mut c21 = init(data.g, data.f, l2, l1)?;
    let mut energy = ergb16_energy(data, eff, alpha, c12.as_ref(), c21.as_ref());
    let mut it = 0;
    while it < params.ergb16_max_iter {
        let m12 = &gf
            + faer::Scale(mu) * c21.transpose()
            + Mat::from_fn(k, k, |i, j| alpha * (dmax - d12[(i, j)]) * c12[(i, j)]);
        c12 = procrustes(m12.as_ref())?;
        let m21 = &fg
            + faer::Scale(mu) * c12.transpose()
            + Mat::from_fn(k, k, |i, j| alpha * (dmax - d21[(i, j)]) * c21[(i, j)]);
        c21 = procrustes(m21.as_ref())?;
        it += 1;
        let e_new = ergb16_energy(data, eff, alpha, c12.as_ref(), c21.as_ref());
        let decrease = energy - e_new;
        energy = e_new;
        if decrease <= params.ergb16_tol * energy.abs().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    // relative Riemannian gradient
    let eye = Mat::<f64>::identity(k, k);
    let r = &c12 * &c21 - &eye;
    let g12 = faer::Scale(2.0) * ((&c12 * data.f - data.g) * data.f.transpose())
        + Mat::from_fn(k, k, |i, j| 2.0 * alpha * d12[(i, j)] * c12[(i, j)])
        + faer::Scale(2.0 * mu) * (&r * c21.transpose());
    let g21 = faer::Scale(2.0) * ((&c21 * data.g - data.f) * data.g.transpose())
        + Mat::from_fn(k, k, |i, j| 2.0 * alpha * d21[(i, j)] * c21[(i, j)])
        + faer::Scale(2.0 * mu) * (c12.transpose() * &r);
    let skew = |c: &Mat<f64>, g: &Mat<f64>| {
        let a = c.transpose() * g;
        let s = Mat::from_fn(k, k, |i, j| 0.5 * (a[(i, j)] - a[(j, i)]));
        s.norm_l2().powi(2)
    };
    let num = (skew(&c12, &g12) + skew(&c21, &g21)).sqrt();
    let den = (g12.norm_l2().powi(2) + g21.norm_l2().powi(2)).sqrt();
    Ok(Ergb16Output {
        c12,
        c21,
        iterations: it,
        energy,
        relative_gradient: if den > 0.0 { num / den } else { 0.0 },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_polar_factor_equals_the_svd_one() {
        // deterministic, well-conditioned, non-symmetric
        let k = 12;
        let m = Mat::<f64>::from_fn(k, k, |i, j| {
            let x = ((i * 31 + j * 17) % 23) as f64 / 23.0 - 0.5;
            x + if i == j { 3.0 } else { 0.0 }
        });
        let svd = m.svd().unwrap();
        let want = svd.U() * svd.V().transpose();
        let got = polar_newton(m.as_ref()).unwrap();
        assert!(
            (&got - &want).norm_l2() < 1e-12,
            "{}",
            (&got - &want).norm_l2()
        );
        // singular input has no polar factor by this route
        let z = Mat::<f64>::zeros(k, k);
        assert!(polar_newton(z.as_ref()).is_none());
    }
}
