//! FAUST-, SCAPE- and TOSCA-style sets: topology, ground truth, determinism.

mod common;
use common::{assert_sphere_like, dist};
use mesh_gen::humanoid::{self, HumanoidParams};
use mesh_gen::{faust_style, scape_style, tosca_style, Size};
use std::sync::OnceLock;

fn scape() -> &'static mesh_gen::ScapeSet {
    static S: OnceLock<mesh_gen::ScapeSet> = OnceLock::new();
    S.get_or_init(|| scape_style(3, Size::Tiny).unwrap())
}

#[test]
fn faust_style_shares_connectivity_and_is_deterministic() {
    let set = faust_style(3, 2, Size::Tiny).unwrap();
    let names: Vec<&str> = set.iter().map(|s| s.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "tr_reg_000",
            "tr_reg_001",
            "tr_reg_002",
            "tr_reg_010",
            "tr_reg_011",
            "tr_reg_012"
        ]
    );
    for (name, m) in &set {
        assert_eq!(m.faces, set[0].1.faces);
        assert_sphere_like(m, Size::Tiny.vertex_range(), name);
    }
    // subjects differ in shape, not only in pose
    assert!(set[0]
        .1
        .positions
        .iter()
        .zip(&set[3].1.positions)
        .any(|(a, b)| dist(*a, *b) > 0.05));
    assert_eq!(set, faust_style(3, 2, Size::Tiny).unwrap());
}

#[test]
fn scape_style_is_remeshed_per_pose() {
    let s = scape();
    assert_eq!(s.shapes.len(), 3);
    // the template is denser than the shapes, like SCAPE's
    for sh in &s.shapes {
        assert_sphere_like(&sh.mesh, (900, 1800), &sh.name);
        assert!(s.template.n_vertices() > sh.mesh.n_vertices());
        assert_eq!(sh.corres.len(), s.template.n_vertices());
        assert!(sh
            .corres
            .iter()
            .all(|&v| (v as usize) < sh.mesh.n_vertices()));
    }
    assert_ne!(s.shapes[0].mesh.faces, s.shapes[1].mesh.faces);
    assert_ne!(s.shapes[1].mesh.n_vertices(), s.shapes[2].mesh.n_vertices());
}

/// Ground truth checked through the SKELETON (not the LBS + nearest-vertex
/// construction that produced it): map each matched pose vertex back to the
/// rest pose with its nearest posed primitive's inverse bone transform and
/// compare with the template vertex.
/// Ground truth checked through the SKELETON (not the LBS + nearest-vertex
/// construction that produced it): map each matched pose vertex back to the
/// rest pose with its nearest posed primitive's inverse bone transform and
/// compare with the template vertex. Returns (mean, p95, coverage) per shape.
fn check_scape_gt(s: &mesh_gen::ScapeSet, size: Size) -> Vec<(f64, f64, f64)> {
    let mut tp = HumanoidParams::new(size);
    tp.h_rel /= 1.45;
    let rig = humanoid::rest(tp).unwrap();
    assert_eq!(rig.mesh, s.template);
    let poses = humanoid::poses(&rig.skeleton);
    let sqrt_area = s.template.surface_area().sqrt();
    let mut out = Vec::new();
    for (i, sh) in s.shapes.iter().enumerate() {
        let matched: Vec<[f64; 3]> = sh
            .corres
            .iter()
            .map(|&v| sh.mesh.positions[v as usize])
            .collect();
        let back = rig
            .unpose_points(&poses[i % poses.len()], &matched)
            .unwrap();
        let errs: Vec<f64> = back
            .iter()
            .zip(&s.template.positions)
            .map(|(a, b)| dist(*a, *b) / sqrt_area)
            .collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        let mut sorted = errs.clone();
        sorted.sort_by(f64::total_cmp);
        let p95 = sorted[sorted.len() * 95 / 100];
        // fraction of shape vertices hit by some template point
        let mut hit = vec![false; sh.mesh.n_vertices()];
        for &v in &sh.corres {
            hit[v as usize] = true;
        }
        let frac = hit.iter().filter(|&&h| h).count() as f64 / hit.len() as f64;
        println!(
            "{}: mean {mean:.4} p95 {p95:.4} coverage {frac:.3}",
            sh.name
        );
        assert!(mean < 0.02, "{}: mean error {mean}", sh.name);
        assert!(p95 < 0.05, "{}: 95th percentile {p95}", sh.name);
        assert!(frac > 0.9, "{}: only {frac} of vertices covered", sh.name);
        out.push((mean, p95, frac));
    }
    out
}

#[test]
fn scape_ground_truth_is_accurate_through_the_skeleton() {
    check_scape_gt(scape(), Size::Tiny);
}

