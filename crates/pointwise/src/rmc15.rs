//! Baseline "RMC15": probabilistic pointwise recovery in the spectral
//! embedding, after Rodolà, Möller & Cremers, *Point-wise map recovery and
//! refinement from functional correspondence* (VMV 2015).
//!
//! Our reading (no public code; see `docs/RMC15.md` for the derivation and
//! the deviations): the rows `y_j = Φ_Y[j, :k_Y]` of Y are data points, the
//! images `C x_i` of the rows `x_i = Φ_X[i, :k_X]` of X are the centroids of
//! an isotropic Gaussian mixture with a uniform outlier component (weight
//! `w`), as in coherent point drift. EM alternates
//! - E-step: `P_ij ∝ exp(−‖y_j − C x_i‖²/(2σ²))`, normalised per `j` with the
//!   outlier term `(2πσ²)^{d/2} · w/(1−w) · n_X/n_Y` (`d = k_Y`), truncated
//!   to the `candidates` nearest centroids of each `y_j` (sparse);
//! - M-step: `C ← argmin Σ P_ij ‖y_j − C x_i‖² + λ‖C − C₀‖²_F` (regularised
//!   least squares towards the input map, or orthogonal Procrustes when
//!   `CᵀC = I` is imposed) and `σ² ← Σ P_ij ‖y_j − C x_i‖² / (d Σ P_ij)`.
//!
//! The output map is `T̂(j) = argmax_i P_ij` for the final `C` (= nearest
//! centroid). Direction: input `C_{X,Y}` (`k_Y × k_X`), output `T̂ : Y → X`.

use crate::checks::check_fmap_and_bases;
use crate::dense::mul;
use crate::error::PointwiseError;
use crate::search::{knn_rows, nearest_rows};
use faer::{Mat, Par, Side};
use fmap_core::{FunctionalMap, PointMap};
use spectral_basis::LbBasis;

/// How the M-step updates `C`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rmc15Update {
    /// `C = argmin Σ P_ij‖y_j − C x_i‖² + λ·(Σ P_ij)·‖C − C₀‖²_F`; the
    /// value is the relative weight `λ` (dimensionless).
    Regularised(f64),
    /// `C = argmin Σ P_ij‖y_j − C x_i‖²` subject to `CᵀC = I` (needs
    /// `k_Y ≥ k_X`): orthogonal Procrustes on `Σ P_ij y_j x_iᵀ`.
    Orthogonal,
}

/// Parameters of [`rmc15`].
#[derive(Clone, Debug, PartialEq)]
pub struct Rmc15Params {
    /// EM iterations (the paper of Huang & Ovsjanikov used 10). Default 10.
    pub iterations: usize,
    /// Uniform outlier weight `w ∈ [0, 1)`. Default 0: CPD's outlier
    /// constant `(2πσ²)^{d/2}·w/(1−w)·n_X/n_Y` is not scale free, and at
    /// `d = k_Y = 60` with the initial `σ²` it exceeds every Gaussian term
    /// (all points start as outliers); measured on cat ← lion (60 × 60 GT
    /// map): mean geodesic error 0.0200 with `w = 0`, 0.0225 with `w = 0.1`
    /// (NN: 0.0244).
    pub outlier_weight: f64,
    /// Nearest centroids kept per data point (sparse E-step). Default 10.
    pub candidates: usize,
    /// M-step variant. Default `Regularised(1e-2)`.
    pub update: Rmc15Update,
    /// Parallelism of the candidate searches. Default `Par::Seq`.
    pub par: Par,
}

impl Default for Rmc15Params {
    fn default() -> Self {
        Self {
            iterations: 10,
            outlier_weight: 0.0,
            candidates: 10,
            update: Rmc15Update::Regularised(1e-2),
            par: Par::Seq,
        }
    }
}

/// Output of [`rmc15`].
#[derive(Clone, Debug)]
pub struct Rmc15Result {
    /// Recovered `T̂ : Y → X` (`target[y] = x`).
    pub map: PointMap,
    /// Refined `C_{X,Y}` (`k_Y × k_X`).
    pub c: Mat<f64>,
    /// `σ²` after each iteration (`iterations + 1` entries; the first is the
    /// initial value).
    pub sigma2: Vec<f64>,
}

