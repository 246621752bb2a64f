//! Descriptor pipeline and match_shapes on generated meshes.
mod common;

use common::{deformed, dense_basis, permuted};
use faer::Mat;
use fmap_core::pipeline::{
    compute_descriptors, match_shapes, DescriptorKind, DescriptorNormalization, DescriptorOptions,
    PipelineOptions,
};
use fmap_core::FmapError;

fn l2(m: &Mat<f64>, j: usize, mass: &[f64]) -> f64 {
    (0..m.nrows())
        .map(|i| mass[i] * m[(i, j)].powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn descriptor_subsampling_normalisation_and_landmarks() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.1);
    let (bx, by) = (dense_basis(&x, 30), dense_basis(&y, 30));
    let mut o = DescriptorOptions::default();
    o.k_descr = 30;
    o.kind = DescriptorKind::Wks { n: 40 };
    o.subsample = 4;
    let (dx, dy) = compute_descriptors(&bx, &by, &o).unwrap();
    assert_eq!((dx.ncols(), dy.ncols()), (10, 10));
    for j in 0..10 {
        assert!((l2(&dx, j, &bx.mass) - 1.0).abs() < 1e-12);
        assert!((l2(&dy, j, &by.mass) - 1.0).abs() < 1e-12);
    }
    o.normalization = DescriptorNormalization::SourceNorm;
    o.landmarks = vec![(0, 0), (5, 5)];
    o.kind = DescriptorKind::Hks { n: 40 };
    let (sx, sy) = compute_descriptors(&bx, &by, &o).unwrap();
    assert_eq!(sx.ncols(), 30);
    // Source norm: X columns unit, Y columns scaled by the same factors.
    let (raw_x, raw_y) = {
        let mut r = o.clone();
        r.normalization = DescriptorNormalization::None;
        compute_descriptors(&bx, &by, &r).unwrap()
    };
    for j in 0..30 {
        assert!((l2(&sx, j, &bx.mass) - 1.0).abs() < 1e-12);
        let f = raw_x[(3, j)] / sx[(3, j)];
        assert!((raw_y[(7, j)] / f - sy[(7, j)]).abs() < 1e-12 * (1.0 + sy[(7, j)].abs()));
    }
    o.landmarks = vec![(0, 9999)];
    assert!(matches!(
        compute_descriptors(&bx, &by, &o),
        Err(FmapError::IndexOutOfRange { .. })
    ));
}

/// A mirror-symmetric deformed sphere `x`, a vertex permutation `y` of it
/// (`perm[y] = x`), their bases (k = 40) and small pipeline options.
struct MirrorPair {
    x: mesh_io::TriMesh,
    y: mesh_io::TriMesh,
    perm: Vec<u32>,
    bx: spectral_basis::LbBasis,
    by: spectral_basis::LbBasis,
    o: PipelineOptions,
}

fn mirror_pair() -> MirrorPair {
    let x = deformed(&mesh_gen::icosphere(3), 0.15);
    let (y, perm) = permuted(&x, 21);
    let (bx, by) = (dense_basis(&x, 40), dense_basis(&y, 40));
    let mut o = PipelineOptions::default();
    o.descriptors.k_descr = 40;
    o.k_init = 15;
    o.k_final = 40;
    o.zoomout_samples = Some(300);
    MirrorPair {
        x,
        y,
        perm,
        bx,
        by,
        o,
    }
}

#[test]
fn match_shapes_recovers_permuted_mirror_symmetric_shape() {
    // `deformed` is mirror-symmetric (y ↦ −y): intrinsic descriptors cannot
    // tell the two halves apart, the orientation check must.
    let MirrorPair {
        x,
        y,
        perm,
        bx,
        by,
        o,
    } = mirror_pair();
    let n = x.n_vertices();
    let res = match_shapes(&x, &bx, &y, &by, &o).unwrap();
    let correct = res
        .point_map
        .target
        .iter()
        .zip(&perm)
        .filter(|(a, b)| a == b)
        .count();
    assert!(correct as f64 >= 0.95 * n as f64, "{correct}/{n} exact");
    // One fit per orientation plus one orientation twin per orientation.
    assert_eq!(res.candidates.len(), 4);
    assert!(!res.candidates[0].reversing);
    assert!(res.candidates[0].orientation_score < 0.5);
    let fit = |rev: bool| {
        res.candidates
            .iter()
            .find(|c| !c.twin && c.reversing == rev)
            .unwrap()
    };
    assert!(fit(false).orientation_score < 0.5 && fit(true).orientation_score > 0.5);
    assert_eq!((res.fmap.k_to(), res.fmap.k_from()), (40, 40));
}

#[test]
fn orientation_twin_holds_the_leading_block_of_its_source() {
    // Each twin is the fit of the other orientation with its leading m × m
    // block held to the check-size map of the first fit it twins: close to
    // that block, and far from the plain fit of its own orientation (whose
    // leading block is the mirror image's).
    let MirrorPair {
        x,
        y,
        bx,
        by,
        mut o,
        ..
    } = mirror_pair();
    let m = o.twin_block;
    let res = match_shapes(&x, &bx, &y, &by, &o).unwrap();
    let block = |c: &faer::Mat<f64>| c.submatrix(0, 0, m, m).to_owned();
    let rel = |a: &faer::Mat<f64>, b: &faer::Mat<f64>| (a - b).norm_l2() / b.norm_l2();
    let twins: Vec<_> = res.candidates.iter().filter(|c| c.twin).collect();
    assert_eq!(twins.len(), 2);
    for t in twins {
        let find = |rev: bool| {
            res.candidates
                .iter()
                .find(|c| !c.twin && c.fit_index == t.fit_index && c.reversing == rev)
                .unwrap()
        };
        let (source, own) = (find(!t.reversing), find(t.reversing));
        let held = rel(&block(&t.init.c), &block(&source.checked.c));
        let plain = rel(&block(&t.init.c), &block(&own.init.c));
        assert!(held < 0.4, "twin vs the block it holds: {held}");
        assert!(
            plain > 0.5,
            "twin vs the plain fit of its orientation: {plain}"
        );
    }
    // Disabled twins leave the plain candidates only.
    o.twin_block = 0;
    let plain = match_shapes(&x, &bx, &y, &by, &o).unwrap();
    assert_eq!(plain.candidates.len(), 2);
    assert!(plain.candidates.iter().all(|c| !c.twin));
}

#[test]
fn match_shapes_rejects_mismatched_inputs() {
    let x = mesh_gen::icosphere(2);
    let bx = dense_basis(&x, 30);
    let o = PipelineOptions::default(); // k_final = 100 > 30
    assert!(matches!(
        match_shapes(&x, &bx, &x, &bx, &o),
        Err(FmapError::SizeMismatch { .. })
    ));
    let small = mesh_gen::icosphere(1);
    let mut o2 = PipelineOptions::default();
    o2.k_final = 30;
    assert!(matches!(
        match_shapes(&small, &bx, &x, &bx, &o2),
        Err(FmapError::SizeMismatch { .. })
    ));
}
