//! Lumped (barycentric) mass matrix.

use mesh_io::TriMesh;

pub use crate::areas::face_areas;

/// Lumped barycentric mass matrix `A` (diagonal), returned as its diagonal
/// (`n_vertices` entries): `A_ii = Σ_{f ∋ i} |f| / 3`.
///
/// Sums to the surface area; equals the row sums of the Galerkin mass
/// ([`fem_mass`](fn@crate::fem_mass)`·1`). This is the paper's and pyFM's
/// choice for the L² inner product `⟨f, g⟩_A = fᵀ A g`. Degenerate triangles
/// contribute 0; unreferenced vertices get 0 (then `A` is singular).
///
/// # Panics
/// If a face index is out of range (see [`validate_mesh`](crate::validate_mesh)).
///
/// # Performance
/// O(n_vertices + n_faces).
///
/// # See also
/// [`voronoi_mass`](fn@crate::voronoi_mass), [`fem_mass`](fn@crate::fem_mass).
pub fn lumped_mass(mesh: &TriMesh) -> Vec<f64> {
    crate::areas::vertex_areas(mesh)
}
