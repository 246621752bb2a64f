//! Prop. 7.1 / Figure 5: with a fixed 3-dimensional basis on M and a growing
//! basis on N, the change-of-basis recovery error vanishes at the full basis
//! while plain nearest-neighbour search does not improve.

mod common;

use common::{dense_basis, gt_fmap, mean_euclidean_error};
use faer::Par;
use fmap_core::{FunctionalMap, PointMap};
use mesh_gen::deformed_spheres::DeformedSphereParams;
use pointwise::{nn_recovery, recover_with_inverse, ChangeOfBasisParams, Embedding};

#[test]
fn change_of_basis_error_vanishes_at_full_basis_nn_does_not() {
    let p = DeformedSphereParams {
        rings: 12,
        segments: 24,
        ..Default::default()
    };
    let mesh_m = p.sphere(0, 7);
    let mesh_n = p.sphere(6, 1);
    let n = mesh_m.n_vertices();
    assert_eq!(n, 290);
    let basis_m = dense_basis(&mesh_m, n);
    let basis_n = dense_basis(&mesh_n, n);
    let truth = PointMap::identity(n);
    let k_m = 3;
    let mut nn_err = Vec::new();
    let mut cob_err = Vec::new();
    let ks = [3usize, 10, 40, 120, 200, n];
    for &k_n in &ks {
        let c_mn = gt_fmap(&truth, &basis_m, &basis_n, k_m, k_n);
        // C_{N,M} in the full basis of M (as in the paper's experiment),
        // induced by T⁻¹ = identity: Φ_Mᵀ A_M Φ_N (n × k_N).
        let c_nm = gt_fmap(&truth, &basis_n, &basis_m, k_n, n);
        let nn = nn_recovery(&c_mn, &basis_m, &basis_n, Embedding::Spectral, Par::Seq).unwrap();
        let cob = recover_with_inverse(
            &c_mn,
            &c_nm,
            &basis_m,
            &basis_n,
            &ChangeOfBasisParams::default(),
        )
        .unwrap();
        nn_err.push(mean_euclidean_error(&mesh_m, &nn, &truth));
        cob_err.push(mean_euclidean_error(&mesh_m, &cob.map, &truth));
        let _ = FunctionalMap::k_from(&c_mn);
    }
    eprintln!("k_N: {ks:?}\nNN : {nn_err:?}\nCoB: {cob_err:?}");
    let last = ks.len() - 1;
    // Full basis: exact recovery of every vertex.
    assert!(
        cob_err[last] < 1e-12,
        "change of basis at k_N = n: {}",
        cob_err[last]
    );
    // The error decreases monotonically and is large for small k_N.
    assert!(
        cob_err.windows(2).all(|w| w[1] <= w[0] + 1e-12),
        "{cob_err:?}"
    );
    assert!(cob_err[0] > 0.05);
    // NN does not improve with k_N: stays within a factor 2 of its k_N = 3 value
    // and far from zero.
    assert!(nn_err[last] > 0.5 * nn_err[0], "NN improved: {nn_err:?}");
    assert!(nn_err[last] > 0.05);
}
