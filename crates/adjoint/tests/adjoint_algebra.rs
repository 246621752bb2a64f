//! Algebra of the adjoint in non-orthonormal bases B = Φ R (64 cases, fixed
//! seed): the adjoint of a composition is the composition of the adjoints in
//! reverse order, (C₂C₁)ᴬ = C₁ᴬC₂ᴬ, and the adjoint of the adjoint is the
//! map, (Xᴬ)ᴬ = C; for the conformal inner product both hold on H¹₀ (the
//! pseudo-inverse drops the constants: (Xᶜ)ᶜ = P_Y C P_X with P the
//! H_B-orthogonal projector onto the non-constant functions).
//!
//! Direction grammar: C₁ : coefficients on X → coefficients on Y (the
//! pull-back of some T : Y → X), C₂ : Y → Z; the adjoint goes back.

mod common;
use adjoint::*;
use common::*;
use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

struct Basis {
    s: Shape,
    b: Mat<f64>,
}

fn shape(seed: u64, k: usize) -> Basis {
    let s = Shape::new(bumpy_sphere(1, 0.2, seed), k);
    let b = s.basis.truncated(k) * random_invertible(k, seed + 100);
    Basis { s, b }
}

fn area(c: &Mat<f64>, x: &Basis, y: &Basis) -> Mat<f64> {
    area_adjoint(
        c.as_ref(),
        x.b.as_ref(),
        &x.s.basis.mass,
        y.b.as_ref(),
        &y.s.basis.mass,
    )
    .unwrap()
    .matrix
}

fn conformal(c: &Mat<f64>, x: &Basis, y: &Basis) -> Mat<f64> {
    conformal_adjoint(
        c.as_ref(),
        x.b.as_ref(),
        &x.s.w,
        y.b.as_ref(),
        &y.s.w,
        PINV_REL_TOL,
    )
    .unwrap()
    .matrix
}

/// H⁺H for the conformal Gram of `x`: the projector onto its range.
fn range_projector(x: &Basis) -> Mat<f64> {
    let h = conformal_gram(x.b.as_ref(), &x.s.w).unwrap();
    psd_pseudo_inverse(h.as_ref(), PINV_REL_TOL).unwrap() * &h
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn adjoint_of_a_composition_reverses_the_order(seed in 0u64..1_000_000) {
        let (kx, ky, kz) = (7, 9, 8);
        let (x, y, z) = (shape(seed, kx), shape(seed + 1, ky), shape(seed + 2, kz));
        let c1 = random_mat(ky, kx, seed + 3); // X → Y
        let c2 = random_mat(kz, ky, seed + 4); // Y → Z
        let c21 = &c2 * &c1;
        let lhs = area(&c21, &x, &z);
        let rhs = area(&c1, &x, &y) * area(&c2, &y, &z);
        prop_assert!(rel(&lhs, &rhs) < 1e-9, "area {}", rel(&lhs, &rhs));
        // conformal: exact when the middle space's projector is the identity
        // on the range of C₁, so compare on H¹₀ of Y: C₂ P_Y C₁.
        let py = range_projector(&y);
        let c2pc1 = &c2 * &py * &c1;
        let lhs = conformal(&c2pc1, &x, &z);
        let rhs = conformal(&c1, &x, &y) * conformal(&c2, &y, &z);
        prop_assert!(rel(&lhs, &rhs) < 1e-7, "conformal {}", rel(&lhs, &rhs));
    }

    #[test]
    fn adjoint_of_the_adjoint_is_the_map(seed in 0u64..1_000_000) {
        let (kx, ky) = (8, 10);
        let (x, y) = (shape(seed, kx), shape(seed + 5, ky));
        let c = random_mat(ky, kx, seed + 6);
        let xa = area(&c, &x, &y);
        prop_assert_eq!((xa.nrows(), xa.ncols()), (kx, ky));
        let back = area(&xa, &y, &x);
        prop_assert!(rel(&back, &c) < 1e-9, "area {}", rel(&back, &c));
        let xc = conformal(&c, &x, &y);
        let back = conformal(&xc, &y, &x);
        let want = range_projector(&y) * &c * range_projector(&x);
        prop_assert!(rel(&back, &want) < 1e-7, "conformal {}", rel(&back, &want));
        // and the projector is not the identity (constants are dropped), so
        // the H¹₀ restriction is what is being tested
        prop_assert!(rel(&want, &c) > 1e-6);
    }
}
