//! Input validation shared by the public entry points.

use crate::AdjointError;
use faer::MatRef;

/// `Err(NonFinite)` if any entry of `m` is NaN or infinite.
pub(crate) fn finite(m: MatRef<'_, f64>, what: &'static str) -> Result<(), AdjointError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(AdjointError::NonFinite { what });
            }
        }
    }
    Ok(())
}

/// `Err(NonFinite)` if any entry of `v` is NaN or infinite.
pub(crate) fn finite_slice(v: &[f64], what: &'static str) -> Result<(), AdjointError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(AdjointError::NonFinite { what })
    }
}

/// `Err(DimensionMismatch)` unless `got == expected`.
pub(crate) fn dim(what: &'static str, expected: usize, got: usize) -> Result<(), AdjointError> {
    if expected == got {
        Ok(())
    } else {
        Err(AdjointError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}
