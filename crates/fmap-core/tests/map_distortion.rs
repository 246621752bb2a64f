//! Metric distortion of pointwise maps: closed cases and invariances.

use fmap_core::map_distortion::{map_distortion, DistortionOptions};
use fmap_core::PointMap;
use mesh_io::TriMesh;

fn nearest(m: &TriMesh, q: [f64; 3]) -> u32 {
    let d = |p: &[f64; 3]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
    (0..m.n_vertices())
        .min_by(|&a, &b| d(&m.positions[a]).total_cmp(&d(&m.positions[b])))
        .unwrap() as u32
}

/// `T : Y → X` with `T(y) = nearest(X, f(p_y))`.
fn map_by(y: &TriMesh, x: &TriMesh, f: impl Fn([f64; 3]) -> [f64; 3]) -> PointMap {
    PointMap::new(
        y.positions.iter().map(|&p| nearest(x, f(p))).collect(),
        x.n_vertices(),
    )
}

#[test]
fn isometries_have_no_distortion_and_a_fold_has_a_large_one() {
    let s = mesh_gen::icosphere(3);
    let o = DistortionOptions::default();
    let id = map_by(&s, &s, |p| p);
    assert!(map_distortion(&s, &s, &id, &o).unwrap().mean < 1e-12);
    // A global mirror image is an isometry: the distortion cannot see it.
    let mirror = map_by(&s, &s, |p| [-p[0], p[1], p[2]]);
    assert!(map_distortion(&s, &s, &mirror, &o).unwrap().mean < 1e-9);
    // Folding the upper hemisphere onto the lower one brings far-apart
    // points together.
    let fold = map_by(&s, &s, |p| [p[0], p[1], -p[2].abs()]);
    let d = map_distortion(&s, &s, &fold, &o).unwrap();
    assert!(d.mean > 0.05 && d.max > 0.2, "{d:?}");
}

/// An icosphere bent into a shape without symmetries (so that the
/// farthest-point samples have no ties to break differently after a
/// rotation).
fn lumpy() -> TriMesh {
    let mut s = mesh_gen::icosphere(3);
    for p in &mut s.positions {
        let f = 1.0 + 0.25 * p[0] + 0.1 * p[1] * p[1] + 0.05 * p[2] + 0.07 * p[0] * p[2];
        *p = [1.3 * f * p[0], f * p[1], 0.8 * f * p[2]];
    }
    s
}

#[test]
fn distortion_is_scale_and_rigid_motion_invariant() {
    let s = lumpy();
    let o = DistortionOptions::default();
    let fold = |p: [f64; 3]| [p[0], p[1], -p[2].abs()];
    let base = map_distortion(&s, &s, &map_by(&s, &s, fold), &o).unwrap();
    // X scaled by 100: the same map (vertex for vertex), the same value.
    let mut big = s.clone();
    for p in &mut big.positions {
        *p = p.map(|c| 100.0 * c);
    }
    let scaled = map_distortion(&s, &big, &map_by(&s, &s, fold), &o).unwrap();
    assert!((scaled.mean - base.mean).abs() < 1e-12 * base.mean.max(1.0));
    // Y rotated (vertex order unchanged): the samples follow the shape.
    let (c, sn) = (0.6f64, 0.8f64);
    let mut rot = s.clone();
    for p in &mut rot.positions {
        *p = [c * p[0] - sn * p[1], sn * p[0] + c * p[1], p[2]];
    }
    let rotated = map_distortion(&rot, &s, &map_by(&s, &s, fold), &o).unwrap();
    // Up to near-ties in the farthest-point order (rounding after the
    // rotation): measured 7e-5 relative.
    assert!(
        (rotated.mean - base.mean).abs() < 1e-3 * base.mean,
        "{rotated:?} vs {base:?}"
    );
}

#[test]
fn bad_maps_are_typed_errors() {
    let s = mesh_gen::icosphere(1);
    let o = DistortionOptions::default();
    let short = PointMap::new(vec![0; 3], s.n_vertices());
    assert!(map_distortion(&s, &s, &short, &o).is_err());
}

/// `Selection::Distortion` in the pipeline: the winner is the candidate of
/// least distortion among those that pass the orientation check, and its
/// score is that distortion.
#[test]
fn distortion_selection_picks_the_least_distorted_orientation_preserving_candidate() {
    use fmap_core::pipeline::{match_shapes, PipelineOptions, Selection};
    use spectral_basis::{compute_basis, BasisOptions};
    let tiny = |n: &str| {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../../fixtures/tiny/faust/{n}.off"));
        mesh_io::read_mesh(&p).unwrap()
    };
    let (x, y) = (tiny("tr_reg_010"), tiny("tr_reg_017"));
    let k = 30;
    let (bx, _) = compute_basis(&x, k, &BasisOptions::default()).unwrap();
    let (by, _) = compute_basis(&y, k, &BasisOptions::default()).unwrap();
    let mut o = PipelineOptions::default();
    o.descriptors.k_descr = k;
    o.k_init = 15;
    o.k_final = k;
    o.zoomout_samples = Some(300);
    o.selection = Selection::Distortion {
        orientation: Default::default(),
        distortion: DistortionOptions::default(),
    };
    let r = match_shapes(&x, &bx, &y, &by, &o).unwrap();
    let scored: Vec<_> = r
        .candidates
        .iter()
        .filter_map(|c| c.refined.as_ref())
        .collect();
    assert!(scored.len() >= 2, "both orientations refined");
    let w = scored[0];
    let d = w
        .distortion
        .as_ref()
        .expect("manifold fixture has a distortion");
    assert!(w.orientation.reversed < w.orientation.preserved);
    assert_eq!(w.selection_score, d.mean);
    assert!(scored
        .iter()
        .all(|s| s.selection_score >= w.selection_score));
    // Two poses of one body: the chosen map is near-isometric, not exact.
    assert!(d.mean > 0.0 && d.mean < 0.08, "{d:?}");
    assert!(r.candidates.iter().all(|c| c.check_distortion.is_some()));
}
