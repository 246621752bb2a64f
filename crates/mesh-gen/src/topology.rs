//! Combinatorial and geometric sanity checks of closed triangle meshes, and
//! the cleaning step used after polygonisation.

use crate::error::MeshGenError;
use crate::vec3::{cross, dot, norm, sub};
use mesh_io::TriMesh;
use std::collections::HashMap;

/// Summary of a mesh that passed [`check_closed_manifold`].
#[derive(Clone, Debug, PartialEq)]
pub struct ManifoldReport {
    /// `nV`.
    pub n_vertices: usize,
    /// `nE` (undirected edges).
    pub n_edges: usize,
    /// `nF`.
    pub n_faces: usize,
    /// `nV − nE + nF` (2 for a sphere).
    pub euler: i64,
    /// Signed enclosed volume `Σ_f (p0 · (p1 × p2)) / 6` (> 0: outward).
    pub signed_volume: f64,
    /// Smallest face area.
    pub min_face_area: f64,
    /// Smallest interior angle over all faces (radians).
    pub min_angle: f64,
}

/// Check that `mesh` is a closed, consistently oriented, edge- and
/// vertex-manifold, single-component topological sphere with outward
/// orientation and faces of area above `1e-10 · diag²`.
///
/// # Errors
/// The first violated property, as a [`MeshGenError`].
///
/// # Performance
/// `O(nF log nF)` time, `O(nF)` memory.
pub fn check_closed_manifold(mesh: &TriMesh) -> Result<ManifoldReport, MeshGenError> {
    let n = mesh.n_vertices();
    for (v, p) in mesh.positions.iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(MeshGenError::NonFinite { vertex: v as u32 });
        }
    }
    let diag = bbox_diagonal(mesh);
    let area_tol = 1e-10 * diag * diag;
    let mut min_area = f64::INFINITY;
    let mut min_angle = f64::INFINITY;
    for (fi, f) in mesh.faces.iter().enumerate() {
        if f.iter().any(|&v| v as usize >= n) || f[0] == f[1] || f[1] == f[2] || f[0] == f[2] {
            return Err(MeshGenError::DegenerateFace {
                face: fi,
                area: 0.0,
            });
        }
        let p = f.map(|v| mesh.positions[v as usize]);
        let area = 0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
        if area.is_nan() || area <= area_tol {
            return Err(MeshGenError::DegenerateFace { face: fi, area });
        }
        min_area = min_area.min(area);
        for c in 0..3 {
            let u = sub(p[(c + 1) % 3], p[c]);
            let w = sub(p[(c + 2) % 3], p[c]);
            let ang = norm(cross(u, w)).atan2(dot(u, w));
            min_angle = min_angle.min(ang);
        }
    }
    // Directed half-edges: each must appear once, with its twin.
    let mut next: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * mesh.n_faces());
    for f in &mesh.faces {
        for e in 0..3 {
            let key = (f[e], f[(e + 1) % 3]);
            if next.insert(key, f[(e + 2) % 3]).is_some() {
                return Err(MeshGenError::NonManifoldEdge {
                    a: key.0,
                    b: key.1,
                    uses: 2 + next.contains_key(&(key.1, key.0)) as usize,
                });
            }
        }
    }
    for &(a, b) in next.keys() {
        if !next.contains_key(&(b, a)) {
            return Err(MeshGenError::NonManifoldEdge { a, b, uses: 1 });
        }
    }
    // Vertex links: for face (v, b, c) the link has arc b → c; a manifold
    // vertex's arcs form one cycle.
    let mut link: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n];
    for f in &mesh.faces {
        for c in 0..3 {
            link[f[c] as usize].push((f[(c + 1) % 3], f[(c + 2) % 3]));
        }
    }
    for (v, arcs) in link.iter_mut().enumerate() {
        if arcs.is_empty() {
            return Err(MeshGenError::UnusedVertex { vertex: v as u32 });
        }
        arcs.sort_unstable();
        let start = arcs[0].0;
        let mut cur = start;
        let mut steps = 0;
        loop {
            let k = arcs
                .binary_search_by_key(&cur, |a| a.0)
                .map_err(|_| MeshGenError::NonManifoldVertex { vertex: v as u32 })?;
            cur = arcs[k].1;
            steps += 1;
            if cur == start || steps > arcs.len() {
                break;
            }
        }
        if steps != arcs.len() || cur != start {
            return Err(MeshGenError::NonManifoldVertex { vertex: v as u32 });
        }
    }
    let components = count_components(mesh);
    if components != 1 {
        return Err(MeshGenError::Components { components });
    }
    let n_edges = next.len() / 2;
    let euler = n as i64 - n_edges as i64 + mesh.n_faces() as i64;
    if euler != 2 {
        return Err(MeshGenError::Genus { euler });
    }
    let volume = signed_volume(mesh);
    if volume.is_nan() || volume <= 0.0 {
        return Err(MeshGenError::InwardOrientation { volume });
    }
    Ok(ManifoldReport {
        n_vertices: n,
        n_edges,
        n_faces: mesh.n_faces(),
        euler,
        signed_volume: volume,
        min_face_area: min_area,
        min_angle,
    })
}

