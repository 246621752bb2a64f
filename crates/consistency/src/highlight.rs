//! Algorithm 1: functions consistent under the maps but least consistent
//! under their adjoints highlight the jointly deformed regions.

use crate::collection::ShapeCollection;
use crate::quadratic::{adjoint_table, consistency_form, InnerProduct};
use crate::ConsistencyError;
use dec_operators::sym_eig;
use faer::{Mat, Par};

/// How the ε threshold of Algorithm 1 step (2) is chosen.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EpsilonRule {
    /// Automatic, in a dimensionless unit (the default): keep the functions
    /// whose **relative** map inconsistency is at most `tol`,
    ///
    /// ```text
    /// Σ_{i≠j} ‖C_ij f_i − f_j‖² / Σ_{i≠j} ‖f_j‖² = μ / (n − 1) ≤ tol²
    /// ```
    ///
    /// (for unit `f`, `Σ_{i≠j} ‖f_j‖² = n − 1`), i.e. `ε = tol² (n − 1)`;
    /// `k` is clamped to `[min(min_k, m), m]`. This is the paper's "largest
    /// value smaller than the k-th eigenvalue at which a significant
    /// deviation from zero occurs" (§8.1) with "significant" fixed once as
    /// an RMS transport error of `tol` (default 0.1 = 10 %), independent of
    /// the dataset, the number of shapes and the mesh scale.
    RelativeResidual {
        /// RMS relative residual allowed (default 0.1).
        tol: f64,
        /// Smallest admissible subspace dimension (default 10).
        min_k: usize,
    },
    /// The largest gap in the low spectrum of `W^C`. Among the smallest
    /// `m + 1` eigenvalues `μ_0 ≤ … ≤ μ_m` (normalised by the largest
    /// eigenvalue), pick `k ∈ [min_k, m]` maximising `μ_k − μ_{k−1}` and set
    /// `ε = μ_{k−1}`, so `F` has `k` columns.
    ///
    /// Caveat: with truncated bases the eigenvalues rise smoothly from ≈ 0
    /// to the inconsistent level `2n` near index `m`, so the largest step is
    /// usually the last one and this rule keeps (almost) all of `R^m`,
    /// including band-edge functions that are inconsistent under the maps
    /// themselves; their `V^X` scores then dominate the highlights (seen on
    /// TOSCA horses, k = 60 of 60, and FAUST, k = 55). Kept for comparison.
    LargestGap {
        /// Smallest admissible subspace dimension (default 10).
        min_k: usize,
    },
    /// A fixed ε (in the units of `W^C`'s eigenvalues).
    Fixed(f64),
    /// Take exactly the `k` smallest eigenvectors.
    Count(usize),
}

impl Default for EpsilonRule {
    fn default() -> Self {
        EpsilonRule::RelativeResidual {
            tol: 0.1,
            min_k: 10,
        }
    }
}

/// Settings of Algorithm 1.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub struct HighlightOptions {
    /// Inner product of the adjoints (default area, the paper's Algorithm 1).
    pub inner_product: InnerProduct,
    /// ε rule (default [`EpsilonRule::RelativeResidual`] with `tol = 0.1`,
    /// `min_k = 10`).
    pub epsilon: EpsilonRule,
    /// How many highlight functions to return, largest inconsistency first
    /// (default 5, as in the paper's Figure 7).
    pub n_functions: usize,
}

impl Default for HighlightOptions {
    fn default() -> Self {
        Self {
            inner_product: InnerProduct::Area,
            epsilon: EpsilonRule::default(),
            n_functions: 5,
        }
    }
}

