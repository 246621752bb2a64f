//! Proposition 6.1: for cycle-consistent bijections T_ij : S_i → S_j in full
//! bases, X_ii = I, X_ji X_ij = I and X_ki X_jk X_ij = I. Here X_ij is the
//! adjoint of the pull-back C_{j,i} (k_i × k_j) induced by T_ij, so it maps
//! L²(S_i) → L²(S_j). The conformal version holds on H¹₀: the products equal
//! the projector I − e₀e₀ᵀ (row/column 0 is the constant function).

mod common;
use adjoint::*;
use common::*;
use faer::Mat;
use fmap_core::FunctionalMap;
use proptest::prelude::*;

fn compose(t_ij: &[u32], t_jk: &[u32]) -> Vec<u32> {
    t_ij.iter().map(|&j| t_jk[j as usize]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(2017), .. ProptestConfig::default() })]

    #[test]
    fn adjoints_are_cycle_consistent(seed in 0u64..1_000_000) {
        let m1 = bumpy_sphere(1, 0.2, seed);
        let n = m1.n_vertices();
        // S2, S3 are relabelled deformations of S1; T_12: S1 → S2 etc.
        let s2 = permutation(n, seed + 1); // vertex y of S2 sits at S1 vertex s2[y]
        let s3 = permutation(n, seed + 2);
        let m2 = relabelled(&m1, &s2, |p| [1.5 * p[0], p[1], p[2]]);
        let m3 = relabelled(&m1, &s3, |p| [p[0], p[1] + 0.3 * p[2] * p[2], 0.7 * p[2]]);
        let shapes = [Shape::new(m1, n), Shape::new(m2, n), Shape::new(m3, n)];
        // T_1j : S1 → Sj is the inverse relabelling
        let t = |i: usize, j: usize| -> Vec<u32> {
            let to = |k: usize| -> Vec<u32> { match k { 0 => (0..n as u32).collect(), 1 => inverse(&s2), _ => inverse(&s3) } };
            let from = |k: usize| -> Vec<u32> { match k { 0 => (0..n as u32).collect(), 1 => s2.clone(), _ => s3.clone() } };
            compose(&from(i), &to(j)) // S_i → S1 → S_j
        };
        // X_ij: adjoint of C_{j,i} = pull-back by T_ij (C_{j,i}: k_i × k_j)
        let x = |i: usize, j: usize, conformal: bool| -> Mat<f64> {
            let c_ji = FunctionalMap::new(pullback(&t(i, j), &shapes[j].basis, n, &shapes[i].basis, n));
            if conformal {
                conformal_adjoint_lb(&c_ji, &shapes[j].lambda(n), &shapes[i].lambda(n), PINV_REL_TOL).unwrap().matrix
            } else {
                area_adjoint_lb(&c_ji).unwrap().matrix
            }
        };
        let eye = identity(n);
        let mut proj = identity(n);
        proj[(0, 0)] = 0.0;
        for conformal in [false, true] {
            let want = if conformal { &proj } else { &eye };
            for i in 0..3 {
                prop_assert!(rel(&x(i, i, conformal), want) < 1e-8);
                for j in 0..3 {
                    let two = x(j, i, conformal) * x(i, j, conformal);
                    prop_assert!(rel(&two, want) < 1e-7, "{i}{j} conformal={conformal}: {}", rel(&two, want));
                    if i != j {
                        let k = 3 - i - j; // the third shape
                        let three = x(k, i, conformal) * x(j, k, conformal) * x(i, j, conformal);
                        prop_assert!(rel(&three, want) < 1e-7, "cycle {i}{j}{k}: {}", rel(&three, want));
                    }
                }
            }
        }
    }
}
