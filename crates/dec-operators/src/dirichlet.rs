//! Cotangent Laplacian with homogeneous Dirichlet boundary conditions.

use crate::topology::boundary_vertices;
use crate::DecError;
use faer::sparse::{SparseColMat, Triplet};
use mesh_io::TriMesh;

/// Stiffness and lumped mass restricted to the interior vertices, for the
/// Dirichlet eigenproblem `W_II φ = λ A_II φ` (`u = 0` on the boundary).
#[derive(Clone, Debug)]
pub struct DirichletLaplacian {
    /// `W_II`: the rows and columns of [`cotan_laplacian`](fn@crate::cotan_laplacian)
    /// at interior vertices (`n_I × n_I`, symmetric positive definite on every
    /// connected component that touches the boundary).
    pub stiffness: SparseColMat<usize, f64>,
    /// Diagonal of the lumped mass at interior vertices (`n_I` entries).
    pub mass: Vec<f64>,
    /// Interior index → vertex index (`n_I` entries, ascending).
    pub interior: Vec<usize>,
    /// Vertex index → interior index, `None` on boundary / unreferenced
    /// vertices (`n_vertices` entries).
    pub vertex_to_interior: Vec<Option<usize>>,
}

impl DirichletLaplacian {
    /// Extends interior values (`n_I` entries) to all vertices by zero
    /// (`n_vertices` entries).
    ///
    /// # Panics
    /// If `values.len() != self.interior.len()`.
    pub fn extend_by_zero(&self, values: &[f64]) -> Vec<f64> {
        assert_eq!(
            values.len(),
            self.interior.len(),
            "one value per interior vertex"
        );
        let mut out = vec![0.0; self.vertex_to_interior.len()];
        for (k, &v) in self.interior.iter().enumerate() {
            out[v] = values[k];
        }
        out
    }
}

/// Builds the Dirichlet-restricted cotangent Laplacian.
///
/// Interior vertices are the vertices referenced by a face and not on a
/// boundary edge (edge used by one face). Restricting `W` and `A` to them is
/// the Galerkin discretisation of `−Δu = λu`, `u|∂M = 0`. On a closed mesh
/// every vertex is interior and the result is the Neumann/closed `W` (still
/// singular).
///
/// # Errors
/// As [`validate_mesh`](crate::validate_mesh);
/// [`DecError::RepeatedVertexInFace`], [`DecError::NonManifoldEdge`] (the
/// boundary would be ill-defined); [`DecError::NoInteriorVertices`].
///
/// # Performance
/// O(n_vertices + n_faces) expected.
pub fn dirichlet_laplacian(mesh: &TriMesh) -> Result<DirichletLaplacian, DecError> {
    let boundary = boundary_vertices(mesh)?;
    let mut referenced = vec![false; mesh.n_vertices()];
    for f in &mesh.faces {
        for &v in f {
            referenced[v as usize] = true;
        }
    }
    let interior: Vec<usize> = (0..mesh.n_vertices())
        .filter(|&v| referenced[v] && !boundary[v])
        .collect();
    if interior.is_empty() {
        return Err(DecError::NoInteriorVertices {
            n_vertices: mesh.n_vertices(),
        });
    }
    let mut vertex_to_interior = vec![None; mesh.n_vertices()];
    for (k, &v) in interior.iter().enumerate() {
        vertex_to_interior[v] = Some(k);
    }
    let w = crate::cotan_laplacian(mesh);
    let stiffness = restrict_symmetric(&w, &vertex_to_interior, interior.len());
    let full_mass = crate::lumped_mass(mesh);
    let mass = interior.iter().map(|&v| full_mass[v]).collect();
    Ok(DirichletLaplacian {
        stiffness,
        mass,
        interior,
        vertex_to_interior,
    })
}

/// Principal submatrix `M[keep, keep]` (`n_keep × n_keep`) of a square sparse
/// matrix, with `map[i] = Some(new index)` for kept rows/columns. Use it to
/// restrict other masses (e.g. [`fem_mass`](fn@crate::fem_mass)) consistently
/// with [`DirichletLaplacian::vertex_to_interior`].
///
/// # Panics
/// If `map.len()` differs from the matrix size.
///
/// # Performance
/// O(nnz(M)).
pub fn restrict_symmetric(
    m: &SparseColMat<usize, f64>,
    map: &[Option<usize>],
    n_keep: usize,
) -> SparseColMat<usize, f64> {
    assert_eq!(m.nrows(), map.len(), "map must have one entry per row");
    assert_eq!(m.ncols(), map.len(), "map must have one entry per column");
    let mut trip = Vec::new();
    for j in 0..m.ncols() {
        let Some(nj) = map[j] else { continue };
        let rows = m.as_ref().row_idx_of_col_raw(j);
        let vals = m.as_ref().val_of_col(j);
        for (&i, &v) in rows.iter().zip(vals) {
            if let Some(ni) = map[i] {
                trip.push(Triplet::new(ni, nj, v));
            }
        }
    }
    crate::assembly::csc_from_triplets(n_keep, n_keep, &trip)
}
