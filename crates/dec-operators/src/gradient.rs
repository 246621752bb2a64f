//! Per-face gradient of piecewise-linear functions.

use faer::sparse::{SparseColMat, Triplet};
use mesh_io::mesh::{cross, norm, sub};
use mesh_io::TriMesh;

/// Gradients of the three hat functions of one triangle, `[∇φ_0, ∇φ_1, ∇φ_2]`:
/// `∇φ_i = N × (p_{i+2} − p_{i+1}) / (2|f|)` with the unit normal
/// `N = (p_1−p_0)×(p_2−p_0)/‖·‖` (the opposite edge rotated by 90° in the
/// face plane, scaled by `1/height`). They sum to zero. Degenerate
/// triangles give zeros.
pub fn triangle_hat_gradients(p: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let u = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    let twice_area = norm(u);
    if twice_area <= f64::MIN_POSITIVE || !twice_area.is_finite() {
        return [[0.0; 3]; 3];
    }
    let nrm = u.map(|c| c / twice_area);
    let mut out = [[0.0; 3]; 3];
    for (i, g) in out.iter_mut().enumerate() {
        let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
        *g = cross(nrm, e).map(|c| c / twice_area);
    }
    out
}

/// Gradient operator `G` (`3·n_faces × n_vertices`): maps per-vertex values
/// `u` of a piecewise-linear function to its constant gradient on each face,
/// rows grouped per face as `(x, y, z)`: `(G u)[3f + d] = Σ_{i ∈ f} u_i ∇φ_i|_f[d]`
/// (see [`triangle_hat_gradients`]).
///
/// Identities (tested): `G·1 = 0`, and with `D = diag(|f| ⊗ (1,1,1))`
/// (`3·n_faces` entries) `Gᵀ D G = W`
/// ([`cotan_laplacian`](fn@crate::cotan_laplacian)). Degenerate faces have
/// zero rows.
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_faces), 9 non-zeros per face.
///
/// # See also
/// [`divergence`](fn@crate::divergence) `= −Gᵀ D`.
pub fn gradient(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    let mut trip = Vec::with_capacity(9 * mesh.n_faces());
    for (fi, f) in mesh.faces.iter().enumerate() {
        let g = triangle_hat_gradients(f.map(|i| mesh.positions[i as usize]));
        for (c, &v) in f.iter().enumerate() {
            for (d, &gd) in g[c].iter().enumerate() {
                if gd != 0.0 {
                    trip.push(Triplet::new(3 * fi + d, v as usize, gd));
                }
            }
        }
    }
    crate::assembly::csc_from_triplets(3 * mesh.n_faces(), mesh.n_vertices(), &trip)
}
