//! With β = γ = 0 the coupled solver returns exactly the two independent
//! one-directional solutions; and scale-free weights are scale invariant.

mod common;
use common::*;
use coupled_solve::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    #[test]
    fn zero_coupling_gives_the_standard_solutions(seed in 0u64..1_000_000, k in 3usize..20, extra in 0usize..15) {
        let s = synthetic(k, k + 2, k + 2 + extra, 0.2, seed);
        let mut params = Params::with_method(Method::Adjoint);
        params.weights.beta = 0.0;
        params.weights.gamma = 0.0;
        params.tol = 1e-12;
        let (a12, a21, rep) = estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &params).unwrap();
        prop_assert!(rep.relative_residual <= 1e-12);
        params.method = Method::Standard;
        params.tol = 1e-10;
        let (s12, s21, _) = estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &params).unwrap();
        prop_assert!(rel(&a12.c, &s12.c) < 1e-8, "{}", rel(&a12.c, &s12.c));
        prop_assert!(rel(&a21.c, &s21.c) < 1e-8, "{}", rel(&a21.c, &s21.c));
    }

    #[test]
    fn scale_free_weights_are_invariant_to_shape_and_descriptor_scale(
        seed in 0u64..1_000_000, sd in -3.0f64..3.0, sl in -3.0f64..3.0,
    ) {
        let s = synthetic(10, 10, 6, 0.4, seed);
        let p = Params::default();
        let (c12, c21, _) = estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &p).unwrap();
        let (a, b) = (10f64.powf(sd), 10f64.powf(sl));
        let f = &s.f * faer::Scale(a);
        let g = &s.g * faer::Scale(a);
        let l1: Vec<f64> = s.lambda_x.iter().map(|x| x * b).collect();
        let l2: Vec<f64> = s.lambda_y.iter().map(|x| x * b).collect();
        let (d12, d21, _) = estimate_pair(f.as_ref(), g.as_ref(), &l1, &l2, &p).unwrap();
        prop_assert!(rel(&d12.c, &c12.c) < 1e-7);
        prop_assert!(rel(&d21.c, &c21.c) < 1e-7);
    }
}

#[test]
fn coupling_moves_the_maps_towards_mutual_adjoints() {
    // few descriptors: the standard maps are unrelated, the adjoint-coupled
    // ones are much closer to C12 = C21ᵀ and to the ground truth. The
    // synthetic truth is orthogonal (area-preserving) but mixes eigenspaces
    // of different eigenvalues (not conformal), so the area coupling β is
    // the one that holds for it: β = 1, γ = 0.1 here (the default's γ = 10,
    // chosen for near-isometric real shapes, pulls towards the conformal
    // adjoint, which this truth is not).
    let s = synthetic(20, 20, 6, 0.05, 11);
    let run = |m| {
        let mut p = Params::with_method(m);
        p.weights.beta = 1.0;
        p.weights.gamma = 0.1;
        estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &p).unwrap()
    };
    let (s12, s21, _) = run(Method::Standard);
    let (a12, a21, _) = run(Method::Adjoint);
    let gap = |c12: &faer::Mat<f64>, c21: &faer::Mat<f64>| rel(c12, &c21.transpose().to_owned());
    assert!(gap(&a12.c, &a21.c) < 0.5 * gap(&s12.c, &s21.c));
    assert!(rel(&a12.c, &s.c_true) < rel(&s12.c, &s.c_true));
}

#[test]
fn bad_input_gives_typed_errors() {
    let s = synthetic(4, 4, 3, 0.1, 1);
    let p = Params::default();
    let short = &s.lambda_x[..3];
    assert!(matches!(
        estimate_pair(s.f.as_ref(), s.g.as_ref(), short, &s.lambda_y, &p),
        Err(CoupledError::DimensionMismatch { .. })
    ));
    let mut f = s.f.clone();
    f[(0, 0)] = f64::NAN;
    assert!(matches!(
        estimate_pair(f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &p),
        Err(CoupledError::NonFinite { .. })
    ));
    let mut q = p;
    q.weights.beta = -1.0;
    assert!(matches!(
        estimate_pair(s.f.as_ref(), s.g.as_ref(), &s.lambda_x, &s.lambda_y, &q),
        Err(CoupledError::InvalidWeight { name: "beta", .. })
    ));
    let s2 = synthetic(4, 5, 3, 0.1, 1);
    assert!(matches!(
        estimate_pair(
            s2.f.as_ref(),
            s2.g.as_ref(),
            &s2.lambda_x,
            &s2.lambda_y,
            &Params::with_method(Method::Ergb16)
        ),
        Err(CoupledError::NotSquare { .. })
    ));
}
