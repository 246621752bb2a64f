//! Integrated divergence of per-face vector fields.

use crate::areas::face_areas;
use crate::gradient::triangle_hat_gradients;
use faer::sparse::{SparseColMat, Triplet};
use mesh_io::TriMesh;

/// Divergence operator `Div = −Gᵀ D` (`n_vertices × 3·n_faces`), with `G` the
/// [`gradient`](fn@crate::gradient) and `D = diag(|f| ⊗ (1,1,1))`.
///
/// For a piecewise-constant vector field `X` (rows grouped per face `xyz`,
/// as produced by `G`), `(Div X)_i = −Σ_{f ∋ i} |f| ∇φ_i|_f · X_f` is the
/// weak divergence integrated over vertex `i`'s dual cell (divergence
/// theorem against the hat function `φ_i`). It is *integrated*, not
/// pointwise: divide by a mass (`A⁻¹ Div X`) for pointwise values.
///
/// Sign: `Div ∘ G = −W`, so `A⁻¹ Div G u ≈ Δu` (the analyst's Laplacian,
/// negative semi-definite) while `W` is positive semi-definite.
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_faces), 9 non-zeros per face.
pub fn divergence(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    let areas = face_areas(mesh);
    let mut trip = Vec::with_capacity(9 * mesh.n_faces());
    for (fi, f) in mesh.faces.iter().enumerate() {
        let g = triangle_hat_gradients(f.map(|i| mesh.positions[i as usize]));
        for (c, &v) in f.iter().enumerate() {
            for (d, &gd) in g[c].iter().enumerate() {
                if gd != 0.0 {
                    trip.push(Triplet::new(v as usize, 3 * fi + d, -areas[fi] * gd));
                }
            }
        }
    }
    crate::assembly::csc_from_triplets(mesh.n_vertices(), 3 * mesh.n_faces(), &trip)
}
