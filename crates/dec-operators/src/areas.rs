//! Per-face and per-vertex (barycentric) areas.

use mesh_io::mesh::{cross, norm, sub};
use mesh_io::TriMesh;

/// Area of one triangle `½‖(b−a)×(c−a)‖`; 0 for a degenerate one.
#[inline]
pub fn triangle_area(p: [[f64; 3]; 3]) -> f64 {
    0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])))
}

/// Area of every triangle, `n_faces` entries (`|f| = ½‖(b−a)×(c−a)‖`, zero
/// for degenerate triangles).
///
/// # Panics
/// If a face index is out of range (see [`validate_mesh`](crate::validate_mesh)).
///
/// # Performance
/// O(n_faces).
pub fn face_areas(mesh: &TriMesh) -> Vec<f64> {
    mesh.faces
        .iter()
        .map(|f| triangle_area(f.map(|i| mesh.positions[i as usize])))
        .collect()
}

/// Barycentric dual-cell area of every vertex, `n_vertices` entries: vertex
/// `i` gets `|f|/3` from each incident triangle `f`. Sums to the surface
/// area; unreferenced vertices get 0. This is the diagonal of the lumped
/// mass matrix ([`lumped_mass`](fn@crate::lumped_mass)).
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_vertices + n_faces).
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f64> {
    let mut m = vec![0.0; mesh.n_vertices()];
    for (f, a) in mesh.faces.iter().zip(face_areas(mesh)) {
        for &v in f {
            m[v as usize] += a / 3.0;
        }
    }
    m
}
