//! The pairwise baselines of Section 6.1: eigenfunctions of shape difference
//! operators (\[ROA*13\], \[OBCCG13\]).

use crate::collection::ShapeCollection;
use crate::quadratic::InnerProduct;
use crate::ConsistencyError;
use dec_operators::sym_eig;
use faer::{Mat, Par};

/// Highlight functions of one shape difference operator on its base shape.
#[derive(Clone, Debug)]
pub struct ShapeDifferenceModes {
    /// Eigenvalues, descending (largest area expansion / conformal
    /// distortion first).
    pub eigenvalues: Vec<f64>,
    /// `coefficients[t]`: `m` spectral coefficients of mode `t` on the base
    /// shape.
    pub coefficients: Vec<Vec<f64>>,
}

/// Eigen-decomposition of the shape difference `D_{i,j}` with base shape `S_i`,
/// for the map `C_ij : L²(S_i) → L²(S_j)` of the collection.
///
/// - Area (\[ROA*13\]): `D^A = C_ijᵀ C_ij`, defined by
///   `h_i(f, D g) = h_j(C f, C g)` in the A-orthonormal LB basis.
/// - Conformal: `D^C = Δ_i⁺ C_ijᵀ Δ_j C_ij`, from the H¹ inner products
///   `fᵀ Δ g`; it is self-adjoint for `Δ_i`, so we decompose the symmetric
///   `Δ_i^{+1/2} C_ijᵀ Δ_j C_ij Δ_i^{+1/2}` and map the vectors back.
///
/// Returns every mode, descending. Eq. 11's functional `E_M` is the Rayleigh
/// quotient of `D^A`, so the first modes are the paper's highlighted
/// functions of Figures 4 and 6.
///
/// # Errors
/// Eigen-decomposition failure.
pub fn shape_difference_modes(
    col: &ShapeCollection,
    i: usize,
    j: usize,
    ip: InnerProduct,
) -> Result<ShapeDifferenceModes, ConsistencyError> {
    let m = col.m;
    let c = &col.maps[i][j];
    let (sym, back): (Mat<f64>, Vec<f64>) = match ip {
        InnerProduct::Area => (c.transpose() * c, vec![1.0; m]),
        InnerProduct::Conformal => {
            let li = col.eigenvalues(i);
            let lj = col.eigenvalues(j);
            let top = li.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
            let s: Vec<f64> = li
                .iter()
                .map(|&l| {
                    if l.abs() > adjoint::PINV_REL_TOL * top {
                        1.0 / l.sqrt()
                    } else {
                        0.0
                    }
                })
                .collect();
            let dc = Mat::<f64>::from_fn(m, m, |a, b| lj[a] * c[(a, b)]);
            let core = c.transpose() * dc;
            (Mat::from_fn(m, m, |a, b| s[a] * core[(a, b)] * s[b]), s)
        }
    };
    let sym = Mat::from_fn(m, m, |a, b| 0.5 * (sym[(a, b)] + sym[(b, a)]));
    let (vals, vecs) = sym_eig(sym.as_ref(), Par::Seq).ok_or(ConsistencyError::EigenFailed)?;
    let mut eigenvalues = Vec::with_capacity(m);
    let mut coefficients = Vec::with_capacity(m);
    for t in (0..m).rev() {
        eigenvalues.push(vals[t]);
        coefficients.push((0..m).map(|r| back[r] * vecs[(r, t)]).collect());
    }
    Ok(ShapeDifferenceModes {
        eigenvalues,
        coefficients,
    })
}
