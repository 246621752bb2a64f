//! The PSD-constrained least squares `min_{H ⪰ 0} ½‖X − H C‖²_F` against
//! independent oracles.
#![allow(clippy::needless_range_loop)] // index loops mirror the math

use faer::Mat;
use pointwise::{fit_psd, fit_symmetric_unconstrained, project_psd, PointwiseError, PsdFitParams};
use proptest::prelude::*;

fn objective(x: &Mat<f64>, c: &Mat<f64>, h: &Mat<f64>) -> f64 {
    let r: Mat<f64> = h * c;
    let mut acc = 0.0;
    for j in 0..r.ncols() {
        for i in 0..r.nrows() {
            acc += (x[(i, j)] - r[(i, j)]).powi(2);
        }
    }
    0.5 * acc
}

fn min_eig(a: &Mat<f64>) -> f64 {
    a.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()[0]
}

/// Tiny deterministic generator (no rand dependency needed here).
fn lcg_mat(seed: u64, r: usize, c: usize) -> Mat<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    Mat::<f64>::from_fn(r, c, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    })
}

/// Nelder–Mead on `H = L Lᵀ`, `L` lower triangular (`k(k+1)/2` parameters).
fn nelder_mead_psd(x: &Mat<f64>, c: &Mat<f64>, k: usize, start: &[f64]) -> f64 {
    let dim = k * (k + 1) / 2;
    let f = |p: &[f64]| {
        let mut l = Mat::<f64>::zeros(k, k);
        let mut t = 0;
        for i in 0..k {
            for j in 0..=i {
                l[(i, j)] = p[t];
                t += 1;
            }
        }
        let h: Mat<f64> = &l * l.transpose();
        objective(x, c, &h)
    };
    let mut simplex: Vec<Vec<f64>> = vec![start.to_vec()];
    for d in 0..dim {
        let mut v = start.to_vec();
        v[d] += 0.5;
        simplex.push(v);
    }
    let mut vals: Vec<f64> = simplex.iter().map(|v| f(v)).collect();
    for _ in 0..20_000 {
        let mut order: Vec<usize> = (0..=dim).collect();
        order.sort_by(|&a, &b| vals[a].partial_cmp(&vals[b]).unwrap());
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        vals = order.iter().map(|&i| vals[i]).collect();
        if vals[dim] - vals[0] < 1e-15 {
            break;
        }
        let centroid: Vec<f64> = (0..dim)
            .map(|d| simplex[..dim].iter().map(|v| v[d]).sum::<f64>() / dim as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..dim)
                .map(|d| centroid[d] + t * (simplex[dim][d] - centroid[d]))
                .collect()
        };
        let xr = along(-1.0);
        let fr = f(&xr);
        if fr < vals[0] {
            let xe = along(-2.0);
            let fe = f(&xe);
            if fe < fr {
                simplex[dim] = xe;
                vals[dim] = fe;
            } else {
                simplex[dim] = xr;
                vals[dim] = fr;
            }
        } else if fr < vals[dim - 1] {
            simplex[dim] = xr;
            vals[dim] = fr;
        } else {
            let xc = along(0.5);
            let fc = f(&xc);
            if fc < vals[dim] {
                simplex[dim] = xc;
                vals[dim] = fc;
            } else {
                for i in 1..=dim {
                    for d in 0..dim {
                        simplex[i][d] = simplex[0][d] + 0.5 * (simplex[i][d] - simplex[0][d]);
                    }
                    vals[i] = f(&simplex[i]);
                }
            }
        }
    }
    vals.iter().cloned().fold(f64::INFINITY, f64::min)
}

#[test]
fn matches_brute_force_nelder_mead_for_k_2_and_3() {
    for k in [2usize, 3] {
        for seed in 0..6u64 {
            let c = lcg_mat(seed, k, k + 1);
            // Target with an indefinite "true" H so the constraint is active.
            let mut h_true = lcg_mat(seed + 100, k, k);
            h_true = Mat::<f64>::from_fn(k, k, |i, j| h_true[(i, j)] + h_true[(j, i)]);
            let x: Mat<f64> = &h_true * &c + lcg_mat(seed + 200, k, k + 1) * 0.1;
            let (h, info) = fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()).unwrap();
            assert!(info.kkt_residual <= 1e-9);
            assert!(min_eig(&h) > -1e-10);
            let dim = k * (k + 1) / 2;
            let mut best = f64::INFINITY;
            for restart in 0..8u64 {
                let s = lcg_mat(seed * 31 + restart, dim, 1);
                let start: Vec<f64> = (0..dim).map(|i| s[(i, 0)]).collect();
                best = best.min(nelder_mead_psd(&x, &c, k, &start));
            }
            let ours = objective(&x, &c, &h);
            assert!(
                ours <= best + 1e-7 * (1.0 + best),
                "k={k} seed={seed}: fista {ours} vs nelder-mead {best}"
            );
            assert!(
                best <= ours + 1e-4 * (1.0 + ours),
                "brute force should find the optimum too: {best} vs {ours}"
            );
        }
    }
}

