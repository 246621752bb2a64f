//! ICP, ZoomOut and shape differences.
mod common;

use common::{deformed, dense_basis, max_abs_diff, permuted};
use faer::{Mat, Par};
use fmap_core::convert::{pointwise_to_fmap, Recovery};
use fmap_core::refine::icp::nearest_orthogonal;
use fmap_core::refine::{icp_refine, zoomout_refine, IcpOptions, ShapeDifference, ZoomOutOptions};
use fmap_core::{FunctionalMap, PointMap};

fn truncate(c: &FunctionalMap, k: usize) -> FunctionalMap {
    FunctionalMap::new(c.c.as_ref().submatrix(0, 0, k, k).to_owned())
}

/// A shape `x` and a vertex-permuted copy `y` (`y`'s vertex `i` is `x`'s
/// `perm[i]`: an exact isometry), their dense bases with `k` pairs and the
/// ground truth `C_{X,Y}` (`k × k`), the pull-back of `T : Y → X`.
struct PermutedCopy {
    x: mesh_io::TriMesh,
    perm: Vec<u32>,
    bx: spectral_basis::LbBasis,
    by: spectral_basis::LbBasis,
    gt: FunctionalMap,
}

fn permuted_copy(x: mesh_io::TriMesh, seed: u64, k: usize) -> PermutedCopy {
    let (y, perm) = permuted(&x, seed);
    let (bx, by) = (dense_basis(&x, k), dense_basis(&y, k));
    let t = PointMap::new(perm.clone(), x.n_vertices());
    let gt = pointwise_to_fmap(&t, &bx, k, &by, k, Par::Seq).unwrap();
    PermutedCopy {
        x,
        perm,
        bx,
        by,
        gt,
    }
}

#[test]
fn icp_output_is_orthogonal_and_recovers_isometry() {
    let k = 20;
    let PermutedCopy {
        perm, bx, by, gt, ..
    } = permuted_copy(deformed(&mesh_gen::icosphere(2), 0.15), 3, k);
    // Perturb the ground truth, then refine.
    let noisy = FunctionalMap::new(&gt.c + common::random_mat(k, k, 1) * faer::Scale(0.05));
    let res = icp_refine(&noisy, &bx, &by, &IcpOptions::default()).unwrap();
    let ctc = res.map.c.transpose() * &res.map.c;
    assert!(max_abs_diff(&ctc, &Mat::identity(k, k)) < 1e-10);
    assert_eq!(res.point_map.target, perm);
    // Rectangular: semi-orthogonal.
    let rect = FunctionalMap::new(gt.c.as_ref().submatrix(0, 0, 12, 20).to_owned());
    let r = icp_refine(&rect, &bx, &by, &IcpOptions::default()).unwrap();
    let cct = &r.map.c * r.map.c.transpose();
    assert!(max_abs_diff(&cct, &Mat::identity(12, 12)) < 1e-10);
}

/// ICP from a given starting map: from the map `icp_refine` itself would
/// recover, the same result bit for bit; from another map, what that map
/// leads to (here a stable ground truth: no change); a map of the wrong
/// size or with out-of-range targets is an error, also with zero rounds.
#[test]
fn icp_from_a_starting_map_equals_icp_and_checks_the_map() {
    use fmap_core::convert::{fmap_to_pointwise, Recovery};
    use fmap_core::refine::icp_refine_from;
    use fmap_core::FmapError;
    let k = 16;
    let PermutedCopy {
        x,
        perm,
        bx,
        by,
        gt,
        ..
    } = permuted_copy(deformed(&mesh_gen::icosphere(2), 0.15), 3, k);
    let n = x.n_vertices();
    let noisy = FunctionalMap::new(&gt.c + common::random_mat(k, k, 4) * faer::Scale(0.3));
    let mut opts = IcpOptions::default();
    opts.max_iter = 3;
    let t0 = fmap_to_pointwise(&noisy, &bx, &by, Recovery::Spectral, Par::Seq).unwrap();
    assert_ne!(t0.target, perm, "the start must not be the answer already");
    let a = icp_refine(&noisy, &bx, &by, &opts).unwrap();
    let b = icp_refine_from(&noisy, t0, &bx, &by, &opts).unwrap();
    assert!(a.map.c == b.map.c && a.point_map == b.point_map && a.iterations == b.iterations);
    let from_gt = icp_refine_from(&noisy, PointMap::new(perm.clone(), n), &bx, &by, &opts).unwrap();
    assert_eq!(from_gt.point_map.target, perm);
    assert_eq!(
        from_gt.iterations, 1,
        "a stable start stops after one round"
    );
    opts.max_iter = 0;
    let short = PointMap::new(perm[..n - 1].to_vec(), n);
    assert!(matches!(
        icp_refine_from(&noisy, short, &bx, &by, &opts),
        Err(FmapError::SizeMismatch { .. })
    ));
    let mut bad = perm.clone();
    bad[0] = n as u32;
    assert!(matches!(
        icp_refine_from(
            &noisy,
            PointMap {
                target: bad,
                n_target: n
            },
            &bx,
            &by,
            &opts
        ),
        Err(FmapError::IndexOutOfRange { .. })
    ));
}

