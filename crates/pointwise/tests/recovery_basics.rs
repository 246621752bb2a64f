//! Identities and error paths of the recovery functions on small generated
//! meshes (dense eigenbases).

mod common;

use common::{dense_basis, exact_fraction, gt_fmap};
use faer::{Mat, Par};
use fmap_core::{FunctionalMap, PointMap};
use mesh_gen::deformed_spheres::DeformedSphereParams;
use pointwise::{
    estimate_adjoint, nn_recovery, recover_from_fmap, recover_with_inverse, rmc15,
    ChangeOfBasisParams, Embedding, PointwiseError, Rmc15Params, Rmc15Update,
};
use spectral_basis::LbBasis;

fn small_pair() -> (mesh_io::TriMesh, mesh_io::TriMesh, LbBasis, LbBasis) {
    let p = DeformedSphereParams {
        rings: 10,
        segments: 20,
        ..Default::default()
    };
    let (mesh_x, mesh_y) = (p.sphere(1, 6), p.sphere(7, 2));
    let (bx, by) = (dense_basis(&mesh_x, 40), dense_basis(&mesh_y, 40));
    (mesh_x, mesh_y, bx, by)
}

/// A fixed permutation of the vertices of `mesh` (Y = permuted copy of X's
/// deformation) so the ground truth is not the identity.
fn permuted(mesh: &mesh_io::TriMesh) -> (mesh_io::TriMesh, PointMap) {
    let n = mesh.n_vertices();
    let perm: Vec<u32> = (0..n as u32).map(|i| (i * 37 + 11) % n as u32).collect(); // new i ← old perm[i]
    assert_eq!(
        {
            let mut s = perm.clone();
            s.sort();
            s.dedup();
            s.len()
        },
        n,
        "37 coprime to n"
    );
    let mut inv = vec![0u32; n];
    for (new, &old) in perm.iter().enumerate() {
        inv[old as usize] = new as u32;
    }
    let positions = perm.iter().map(|&o| mesh.positions[o as usize]).collect();
    let faces = mesh
        .faces
        .iter()
        .map(|f| f.map(|v| inv[v as usize]))
        .collect();
    // T : Y → X, vertex `new` of Y is vertex perm[new] of X.
    (
        mesh_io::TriMesh::new(positions, faces),
        PointMap::new(perm, n),
    )
}

#[test]
fn nn_is_exact_on_a_permuted_copy_in_both_embeddings() {
    let p = DeformedSphereParams {
        rings: 10,
        segments: 20,
        ..Default::default()
    };
    let mesh_x = p.sphere(3, 4);
    let (mesh_y, truth) = permuted(&mesh_x);
    let (bx, by) = (dense_basis(&mesh_x, 30), dense_basis(&mesh_y, 30));
    let c = gt_fmap(&truth, &bx, &by, 30, 30);
    for emb in [Embedding::Spectral, Embedding::Dirac] {
        let t = nn_recovery(&c, &bx, &by, emb, Par::Seq).unwrap();
        assert_eq!(exact_fraction(&t, &truth), 1.0, "{emb:?}");
    }
    let cob = recover_from_fmap(&c, &bx, &by, &ChangeOfBasisParams::default()).unwrap();
    assert_eq!(exact_fraction(&cob.map, &truth), 1.0);
}

