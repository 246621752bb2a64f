//! The cotangent stiffness matrix `W` (positive semi-definite convention).

use faer::sparse::{SparseColMat, Triplet};
use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;

/// Cotangent weights of one triangle: `cot` of the angle opposite each edge.
///
/// Returns `[cot_0, cot_1, cot_2]` where `cot_i` is the cotangent of the
/// angle at corner `i`, i.e. the weight of the edge `(i+1, i+2)` opposite it.
/// A degenerate (zero-area) triangle yields zeros.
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
/// Off-diagonal `W_ij = -½(cot α_ij + cot β_ij)` for each interior edge, one
/// cotangent for a boundary edge (natural / Neumann boundary); `W_ii = -Σ_j W_ij`.
/// This is the sign convention of pyFM and of the paper (`W φ = λ A φ`, λ ≥ 0);
/// libigl's `cotmatrix` is `-W`.
///
/// # Performance
/// O(n_faces) time, 9 triplets per face before summation.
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
    SparseColMat::try_new_from_triplets(n, n, &trip).expect("valid triplet indices")
}