#[test]
fn nearest_orthogonal_determinant_fix() {
    // A reflection stays a reflection unless forced to a rotation.
    let mut m = Mat::<f64>::identity(4, 4);
    m[(3, 3)] = -0.5;
    let keep = nearest_orthogonal(m.as_ref(), false).unwrap();
    assert!((keep.determinant() + 1.0).abs() < 1e-12);
    let rot = nearest_orthogonal(m.as_ref(), true).unwrap();
    assert!((rot.determinant() - 1.0).abs() < 1e-12);
    assert!(max_abs_diff(&(rot.transpose() * &rot), &Mat::identity(4, 4)) < 1e-12);
    assert!(max_abs_diff(&rot, &Mat::identity(4, 4)) < 1e-12);
}

#[test]
fn zoomout_at_full_rank_with_correct_map_is_a_fixed_point() {
    let x = mesh_gen::icosphere(1);
    let n = x.n_vertices();
    let PermutedCopy {
        perm, bx, by, gt, ..
    } = permuted_copy(x, 11, n);
    let t = PointMap::new(perm.clone(), n);
    let res = zoomout_refine(&gt, &bx, &by, &ZoomOutOptions::to_size(n, 1)).unwrap();
    assert_eq!(res.steps, 0);
    assert_eq!(res.point_map, t);
    assert!(res.fixed_point_residual < 1e-12);
    assert!(max_abs_diff(&res.map.c, &gt.c) < 1e-12);
}

#[test]
fn zoomout_upsamples_truncated_ground_truth_to_exact_map() {
    // Non-symmetric shape and a permuted copy: exact isometry.
    let k1 = 60;
    let PermutedCopy {
        x,
        perm,
        bx,
        by,
        gt,
        ..
    } = permuted_copy(deformed(&mesh_gen::icosphere(2), 0.15), 5, k1);
    let n = x.n_vertices();
    let t = PointMap::new(perm.clone(), n);
    // Every recovery of ZoomOutOptions::recovery (an isometry: C is
    // orthogonal, so all three comparisons agree; Dirac weighs the sampled
    // rows by their own vertices' masses, which differ under the
    // permutation).
    let recoveries = [Recovery::Spectral, Recovery::Dirac, Recovery::Adjoint];
    for ((samples, step), recovery) in [
        (None, 1),
        (Some((0..n as u32).step_by(2).collect::<Vec<_>>()), 4),
    ]
    .into_iter()
    .flat_map(|s| recoveries.map(|r| (s.clone(), r)))
    {
        let mut o = ZoomOutOptions::to_size(k1, step);
        o.recovery = recovery;
        if let Some(s) = &samples {
            o.samples_x = Some(s.clone());
            // Samples of Y are the images of the samples of X under T⁻¹.
            let mut inv = vec![0u32; n];
            for (yy, &xx) in perm.iter().enumerate() {
                inv[xx as usize] = yy as u32;
            }
            o.samples_y = Some(s.iter().map(|&v| inv[v as usize]).collect());
        }
        let res = zoomout_refine(&truncate(&gt, 8), &bx, &by, &o).unwrap();
        assert_eq!(
            res.point_map,
            t,
            "samples {:?}, {recovery:?}",
            samples.is_some()
        );
        assert!(max_abs_diff(&res.map.c, &gt.c) < 1e-8);
        assert!(res.fixed_point_residual < 1e-8);
    }
}

