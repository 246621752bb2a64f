//! The data shared by all three estimation methods: descriptor
//! coefficients and eigenvalues of both shapes, plus validated weights.

use crate::CoupledError;
use faer::{Mat, MatRef};

/// Descriptors and spectra of a shape pair.
///
/// - `f`: `k₁ × d`, spectral coefficients of `d` descriptors on shape 1
///   (`F = Φ₁ᵀ A₁ D₁`);
/// - `g`: `k₂ × d`, the same descriptors on shape 2 (column `c` of `g`
///   corresponds to column `c` of `f`);
/// - `lambda_1` (`k₁`), `lambda_2` (`k₂`): the diagonals of `Δ₁`, `Δ₂`.
///
/// Maps: `C₁₂ = C_{1,2} : L²(1) → L²(2)` is `k₂ × k₁` (want `C₁₂ F ≈ G`),
/// `C₂₁` is `k₁ × k₂` (want `C₂₁ G ≈ F`).
#[derive(Clone, Copy, Debug)]
pub struct PairData<'a> {
    /// `F` (`k₁ × d`).
    pub f: MatRef<'a, f64>,
    /// `G` (`k₂ × d`).
    pub g: MatRef<'a, f64>,
    /// Eigenvalues of shape 1 (`k₁`).
    pub lambda_1: &'a [f64],
    /// Eigenvalues of shape 2 (`k₂`).
    pub lambda_2: &'a [f64],
}

impl<'a> PairData<'a> {
    /// Validates sizes and finiteness.
    ///
    /// # Errors
    /// [`CoupledError::DimensionMismatch`], [`CoupledError::NonFinite`].
    pub fn new(
        f: MatRef<'a, f64>,
        g: MatRef<'a, f64>,
        lambda_1: &'a [f64],
        lambda_2: &'a [f64],
    ) -> Result<Self, CoupledError> {
        dim("G columns (descriptor count d)", f.ncols(), g.ncols())?;
        dim("lambda_1 (k1 = F rows)", f.nrows(), lambda_1.len())?;
        dim("lambda_2 (k2 = G rows)", g.nrows(), lambda_2.len())?;
        finite(f, "F")?;
        finite(g, "G")?;
        if !lambda_1.iter().chain(lambda_2).all(|x| x.is_finite()) {
            return Err(CoupledError::NonFinite {
                what: "eigenvalues",
            });
        }
        Ok(Self {
            f,
            g,
            lambda_1,
            lambda_2,
        })
    }

    /// `k₁`.
    pub fn k1(&self) -> usize {
        self.f.nrows()
    }

    /// `k₂`.
    pub fn k2(&self) -> usize {
        self.g.nrows()
    }

    /// Descriptor scale `s = (‖F‖²_F / k₁ + ‖G‖²_F / k₂) / 2`: the mean
    /// descriptor energy per basis function, the unit of the scale-free
    /// weights.
    pub fn descriptor_scale(&self) -> f64 {
        let nf = self.f.norm_l2().powi(2) / self.k1().max(1) as f64;
        let ng = self.g.norm_l2().powi(2) / self.k2().max(1) as f64;
        0.5 * (nf + ng)
    }
}

pub(crate) fn dim(what: &'static str, expected: usize, got: usize) -> Result<(), CoupledError> {
    if expected == got {
        Ok(())
    } else {
        Err(CoupledError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}

pub(crate) fn finite(m: MatRef<'_, f64>, what: &'static str) -> Result<(), CoupledError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(CoupledError::NonFinite { what });
            }
        }
    }
    Ok(())
}

/// `D_{ij} = (λ₂ᵢ − λ₁ⱼ)²` (`k₂ × k₁`): `‖Δ₂C − CΔ₁‖² = Σ D_{ij} C_{ij}²`.
pub(crate) fn commutator_weights(lambda_1: &[f64], lambda_2: &[f64]) -> Mat<f64> {
    Mat::from_fn(lambda_2.len(), lambda_1.len(), |i, j| {
        (lambda_2[i] - lambda_1[j]).powi(2)
    })
}