#[test]
fn equals_unconstrained_solution_when_that_is_psd() {
    let k = 8;
    let c = lcg_mat(7, k, 12);
    let b = lcg_mat(8, k, k);
    let h_true: Mat<f64> = &b * b.transpose() + Mat::<f64>::identity(k, k);
    let x: Mat<f64> = &h_true * &c;
    let h_unc = fit_symmetric_unconstrained(x.as_ref(), c.as_ref()).unwrap();
    assert!(min_eig(&h_unc) > 0.0);
    let (h, info) = fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()).unwrap();
    assert!(info.unconstrained_min_eig > 0.0);
    for j in 0..k {
        for i in 0..k {
            assert!((h[(i, j)] - h_true[(i, j)]).abs() < 1e-8);
        }
    }
}

#[test]
fn kkt_conditions_hold_when_constraint_active() {
    let k = 10;
    let c = lcg_mat(11, k, k);
    let x = lcg_mat(12, k, k);
    let (h, info) = fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()).unwrap();
    assert!(
        info.unconstrained_min_eig < 0.0,
        "test needs an active constraint"
    );
    // G = sym((H C − X) Cᵀ) must be PSD and complementary to H.
    let r: Mat<f64> = (&h * &c - &x) * c.transpose();
    let g = Mat::<f64>::from_fn(k, k, |i, j| 0.5 * (r[(i, j)] + r[(j, i)]));
    let scale = (&x * c.transpose()).norm_l2();
    assert!(min_eig(&h) > -1e-12);
    assert!(min_eig(&g) > -1e-7 * scale, "{}", min_eig(&g));
    let hg: Mat<f64> = &h * &g;
    assert!(hg.norm_l2() < 1e-6 * scale * h.norm_l2().max(1.0));
}

#[test]
fn rejects_bad_input() {
    let c = Mat::<f64>::identity(3, 3);
    let x = Mat::<f64>::zeros(2, 3);
    assert!(matches!(
        fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()),
        Err(PointwiseError::DimensionMismatch { .. })
    ));
    let mut x = Mat::<f64>::zeros(3, 3);
    x[(0, 0)] = f64::NAN;
    assert!(matches!(
        fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()),
        Err(PointwiseError::NonFinite { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Projection onto the PSD cone: idempotent, PSD, and no PSD matrix is closer.
    #[test]
    fn psd_projection_is_a_projection(seed in 0u64..10_000, k in 1usize..6) {
        let a = lcg_mat(seed, k, k);
        let a = Mat::<f64>::from_fn(k, k, |i, j| a[(i, j)] + a[(j, i)]);
        let p = project_psd(a.as_ref()).unwrap();
        prop_assert!(min_eig(&p) > -1e-12);
        let pp = project_psd(p.as_ref()).unwrap();
        prop_assert!((&pp - &p).norm_l2() < 1e-12);
        let b = lcg_mat(seed + 1, k, k);
        let q: Mat<f64> = &b * b.transpose();
        prop_assert!((&a - &p).norm_l2() <= (&a - &q).norm_l2() + 1e-12);
    }

    /// The FISTA optimum is never beaten by random PSD candidates.
    #[test]
    fn fista_beats_random_psd_candidates(seed in 0u64..10_000) {
        let k = 4;
        let c = lcg_mat(seed, k, 6);
        let x = lcg_mat(seed + 3, k, 6);
        let (h, _) = fit_psd(x.as_ref(), c.as_ref(), &PsdFitParams::default()).unwrap();
        let f = objective(&x, &c, &h);
        for t in 0..20u64 {
            let b = lcg_mat(seed * 97 + t, k, k);
            let q: Mat<f64> = &h + &b * b.transpose() * 0.01;
            prop_assert!(f <= objective(&x, &c, &q) + 1e-10);
        }
    }
}
