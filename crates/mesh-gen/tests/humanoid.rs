//! The humanoid rig: topology, skinning, posing and proportions (tiny size).

mod common;
use common::{assert_sphere_like, dist};
use mesh_gen::humanoid::{self, HumanoidParams};
use mesh_gen::{Proportions, Size};
use std::sync::OnceLock;

fn rig() -> &'static mesh_gen::Rig {
    static R: OnceLock<mesh_gen::Rig> = OnceLock::new();
    R.get_or_init(|| humanoid::rest(HumanoidParams::new(Size::Tiny)).unwrap())
}

#[test]
fn rest_mesh_is_a_clean_sphere_of_tiny_size() {
    let r = rig();
    assert_sphere_like(&r.mesh, Size::Tiny.vertex_range(), "humanoid rest");
    assert_eq!(r.n_bones(), humanoid::BONES.len());
    // height ≈ 1.75 m, feet on the ground
    let ys: Vec<f64> = r.mesh.positions.iter().map(|p| p[1]).collect();
    let (lo, hi) = (
        ys.iter().cloned().fold(f64::INFINITY, f64::min),
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    assert!(
        lo.abs() < 0.03 && (hi - 1.75).abs() < 0.05,
        "y range {lo}..{hi}"
    );
}

#[test]
fn weights_are_a_partition_of_unity() {
    let r = rig();
    for v in 0..r.mesh.n_vertices() {
        let row = r.weights.row(v);
        assert!(row.iter().all(|&w| w >= 0.0));
        assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn rest_pose_is_the_identity_and_poses_keep_connectivity() {
    let r = rig();
    let poses = humanoid::poses(&r.skeleton);
    assert!(poses.len() >= 10);
    let rest = r.pose(&poses[0]);
    for (a, b) in rest.positions.iter().zip(&r.mesh.positions) {
        assert!(dist(*a, *b) < 1e-12);
    }
    for p in &poses[1..] {
        let m = r.pose(p);
        assert_eq!(m.faces, r.mesh.faces, "{}", p.name);
        assert_sphere_like(&m, Size::Tiny.vertex_range(), &p.name);
        // a pose actually moves something
        let moved = m
            .positions
            .iter()
            .zip(&r.mesh.positions)
            .map(|(a, b)| dist(*a, *b))
            .fold(0.0, f64::max);
        assert!(moved > 0.05, "{} moves at most {moved}", p.name);
        // near-isometry: the area changes by less than 8 %
        let ratio = m.surface_area() / r.mesh.surface_area();
        assert!((ratio - 1.0).abs() < 0.08, "{} area ratio {ratio}", p.name);
    }
}

#[test]
fn rigidly_skinned_vertices_move_rigidly() {
    let r = rig();
    let poses = humanoid::poses(&r.skeleton);
    let head = r.skeleton.bone("head");
    let rigid: Vec<usize> = (0..r.mesh.n_vertices())
        .filter(|&v| r.weights.row(v)[head] == 1.0)
        .collect();
    assert!(rigid.len() > 20, "{} head vertices", rigid.len());
    let m = r.pose(&poses[5]); // twist turns the head
    for w in rigid.windows(2) {
        let d0 = dist(r.mesh.positions[w[0]], r.mesh.positions[w[1]]);
        let d1 = dist(m.positions[w[0]], m.positions[w[1]]);
        assert!((d0 - d1).abs() < 1e-12);
    }
}

#[test]
fn proportions_change_shape_not_connectivity() {
    let r = rig();
    let same = r.with_proportions(&Proportions::identity(r.n_bones()));
    for (a, b) in same.mesh.positions.iter().zip(&r.mesh.positions) {
        assert!(dist(*a, *b) < 1e-12);
    }
    let height = |m: &mesh_io::TriMesh| {
        m.positions
            .iter()
            .map(|p| p[1])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let slim = r.with_proportions(&humanoid::subject_proportions(&r.skeleton, 1));
    let stocky = r.with_proportions(&humanoid::subject_proportions(&r.skeleton, 2));
    assert_eq!(slim.mesh.faces, r.mesh.faces);
    assert_sphere_like(&slim.mesh, Size::Tiny.vertex_range(), "slim");
    assert_sphere_like(&stocky.mesh, Size::Tiny.vertex_range(), "stocky");
    assert!(height(&slim.mesh) > height(&r.mesh) + 0.05);
    assert!(height(&stocky.mesh) < height(&r.mesh) - 0.05);
    let vol = |m: &mesh_io::TriMesh| mesh_gen::topology::signed_volume(m) / height(m);
    assert!(
        vol(&stocky.mesh) > 1.2 * vol(&slim.mesh),
        "stocky is thicker per unit height"
    );
}

#[test]
fn generation_is_deterministic() {
    let again = humanoid::rest(HumanoidParams::new(Size::Tiny)).unwrap();
    assert_eq!(&again, rig());
}

#[test]
fn bad_parameters_are_typed_errors() {
    let mut p = HumanoidParams::new(Size::Tiny);
    p.height = f64::NAN;
    assert!(matches!(
        humanoid::rest(p),
        Err(mesh_gen::MeshGenError::InvalidParameter(_))
    ));
}