/// Result of Algorithm 1 on a collection.
#[derive(Clone, Debug)]
pub struct Highlights {
    /// All eigenvalues of `W^C`, ascending (`n·m` values).
    pub wc_spectrum: Vec<f64>,
    /// The ε actually used.
    pub epsilon: f64,
    /// Dimension `k` of the map-consistent subspace `F` (`nm × k`).
    pub k: usize,
    /// Eigenvalues of `Fᵀ V^X F`, **descending** (the inconsistency under the
    /// adjoints of each highlight function; `k` values).
    pub scores: Vec<f64>,
    /// `map_inconsistency[t] = (F b_t)ᵀ W^C (F b_t) ≤ ε`: how inconsistent
    /// highlight function `t` is under the maps themselves (compare with
    /// `scores[t]`; a highlight is informative when its score is well above
    /// this). One value per returned function.
    pub map_inconsistency: Vec<f64>,
    /// `coefficients[t]` is `F b_t` split per shape: `coefficients[t][i]` has
    /// the `m` spectral coefficients of highlight function `t` on shape `i`
    /// (`t < n_functions`). Unit norm over the whole collection.
    pub coefficients: Vec<Vec<Vec<f64>>>,
}

impl Highlights {
    /// Per-vertex values of highlight function `t` on shape `i` of `col`
    /// (`Φ_i f_i`, `n_vertices(i)` entries).
    pub fn vertex_values(&self, col: &ShapeCollection, t: usize, i: usize) -> Vec<f64> {
        let basis = &col.shapes[i].basis;
        let c = Mat::<f64>::from_fn(col.m, 1, |r, _| self.coefficients[t][i][r]);
        let v = basis.reconstruct(c.as_ref());
        (0..v.nrows()).map(|r| v[(r, 0)]).collect()
    }

    /// The paper's compact view on shape `i`: `f = Σ_t s_t f_t²` over the
    /// returned functions, with `s_t` their scores (§8.1, Figure 6).
    pub fn compact_view(&self, col: &ShapeCollection, i: usize) -> Vec<f64> {
        let mut acc = vec![0.0; col.shapes[i].basis.n_vertices()];
        for t in 0..self.coefficients.len() {
            let v = self.vertex_values(col, t, i);
            for (a, x) in acc.iter_mut().zip(v) {
                *a += self.scores[t] * x * x;
            }
        }
        acc
    }

    /// `vertex_fields(col)[t][i]` = [`Self::vertex_values`]`(col, t, i)`:
    /// every returned function on every shape.
    pub fn vertex_fields(&self, col: &ShapeCollection) -> Vec<Vec<Vec<f64>>> {
        (0..self.coefficients.len())
            .map(|t| {
                (0..col.len())
                    .map(|i| self.vertex_values(col, t, i))
                    .collect()
            })
            .collect()
    }

    /// [`Self::compact_view`] on every shape of `col`.
    pub fn compact_views(&self, col: &ShapeCollection) -> Vec<Vec<f64>> {
        (0..col.len()).map(|i| self.compact_view(col, i)).collect()
    }
}

/// Chooses the subspace dimension `k` from the ascending spectrum `mu` of
/// `W^C` (`n·m` values) by `rule`, for `n` shapes and basis size `m`.
/// Returns `(k, ε)` with `1 ≤ k ≤ mu.len()`. Cost O(m).
///
/// # Panics
/// If `mu` is empty.
pub fn choose_epsilon(mu: &[f64], n: usize, m: usize, rule: EpsilonRule) -> (usize, f64) {
    let total = mu.len();
    assert!(total > 0, "empty spectrum");
    match rule {
        EpsilonRule::RelativeResidual { tol, min_k } => {
            let eps = tol * tol * n.saturating_sub(1).max(1) as f64;
            let hi = m.clamp(1, total);
            let lo = min_k.clamp(1, hi);
            let k = mu.iter().take(hi).take_while(|&&v| v <= eps).count();
            if k < lo {
                // Fewer than `min_k` functions pass: take `min_k` and report
                // the ε that admits them.
                (lo, mu[lo - 1])
            } else {
                (k, eps)
            }
        }
        EpsilonRule::Fixed(eps) => {
            let k = mu.iter().take_while(|&&v| v <= eps).count().max(1);
            (k, eps)
        }
        EpsilonRule::Count(k) => {
            let k = k.clamp(1, total);
            (k, mu[k - 1])
        }
        EpsilonRule::LargestGap { min_k } => {
            let top = mu
                .last()
                .copied()
                .unwrap_or(1.0)
                .abs()
                .max(f64::MIN_POSITIVE);
            let hi = m.min(total - 1).max(1);
            let lo = min_k.clamp(1, hi);
            let mut best = (lo, f64::NEG_INFINITY);
            for k in lo..=hi {
                let gap = (mu[k] - mu[k - 1]) / top;
                if gap > best.1 {
                    best = (k, gap);
                }
            }
            (best.0, mu[best.0 - 1])
        }
    }
}

