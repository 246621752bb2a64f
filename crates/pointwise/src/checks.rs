//! Input validation shared by the recovery methods.

use crate::error::{check_finite, PointwiseError};
use faer::MatRef;
use spectral_basis::LbBasis;

/// Checks `C_{X,Y}` (`k_Y × k_X`) against the two bases and for finiteness.
pub(crate) fn check_fmap_and_bases(
    c_xy: MatRef<'_, f64>,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
) -> Result<(), PointwiseError> {
    if c_xy.nrows() == 0 || c_xy.ncols() == 0 {
        return Err(PointwiseError::Empty {
            what: "functional map C_{X,Y}",
        });
    }
    if basis_x.n_vertices() == 0 || basis_y.n_vertices() == 0 {
        return Err(PointwiseError::Empty {
            what: "basis (no vertices)",
        });
    }
    if c_xy.ncols() > basis_x.k() {
        return Err(PointwiseError::BasisTooSmall {
            what: "C_{X,Y} columns (basis on X)",
            needed: c_xy.ncols(),
            available: basis_x.k(),
        });
    }
    if c_xy.nrows() > basis_y.k() {
        return Err(PointwiseError::BasisTooSmall {
            what: "C_{X,Y} rows (basis on Y)",
            needed: c_xy.nrows(),
            available: basis_y.k(),
        });
    }
    for (b, what) in [(basis_x, "mass of X"), (basis_y, "mass of Y")] {
        if b.mass.len() != b.n_vertices() {
            return Err(PointwiseError::DimensionMismatch {
                what,
                expected: b.n_vertices(),
                got: b.mass.len(),
            });
        }
        if b.mass.iter().any(|m| !m.is_finite() || *m <= 0.0) {
            return Err(PointwiseError::NonFinite { what });
        }
    }
    check_finite(c_xy, "functional map C_{X,Y}")?;
    check_finite(basis_x.vectors.as_ref(), "basis Φ_X")?;
    check_finite(basis_y.vectors.as_ref(), "basis Φ_Y")?;
    Ok(())
}