#[test]
fn kappa_estimate_reproduces_the_inverse_maps_adjoint() {
    // Bijection T = identity between two deformed spheres: X^A_{X,Y} is the
    // transpose of C_{Y,X} = Φ_Xᵀ A_X Φ_Y (Prop. 3.1/3.2), here truncated.
    let (_, _, bx, by) = small_pair();
    let id = PointMap::identity(bx.n_vertices());
    let k = 20;
    let c_xy = gt_fmap(&id, &bx, &by, k, k);
    let c_yx = gt_fmap(&id, &by, &bx, k, k);
    let est = estimate_adjoint(&c_xy, &bx, &by).unwrap();
    let truth = c_yx.c.transpose().to_owned();
    let rel = (&est.x_adjoint - &truth).norm_l2() / truth.norm_l2();
    // Against the naive guess X^A ≈ C_{X,Y} (area preserving maps only):
    let naive = (&c_xy.c - &truth).norm_l2() / truth.norm_l2();
    eprintln!("relative error of X^A: κ estimate {rel:.3e}, naive C {naive:.3e}");
    assert!(rel < 0.5 * naive, "κ estimate {rel} vs naive {naive}");
    // κ integrates to area(Y): ∫_X κ dA_X = ∫_Y 1 dA_Y (up to truncation).
    let int_x: f64 = est.kappa.iter().zip(&bx.mass).map(|(k, a)| k * a).sum();
    let area_y: f64 = by.mass.iter().sum();
    assert!(
        (int_x - area_y).abs() < 1e-8 * area_y,
        "{int_x} vs {area_y}"
    );
}

#[test]
fn with_exact_inverse_the_new_basis_orthonormalises_c() {
    // C̃ᵀ C̃ = Cᵀ H̃ C = I when H̃ = C_{Y,X}ᵀ C_{Y,X} with the full basis on X
    // (proof of Prop. 7.1), checked on the first k_X columns.
    let p = DeformedSphereParams {
        rings: 8,
        segments: 16,
        ..Default::default()
    };
    let (mesh_x, mesh_y) = (p.sphere(0, 7), p.sphere(7, 0));
    let nv = mesh_x.n_vertices();
    let (bx, by) = (dense_basis(&mesh_x, nv), dense_basis(&mesh_y, nv));
    let id = PointMap::identity(nv);
    let c_xy = gt_fmap(&id, &bx, &by, 10, nv);
    let c_yx = gt_fmap(&id, &by, &bx, nv, nv);
    let rec =
        recover_with_inverse(&c_xy, &c_yx, &bx, &by, &ChangeOfBasisParams::default()).unwrap();
    let g: Mat<f64> = rec.c_tilde.transpose() * &rec.c_tilde;
    let err = (&g - Mat::<f64>::identity(10, 10)).norm_l2();
    assert!(err < 1e-8, "‖C̃ᵀC̃ − I‖ = {err}");
    assert_eq!(exact_fraction(&rec.map, &id), 1.0);
}

