//! The workspace's one dense symmetric eigendecomposition (explicit
//! parallelism), in the lowest numeric crate so that every crate above can
//! use it (spectral-basis re-exports it as `spectral_basis::sym_eig`).

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::{Mat, MatRef, Par};

/// Eigen-decomposition of a symmetric `h` (`n × n`, lower triangle read)
/// with the given parallelism (faer's `Mat::self_adjoint_eigen` uses the
/// global setting, all cores by default, and spawns rayon's pool on first
/// use): eigenvalues ascending and the orthonormal eigenvectors as the
/// columns of an `n × n` matrix. `None` if the EVD fails (non-finite input).
/// The workspace's one dense symmetric EVD: every crate calls this (the
/// `k × k` kernels with `Par::Seq`). Cost O(n³), one `n × n` allocation plus
/// faer's scratch.
///
/// ```
/// let h = faer::mat![[2.0, 1.0], [1.0, 2.0]];
/// let (vals, vecs) = dec_operators::sym_eig(h.as_ref(), faer::Par::Seq).unwrap();
/// assert!((vals[0] - 1.0).abs() < 1e-14 && (vals[1] - 3.0).abs() < 1e-14);
/// assert!((vecs[(0, 1)].abs() - 0.5f64.sqrt()).abs() < 1e-14);
/// ```
pub fn sym_eig(h: MatRef<'_, f64>, par: Par) -> Option<(Vec<f64>, Mat<f64>)> {
    let n = h.nrows();
    let mut s = Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    let mut mem = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
        n,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    ));
    self_adjoint_evd(
        h,
        s.as_mut(),
        Some(u.as_mut()),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .ok()?;
    let vals = s.column_vector();
    Some(((0..n).map(|i| vals[i]).collect(), u))
}
