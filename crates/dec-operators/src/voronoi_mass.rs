//! Mixed Voronoi mass matrix (Meyer, Desbrun, Schröder & Barr 2003).

use crate::areas::triangle_area;
use crate::cotan_laplacian::triangle_cotangents;
use mesh_io::mesh::{dot, sub};
use mesh_io::TriMesh;

/// Mixed Voronoi area of each corner of one triangle (`[a_0, a_1, a_2]`,
/// summing to the triangle area).
///
/// Non-obtuse triangle: the Voronoi part
/// `a_i = ⅛ (‖p_i − p_{i+1}‖² cot θ_{i+2} + ‖p_i − p_{i+2}‖² cot θ_{i+1})`.
/// Obtuse triangle: `|f|/2` to the obtuse corner and `|f|/4` to the others
/// (Meyer et al.'s rule, which keeps all parts positive). Degenerate
/// triangles give zeros.
pub fn triangle_mixed_areas(p: [[f64; 3]; 3]) -> [f64; 3] {
    let area = triangle_area(p);
    if area <= 0.0 || !area.is_finite() {
        return [0.0; 3];
    }
    let obtuse = (0..3).find(|&i| {
        let a = p[i];
        dot(sub(p[(i + 1) % 3], a), sub(p[(i + 2) % 3], a)) < 0.0
    });
    match obtuse {
        Some(i) => {
            let mut out = [0.25 * area; 3];
            out[i] = 0.5 * area;
            out
        }
        None => {
            let cot = triangle_cotangents(p);
            let mut out = [0.0; 3];
            for (i, o) in out.iter_mut().enumerate() {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let eij = sub(p[j], p[i]);
                let eik = sub(p[k], p[i]);
                *o = 0.125 * (dot(eij, eij) * cot[k] + dot(eik, eik) * cot[j]);
            }
            out
        }
    }
}

/// Mixed Voronoi mass matrix (diagonal), as its diagonal (`n_vertices`
/// entries): `A_ii = Σ_{f ∋ i} a_i(f)` with the per-corner areas of
/// [`triangle_mixed_areas`]. Positive for every referenced vertex of a mesh
/// without degenerate triangles, sums to the surface area. Matches the
/// cotangent Laplacian's consistency on non-obtuse meshes (Meyer et al. 2003).
///
/// # Panics
/// If a face index is out of range (see [`validate_mesh`](crate::validate_mesh)).
///
/// # Performance
/// O(n_vertices + n_faces).
pub fn voronoi_mass(mesh: &TriMesh) -> Vec<f64> {
    let mut m = vec![0.0; mesh.n_vertices()];
    for f in &mesh.faces {
        let a = triangle_mixed_areas(f.map(|i| mesh.positions[i as usize]));
        for (c, &v) in f.iter().enumerate() {
            m[v as usize] += a[c];
        }
    }
    m
}
