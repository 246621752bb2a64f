//! `adjmap_pipeline::match_shapes` on a fixture pair with a known
//! correspondence (the tiny FAUST-style fixtures share one template, so the
//! ground truth is the identity).

use adjmap_pipeline::{
    eval_params, evaluate, match_shapes, MatchOptions, Method, PipelineError, Refine, ShapeKind,
};
use faer::Par;
use fmap_core::convert::{fmap_to_pointwise, Recovery};
use fmap_core::eval::{EvalInput, GroundTruth};
use fmap_core::FunctionalMap;
use mesh_io::TriMesh;
use spectral_basis::{compute_basis, BasisOptions, LbBasis};

fn fixture(name: &str) -> TriMesh {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/tiny/faust/");
    mesh_io::read_mesh(format!("{p}{name}.off")).unwrap()
}

fn basis(m: &TriMesh, k: usize) -> LbBasis {
    compute_basis(m, k, &BasisOptions::default()).unwrap().0
}

fn error(src: &TriMesh, tgt: &TriMesh, map: &fmap_core::PointMap) -> f64 {
    let n = src.n_vertices() as u32;
    let gt = GroundTruth::Dense((0..n).collect());
    let input = EvalInput {
        mesh_x: tgt,
        mesh_y: src,
        map,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    evaluate(
        &input,
        ShapeKind::Mesh,
        eval_params(300, src.n_vertices(), Par::Seq),
        None,
    )
    .unwrap()
    .mean_geodesic_error
}

#[test]
fn both_directions_are_good_and_the_reverse_map_is_the_area_adjoints() {
    let (src, tgt) = (fixture("tr_reg_000"), fixture("tr_reg_001"));
    let mut o = MatchOptions::default();
    o.k_init = 15;
    o.k_final = 40;
    o.zoomout_samples = Some(400);
    let (bs, bt) = (basis(&src, o.basis_size()), basis(&tgt, o.basis_size()));
    let r = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    // T : SRC → TGT and T' : TGT → SRC, shapes and sizes.
    assert_eq!(r.src_to_tgt.target.len(), src.n_vertices());
    assert_eq!(r.src_to_tgt.n_target, tgt.n_vertices());
    assert_eq!(r.tgt_to_src.target.len(), tgt.n_vertices());
    assert_eq!((r.c_xy.k_to(), r.c_xy.k_from()), (40, 40));
    // Both maps are close to the identity ground truth (a flipped or
    // swapped direction would be ~0.3 or worse).
    let e_fwd = error(&src, &tgt, &r.src_to_tgt);
    let e_rev = error(&tgt, &src, &r.tgt_to_src);
    eprintln!("forward {e_fwd:.4}, reverse {e_rev:.4}");
    assert!(e_fwd < 0.05, "forward error {e_fwd}");
    assert!(e_rev < 0.06, "reverse error {e_rev}");
    // T' is read off C_{X,Y}ᵀ (the area adjoint in LB bases), exactly.
    let adj = FunctionalMap::new(r.c_xy.c.transpose().to_owned());
    let t = fmap_to_pointwise(&adj, &bs, &bt, Recovery::Spectral, Par::Seq).unwrap();
    assert_eq!(t.target, r.tgt_to_src.target);
    // The near-isometry makes the adjoint close to the inverse (Prop. 3.1).
    assert!(r.diagnostics.adjoint_vs_inverse.area_preservation < 0.5);
    assert!(r.diagnostics.orientation.reversed < 0.2);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // Identical for every thread count.
    o.par = Par::rayon(2);
    let r2 = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    assert_eq!(r2.src_to_tgt.target, r.src_to_tgt.target);
    assert_eq!(r2.tgt_to_src.target, r.tgt_to_src.target);
}

#[test]
fn raw_estimator_with_basis_change_recovery() {
    let (src, tgt) = (fixture("tr_reg_000"), fixture("tr_reg_002"));
    let mut o = MatchOptions::default();
    o.method = Method::PaperAdjoint;
    o.refine = Refine::None;
    o.recovery = adjmap_pipeline::PointRecovery::BasisChange;
    o.k_init = 20;
    assert_eq!(o.basis_size(), 20);
    let (bs, bt) = (basis(&src, 20), basis(&tgt, 20));
    let r = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    assert!(matches!(r.init, adjmap_pipeline::InitReport::Raw { .. }));
    assert_eq!((r.k_init, r.k_final), (20, 20));
    let names: Vec<_> = r.stage_seconds.iter().map(|s| s.0).collect();
    assert_eq!(
        names,
        [
            "descriptors",
            "estimate",
            "refine",
            "pointwise",
            "diagnostics"
        ]
    );
    let e = error(&src, &tgt, &r.src_to_tgt);
    eprintln!("paper-adjoint + basis change {e:.4}");
    assert!(e.is_finite() && e < 0.5);
}

#[test]
fn bad_options_are_typed_errors_naming_the_problem() {
    let (src, tgt) = (fixture("tr_reg_000"), fixture("tr_reg_001"));
    let (bs, bt) = (basis(&src, 12), basis(&tgt, 12));
    let msg = |o: &MatchOptions| match match_shapes(&src, &bs, &tgt, &bt, o) {
        Err(PipelineError::InvalidOption(m)) => m,
        other => panic!("expected InvalidOption, got {:?}", other.map(|_| ())),
    };
    let mut o = MatchOptions::default();
    assert!(msg(&o).contains("need 100 eigenpairs but the basis has 12"));
    o.k_init = 0;
    assert!(msg(&o).contains("k_init"));
    o.k_init = 6;
    o.k_final = 5;
    assert!(msg(&o).contains("k_final = 5 is below k_init = 6"));
    o.k_final = 12;
    o.landmarks = vec![(0, 0), (5, 99_999)];
    assert!(msg(&o).contains("landmark (5, 99999) out of range"));
    o.landmarks.clear();
    let small = basis(&fixture("tr_reg_002"), 12);
    let mut cut = small.clone();
    cut.vectors = cut.vectors.subrows(0, 100).to_owned();
    match match_shapes(&src, &cut, &tgt, &bt, &o) {
        Err(PipelineError::InvalidOption(m)) => assert!(m.contains("SRC: the basis has 100 rows")),
        other => panic!("{:?}", other.map(|_| ())),
    }
}

#[test]
fn landmarks_are_held_by_both_maps_for_every_refinement() {
    let (src, tgt) = (fixture("tr_reg_000"), fixture("tr_reg_003"));
    // Deliberately "wrong" pairs (not the identity ground truth), so a map
    // that merely follows the geometry would not reproduce them.
    let lm = vec![(10u32, 400u32), (700, 20), (1200, 1300)];
    for refine in [Refine::Zoomout, Refine::Icp, Refine::None] {
        let mut o = MatchOptions::default();
        o.k_init = 10;
        o.k_final = 30;
        o.zoomout_samples = Some(300);
        o.refine = refine;
        o.landmarks = lm.clone();
        let k = o.basis_size();
        let (bs, bt) = (basis(&src, k), basis(&tgt, k));
        let r = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
        for &(s, t) in &lm {
            assert_eq!(r.src_to_tgt.target[s as usize], t, "{refine:?}: T({s})");
            assert_eq!(r.tgt_to_src.target[t as usize], s, "{refine:?}: T'({t})");
        }
    }
}

#[test]
fn zoomout_holds_landmarks_at_every_step() {
    // ZoomOut alone on an identity pair with one deliberately wrong
    // landmark: the final map keeps it and stays the identity elsewhere.
    let m = fixture("tr_reg_000");
    let b = basis(&m, 30);
    let c0 = FunctionalMap::new(faer::Mat::identity(10, 10));
    let mut zo = fmap_core::refine::ZoomOutOptions::to_size(30, 1)
        .with_samples(&m, &m, 300)
        .unwrap();
    zo.landmarks = vec![(5, 900)]; // (x, y): vertex 900 of Y is sent to 5 of X
    let z = fmap_core::refine::zoomout_refine(&c0, &b, &b, &zo).unwrap();
    assert_eq!(z.point_map.target[900], 5);
    let same = (0..m.n_vertices())
        .filter(|&i| z.point_map.target[i] == i as u32)
        .count();
    assert!(same as f64 > 0.95 * m.n_vertices() as f64, "{same}");
}

#[test]
fn landmark_restart_is_zoomout_at_every_vertex_from_the_pull_back_of_the_map() {
    // LandmarkRestart::Always equals, composed by hand: the map without
    // restart, its k0 x k0 pull-back C_{X,Y} (X = TGT, Y = SRC), ZoomOut
    // at every vertex to k1 with the landmarks held and the adjoint
    // embedding. Auto does not restart this near-isometric pair (its
    // conformality gap is below the threshold); without landmarks the
    // option changes nothing.
    use adjmap_pipeline::{LandmarkRestart, LANDMARK_RESTART_SIZES};
    use fmap_core::convert::{pointwise_to_fmap, Recovery};
    use fmap_core::refine::{zoomout_refine, ZoomOutOptions};
    let (src, tgt) = (fixture("tr_reg_000"), fixture("tr_reg_003"));
    let lm = vec![(10u32, 400u32), (700, 20), (1200, 1300)];
    let (k0, k1) = LANDMARK_RESTART_SIZES;
    let mut o = MatchOptions::default();
    o.k_init = 10;
    o.k_final = k1;
    o.zoomout_samples = Some(300);
    let (bs, bt) = (basis(&src, k1), basis(&tgt, k1));
    o.landmark_restart = LandmarkRestart::Always;
    let unchanged = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    o.landmark_restart = LandmarkRestart::Never;
    let plain = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    assert_eq!(
        unchanged.src_to_tgt, plain.src_to_tgt,
        "no landmarks: no restart"
    );
    assert_eq!(unchanged.c_xy.c, plain.c_xy.c);
    assert!(unchanged.landmark_restart.is_none());

    o.landmarks = lm.clone();
    let held = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    assert!(held.landmark_restart.is_none());
    o.landmark_restart = LandmarkRestart::Always;
    let r = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    let c0 = pointwise_to_fmap(&held.src_to_tgt, &bt, k0, &bs, k0, Par::Seq).unwrap();
    let mut zo = ZoomOutOptions::to_size(k1, 1);
    zo.landmarks = lm.iter().map(|&(s, t)| (t, s)).collect();
    zo.recovery = Recovery::Adjoint;
    let z = zoomout_refine(&c0, &bt, &bs, &zo).unwrap();
    assert_eq!((r.c_xy.k_to(), r.c_xy.k_from(), r.k_final), (k1, k1, k1));
    assert_eq!(r.c_xy.c, z.map.c);
    assert_eq!(r.src_to_tgt, z.point_map);
    assert_ne!(r.src_to_tgt, held.src_to_tgt);
    for &(s, t) in &lm {
        assert_eq!(r.src_to_tgt.target[s as usize], t, "T({s})");
        assert_eq!(r.tgt_to_src.target[t as usize], s, "T'({t})");
    }
    let rep = r.landmark_restart.unwrap();
    assert!(rep.applied && rep.sizes == (k0, k1), "{rep:?}");
    // Auto: a near-isometric pair keeps the ZoomOut map.
    o.landmark_restart = LandmarkRestart::Auto;
    let auto = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    let rep = auto.landmark_restart.unwrap();
    assert!(
        !rep.applied && rep.conformality_gap < rep.threshold,
        "{rep:?}"
    );
    assert_eq!(auto.src_to_tgt, held.src_to_tgt);
    assert_eq!(
        rep.conformality_gap,
        held.diagnostics.adjoint_vs_inverse.conformality
    );
    // The decision does not depend on the units: the target scaled by 100
    // (its basis recomputed) has the same gap, to rounding; the
    // area-preservation gap, by contrast, changes with the scale.
    let mut big = tgt.clone();
    for p in &mut big.positions {
        *p = p.map(|c| 100.0 * c);
    }
    let bb = basis(&big, k1);
    let scaled = match_shapes(&src, &bs, &big, &bb, &o).unwrap();
    let g = scaled.landmark_restart.unwrap().conformality_gap;
    assert!(
        (g - rep.conformality_gap).abs() < 1e-6 * rep.conformality_gap,
        "{g} vs {rep:?}"
    );
    let area =
        |r: &adjmap_pipeline::Correspondence| r.diagnostics.adjoint_vs_inverse.area_preservation;
    assert!(
        (area(&scaled) - area(&auto)).abs() > 0.1,
        "area gap should see the scale"
    );
    // Capped at k_final.
    o.landmark_restart = LandmarkRestart::Always;
    o.k_final = 30;
    let capped = match_shapes(&src, &bs, &tgt, &bt, &o).unwrap();
    assert_eq!(capped.c_xy.k_from(), 30);
    assert_eq!(capped.landmark_restart.unwrap().sizes, (30, 30));
}
