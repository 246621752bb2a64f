//! The quadruped rig (tiny size).

mod common;
use common::assert_sphere_like;
use mesh_gen::quadruped::{self, QuadrupedParams};
use mesh_gen::Size;

#[test]
fn quadruped_rest_and_poses_are_clean_spheres() {
    let r = quadruped::rest(QuadrupedParams::new(Size::Tiny)).unwrap();
    assert_sphere_like(&r.mesh, Size::Tiny.vertex_range(), "quadruped rest");
    // four-legged: longer (z) than tall (y), paws on the ground
    let ext = |a: usize| {
        let v: Vec<f64> = r.mesh.positions.iter().map(|p| p[a]).collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    assert!(ext(2) > 1.2 * ext(1), "length {} height {}", ext(2), ext(1));
    let poses = quadruped::poses(&r.skeleton);
    assert!(poses.len() >= 6);
    for p in &poses {
        let m = r.pose(p);
        assert_eq!(m.faces, r.mesh.faces);
        assert_sphere_like(&m, Size::Tiny.vertex_range(), &p.name);
    }
}
