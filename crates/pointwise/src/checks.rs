//! Input validation shared by the recovery methods.

use crate::error::{check_finite, PointwiseError};
use faer::MatRef;
use spectral_basis::LbBasis;

/// Checks `C_{M,N}` (`k_N × k_M`) against the two bases and for finiteness.
pub(crate) fn check_fmap_and_bases(
    c_mn: MatRef<'_, f64>,
    basis_m: &LbBasis,
    basis_n: &LbBasis,
) -> Result<(), PointwiseError> {
    if c_mn.nrows() == 0 || c_mn.ncols() == 0 {
        return Err(PointwiseError::Empty {
            what: "functional map C_{M,N}",
        });
    }
    if basis_m.n_vertices() == 0 || basis_n.n_vertices() == 0 {
        return Err(PointwiseError::Empty {
            what: "basis (no vertices)",
        });
    }
    if c_mn.ncols() > basis_m.k() {
        return Err(PointwiseError::BasisTooSmall {
            what: "C_{M,N} columns (basis on M)",
            needed: c_mn.ncols(),
            available: basis_m.k(),
        });
    }
    if c_mn.nrows() > basis_n.k() {
        return Err(PointwiseError::BasisTooSmall {
            what: "C_{M,N} rows (basis on N)",
            needed: c_mn.nrows(),
            available: basis_n.k(),
        });
    }
    for (b, what) in [(basis_m, "mass of M"), (basis_n, "mass of N")] {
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
    check_finite(c_mn, "functional map C_{M,N}")?;
    check_finite(basis_m.vectors.as_ref(), "basis Φ_M")?;
    check_finite(basis_n.vectors.as_ref(), "basis Φ_N")?;
    Ok(())
}
