//! Input validation shared by the fallible constructors.

use crate::DecError;
use mesh_io::TriMesh;

/// Checks that every coordinate is finite and every face index is in range.
///
/// The infallible operators ([`cotan_laplacian`](fn@crate::cotan_laplacian),
/// the masses, …) assume this; call it first on untrusted meshes.
/// Zero-area (geometrically degenerate) triangles are accepted: every
/// operator gives them zero weight.
///
/// # Errors
/// [`DecError::NoFaces`], [`DecError::NonFiniteCoordinate`],
/// [`DecError::FaceIndexOutOfRange`] (first offender reported).
///
/// # Performance
/// O(n_vertices + n_faces).
pub fn validate_mesh(mesh: &TriMesh) -> Result<(), DecError> {
    if mesh.faces.is_empty() {
        return Err(DecError::NoFaces);
    }
    if let Some(vertex) = mesh
        .positions
        .iter()
        .position(|p| p.iter().any(|c| !c.is_finite()))
    {
        return Err(DecError::NonFiniteCoordinate { vertex });
    }
    let n = mesh.n_vertices();
    for (face, f) in mesh.faces.iter().enumerate() {
        if let Some(&index) = f.iter().find(|&&i| i as usize >= n) {
            return Err(DecError::FaceIndexOutOfRange {
                face,
                index,
                n_vertices: n,
            });
        }
    }
    Ok(())
}

/// [`validate_mesh`] plus: no face repeats a vertex.
pub(crate) fn validate_combinatorial(mesh: &TriMesh) -> Result<(), DecError> {
    validate_mesh(mesh)?;
    if let Some(face) = mesh
        .faces
        .iter()
        .position(|f| f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
    {
        return Err(DecError::RepeatedVertexInFace { face });
    }
    Ok(())
}
