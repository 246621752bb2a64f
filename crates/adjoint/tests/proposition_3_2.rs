//! Proposition 3.2 (our convention): κ = C_{X,Y}ᵀ 1_Y is the area ratio
//! a_Y(T⁻¹x)/a_X(x) on X, and C_{Y,X}ᵀ M_κ = C_{X,Y} (full bases).

mod common;
use adjoint::*;
use common::*;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn kappa_corrected_adjoint_reproduces_the_map(seed in 0u64..1_000_000, s in 1.1f64..1.8) {
        let mx = bumpy_sphere(1, 0.2, seed);
        let n = mx.n_vertices();
        let sigma = permutation(n, seed + 5);
        let my = relabelled(&mx, &sigma, |p| [s * p[0], p[1] + 0.2 * p[0] * p[0], p[2]]);
        let (sx, sy) = (Shape::new(mx, n), Shape::new(my, n));
        let c_xy = FunctionalMap::new(pullback(&sigma, &sx.basis, n, &sy.basis, n));
        let c_yx = FunctionalMap::new(pullback(&inverse(&sigma), &sy.basis, n, &sx.basis, n));

        let kap = kappa(&c_xy, &sx.basis, &sy.basis).unwrap();
        let inv_t = inverse(&sigma);
        for x in 0..n {
            let want = sy.basis.mass[inv_t[x] as usize] / sx.basis.mass[x];
            prop_assert!((kap[x] - want).abs() < 1e-8 * want, "x {x}: {} vs {want}", kap[x]);
        }
        let mk = multiplication_operator(&sx.basis, &kap, n).unwrap();
        let corrected = area_corrected_adjoint(&c_yx, mk.as_ref()).unwrap();
        prop_assert!(rel(&corrected.matrix, &c_xy.c) < 1e-8, "{}", rel(&corrected.matrix, &c_xy.c));
        // without the correction the plain adjoint is off (map is not area-preserving)
        let plain = area_adjoint_lb(&c_yx).unwrap();
        prop_assert!(rel(&plain.matrix, &c_xy.c) > 1e-3);
    }
}

#[test]
fn kappa_is_one_for_rigid_relabelling_in_reduced_basis() {
    let mx = bumpy_sphere(2, 0.1, 42);
    let sigma = permutation(mx.n_vertices(), 1);
    let my = relabelled(&mx, &sigma, |p| [p[1], -p[0], p[2] + 1.0]);
    let k = 15;
    let (sx, sy) = (Shape::new(mx, k), Shape::new(my, k));
    let c_xy = FunctionalMap::new(pullback(&sigma, &sx.basis, k, &sy.basis, k));
    let kap = kappa(&c_xy, &sx.basis, &sy.basis).unwrap();
    assert!(kap.iter().all(|v| (v - 1.0).abs() < 1e-8));
    let coef = kappa_coefficients(&c_xy, &sy.basis).unwrap();
    assert_eq!(coef.len(), k);
}
