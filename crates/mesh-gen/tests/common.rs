//! Shared helpers of the mesh-gen integration tests.
#![allow(dead_code, missing_docs)]

use mesh_io::TriMesh;

pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Lumped (⅓ of incident face areas) vertex areas.
pub fn vertex_areas(m: &TriMesh) -> Vec<f64> {
    let mut a = vec![0.0; m.n_vertices()];
    for f in &m.faces {
        let p = f.map(|v| m.positions[v as usize]);
        let u = mesh_io::mesh::sub(p[1], p[0]);
        let w = mesh_io::mesh::sub(p[2], p[0]);
        let area = 0.5 * mesh_io::mesh::norm(mesh_io::mesh::cross(u, w));
        for &v in f {
            a[v as usize] += area / 3.0;
        }
    }
    a
}

/// Panics with the error if `m` is not a closed oriented manifold sphere;
/// checks the vertex count range.
pub fn assert_sphere_like(m: &TriMesh, range: (usize, usize), what: &str) {
    let rep =
        mesh_gen::topology::check_closed_manifold(m).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(rep.signed_volume > 0.0, "{what}");
    assert_eq!(rep.euler, 2, "{what}");
    let n = m.n_vertices();
    assert!(
        n >= range.0 && n <= range.1,
        "{what}: {n} vertices not in {range:?}"
    );
    assert!(
        rep.min_angle > 1f64.to_radians(),
        "{what}: min angle {}",
        rep.min_angle.to_degrees()
    );
}
