//! Triangle-quality and edge-length statistics (to compare a remesh with
//! its input and to record in variant manifests).

use crate::vec3::{cross, dot, norm, sub, V3};
use mesh_io::TriMesh;

/// Smallest interior angle of a triangle (radians; 0 when degenerate).
fn min_angle(p: [V3; 3]) -> f64 {
    let mut m = f64::INFINITY;
    for c in 0..3 {
        let u = sub(p[(c + 1) % 3], p[c]);
        let w = sub(p[(c + 2) % 3], p[c]);
        let ang = norm(cross(u, w)).atan2(dot(u, w));
        m = m.min(ang);
    }
    if m.is_finite() {
        m
    } else {
        0.0
    }
}

/// Statistics of [`quality`]. Angles in degrees; faces with a zero-length
/// edge count as angle 0, aspect ∞.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshQuality {
    /// Vertices.
    pub n_vertices: usize,
    /// Faces.
    pub n_faces: usize,
    /// Smallest angle over all faces.
    pub min_angle_deg: f64,
    /// Mean over faces of each face's smallest angle (60 for equilateral).
    pub mean_min_angle_deg: f64,
    /// Fraction of faces whose smallest angle is below 30°.
    pub frac_min_angle_below_30: f64,
    /// Mean undirected edge length.
    pub edge_mean: f64,
    /// Shortest edge.
    pub edge_min: f64,
    /// Longest edge.
    pub edge_max: f64,
    /// Standard deviation of the edge lengths over their mean.
    pub edge_cv: f64,
    /// Mean aspect ratio, longest edge over shortest altitude times `√3/2`
    /// (1 for equilateral).
    pub mean_aspect: f64,
    /// Largest aspect ratio.
    pub max_aspect: f64,
}

/// Undirected edges `[a, b]`, `a < b`, sorted. Cost `O(F log F)`.
pub fn edges(mesh: &TriMesh) -> Vec<[u32; 2]> {
    let mut e: Vec<[u32; 2]> = mesh
        .faces
        .iter()
        .flat_map(|f| (0..3).map(move |c| [f[c].min(f[(c + 1) % 3]), f[c].max(f[(c + 1) % 3])]))
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

/// Mean undirected edge length (0 without faces). Cost `O(F log F)`.
pub fn mean_edge_length(mesh: &TriMesh) -> f64 {
    let e = edges(mesh);
    if e.is_empty() {
        return 0.0;
    }
    e.iter()
        .map(|&[a, b]| norm(sub(mesh.positions[a as usize], mesh.positions[b as usize])))
        .sum::<f64>()
        / e.len() as f64
}

/// Angle, edge-length and aspect statistics of `mesh`. Cost `O(F log F)`.
pub fn quality(mesh: &TriMesh) -> MeshQuality {
    let mut min_a = f64::INFINITY;
    let mut sum_min = 0.0;
    let mut below = 0usize;
    let mut sum_aspect = 0.0;
    let mut max_aspect: f64 = 0.0;
    for f in &mesh.faces {
        let p = f.map(|v| mesh.positions[v as usize]);
        let a = min_angle(p).to_degrees();
        min_a = min_a.min(a);
        sum_min += a;
        if a < 30.0 {
            below += 1;
        }
        let longest = (0..3)
            .map(|c| norm(sub(p[(c + 1) % 3], p[c])))
            .fold(0.0, f64::max);
        let area2 = norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
        let aspect = if area2 > 0.0 {
            // shortest altitude = 2·area / longest edge
            longest * longest / area2 * 3f64.sqrt() / 2.0
        } else {
            f64::INFINITY
        };
        sum_aspect += aspect;
        max_aspect = max_aspect.max(aspect);
    }
    let nf = mesh.n_faces().max(1) as f64;
    let lens: Vec<f64> = edges(mesh)
        .iter()
        .map(|&[a, b]| norm(sub(mesh.positions[a as usize], mesh.positions[b as usize])))
        .collect();
    let ne = lens.len().max(1) as f64;
    let mean = lens.iter().sum::<f64>() / ne;
    let var = lens.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / ne;
    MeshQuality {
        n_vertices: mesh.n_vertices(),
        n_faces: mesh.n_faces(),
        min_angle_deg: if mesh.faces.is_empty() { 0.0 } else { min_a },
        mean_min_angle_deg: sum_min / nf,
        frac_min_angle_below_30: below as f64 / nf,
        edge_mean: mean,
        edge_min: lens.iter().copied().fold(f64::INFINITY, f64::min),
        edge_max: lens.iter().copied().fold(0.0, f64::max),
        edge_cv: if mean > 0.0 { var.sqrt() / mean } else { 0.0 },
        mean_aspect: sum_aspect / nf,
        max_aspect,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilateral_triangle_is_perfect() {
        let h = 3f64.sqrt() / 2.0;
        let m = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h, 0.0]],
            vec![[0, 1, 2]],
        );
        let q = quality(&m);
        assert!((q.min_angle_deg - 60.0).abs() < 1e-9);
        assert!((q.mean_aspect - 1.0).abs() < 1e-12);
        assert!(q.edge_cv < 1e-12);
        assert_eq!(q.frac_min_angle_below_30, 0.0);
        // squashed by 3 across its base: aspect 3
        let m = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, h / 3.0, 0.0]],
            vec![[0, 1, 2]],
        );
        assert!((quality(&m).mean_aspect - 3.0).abs() < 1e-12);
    }
}
