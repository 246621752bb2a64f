//! Paper §3.3: the adjoint equals the inverse iff the map is area-preserving
//! (area adjoint) or conformal (conformal adjoint).
//! - rigid motion + vertex relabelling: both adjoints equal the inverse;
//! - uniform scaling (conformal, not area-preserving): X^C = C_{Y,X} on H¹₀,
//!   X^A = C_{Y,X} · s² ≠ C_{Y,X};
//! - anisotropic stretch: neither.

mod common;
use adjoint::*;
use common::*;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

fn rotate(p: [f64; 3], a: f64, t: [f64; 3]) -> [f64; 3] {
    let (s, c) = a.sin_cos();
    [
        c * p[0] - s * p[1] + t[0],
        s * p[0] + c * p[1] + t[1],
        p[2] + t[2],
    ]
}

struct Case {
    c_xy: FunctionalMap,
    c_yx: FunctionalMap,
    lx: Vec<f64>,
    ly: Vec<f64>,
}

fn case(seed: u64, g: impl Fn([f64; 3]) -> [f64; 3], k: usize) -> Case {
    let mx = bumpy_sphere(1, 0.2, seed);
    let n = mx.n_vertices();
    let sigma = permutation(n, seed + 1);
    let my = relabelled(&mx, &sigma, g);
    let (sx, sy) = (Shape::new(mx, k), Shape::new(my, k));
    Case {
        c_xy: FunctionalMap::new(pullback(&sigma, &sx.basis, k, &sy.basis, k)),
        c_yx: FunctionalMap::new(pullback(&inverse(&sigma), &sy.basis, k, &sx.basis, k)),
        lx: sx.lambda(k),
        ly: sy.lambda(k),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn rigid_motion_adjoints_are_the_inverse(seed in 0u64..1_000_000, a in 0.0f64..6.0) {
        // reduced basis k = 12 < n: exact because eigenvalues are simple
        let c = case(seed, |p| rotate(p, a, [0.3, -1.0, 2.0]), 12);
        let d = adjoint_diagnostics(&c.c_xy, &c.c_yx, &c.lx, &c.ly).unwrap();
        prop_assert!(d.area_preservation < 1e-8, "{d:?}");
        prop_assert!(d.conformality < 1e-8, "{d:?}");
        let xa = area_adjoint_lb(&c.c_xy).unwrap();
        prop_assert!(rel(&xa.matrix, &c.c_yx.c) < 1e-8);
    }

    #[test]
    fn uniform_scaling_is_conformal_not_area_preserving(seed in 0u64..1_000_000, s in 1.3f64..2.5) {
        let n = 42;
        let c = case(seed, |p| [s * p[0], s * p[1], s * p[2]], n);
        let d = adjoint_diagnostics(&c.c_xy, &c.c_yx, &c.lx, &c.ly).unwrap();
        prop_assert!(d.conformality < 1e-8, "{d:?}");
        prop_assert!(d.area_preservation > 0.2, "{d:?}");
        // X^A = s² C_{Y,X} exactly (areas scale by s²)
        let xa = area_adjoint_lb(&c.c_xy).unwrap();
        let scaled = &c.c_yx.c * faer::Scale(s * s);
        prop_assert!(rel(&xa.matrix, &scaled) < 1e-8);
    }

    #[test]
    fn anisotropic_stretch_is_neither(seed in 0u64..1_000_000, s in 1.4f64..2.0) {
        let n = 42;
        let c = case(seed, |p| [s * p[0], p[1], p[2] / s], n);
        let d = adjoint_diagnostics(&c.c_xy, &c.c_yx, &c.lx, &c.ly).unwrap();
        prop_assert!(d.area_preservation > 0.05, "{d:?}");
        prop_assert!(d.conformality > 0.05, "{d:?}");
    }
}

#[test]
fn diagnostics_serialise_to_json() {
    let c = case(3, |p| [2.0 * p[0], p[1], p[2]], 10);
    let d = adjoint_diagnostics(&c.c_xy, &c.c_yx, &c.lx, &c.ly).unwrap();
    let s = serde_json::to_string(&d).unwrap();
    let v: serde_json::Value = serde_json::from_str(&s).unwrap();
    // The serialised numbers are the computed ones ...
    assert_eq!(
        v["area_preservation"].as_f64(),
        Some(d.area_preservation),
        "{s}"
    );
    assert_eq!(v["conformality"].as_f64(), Some(d.conformality), "{s}");
    // ... and a 2× stretch along x is neither area-preserving nor conformal.
    assert!(d.area_preservation > 1e-2 && d.conformality > 1e-2, "{d:?}");
}