/// RMC15 recovery of `T : Y → X` from `C_{X,Y}` (see module docs).
///
/// # Errors
/// Input errors as [`crate::nn_recovery`];
/// [`PointwiseError::DimensionMismatch`] for `candidates == 0`, `w ∉ [0,1)`
/// or `Orthogonal` with `k_Y < k_X`; [`PointwiseError::Decomposition`] if
/// the M-step's small dense solve fails.
///
/// # Performance
/// Per iteration O(n_Y·n_X·k_Y) for the candidate search (blocked GEMM) and
/// O(n_Y·K·k_Y + (n_Y + n_X)·k_X·k_Y) for the E and M steps.
pub fn rmc15(
    c_xy: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    params: &Rmc15Params,
) -> Result<Rmc15Result, PointwiseError> {
    let c0 = c_xy.c.as_ref();
    check_fmap_and_bases(c0, basis_x, basis_y)?;
    let (k_y, k_x) = (c0.nrows(), c0.ncols());
    let (n_x, n_y) = (basis_x.n_vertices(), basis_y.n_vertices());
    let kk = params.candidates.min(n_x);
    if kk == 0 {
        return Err(PointwiseError::DimensionMismatch {
            what: "RMC15 candidates (≥ 1)",
            expected: 1,
            got: 0,
        });
    }
    let w = params.outlier_weight;
    if !(0.0..1.0).contains(&w) {
        return Err(PointwiseError::NonFinite {
            what: "RMC15 outlier weight (must be in [0, 1))",
        });
    }
    if params.update == Rmc15Update::Orthogonal && k_y < k_x {
        return Err(PointwiseError::DimensionMismatch {
            what: "RMC15 orthogonal update needs k_Y ≥ k_X",
            expected: k_x,
            got: k_y,
        });
    }
    let x = basis_x.truncated(k_x);
    let y = basis_y.truncated(k_y);
    let d = k_y as f64;
    let log_ratio = if w > 0.0 {
        (w / (1.0 - w)).ln() + (n_x as f64 / n_y as f64).ln()
    } else {
        f64::NEG_INFINITY
    };
    let mut c = c0.to_owned();
    let mut sigma2_hist = Vec::with_capacity(params.iterations + 1);
    let mut sigma2 = f64::NAN;
    for it in 0..params.iterations {
        let centroids = mul(x, c.transpose(), params.par); // n_X × k_Y
        let (idx, d2) = knn_rows(centroids.as_ref(), y, kk, params.par);
        if it == 0 {
            let mean = d2.iter().sum::<f64>() / d2.len() as f64;
            sigma2 = (mean / d).max(1e-300);
            sigma2_hist.push(sigma2);
        }
        // E-step (log domain).
        let log_out = 0.5 * d * (2.0 * std::f64::consts::PI * sigma2).ln() + log_ratio;
        let mut p = vec![0.0f64; n_y * kk];
        for j in 0..n_y {
            let row = &d2[j * kk..(j + 1) * kk];
            let mut m = log_out;
            for &dd in row {
                m = m.max(-dd / (2.0 * sigma2));
            }
            let mut z = (log_out - m).exp();
            for (s, &dd) in row.iter().enumerate() {
                let e = (-dd / (2.0 * sigma2) - m).exp();
                p[j * kk + s] = e;
                z += e;
            }
            for s in 0..kk {
                p[j * kk + s] /= z;
            }
        }
        // M-step: B = Σ P_ij y_j x_iᵀ = Yᵀ X̄, A = Σ P_ij x_i x_iᵀ = Xᵀ diag(colsum) X.
        let mut xbar = Mat::<f64>::zeros(n_y, k_x);
        let mut colsum = vec![0.0f64; n_x];
        for j in 0..n_y {
            for s in 0..kk {
                let i = idx[j * kk + s] as usize;
                let pij = p[j * kk + s];
                colsum[i] += pij;
                for q in 0..k_x {
                    xbar[(j, q)] += pij * x[(i, q)];
                }
            }
        }
        let np: f64 = colsum.iter().sum();
        let b = mul(y.transpose(), xbar.as_ref(), params.par); // k_Y × k_X
        c = match params.update {
            Rmc15Update::Orthogonal => {
                let svd = b.thin_svd().map_err(|_| PointwiseError::Decomposition {
                    what: "SVD (RMC15 Procrustes)",
                })?;
                svd.U() * svd.V().transpose()
            }
            Rmc15Update::Regularised(lambda) => {
                let wx = Mat::<f64>::from_fn(n_x, k_x, |i, q| colsum[i] * x[(i, q)]);
                let lam = lambda * np.max(1e-300);
                let mut a = mul(x.transpose(), wx.as_ref(), params.par);
                for q in 0..k_x {
                    a[(q, q)] += lam;
                }
                let rhs = Mat::<f64>::from_fn(k_y, k_x, |r, q| b[(r, q)] + lam * c0[(r, q)]);
                // C A = rhs  ⇔  A Cᵀ = rhsᵀ (A symmetric positive definite).
                let llt = a
                    .llt(Side::Lower)
                    .map_err(|_| PointwiseError::Decomposition {
                        what: "Cholesky (RMC15 M-step)",
                    })?;
                let ct = faer::linalg::solvers::Solve::solve(&llt, rhs.transpose());
                ct.transpose().to_owned()
            }
        };
        // σ² with the new C over the same sparse responsibilities.
        let centroids = mul(x, c.transpose(), params.par);
        let mut acc = 0.0;
        for j in 0..n_y {
            for s in 0..kk {
                let i = idx[j * kk + s] as usize;
                let mut dd = 0.0;
                for r in 0..k_y {
                    dd += (y[(j, r)] - centroids[(i, r)]).powi(2);
                }
                acc += p[j * kk + s] * dd;
            }
        }
        sigma2 = (acc / (d * np.max(1e-300))).max(1e-12 * sigma2_hist[0]);
        sigma2_hist.push(sigma2);
    }
    let centroids = mul(x, c.transpose(), params.par);
    let target = nearest_rows(centroids.as_ref(), y, params.par);
    Ok(Rmc15Result {
        map: PointMap {
            target,
            n_target: n_x,
        },
        c,
        sigma2: sigma2_hist,
    })
}
