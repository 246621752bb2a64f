//! A consistent latent basis for the collection (\[WHG13\], \[HWG14\]).

use crate::collection::ShapeCollection;
use crate::quadratic::consistency_form;
use crate::ConsistencyError;
use dec_operators::sym_eig;
use faer::Par;

/// Latent functions: `(inconsistencies, coefficients[t][shape][r])`.
pub type LatentFunctions = (Vec<f64>, Vec<Vec<Vec<f64>>>);

/// The `k` most map-consistent functions of the collection: the smallest
/// eigenvectors of `W^C` (eq. 17), each split into one `m`-vector per shape.
/// `latent[t][i]` are the coefficients of latent function `t` on shape `i`;
/// the returned eigenvalues (ascending) are their inconsistencies
/// `Σ_{i≠j} ‖C_ij f_i − f_j‖²` under the unit-norm constraint.
///
/// # Errors
/// Eigen-decomposition failure.
pub fn latent_basis(col: &ShapeCollection, k: usize) -> Result<LatentFunctions, ConsistencyError> {
    let m = col.m;
    let n = col.len();
    let (mu, v) = sym_eig(consistency_form(&col.maps, m).as_ref(), Par::Seq)
        .ok_or(ConsistencyError::EigenFailed)?;
    let k = k.min(n * m);
    let funcs = (0..k)
        .map(|t| {
            (0..n)
                .map(|i| (0..m).map(|r| v[(i * m + r, t)]).collect())
                .collect()
        })
        .collect();
    Ok((mu[..k].to_vec(), funcs))
}