#[test]
fn rmc15_with_a_strong_anchor_equals_nn_and_reports_sigma() {
    let (_, _, bx, by) = small_pair();
    let id = PointMap::identity(bx.n_vertices());
    let c = gt_fmap(&id, &bx, &by, 30, 30);
    let nn = nn_recovery(&c, &bx, &by, Embedding::Spectral, Par::Seq).unwrap();
    let params = Rmc15Params {
        update: Rmc15Update::Regularised(1e12),
        ..Default::default()
    };
    let r = rmc15(&c, &bx, &by, &params).unwrap();
    assert_eq!(r.map, nn);
    assert_eq!(r.sigma2.len(), params.iterations + 1);
    // Free updates: σ² decreases from its initial value; maps stay valid.
    for update in [Rmc15Update::Regularised(1e-2), Rmc15Update::Orthogonal] {
        let r = rmc15(
            &c,
            &bx,
            &by,
            &Rmc15Params {
                update,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            r.sigma2.last().unwrap() < &r.sigma2[0],
            "{update:?}: {:?}",
            r.sigma2
        );
        assert_eq!(r.map.n_target, bx.n_vertices());
        assert!(exact_fraction(&r.map, &id) > 0.5, "{update:?}");
    }
}

#[test]
fn parallel_and_sequential_searches_agree() {
    let (_, _, bx, by) = small_pair();
    let id = PointMap::identity(bx.n_vertices());
    let c = gt_fmap(&id, &bx, &by, 20, 30);
    let par = Par::rayon(2);
    let a = nn_recovery(&c, &bx, &by, Embedding::Spectral, Par::Seq).unwrap();
    let b = nn_recovery(&c, &bx, &by, Embedding::Spectral, par).unwrap();
    assert_eq!(a, b);
    let ra = rmc15(&c, &bx, &by, &Rmc15Params::default()).unwrap();
    let rb = rmc15(
        &c,
        &bx,
        &by,
        &Rmc15Params {
            par,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(ra.map, rb.map);
    let pa = ChangeOfBasisParams::default();
    let pb = ChangeOfBasisParams {
        par,
        ..Default::default()
    };
    assert_eq!(
        recover_from_fmap(&c, &bx, &by, &pa).unwrap().map,
        recover_from_fmap(&c, &bx, &by, &pb).unwrap().map
    );
}

#[test]
fn bad_inputs_give_typed_errors() {
    let (_, _, bx, by) = small_pair();
    let big = FunctionalMap::new(Mat::<f64>::zeros(41, 10));
    assert!(matches!(
        nn_recovery(&big, &bx, &by, Embedding::Spectral, Par::Seq),
        Err(PointwiseError::BasisTooSmall { .. })
    ));
    let mut nan = Mat::<f64>::identity(10, 10);
    nan[(2, 3)] = f64::NAN;
    let nan = FunctionalMap::new(nan);
    assert!(matches!(
        recover_from_fmap(&nan, &bx, &by, &ChangeOfBasisParams::default()),
        Err(PointwiseError::NonFinite { .. })
    ));
    assert!(matches!(
        rmc15(&nan, &bx, &by, &Rmc15Params::default()),
        Err(PointwiseError::NonFinite { .. })
    ));
    let c = FunctionalMap::new(Mat::<f64>::identity(10, 10));
    let wrong_inv = FunctionalMap::new(Mat::<f64>::identity(10, 9));
    assert!(matches!(
        recover_with_inverse(&c, &wrong_inv, &bx, &by, &ChangeOfBasisParams::default()),
        Err(PointwiseError::DimensionMismatch { .. })
    ));
    let too_many_cols = ChangeOfBasisParams {
        search_columns: Some(11),
        ..Default::default()
    };
    assert!(matches!(
        recover_from_fmap(&c, &bx, &by, &too_many_cols),
        Err(PointwiseError::DimensionMismatch { .. })
    ));
    // A map that is zero has κ = 0 and a singular M_κ.
    let zero = FunctionalMap::new(Mat::<f64>::zeros(10, 10));
    assert!(matches!(
        estimate_adjoint(&zero, &bx, &by),
        Err(PointwiseError::Singular { .. })
    ));
}

#[test]
fn map_quality_reports_zero_error_for_the_truth_and_positive_otherwise() {
    use fmap_core::eval::GroundTruth;
    let m = mesh_gen::icosphere(2);
    let mass = dec_operators::lumped_mass(&m);
    let n = m.n_vertices();
    let gt = GroundTruth::Dense((0..n as u32).collect());
    let q = pointwise::map_quality(&m, &mass, &PointMap::identity(n), &gt, Par::Seq).unwrap();
    assert_eq!(q.mean_error, 0.0);
    assert!((q.coverage - 1.0).abs() < 1e-12 && q.surjectivity == 1.0);
    assert!((q.curve.auc() - 1.0).abs() < 1e-12);
    // Everything to vertex 0: error = geodesic distance to vertex 0 / √area.
    let collapsed = PointMap::new(vec![0; n], n);
    let q = pointwise::map_quality(&m, &mass, &collapsed, &gt, Par::Seq).unwrap();
    assert!(q.mean_error > 0.2 && q.surjectivity == 1.0 / n as f64);
    // Geodesics on the inscribed polyhedron are at most π (radial projection
    // to the unit sphere only lengthens curves).
    assert!(q
        .errors
        .iter()
        .all(|&e| e <= std::f64::consts::PI / m.surface_area().sqrt() + 1e-9));
}
