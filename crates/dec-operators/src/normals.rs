//! Face and vertex normals.

use mesh_io::mesh::{cross, norm, sub};
use mesh_io::TriMesh;

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = norm(v);
    if n > 0.0 && n.is_finite() {
        v.map(|c| c / n)
    } else {
        [0.0; 3]
    }
}

/// Unit normal of every face, `n_faces` entries: `(b−a)×(c−a)` normalised
/// (right-hand rule on the face's vertex order). Degenerate faces get
/// `[0, 0, 0]`.
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_faces).
pub fn face_normals(mesh: &TriMesh) -> Vec<[f64; 3]> {
    mesh.faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
            normalized(cross(sub(b, a), sub(c, a)))
        })
        .collect()
}

/// Area-weighted unit vertex normals, `n_vertices` entries:
/// `n_i ∝ Σ_{f ∋ i} |f| N_f = ½ Σ_{f ∋ i} (b−a)×(c−a)`, normalised.
/// Vertices whose weighted sum vanishes (unreferenced, only degenerate faces,
/// or cancelling faces) get `[0, 0, 0]`.
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_vertices + n_faces).
pub fn vertex_normals(mesh: &TriMesh) -> Vec<[f64; 3]> {
    let mut acc = vec![[0.0; 3]; mesh.n_vertices()];
    for f in &mesh.faces {
        let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
        let n = cross(sub(b, a), sub(c, a));
        for &v in f {
            for d in 0..3 {
                acc[v as usize][d] += n[d];
            }
        }
    }
    acc.into_iter().map(normalized).collect()
}
