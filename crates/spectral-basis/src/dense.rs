//! Dense reference eigensolver for small meshes and test oracles.

use crate::basis::LbBasis;
use crate::error::SpectralError;
use crate::mass::MassRef;
use crate::sign_rule::apply_sign_rule;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::sparse::SparseColMat;
use faer::{Mat, Par};

pub use dec_operators::sym_eig;

/// Solves `W φ = λ A φ` densely for a diagonal `A` and returns the smallest
/// `k` eigenpairs, A-orthonormal. Cost O(n³) time, O(n²) memory: use only for
/// `n` up to a few thousand (tests, oracles).
///
/// Reduction: `T = A^{-1/2} W A^{-1/2}`, `φ = A^{-1/2} u`. Signs follow the
/// crate's rule ([`crate::sign_rule`]: third moment `Σ a_i φ_i³ > 0`, else
/// largest entry positive), the same as [`crate::eigsh()`].
///
/// # Panics
/// If sizes mismatch, `k > n`, or the dense EVD fails (non-finite input).
pub fn eigs_dense(w: &Mat<f64>, mass: &[f64], k: usize) -> LbBasis {
    let n = mass.len();
    assert_eq!(w.nrows(), n);
    assert!(k <= n);
    let s: Vec<f64> = mass.iter().map(|m| 1.0 / m.sqrt()).collect();
    let t = Mat::<f64>::from_fn(n, n, |i, j| s[i] * 0.5 * (w[(i, j)] + w[(j, i)]) * s[j]);
    let (vals, u) = sym_eig(t.as_ref(), Par::Seq).expect("dense EVD converges");
    let mut vectors = Mat::<f64>::from_fn(n, k, |i, j| s[i] * u[(i, j)]);
    apply_sign_rule(&mut vectors, mass);
    LbBasis {
        eigenvalues: (0..k).map(|j| vals[j]).collect(),
        vectors,
        mass: mass.to_vec(),
    }
}

/// Cholesky factor `L` (lower triangular, upper part zero) of a symmetric
/// positive definite `a` (`n × n`, lower triangle read), with the given
/// parallelism; `None` if `a` is not numerically SPD. Cost O(n³/3).
pub(crate) fn llt_lower(mut a: Mat<f64>, par: Par) -> Option<Mat<f64>> {
    use faer::linalg::cholesky::llt::factor::{
        cholesky_in_place, cholesky_in_place_scratch, LltRegularization,
    };
    let n = a.nrows();
    let mut mem = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, par, Default::default()));
    cholesky_in_place(
        a.as_mut(),
        LltRegularization::default(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .ok()?;
    for j in 0..n {
        for i in 0..j {
            a[(i, j)] = 0.0;
        }
    }
    Some(a)
}

/// Dense generalised solve for sparse `W` and diagonal or sparse `A`
/// (`n × n`): returns the `k` smallest eigenvalues and `A`-orthonormal
/// vectors (`n × k`, signs not yet fixed). Reduction by Cholesky
/// `A = LLᵀ`, `C = L⁻¹WL⁻ᵀ`, `φ = L⁻ᵀu`. Cost O(n³).
///
/// # Errors
/// [`SpectralError::SingularMass`] if `A` is not positive definite,
/// [`SpectralError::DenseEvd`] if the EVD fails.
pub fn eigs_dense_general(
    w: &SparseColMat<usize, f64>,
    a: MassRef<'_>,
    k: usize,
) -> Result<(Vec<f64>, Mat<f64>), SpectralError> {
    let n = w.nrows();
    let wd = w.to_dense();
    let wd = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (wd[(i, j)] + wd[(j, i)]));
    match a {
        MassRef::Diagonal(d) => {
            let s: Vec<f64> = d.iter().map(|m| 1.0 / m.sqrt()).collect();
            let t = Mat::<f64>::from_fn(n, n, |i, j| s[i] * wd[(i, j)] * s[j]);
            let (vals, u) = sym_eig(t.as_ref(), Par::Seq).ok_or(SpectralError::DenseEvd)?;
            Ok((
                (0..k).map(|j| vals[j]).collect(),
                Mat::from_fn(n, k, |i, j| s[i] * u[(i, j)]),
            ))
        }
        MassRef::Sparse(am) => {
            let ad = am.to_dense();
            let ad = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (ad[(i, j)] + ad[(j, i)]));
            let l = llt_lower(ad, Par::Seq).ok_or(SpectralError::SingularMass {
                vertex: 0,
                mass: f64::NAN,
            })?;
            let l = l.as_ref();
            let mut x = wd.clone();
            solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
            let mut c = x.transpose().to_owned();
            solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
            let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
            let (vals, u) = sym_eig(c.as_ref(), Par::Seq).ok_or(SpectralError::DenseEvd)?;
            let mut phi = u.subcols(0, k).to_owned();
            solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
            Ok(((0..k).map(|j| vals[j]).collect(), phi))
        }
    }
}
