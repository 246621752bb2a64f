//! Typed errors for bad input and the pseudo-inverse's defining properties.

mod common;
use adjoint::*;
use common::*;
use faer::Mat;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

#[test]
fn nan_and_size_errors_are_typed() {
    let mut c = random_mat(3, 2, 1);
    let hx = identity(2);
    let hy = identity(3);
    assert!(matches!(
        adjoint_spd(c.as_ref(), hy.as_ref(), hy.as_ref(), InnerProduct::Custom),
        Err(AdjointError::DimensionMismatch { .. })
    ));
    c[(1, 1)] = f64::NAN;
    assert!(matches!(
        adjoint_spd(c.as_ref(), hx.as_ref(), hy.as_ref(), InnerProduct::Custom),
        Err(AdjointError::NonFinite { .. })
    ));
    assert!(matches!(
        area_adjoint_lb(&FunctionalMap::new(c.clone())),
        Err(AdjointError::NonFinite { .. })
    ));
    let c = random_mat(3, 2, 2);
    let not_spd = Mat::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 });
    assert!(matches!(
        adjoint_spd(
            c.as_ref(),
            not_spd.as_ref(),
            hy.as_ref(),
            InnerProduct::Custom
        ),
        Err(AdjointError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        conformal_adjoint_lb(
            &FunctionalMap::new(c),
            &[0.0, 1.0, 2.0],
            &[0.0; 3],
            PINV_REL_TOL
        ),
        Err(AdjointError::DimensionMismatch { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20, .. ProptestConfig::default() })]

    #[test]
    fn pseudo_inverse_penrose_conditions(seed in 0u64..1_000_000, k in 2usize..12, r in 1usize..12) {
        let r = r.min(k);
        let g = random_mat(k, r, seed);
        let h = &g * g.transpose(); // PSD of rank r
        let hp = psd_pseudo_inverse(h.as_ref(), PINV_REL_TOL).unwrap();
        prop_assert!(rel(&(&h * &hp * &h), &h) < 1e-9);
        prop_assert!(rel(&(&hp * &h * &hp), &hp) < 1e-8);
        let hhp = &h * &hp;
        prop_assert!(rel(&hhp, &hhp.transpose().to_owned()) < 1e-8);
        if r == k {
            // full rank: pseudo-inverse = inverse
            prop_assert!(rel(&hhp, &identity(k)) < 1e-6);
        }
    }

    #[test]
    fn diag_pseudo_inverse_zeroes_only_tiny_entries(d in proptest::collection::vec(0.001f64..10.0, 2..20)) {
        let mut d = d;
        d[0] = 1e-15;
        let p = diag_pseudo_inverse(&d, PINV_REL_TOL);
        prop_assert_eq!(p[0], 0.0);
        for i in 1..d.len() {
            prop_assert!((p[i] * d[i] - 1.0).abs() < 1e-14);
        }
    }
}