#[test]
fn shape_differences_of_an_isometry_are_identity() {
    let x = deformed(&mesh_gen::icosphere(2), 0.15);
    let n = x.n_vertices();
    let PermutedCopy { bx, by, gt: c, .. } = permuted_copy(x, 8, n);
    let da = ShapeDifference::area(&c);
    assert!(
        da.deviation_from_identity() < 1e-8,
        "{}",
        da.deviation_from_identity()
    );
    let dc = ShapeDifference::conformal(&c, &bx.eigenvalues, &by.eigenvalues, 1e-9);
    assert!(
        dc.deviation_from_identity() < 1e-6,
        "{}",
        dc.deviation_from_identity()
    );
    assert!((0..n).all(|j| dc.matrix[(0, j)] == 0.0));
}

#[test]
fn shape_differences_detect_area_distortion() {
    // Identity map onto a deformed copy: area changes, D^A ≠ I.
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.2);
    let n = x.n_vertices();
    let (bx, by) = (dense_basis(&x, n), dense_basis(&y, n));
    let c = pointwise_to_fmap(&PointMap::identity(n), &bx, n, &by, n, Par::Seq).unwrap();
    let da = ShapeDifference::area(&c);
    // Full rank: D^A = Φ_Xᵀ A_Y Φ_X (A_Y in X's vertex order), trace = Σ a_Y/a_X.
    let tr: f64 = (0..n).map(|i| da.matrix[(i, i)]).sum();
    let expect: f64 = (0..n).map(|i| by.mass[i] / bx.mass[i]).sum();
    assert!((tr - expect).abs() < 1e-8 * expect);
    assert!(da.deviation_from_identity() > 0.1);
}

#[test]
fn zoomout_samples_do_not_depend_on_vertex_order() {
    // Y is X with its vertices renumbered (T: Y → X is `perm`): the spatial
    // samples of Y must be the same points as those of X (as a set: the
    // order can differ where two candidates are exactly equidistant, which
    // the deformed icosphere's symmetry produces once).
    let x = deformed(&mesh_gen::icosphere(3), 0.15);
    let (y, perm) = permuted(&x, 7);
    let zo = ZoomOutOptions::to_size(20, 1)
        .with_samples(&x, &y, 60)
        .unwrap();
    let (sx, sy) = (zo.samples_x.unwrap(), zo.samples_y.unwrap());
    assert_eq!((sx.len(), sy.len()), (60, 60));
    let mut carried: Vec<u32> = sy.iter().map(|&v| perm[v as usize]).collect();
    let mut sx_sorted = sx.clone();
    carried.sort_unstable();
    sx_sorted.sort_unstable();
    assert_eq!(carried, sx_sorted);
    // at least the final size; none when that covers the whole mesh
    let zo = ZoomOutOptions::to_size(30, 1)
        .with_samples(&x, &y, 10)
        .unwrap();
    assert_eq!(zo.samples_x.map(|s| s.len()), Some(30));
    let all = ZoomOutOptions::to_size(20, 1)
        .with_samples(&x, &y, x.n_vertices())
        .unwrap();
    assert!(all.samples_x.is_none() && all.samples_y.is_none());
}

#[test]
fn sampled_dirac_zoomout_weighs_each_sampled_row_by_its_own_mass() {
    // A strongly deformed shape (vertex masses vary widely) and a permuted
    // copy: with the sampled rows weighted by their own vertices' masses,
    // matching rows are equal and ZoomOut from the truncated ground truth
    // returns the exact map; weights taken from the wrong vertices would
    // scale the matching rows apart.
    let k1 = 40;
    let PermutedCopy {
        x,
        perm,
        bx,
        by,
        gt,
        ..
    } = permuted_copy(deformed(&mesh_gen::icosphere(2), 0.6), 11, k1);
    let n = x.n_vertices();
    let t = PointMap::new(perm.clone(), n);
    let mut inv = vec![0u32; n];
    for (yy, &xx) in perm.iter().enumerate() {
        inv[xx as usize] = yy as u32;
    }
    let s: Vec<u32> = (0..n as u32).step_by(2).collect();
    let mut o = ZoomOutOptions::to_size(k1, 2);
    o.recovery = Recovery::Dirac;
    o.samples_x = Some(s.clone());
    o.samples_y = Some(s.iter().map(|&v| inv[v as usize]).collect());
    let res = zoomout_refine(&truncate(&gt, 8), &bx, &by, &o).unwrap();
    assert_eq!(res.point_map, t);
}
