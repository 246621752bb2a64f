//! Shape-difference operators \[ROA*13\] as first-class values.
//!
//! For `C = C_{X,Y} : L²(X) → L²(Y)` (`k_Y × k_X`) in LB bases with
//! `Φᵀ A Φ = I` (paper Section 3.1, with M = X, N = Y):
//! - area: `h^A_X(f, D^A g) = h^A_Y(Cf, Cg)` ⇒ `D^A_{X,Y} = Cᵀ C`;
//! - conformal: `h^C_X(f, D^C g) = h^C_Y(Cf, Cg)` with `h^C = ⟨∇·,∇·⟩`,
//!   i.e. the `Δ`-weighted products, ⇒ `D^C_{X,Y} = Δ_X⁺ Cᵀ Δ_Y C`.
//!
//! Both are `k_X × k_X` operators on functions of X. A bijection is locally
//! area-preserving (conformal) iff `D^A` (`D^C`) is the identity. `D^C` acts
//! on `H¹₀` (functions modulo constants): rows for zero eigenvalues are 0.
//! Note the scale: a pull-back between shapes of areas `a_X`, `a_Y` carries
//! `√(a_Y/a_X)`, so `D^A ≈ (a_Y/a_X) I` for a similarity; normalise areas
//! first if that is not wanted.

use crate::types::FunctionalMap;
use faer::Mat;

/// Which shape difference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeDifferenceKind {
    /// `D^A = Cᵀ C`.
    Area,
    /// `D^C = Δ_X⁺ Cᵀ Δ_Y C`.
    Conformal,
}

/// A shape difference `D_{X,Y}` (`k_X × k_X`, acts on `L²(X)`).
#[derive(Clone, Debug)]
pub struct ShapeDifference {
    /// Which one.
    pub kind: ShapeDifferenceKind,
    /// The `k_X × k_X` matrix.
    pub matrix: Mat<f64>,
}

impl ShapeDifference {
    /// `D^A_{X,Y} = Cᵀ C`. Cost `O(k_Y k_X²)`.
    pub fn area(c: &FunctionalMap) -> Self {
        Self {
            kind: ShapeDifferenceKind::Area,
            matrix: c.c.transpose() * &c.c,
        }
    }

    /// `D^C_{X,Y} = Δ_X⁺ Cᵀ Δ_Y C` with `Δ_X = diag(evals_x)`,
    /// `Δ_Y = diag(evals_y)`; eigenvalues `≤ zero_tol · max|λ|` count as zero
    /// in the pseudo-inverse (default choice: `1e-9`).
    ///
    /// # Panics
    /// If `evals_x.len() < k_X` or `evals_y.len() < k_Y`.
    pub fn conformal(c: &FunctionalMap, evals_x: &[f64], evals_y: &[f64], zero_tol: f64) -> Self {
        let (k_y, k_x) = (c.k_to(), c.k_from());
        assert!(evals_x.len() >= k_x && evals_y.len() >= k_y);
        let lmax = evals_x[..k_x].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let dy_c = Mat::<f64>::from_fn(k_y, k_x, |i, j| evals_y[i] * c.c[(i, j)]);
        let mut m = c.c.transpose() * dy_c;
        for i in 0..k_x {
            let inv = if evals_x[i].abs() > zero_tol * lmax {
                1.0 / evals_x[i]
            } else {
                0.0
            };
            for j in 0..k_x {
                m[(i, j)] *= inv;
            }
        }
        Self {
            kind: ShapeDifferenceKind::Conformal,
            matrix: m,
        }
    }

    /// `‖D − P‖_F` where `P` is the identity (area) or the identity with the
    /// kernel rows of `Δ_X` removed (conformal, as detected from zero rows).
    /// 0 for an isometry.
    pub fn deviation_from_identity(&self) -> f64 {
        let k = self.matrix.nrows();
        let mut s = 0.0;
        for i in 0..k {
            let zero_row = (0..k).all(|j| self.matrix[(i, j)] == 0.0);
            for j in 0..k {
                let target = if i == j && !(self.kind == ShapeDifferenceKind::Conformal && zero_row)
                {
                    1.0
                } else {
                    0.0
                };
                s += (self.matrix[(i, j)] - target).powi(2);
            }
        }
        s.sqrt()
    }
}