/// Algorithm 1 of the paper on a shape collection.
///
/// 1. `X_ij` = adjoint of `C_ji` (area: `C_jiᵀ`; conformal: `Δ_j⁺ C_jiᵀ Δ_i`).
/// 2. `W^C` (eq. 17); `F` = its eigenvectors with eigenvalue ≤ ε (`nm × k`).
/// 3. `V^X` (eq. 16); eigenvectors `b_t` of `Fᵀ V^X F`, descending.
/// 4. Highlight function `t` is `F b_t`, split into one function per shape.
///
/// # Errors
/// Propagates adjoint errors (NaN) and eigen-decomposition failures.
///
/// # Performance
/// Two dense symmetric eigen-decompositions of size `nm` plus
/// O(n² m³) assembly: 10 shapes × m = 60 (600 × 600) take well under a
/// second.
pub fn highlight_deformations(
    col: &ShapeCollection,
    opts: &HighlightOptions,
) -> Result<Highlights, ConsistencyError> {
    let n = col.len();
    // The conformal inner product lives on H¹₀ (functions modulo constants):
    // its adjoint annihilates the constant mode, so for it the constant
    // coefficient (index 0 of every LB basis) is removed from the problem and
    // the returned coefficients have 0 there.
    let skip = usize::from(opts.inner_product == InnerProduct::Conformal);
    let m = col.m - skip;
    let crop = |t: &[Vec<Mat<f64>>]| -> Vec<Vec<Mat<f64>>> {
        t.iter()
            .map(|row| {
                row.iter()
                    .map(|c| c.as_ref().submatrix(skip, skip, m, m).to_owned())
                    .collect()
            })
            .collect()
    };
    let wc = consistency_form(&crop(&col.maps), m);
    let (mu, vecs) = sym_eig(wc.as_ref(), Par::Seq).ok_or(ConsistencyError::EigenFailed)?;
    let (k, epsilon) = choose_epsilon(&mu, n, m, opts.epsilon);
    let f = vecs.as_ref().subcols(0, k).to_owned();
    let evals: Vec<&[f64]> = (0..n).map(|i| col.eigenvalues(i)).collect();
    let x = crop(&adjoint_table(&col.maps, &evals, opts.inner_product)?);
    let vx = consistency_form(&x, m);
    let reduced = f.transpose() * &vx * &f;
    let reduced = Mat::from_fn(k, k, |a, b| 0.5 * (reduced[(a, b)] + reduced[(b, a)]));
    let (s, b) = sym_eig(reduced.as_ref(), Par::Seq).ok_or(ConsistencyError::EigenFailed)?;
    let n_out = opts.n_functions.min(k);
    let mut scores = s.clone();
    scores.reverse();
    let mut coefficients = Vec::with_capacity(n_out);
    let mut map_inconsistency = Vec::with_capacity(n_out);
    for t in 0..n_out {
        let col_idx = k - 1 - t;
        let bt = b.as_ref().subcols(col_idx, 1);
        map_inconsistency.push((0..k).map(|c| bt[(c, 0)] * bt[(c, 0)] * mu[c]).sum());
        let g = &f * bt;
        // Sign rule: the entry of largest magnitude is positive.
        let mut big = 0.0f64;
        for r in 0..g.nrows() {
            if g[(r, 0)].abs() > big.abs() {
                big = g[(r, 0)];
            }
        }
        let sign = if big < 0.0 { -1.0 } else { 1.0 };
        coefficients.push(
            (0..n)
                .map(|i| {
                    let mut c = vec![0.0; col.m];
                    for r in 0..m {
                        c[r + skip] = sign * g[(i * m + r, 0)];
                    }
                    c
                })
                .collect(),
        );
    }
    Ok(Highlights {
        wc_spectrum: mu,
        epsilon,
        k,
        scores,
        map_inconsistency,
        coefficients,
    })
}
