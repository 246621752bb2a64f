//! The consistency quadratic forms `W^C` (eq. 17) and `V^X` (eq. 16).

use crate::ConsistencyError;
use faer::Mat;
use fmap_core::FunctionalMap;

/// Which adjoint the inconsistency form `V^X` uses (Definition 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InnerProduct {
    /// Area (L²) adjoint: in the LB basis `X_ij = C_jiᵀ` (eq. 10).
    #[default]
    Area,
    /// Conformal (H¹₀) adjoint: `X_ij = Δ_j⁺ C_jiᵀ Δ_i` (eq. 10).
    Conformal,
}

/// Assembles the `mn × mn` matrix of `E(f) = Σ_{i≠j} ‖M_ij f_i − f_j‖²`
/// for block operators `M_ij : L²(S_i) → L²(S_j)` (`m × m`):
///
/// ```text
/// block (i, i) = Σ_{j≠i} (I + M_ijᵀ M_ij)
/// block (i, j) = −(M_ji + M_ijᵀ)            (i ≠ j)
/// ```
///
/// This is eq. 17 with `M = C` (giving `W^C`) and eq. 16 with `M = X`
/// (giving `V^X`). The result is symmetric by construction (block `(j, i)`
/// is the transpose of block `(i, j)`; the diagonal blocks are symmetrised
/// exactly).
///
/// # Panics
/// If `ops` is not `n × n` or a block is not `m × m`.
///
/// # Performance
/// O(n² m³) time, O(n² m²) memory.
pub fn consistency_form(ops: &[Vec<Mat<f64>>], m: usize) -> Mat<f64> {
    let n = ops.len();
    let mut q = Mat::<f64>::zeros(n * m, n * m);
    for i in 0..n {
        assert_eq!(ops[i].len(), n, "operator table must be n × n");
        for d in i * m..(i + 1) * m {
            q[(d, d)] += (n - 1) as f64;
        }
        for j in 0..n {
            if i == j {
                continue;
            }
            let mij = &ops[i][j];
            assert!(
                mij.nrows() == m && mij.ncols() == m,
                "block ({i},{j}) is not m × m"
            );
            let gram = mij.transpose() * mij;
            for a in 0..m {
                for b in 0..m {
                    q[(i * m + a, i * m + b)] += 0.5 * (gram[(a, b)] + gram[(b, a)]);
                }
            }
            if j > i {
                let mji = &ops[j][i];
                for a in 0..m {
                    for b in 0..m {
                        let v = -(mji[(a, b)] + mij[(b, a)]);
                        q[(i * m + a, j * m + b)] = v;
                        q[(j * m + b, i * m + a)] = v;
                    }
                }
            }
        }
    }
    q
}

/// The adjoint operators `X_ij : L²(S_i) → L²(S_j)` of the collection's maps
/// (`X_ij` is the adjoint of `C_ji`), step (1) of Algorithm 1, for the chosen
/// inner product. `evals[i]` are the first `m` eigenvalues of shape `i`.
pub fn adjoint_table(
    maps: &[Vec<Mat<f64>>],
    evals: &[&[f64]],
    ip: InnerProduct,
) -> Result<Vec<Vec<Mat<f64>>>, ConsistencyError> {
    let n = maps.len();
    let mut table = Vec::with_capacity(n);
    for i in 0..n {
        let mut row = Vec::with_capacity(n);
        for j in 0..n {
            // C_ji : L²(S_j) → L²(S_i); its adjoint X_ij : L²(S_i) → L²(S_j).
            let c_ji = FunctionalMap::new(maps[j][i].clone());
            let x = match ip {
                InnerProduct::Area => adjoint::area_adjoint_lb(&c_ji),
                InnerProduct::Conformal => {
                    adjoint::conformal_adjoint_lb(&c_ji, evals[j], evals[i], adjoint::PINV_REL_TOL)
                }
            }
            .map_err(|e| ConsistencyError::Adjoint(e.to_string()))?;
            row.push(x.matrix);
        }
        table.push(row);
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `fᵀ Q f` equals the direct sum of squared residuals.
    #[test]
    fn form_matches_energy() {
        let m = 3;
        let n = 3;
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let ops: Vec<Vec<Mat<f64>>> = (0..n)
            .map(|_| (0..n).map(|_| Mat::from_fn(m, m, |_, _| rnd())).collect())
            .collect();
        let q = consistency_form(&ops, m);
        let f = Mat::<f64>::from_fn(n * m, 1, |_, _| rnd());
        let quad = (f.transpose() * &q * &f)[(0, 0)];
        let mut direct = 0.0;
        for (i, row) in ops.iter().enumerate() {
            for (j, op) in row.iter().enumerate() {
                if i == j {
                    continue;
                }
                let fi = f.as_ref().subrows(i * m, m);
                let fj = f.as_ref().subrows(j * m, m);
                let r = op * fi - fj;
                direct += (0..m).map(|a| r[(a, 0)] * r[(a, 0)]).sum::<f64>();
            }
        }
        assert!(
            (quad - direct).abs() < 1e-12 * direct.max(1.0),
            "{quad} vs {direct}"
        );
        for a in 0..n * m {
            for b in 0..n * m {
                assert_eq!(q[(a, b)], q[(b, a)]);
            }
        }
    }
}
