//! Ground-truth transport between a mesh and a variant of it: vertex maps
//! by geometry (for remeshes, whose vertices lie on the original surface)
//! or by construction (perturbations keep vertex identity), their
//! composition, and `.vts`-style index lists carried through them.

use super::projector::Projector;
use crate::vec3::{cross, dot, norm, sub};
use mesh_io::TriMesh;

/// A vertex map `from → to` with the Euclidean distance of every vertex of
/// `from` to its image.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexTransport {
    /// `map[v]`: vertex of `to` for vertex `v` of `from` (0-based).
    pub map: Vec<u32>,
    /// `|from[v] − to[map[v]]|`.
    pub distance: Vec<f64>,
}

/// For every vertex `v` of `from`: the closest point of the surface `to`
/// (over the triangles of `to` whose normal agrees with `v`'s area-weighted
/// normal, so a vertex is never sent to the facing side of a nearly
/// touching part; over all triangles if none agrees), then the corner of
/// that triangle nearest to `v`.
///
/// This is the transport in both directions of a remesh `V` of `O`:
/// `closest_vertex_map(O, V)` gives the new `A.vts[k]` as the `V` vertex
/// nearest to original vertex `A.vts[k]` (nearest among the corners of the
/// closest triangle: the same vertex as a global nearest-vertex search
/// except next to obtuse triangles or touching parts, where this choice
/// stays on the right sheet), and `closest_vertex_map(V, O)` sends each `V`
/// vertex to the nearest vertex of the `O` triangle it lies on.
/// Guarantee: `distance[v] ≤ d(v, to) + longest edge of the chosen
/// triangle`, with `d(v, to) = 0` for a vertex on the surface `to` (the
/// tests check round trips `O → V → O` within the local edge length).
/// Cost `O((n_from + F_to) log F_to)`. Deterministic.
///
/// # Panics
/// If `to` has no faces.
pub fn closest_vertex_map(from: &TriMesh, to: &TriMesh) -> VertexTransport {
    assert!(
        to.n_faces() > 0,
        "closest_vertex_map: target mesh has no faces"
    );
    let proj = Projector::triangles(to);
    let normals = vertex_normals(from);
    let mut map = Vec::with_capacity(from.n_vertices());
    let mut distance = Vec::with_capacity(from.n_vertices());
    for (p, n) in from.positions.iter().zip(&normals) {
        let nrm = (norm(*n) > 0.0).then_some(*n);
        let hit = proj
            .closest(*p, nrm)
            .expect("a mesh with faces has a closest point");
        let face = to.faces[hit.prim as usize];
        let (best, d2) = face
            .iter()
            .map(|&c| {
                let d = sub(to.positions[c as usize], *p);
                (c, dot(d, d))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .expect("three corners");
        map.push(best);
        distance.push(d2.sqrt());
    }
    VertexTransport { map, distance }
}

/// Unit area-weighted vertex normals (zero for vertices without faces or
/// whose faces cancel). Cost `O(n + F)`.
pub fn vertex_normals(mesh: &TriMesh) -> Vec<[f64; 3]> {
    let mut normals = vec![[0.0; 3]; mesh.n_vertices()];
    for f in &mesh.faces {
        let p = f.map(|v| mesh.positions[v as usize]);
        let c = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        for &v in f {
            for a in 0..3 {
                normals[v as usize][a] += c[a];
            }
        }
    }
    for n in &mut normals {
        let l = norm(*n);
        if l > 0.0 {
            *n = [n[0] / l, n[1] / l, n[2] / l];
        }
    }
    normals
}

/// `first` then `second`: `(second ∘ first)[v] = second[first[v]]`.
///
/// # Panics
/// If an entry of `first` is out of range of `second`.
pub fn compose(first: &[u32], second: &[u32]) -> Vec<u32> {
    first.iter().map(|&v| second[v as usize]).collect()
}

/// Carries a `.vts`-style index list (entries are vertices of the
/// original, 0-based) to the variant: `out[k] = original_to_variant[vts[k]]`.
/// Entries out of range are reported as `Err(k)` (the first one).
pub fn transport_indices(vts: &[u32], original_to_variant: &[u32]) -> Result<Vec<u32>, usize> {
    vts.iter()
        .enumerate()
        .map(|(k, &v)| original_to_variant.get(v as usize).copied().ok_or(k))
        .collect()
}
