//! Prop. 7.1 / Figure 5: with a fixed 3-dimensional basis on X and a growing
//! basis on Y, the change-of-basis recovery error vanishes at the full basis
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
    let mesh_x = p.sphere(0, 7);
    let mesh_y = p.sphere(6, 1);
    let n = mesh_x.n_vertices();
    assert_eq!(n, 290);
    let basis_x = dense_basis(&mesh_x, n);
    let basis_y = dense_basis(&mesh_y, n);
    let truth = PointMap::identity(n);
    let k_x = 3;
    let mut nn_err = Vec::new();
    let mut cob_err = Vec::new();
    let ks = [3usize, 10, 40, 120, 200, n];
    for &k_y in &ks {
        let c_xy = gt_fmap(&truth, &basis_x, &basis_y, k_x, k_y);
        // C_{Y,X} in the full basis of X (as in the paper's experiment),
        // induced by T⁻¹ = identity: Φ_Xᵀ A_X Φ_Y (n × k_Y).
        let c_yx = gt_fmap(&truth, &basis_y, &basis_x, k_y, n);
        let nn = nn_recovery(&c_xy, &basis_x, &basis_y, Embedding::Spectral, Par::Seq).unwrap();
        let cob = recover_with_inverse(
            &c_xy,
            &c_yx,
            &basis_x,
            &basis_y,
            &ChangeOfBasisParams::default(),
        )
        .unwrap();
        nn_err.push(mean_euclidean_error(&mesh_x, &nn, &truth));
        cob_err.push(mean_euclidean_error(&mesh_x, &cob.map, &truth));
        let _ = FunctionalMap::k_from(&c_xy);
    }
    eprintln!("k_Y: {ks:?}\nNN : {nn_err:?}\nCoB: {cob_err:?}");
    let last = ks.len() - 1;
    // Full basis: exact recovery of every vertex.
    assert!(
        cob_err[last] < 1e-12,
        "change of basis at k_Y = n: {}",
        cob_err[last]
    );
    // The error decreases monotonically and is large for small k_Y.
    assert!(
        cob_err.windows(2).all(|w| w[1] <= w[0] + 1e-12),
        "{cob_err:?}"
    );
    assert!(cob_err[0] > 0.05);
    // NN does not improve with k_Y: stays within a factor 2 of its k_Y = 3 value
    // and far from zero.
    assert!(nn_err[last] > 0.5 * nn_err[0], "NN improved: {nn_err:?}");
    assert!(nn_err[last] > 0.05);
}
