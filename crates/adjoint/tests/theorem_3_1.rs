//! Theorem 3.1 / eq. 6: the adjoint satisfies ⟨X g, f⟩_{H_X} = ⟨g, C f⟩_{H_Y}
//! for the area and the conformal inner product, in the orthonormal LB basis
//! and in non-orthonormal bases B = Φ R; and the adjoint does not depend on
//! the basis it is computed in.

mod common;
use adjoint::*;
use common::*;
use faer::Mat;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

/// A random (non-bijective) pointwise map T: Y → X.
fn random_target(n_y: usize, n_x: usize, seed: u64) -> Vec<u32> {
    use rand::Rng;
    let mut r = rng(seed);
    (0..n_y).map(|_| r.random_range(0..n_x as u32)).collect()
}

/// `gᵀ H_Y C f` vs `(X g)ᵀ H_X f` for random f, g; returns relative gap.
fn identity_gap(x: &Mat<f64>, c: &Mat<f64>, hx: &Mat<f64>, hy: &Mat<f64>, seed: u64) -> f64 {
    let f = random_mat(c.ncols(), 3, seed);
    let g = random_mat(c.nrows(), 3, seed + 1);
    let lhs = (x * &g).transpose() * hx * &f;
    let rhs = g.transpose() * hy * (c * &f);
    (&lhs - &rhs).norm_l2() / rhs.norm_l2().max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn area_adjoint_identity_in_lb_and_nonorthonormal_bases(seed in 0u64..1_000_000) {
        let (kx, ky) = (9, 12);
        let sx = Shape::new(bumpy_sphere(2, 0.15, seed), 16);
        let sy = Shape::new(bumpy_sphere(2, 0.15, seed + 7), 16);
        let t = random_target(sy.n(), sx.n(), seed + 3);
        let c = pullback(&t, &sx.basis, kx, &sy.basis, ky);

        // orthonormal LB basis: eq. 10 and the general eq. 8 agree, X^A = Cᵀ
        let xa = area_adjoint_lb(&FunctionalMap::new(c.clone())).unwrap();
        let xg = area_adjoint(c.as_ref(), sx.basis.truncated(kx), &sx.basis.mass,
                              sy.basis.truncated(ky), &sy.basis.mass).unwrap();
        prop_assert!(rel(&xg.matrix, &xa.matrix) < 1e-9);
        prop_assert_eq!((xa.k_to(), xa.k_from()), (kx, ky));
        // (In the orthonormal basis the identity is ⟨Cᵀg, f⟩ = ⟨g, Cf⟩, the
        // same number twice; the informative checks are eq. 8 = eq. 10 above
        // and the non-orthonormal bases below.)

        // non-orthonormal B = Φ R: C_B = R_Y⁻¹ C R_X
        let rx = random_invertible(kx, seed + 11);
        let ry = random_invertible(ky, seed + 12);
        let bx = sx.basis.truncated(kx) * &rx;
        let by = sy.basis.truncated(ky) * &ry;
        let cb = inv(&ry) * &c * &rx;
        let xb = area_adjoint(cb.as_ref(), bx.as_ref(), &sx.basis.mass, by.as_ref(), &sy.basis.mass).unwrap();
        let hx = area_gram(bx.as_ref(), &sx.basis.mass).unwrap();
        let hy = area_gram(by.as_ref(), &sy.basis.mass).unwrap();
        let gap = identity_gap(&xb.matrix, &cb, &hx, &hy, seed + 5);
        prop_assert!(gap < 1e-10, "gap {gap}");
        // basis independence: R_X X_B R_Y⁻¹ = Cᵀ
        let back = &rx * &xb.matrix * inv(&ry);
        prop_assert!(rel(&back, &xa.matrix) < 1e-9);
    }

    #[test]
    fn conformal_adjoint_identity_in_lb_and_nonorthonormal_bases(seed in 0u64..1_000_000) {
        let (kx, ky) = (10, 8);
        let sx = Shape::new(bumpy_sphere(2, 0.15, seed), 14);
        let sy = Shape::new(bumpy_sphere(2, 0.15, seed + 9), 14);
        let t = random_target(sy.n(), sx.n(), seed + 4);
        let c = pullback(&t, &sx.basis, kx, &sy.basis, ky);
        let cm = FunctionalMap::new(c.clone());

        // LB basis: eq. 9 with B = Φ equals eq. 10 Δ_X⁺ Cᵀ Δ_Y
        let xl = conformal_adjoint_lb(&cm, &sx.lambda(kx), &sy.lambda(ky), PINV_REL_TOL).unwrap();
        let xg = conformal_adjoint(c.as_ref(), sx.basis.truncated(kx), &sx.w,
                                   sy.basis.truncated(ky), &sy.w, PINV_REL_TOL).unwrap();
        prop_assert!(rel(&xg.matrix, &xl.matrix) < 1e-8, "{}", rel(&xg.matrix, &xl.matrix));
        prop_assert_eq!(xl.inner_product, InnerProduct::Conformal);
        let hx = conformal_gram(sx.basis.truncated(kx), &sx.w).unwrap();
        let hy = conformal_gram(sy.basis.truncated(ky), &sy.w).unwrap();
        let gap = identity_gap(&xl.matrix, &c, &hx, &hy, seed);
        prop_assert!(gap < 1e-9, "gap {gap}");

        // non-orthonormal basis
        let rx = random_invertible(kx, seed + 21);
        let ry = random_invertible(ky, seed + 22);
        let bx = sx.basis.truncated(kx) * &rx;
        let by = sy.basis.truncated(ky) * &ry;
        let cb = inv(&ry) * &c * &rx;
        let xb = conformal_adjoint(cb.as_ref(), bx.as_ref(), &sx.w, by.as_ref(), &sy.w, PINV_REL_TOL).unwrap();
        let hxb = conformal_gram(bx.as_ref(), &sx.w).unwrap();
        let hyb = conformal_gram(by.as_ref(), &sy.w).unwrap();
        let gap = identity_gap(&xb.matrix, &cb, &hxb, &hyb, seed + 2);
        prop_assert!(gap < 1e-8, "gap {gap}");
        // same operator on H¹₀: compare the conformal images (X g) in the LB
        // basis modulo constants (row 0 is the constant).
        let back = &rx * &xb.matrix * inv(&ry);
        let (b0, l0) = (back.subrows(1, kx - 1).to_owned(), xl.matrix.subrows(1, kx - 1).to_owned());
        prop_assert!(rel(&b0, &l0) < 1e-8, "{}", rel(&b0, &l0));
    }
}
