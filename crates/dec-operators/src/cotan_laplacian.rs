//! The cotangent stiffness matrix `W` (positive semi-definite convention).

use faer::sparse::{SparseColMat, Triplet};
use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;

/// Cotangent weights of one triangle: `cot` of the angle at each corner.
///
/// Returns `[cot_0, cot_1, cot_2]` where `cot_i = (p_{i+1}−p_i)·(p_{i+2}−p_i)
/// / ‖(p_{i+1}−p_i)×(p_{i+2}−p_i)‖` is the cotangent of the angle at corner
/// `i`, i.e. the weight of the edge `(i+1, i+2)` opposite it. A degenerate
/// (zero-area or non-finite) triangle yields zeros.
pub fn triangle_cotangents(p: [[f64; 3]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    let twice_area = norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    if twice_area <= f64::MIN_POSITIVE || !twice_area.is_finite() {
        return out;
    }
    for (i, o) in out.iter_mut().enumerate() {
        let a = p[i];
        let b = p[(i + 1) % 3];
        let c = p[(i + 2) % 3];
        *o = dot(sub(b, a), sub(c, a)) / twice_area;
    }
    out
}

/// Cotangent stiffness matrix `W` (`n_vertices × n_vertices`, symmetric
/// positive semi-definite, `W·1 = 0`).
///
/// ```text
/// W_ij = −½ (cot α_ij + cot β_ij)   (i ≠ j adjacent; one cotangent on a boundary edge)
/// W_ii = −Σ_{j≠i} W_ij
/// ```
///
/// where `α_ij`, `β_ij` are the angles opposite edge `ij`. Boundary edges get
/// a single cotangent: the natural (Neumann) boundary condition; see
/// [`dirichlet_laplacian`](crate::dirichlet_laplacian) for Dirichlet. `W` is
/// the Galerkin stiffness matrix `∫ ∇φ_i·∇φ_j` of piecewise-linear hat
/// functions, i.e. the H¹ (conformal) Gram matrix of Definition 3.1
/// ([`h1_inner_product`](crate::h1_inner_product)), and
/// `W = Gᵀ diag(|f|⊗3) G` with the [`gradient`](fn@crate::gradient) `G`.
///
/// Sign: this is the convention of pyFM and of the paper (`W φ = λ A φ`,
/// `λ ≥ 0`); libigl's `cotmatrix` is `−W`. Off-diagonals can be positive on
/// obtuse meshes; see
/// [`intrinsic_delaunay_laplacian`](crate::intrinsic_delaunay_laplacian).
/// Degenerate triangles contribute nothing.
///
/// # Panics
/// If a face index is out of range (check with
/// [`validate_mesh`](crate::validate_mesh)).
///
/// # Performance
/// O(n_faces) time, 12 triplets per face before summation.
pub fn cotan_laplacian(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    let n = mesh.n_vertices();
    let mut trip = Vec::with_capacity(mesh.n_faces() * 12);
    for f in &mesh.faces {
        let idx = f.map(|i| i as usize);
        let cots = triangle_cotangents(idx.map(|i| mesh.positions[i]));
        for c in 0..3 {
            let i = idx[(c + 1) % 3];
            let j = idx[(c + 2) % 3];
            let w = 0.5 * cots[c];
            trip.push(Triplet::new(i, j, -w));
            trip.push(Triplet::new(j, i, -w));
            trip.push(Triplet::new(i, i, w));
            trip.push(Triplet::new(j, j, w));
        }
    }
    crate::assembly::csc_from_triplets(n, n, &trip)
}
