//! The two inner products of Definition 3.1 of the paper as Gram matrices of
//! the piecewise-linear hat basis.

use faer::sparse::{SparseColMat, Triplet};
use mesh_io::TriMesh;

/// Which discretisation of the area (L²) inner product — the mass matrix
/// `A` — to use. Shared by the whole workspace (`spectral-basis` re-exports
/// it for its solver options).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Default, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum MassKind {
    /// Lumped barycentric, diagonal ([`lumped_mass`](fn@crate::lumped_mass)).
    /// The paper's and pyFM's default.
    #[default]
    Lumped,
    /// Mixed Voronoi, diagonal ([`voronoi_mass`](fn@crate::voronoi_mass)).
    Voronoi,
    /// Galerkin / consistent FEM, 7 non-zeros per row on average
    /// ([`fem_mass`](fn@crate::fem_mass)).
    Fem,
}

/// Area-based (L²) inner product `h^A(f, g) = ∫ f g dV` (paper eq. (1)) as
/// its Gram matrix `A` (`n_vertices × n_vertices`): `⟨f, g⟩_A = fᵀ A g` for
/// per-vertex values `f`, `g`. Diagonal for [`MassKind::Lumped`] and
/// [`MassKind::Voronoi`].
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_vertices + n_faces).
pub fn l2_inner_product(mesh: &TriMesh, kind: MassKind) -> SparseColMat<usize, f64> {
    let diag = match kind {
        MassKind::Lumped => crate::lumped_mass(mesh),
        MassKind::Voronoi => crate::voronoi_mass(mesh),
        MassKind::Fem => return crate::fem_mass(mesh),
    };
    diagonal_matrix(&diag)
}

/// Conformal (H¹₀) inner product `h^C(f, g) = ∫ ∇f·∇g dV` (paper eq. (2)) as
/// its Gram matrix, which is exactly the cotangent stiffness matrix `W`
/// ([`cotan_laplacian`](fn@crate::cotan_laplacian)): `⟨f, g⟩_W = fᵀ W g`. It is
/// only semi-definite (constants have zero norm: the space is "modulo
/// constants"), invariant under uniform scaling of the mesh in 2-D (conformal
/// invariance), and positive on every non-constant function of a connected
/// mesh.
///
/// # Panics
/// If a face index is out of range.
///
/// # Performance
/// O(n_faces).
pub fn h1_inner_product(mesh: &TriMesh) -> SparseColMat<usize, f64> {
    crate::cotan_laplacian(mesh)
}

/// Sparse diagonal matrix from its diagonal.
pub fn diagonal_matrix(diag: &[f64]) -> SparseColMat<usize, f64> {
    let n = diag.len();
    let trip: Vec<Triplet<usize, usize, f64>> = diag
        .iter()
        .enumerate()
        .map(|(i, &v)| Triplet::new(i, i, v))
        .collect();
    crate::assembly::csc_from_triplets(n, n, &trip)
}
