//! Edge–face incidence, boundary detection and manifoldness checks.

use crate::validate::validate_combinatorial;
use crate::DecError;
use mesh_io::TriMesh;
use std::collections::HashMap;

/// One use of an undirected edge by a face: the face and whether the face
/// traverses it from the smaller to the larger vertex index.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EdgeUse {
    pub face: usize,
    /// Corner of `face` opposite the edge (0, 1, 2).
    pub corner: usize,
    pub forward: bool,
}

/// Undirected edge `(min, max)` → its uses, for a combinatorially valid mesh.
///
/// # Errors
/// As [`validate_mesh`](crate::validate_mesh), plus
/// [`DecError::RepeatedVertexInFace`] and [`DecError::NonManifoldEdge`].
pub(crate) fn edge_uses(mesh: &TriMesh) -> Result<HashMap<(u32, u32), Vec<EdgeUse>>, DecError> {
    let map = edge_uses_any(mesh)?;
    for (&(a, b), uses) in &map {
        if uses.len() > 2 {
            return Err(DecError::NonManifoldEdge {
                a,
                b,
                count: uses.len(),
            });
        }
    }
    Ok(map)
}

/// Undirected edge `(min, max)` → its uses in face order, any number of
/// uses per edge (non-manifold edges allowed).
///
/// # Errors
/// As [`validate_mesh`](crate::validate_mesh), plus
/// [`DecError::RepeatedVertexInFace`].
pub(crate) fn edge_uses_any(mesh: &TriMesh) -> Result<HashMap<(u32, u32), Vec<EdgeUse>>, DecError> {
    validate_combinatorial(mesh)?;
    let mut map: HashMap<(u32, u32), Vec<EdgeUse>> = HashMap::with_capacity(3 * mesh.n_faces() / 2);
    for (face, f) in mesh.faces.iter().enumerate() {
        for corner in 0..3 {
            let (a, b) = (f[(corner + 1) % 3], f[(corner + 2) % 3]);
            let key = (a.min(b), a.max(b));
            map.entry(key).or_default().push(EdgeUse {
                face,
                corner,
                forward: a < b,
            });
        }
    }
    Ok(map)
}

/// Boundary flags, `n_vertices` entries: `true` for every endpoint of an edge
/// used by exactly one face.
///
/// # Errors
/// As [`validate_mesh`](crate::validate_mesh), plus
/// [`DecError::RepeatedVertexInFace`] and [`DecError::NonManifoldEdge`].
///
/// # Performance
/// O(n_vertices + n_faces) expected (hash map of edges).
pub fn boundary_vertices(mesh: &TriMesh) -> Result<Vec<bool>, DecError> {
    let uses = edge_uses(mesh)?;
    let mut flags = vec![false; mesh.n_vertices()];
    for (&(a, b), u) in &uses {
        if u.len() == 1 {
            flags[a as usize] = true;
            flags[b as usize] = true;
        }
    }
    Ok(flags)
}
