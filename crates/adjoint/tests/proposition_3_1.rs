//! Proposition 3.1: for a bijection T : Y → X, X^A = D^A C_{Y,X} and
//! X^C = D^C C_{Y,X} in full bases (k = n), where (our convention)
//! D_{X,Y} : L²(X) → L²(X), ⟨f, D g⟩_X = ⟨C_{X,Y} f, C_{X,Y} g⟩_Y, built here
//! independently from per-vertex quantities:
//! D^A = Φ_Xᵀ diag(a_Y ∘ T⁻¹) Φ_X,  D^C = (Φ_Xᵀ W_X Φ_X)⁺ Φ_Xᵀ Pᵀ W_Y P Φ_X.

mod common;
use adjoint::*;
use common::*;
use faer::Mat;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn adjoint_is_shape_difference_times_inverse(seed in 0u64..1_000_000, sx in 1.0f64..1.8) {
        let mx = bumpy_sphere(1, 0.2, seed);
        let n = mx.n_vertices();
        let sigma = permutation(n, seed + 1);
        // Y: a relabelled, anisotropically stretched, bumped copy of X
        let my = relabelled(&mx, &sigma, |p| [sx * p[0], p[1], (1.0 + 0.3 * p[0]) * p[2]]);
        let (shx, shy) = (Shape::new(mx, n), Shape::new(my, n));
        let t = &sigma; // T(y) = sigma[y]
        let c_xy = pullback(t, &shx.basis, n, &shy.basis, n);
        let c_yx = pullback(&inverse(t), &shy.basis, n, &shx.basis, n);
        // full bases: C_{X,Y} C_{Y,X} = I
        prop_assert!(rel(&(&c_xy * &c_yx), &identity(n)) < 1e-8);

        let phix = shx.basis.vectors.as_ref();
        let inv_t = inverse(t);
        // D^A from the area ratio
        let a_pull: Vec<f64> = (0..n).map(|x| shy.basis.mass[inv_t[x] as usize]).collect();
        let da = phix.transpose() * Mat::<f64>::from_fn(n, n, |i, j| a_pull[i] * phix[(i, j)]);
        let xa = area_adjoint_lb(&FunctionalMap::new(c_xy.clone())).unwrap();
        prop_assert!(rel(&xa.matrix, &(&da * &c_yx)) < 1e-8);

        // D^C from the pulled-back cotangent matrix
        let p = pullback_matrix(t, n);
        let wy = shy.w.to_dense();
        let hx = conformal_gram(phix, &shx.w).unwrap();
        let rhs = phix.transpose() * (p.transpose() * &wy * &p) * phix;
        let dc = psd_pseudo_inverse(hx.as_ref(), PINV_REL_TOL).unwrap() * &rhs;
        let xc = conformal_adjoint_lb(&FunctionalMap::new(c_xy.clone()),
                                      &shx.lambda(n), &shy.lambda(n), PINV_REL_TOL).unwrap();
        let want = &dc * &c_yx;
        prop_assert!(rel(&xc.matrix, &want) < 1e-7, "{}", rel(&xc.matrix, &want));
        // and the stretched map is neither area-preserving nor conformal:
        // D^A ≠ I, D^C ≠ I on H¹₀
        prop_assert!(rel(&da, &identity(n)) > 1e-3);
    }
}