/// Signed volume `Σ_f p0 · (p1 × p2) / 6` (positive for a closed mesh with
/// outward-facing counter-clockwise faces).
pub fn signed_volume(mesh: &TriMesh) -> f64 {
    mesh.faces
        .iter()
        .map(|f| {
            let p = f.map(|v| mesh.positions[v as usize]);
            dot(p[0], cross(p[1], p[2]))
        })
        .sum::<f64>()
        / 6.0
}

/// Length of the bounding-box diagonal (0 for an empty mesh).
pub fn bbox_diagonal(mesh: &TriMesh) -> f64 {
    let (lo, hi) = bbox(&mesh.positions);
    norm(sub(hi, lo)).max(0.0)
}

pub(crate) fn bbox(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    if points.is_empty() {
        return ([0.0; 3], [0.0; 3]);
    }
    (lo, hi)
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        parent[x as usize] = parent[parent[x as usize] as usize];
        x = parent[x as usize];
    }
    x
}

/// Per-vertex component labels (`0..count`, in order of first vertex) and
/// the component count, connecting vertices that share a face.
pub fn component_labels(mesh: &TriMesh) -> (Vec<u32>, usize) {
    let n = mesh.n_vertices();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for f in &mesh.faces {
        for &v in &f[1..] {
            let r0 = find(&mut parent, f[0]);
            let r = find(&mut parent, v);
            if r != r0 {
                parent[r.max(r0) as usize] = r.min(r0);
            }
        }
    }
    let mut label = vec![u32::MAX; n];
    let mut count = 0usize;
    for v in 0..n as u32 {
        let r = find(&mut parent, v) as usize;
        if label[r] == u32::MAX {
            label[r] = count as u32;
            count += 1;
        }
        label[v as usize] = label[r];
    }
    (label, count)
}

fn count_components(mesh: &TriMesh) -> usize {
    component_labels(mesh).1
}

/// Keep only the component with the most faces (ties: the first), drop
/// unused vertices, and renumber (order of surviving vertices preserved).
pub fn keep_largest_component(mesh: &TriMesh) -> TriMesh {
    let (label, count) = component_labels(mesh);
    if count <= 1 {
        return remove_unused_vertices(mesh);
    }
    let mut faces_per = vec![0usize; count];
    for f in &mesh.faces {
        faces_per[label[f[0] as usize] as usize] += 1;
    }
    let best = (0..count)
        .max_by_key(|&c| (faces_per[c], usize::MAX - c))
        .unwrap_or(0) as u32;
    let faces: Vec<[u32; 3]> = mesh
        .faces
        .iter()
        .copied()
        .filter(|f| label[f[0] as usize] == best)
        .collect();
    remove_unused_vertices(&TriMesh::new(mesh.positions.clone(), faces))
}

/// Drop vertices referenced by no face and renumber the rest in order.
pub fn remove_unused_vertices(mesh: &TriMesh) -> TriMesh {
    let mut map = vec![u32::MAX; mesh.n_vertices()];
    for f in &mesh.faces {
        for &v in f {
            map[v as usize] = 0;
        }
    }
    let mut positions = Vec::new();
    for (v, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = positions.len() as u32;
            positions.push(mesh.positions[v]);
        }
    }
    let faces = mesh
        .faces
        .iter()
        .map(|f| f.map(|v| map[v as usize]))
        .collect();
    TriMesh::new(positions, faces)
}
