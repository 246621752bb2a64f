//! The ERGB16 baseline: orthogonality, monotone energy decrease, recovery of
//! an exact orthogonal map, and the no-diagonality variant.

mod common;
use common::*;
use coupled_solve::*;
use faer::Mat;
use proptest::prelude::*;

fn orthogonality_error(c: &Mat<f64>) -> f64 {
    (c.transpose() * c - Mat::<f64>::identity(c.ncols(), c.ncols())).norm_l2()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, .. ProptestConfig::default() })]

    #[test]
    fn ergb16_outputs_orthogonal_maps_and_lowers_the_energy(seed in 0u64..1_000_000, k in 3usize..16, diag in any::<bool>()) {
        let s = synthetic(k, k, 8, 0.3, seed);
        let mut p = Params::with_method(Method::Ergb16);
        p.ergb16_diagonality = diag;
        let data = PairData::new(s.f.as_ref(), s.g.as_ref(), &s.lambda_1, &s.lambda_2).unwrap();
        let eff = p.effective(&data).unwrap();
        let out = solve_ergb16(&data, &eff, &p).unwrap();
        prop_assert!(orthogonality_error(&out.c12) < 1e-10);
        prop_assert!(orthogonality_error(&out.c21) < 1e-10);
        // never worse than the orthogonal identity pair or the zero-iteration start
        let alpha = if diag { eff.weights.alpha } else { 0.0 };
        let eye = Mat::<f64>::identity(k, k);
        let mut p0 = p;
        p0.ergb16_max_iter = 0;
        let start = solve_ergb16(&data, &eff, &p0).unwrap();
        prop_assert!(out.energy <= start.energy * (1.0 + 1e-12));
        prop_assert!((out.energy - ergb16_energy(&data, &eff, alpha, out.c12.as_ref(), out.c21.as_ref())).abs() <= 1e-9 * out.energy.max(1e-12));
        let at_identity = ergb16_energy(&data, &eff, alpha, eye.as_ref(), eye.as_ref());
        prop_assert!(out.energy <= at_identity * (1.0 + 1e-12), "{} > identity pair {}", out.energy, at_identity);
        // more sweeps never increase the energy (MM is monotone)
        let mut p5 = p;
        p5.ergb16_max_iter = 5;
        p5.ergb16_tol = 0.0;
        let five = solve_ergb16(&data, &eff, &p5).unwrap();
        prop_assert!(five.energy <= start.energy * (1.0 + 1e-12));
        prop_assert!(out.energy <= five.energy * (1.0 + 1e-9) || out.iterations < 5);
    }
}

#[test]
fn ergb16_recovers_an_exact_orthogonal_map() {
    let s = synthetic(12, 12, 30, 0.0, 5);
    let (c12, c21, rep) = estimate_pair(
        s.f.as_ref(),
        s.g.as_ref(),
        &s.lambda_1,
        &s.lambda_2,
        &Params::with_method(Method::Ergb16),
    )
    .unwrap();
    assert!(rel(&c12.c, &s.c_true) < 1e-3, "{}", rel(&c12.c, &s.c_true));
    assert!(rel(&c21.c, &s.c_true.transpose().to_owned()) < 1e-3);
    assert!(rep.iterations >= 1);
}
