//! Galerkin (consistent FEM) mass matrix.

use crate::areas::face_areas;
use faer::sparse::{SparseColMat, Triplet};
use mesh_io::TriMesh;

/// Galerkin mass matrix `M_ij = ∫ φ_i φ_j` of piecewise-linear hat functions
/// (`n_vertices × n_vertices`, symmetric positive semi-definite; definite when
/// every vertex is in a non-degenerate triangle).
///
/// Per triangle `f`: `|f|/6` on each diagonal entry, `|f|/12` on each
/// off-diagonal pair. Row sums equal the lumped mass
/// (`M·1 =` [`lumped_mass`](fn@crate::lumped_mass)), so `1ᵀ M 1` is the
/// surface area.
///
/// # Panics
/// If a face index is out of range (see [`validate_mesh`](crate::validate_mesh)).
///
/// # Performance
/// O(n_faces), 9 triplets per face.
pub fn fem_mass(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    let n = mesh.n_vertices();
    let mut trip = Vec::with_capacity(9 * mesh.n_faces());
    for (f, a) in mesh.faces.iter().zip(face_areas(mesh)) {
        for (r, &i) in f.iter().enumerate() {
            for (c, &j) in f.iter().enumerate() {
                let v = if r == c { a / 6.0 } else { a / 12.0 };
                trip.push(Triplet::new(i as usize, j as usize, v));
            }
        }
    }
    crate::assembly::csc_from_triplets(n, n, &trip)
}