#[test]
#[ignore = "slow: full-size SCAPE-style set (~10 s in the test profile)"]
fn scape_full_ground_truth_is_accurate() {
    let s = scape_style(12, Size::Full).unwrap();
    for sh in &s.shapes {
        assert_sphere_like(&sh.mesh, Size::Full.vertex_range(), &sh.name);
    }
    check_scape_gt(&s, Size::Full);
}

#[test]
fn full_size_rest_bodies_are_in_range() {
    let h = humanoid::rest(HumanoidParams::new(Size::Full)).unwrap();
    assert_sphere_like(&h.mesh, Size::Full.vertex_range(), "full humanoid");
    let q =
        mesh_gen::quadruped::rest(mesh_gen::quadruped::QuadrupedParams::new(Size::Full)).unwrap();
    assert_sphere_like(&q.mesh, Size::Full.vertex_range(), "full quadruped");
}

#[test]
fn scape_style_is_deterministic() {
    assert_eq!(&scape_style(3, Size::Tiny).unwrap(), scape());
}

#[test]
fn tosca_style_ground_truth_undoes_the_permutations() {
    let t = tosca_style(2, Size::Tiny).unwrap();
    let names: Vec<&str> = t.isometric.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["human0", "human1", "dog0", "dog1"]);
    // Pull every shape back to template order through its ground truth:
    // connectivity of a class must then coincide.
    let pulled = |s: &mesh_gen::Corresponded| {
        let mut old_of_new = vec![0u32; s.corres.len()];
        for (k, &v) in s.corres.iter().enumerate() {
            old_of_new[v as usize] = k as u32;
        }
        let mut f: Vec<[u32; 3]> = s
            .mesh
            .faces
            .iter()
            .map(|f| f.map(|v| old_of_new[v as usize]))
            .collect();
        f.sort_unstable();
        f
    };
    for s in t.isometric.iter().chain(&t.non_isometric) {
        assert_sphere_like(&s.mesh, Size::Tiny.vertex_range(), &s.name);
    }
    for pair in t.isometric.chunks(2) {
        let mut c = pair[0].corres.clone();
        c.sort_unstable();
        assert!(
            c.iter().enumerate().all(|(i, &v)| i as u32 == v),
            "dense gt is a bijection"
        );
        assert_eq!(pulled(&pair[0]), pulled(&pair[1]));
        assert_ne!(
            pair[0].mesh.faces, pair[1].mesh.faces,
            "vertex orders differ"
        );
    }
    // non-isometric: sparse, same length, distinct sample points
    let ni = &t.non_isometric;
    assert_eq!(
        ni.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(),
        ["slim_01", "slim_02", "stocky_01", "stocky_02"]
    );
    let n = ni[0].mesh.n_vertices();
    for s in ni {
        assert_eq!(s.corres.len(), n / 6);
        let mut c = s.corres.clone();
        c.sort_unstable();
        c.dedup();
        assert_eq!(c.len(), n / 6);
    }
    // slim and stocky differ in shape: the sparse gt points are not isometric
    let d = |s: &mesh_gen::Corresponded, a: usize, b: usize| {
        dist(
            s.mesh.positions[s.corres[a] as usize],
            s.mesh.positions[s.corres[b] as usize],
        )
    };
    let (slim, stocky) = (&ni[0], &ni[2]);
    let max_rel = (1..slim.corres.len())
        .map(|k| (d(slim, 0, k) / d(stocky, 0, k) - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(
        max_rel > 0.1,
        "slim vs stocky distances differ by at most {max_rel}"
    );
}

#[test]
fn symmetric_ground_truth_mirrors_the_rest_pose() {
    let t = tosca_style(1, Size::Tiny).unwrap();
    for s in t.isometric.iter().chain(&t.non_isometric[..1]) {
        // shape 0 of each class is in the rest pose, which is mirror-symmetric
        let sqrt_area = s.mesh.surface_area().sqrt();
        let mut err = 0.0;
        let mut fixed = 0;
        for (&a, &b) in s.corres.iter().zip(&s.sym_corres) {
            let p = s.mesh.positions[a as usize];
            let q = s.mesh.positions[b as usize];
            err += dist([-p[0], p[1], p[2]], q) / sqrt_area;
            fixed += (a == b) as usize;
        }
        let mean = err / s.corres.len() as f64;
        assert!(mean < 0.015, "{}: mean mirror error {mean}", s.name);
        // only the midline maps to itself
        assert!(
            fixed * 10 < s.corres.len(),
            "{}: {fixed} fixed points",
            s.name
        );
    }
    let m = mesh_gen::datasets::mirror_map(
        &humanoid::rest(HumanoidParams::new(Size::Tiny))
            .unwrap()
            .mesh,
    );
    let involutive = (0..m.len())
        .filter(|&v| m[m[v] as usize] as usize == v)
        .count();
    assert!(
        involutive as f64 > 0.6 * m.len() as f64,
        "{involutive} of {}",
        m.len()
    );
}
