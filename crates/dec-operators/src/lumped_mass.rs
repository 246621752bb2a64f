//! Lumped (barycentric) mass matrix.

use mesh_io::mesh::{cross, norm, sub};
use mesh_io::TriMesh;

/// Area of every triangle, `n_faces` entries. Cost O(n_faces).
pub fn face_areas(mesh: &TriMesh) -> Vec<f64> {
    mesh.faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
            0.5 * norm(cross(sub(b, a), sub(c, a)))
        })
        .collect()
}

/// Lumped barycentric mass: vertex `i` gets ⅓ of the area of each incident
/// triangle. Returns the diagonal of `A` (`n_vertices` entries, sums to the
/// surface area). This is the paper's and pyFM's choice.
pub fn lumped_mass(mesh: &TriMesh) -> Vec<f64> {
    let mut m = vec![0.0; mesh.n_vertices()];
    for (f, a) in mesh.faces.iter().zip(face_areas(mesh)) {
        for &v in f {
            m[v as usize] += a / 3.0;
        }
    }
    m
}
