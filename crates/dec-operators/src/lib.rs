//! `dec-operators`: discrete differential operators on triangle meshes —
//! the cotangent stiffness `W`, mass matrices `A`, per-face gradient and
//! divergence, the L² / H¹ inner products of the paper's Definition 3.1, and
//! the intrinsic Delaunay Laplacian.
//!
//! # Conventions
//! - **Sign of `W`**: positive semi-definite, `W_ij = −½(cot α_ij + cot β_ij)`,
//!   `W·1 = 0`; the eigenproblem is `W φ = λ A φ` with `λ ≥ 0` (pyFM, the
//!   paper). libigl's `cotmatrix` is `−W`; the analyst's Laplacian is
//!   `Δ ≈ −A⁻¹W`, and [`divergence`](fn@divergence)`∘`[`gradient`](fn@gradient)` = −W`.
//! - **Mass**: [`lumped_mass`](fn@lumped_mass) (barycentric, diagonal, the default),
//!   [`voronoi_mass`](fn@voronoi_mass) (Meyer et al. mixed Voronoi, diagonal) or [`fem_mass`](fn@fem_mass)
//!   (Galerkin `∫φ_iφ_j`, sparse). Diagonal masses are returned as
//!   `Vec<f64>` (`n_vertices` entries); all three sum to the surface area and
//!   `fem_mass·1 = lumped_mass`.
//! - **Integrated vs pointwise**: `W u`, [`divergence`](fn@divergence) and masses are
//!   integrated quantities (per dual cell); divide by a mass for pointwise
//!   values. [`gradient`](fn@gradient) is pointwise (constant per face).
//! - **Boundary**: operators are assembled with natural (Neumann) boundary
//!   conditions; [`dirichlet_laplacian`] restricts to interior vertices.
//! - **Degenerate input**: zero-area triangles contribute zero weight, zero
//!   area and zero gradient — nothing panics on them. NaN coordinates and
//!   out-of-range indices are reported by [`validate_mesh`]; the
//!   infallible constructors assume a validated mesh (indices out of range
//!   panic).
//! - **Non-manifold input**: every operator here except
//!   [`robust_laplacian`](fn@robust_laplacian) treats the mesh as a triangle
//!   soup or requires a manifold ([`DecError::NonManifoldEdge`]);
//!   [`robust_laplacian`](fn@robust_laplacian) accepts edges with any number
//!   of faces, non-manifold vertices and non-orientable meshes, and returns a
//!   `W` with non-negative edge weights and a positive lumped mass (tufted
//!   cover + intrinsic Delaunay flips).
//! - **Point clouds**: [`point_cloud_laplacian`](fn@point_cloud_laplacian)
//!   builds the same `(W, A)` from points alone (k-nearest-neighbour local
//!   Delaunay stars in the tangent plane, then the robust Laplacian);
//!   [`point_cloud_surface`](fn@point_cloud_surface) winds the same stars
//!   about a consistently oriented normal field into a proxy triangle mesh
//!   on the points, for the callers that need faces;
//!   [`mls_project`](fn@mls_project) denoises a scan first (each point onto
//!   the least-squares quadric of its neighbourhood).
//! - Matrices are `faer::sparse::SparseColMat<usize, f64>`; sizes are
//!   `n_vertices × n_vertices` unless stated (gradient `3·n_faces ×
//!   n_vertices`, rows grouped per face `xyz`).
//!
//! # Scope
//! Assembly of linear operators from one mesh, O(n) each. Not in scope:
//! eigenbases (`spectral-basis`), file IO (`mesh-io`), linear solves, vertex
//! insertion / intrinsic refinement (only edge flips), non-manifold repair.
//!
//! # Example
//! ```
//! use dec_operators::{cotan_laplacian, fem_mass, lumped_mass, voronoi_mass};
//! let mesh = mesh_gen::grid(4, 3, 2.0, 1.5);
//! let w = cotan_laplacian(&mesh).to_dense();
//! let n = mesh.n_vertices();
//! // W·1 = 0 and W is symmetric
//! for i in 0..n {
//!     let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
//!     assert!(row.abs() < 1e-12);
//!     for j in 0..n {
//!         assert!((w[(i, j)] - w[(j, i)]).abs() < 1e-12);
//!     }
//! }
//! // every mass integrates the constant function to the area 2 × 1.5
//! let lumped: f64 = lumped_mass(&mesh).iter().sum();
//! let voronoi: f64 = voronoi_mass(&mesh).iter().sum();
//! let m = fem_mass(&mesh).to_dense();
//! let fem: f64 = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).sum();
//! for total in [lumped, voronoi, fem] {
//!     assert!((total - 3.0).abs() < 1e-12);
//! }
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod areas;
pub mod assembly;
pub mod cloud_orientation;
pub mod cotan_laplacian;
pub mod dense_evd;
pub mod dirichlet;
pub mod divergence;
pub mod error;
pub mod fem_mass;
pub mod gradient;
pub mod inner_products;
pub mod intrinsic_delaunay;
pub mod intrinsic_triangulation;
pub mod lumped_mass;
pub mod mesh_geometry;
pub mod mls_projection;
pub mod nearest_neighbors;
pub mod normals;
pub mod point_cloud_laplacian;
pub mod point_cloud_surface;
pub mod robust_laplacian;
mod topology;
pub mod validate;
pub mod voronoi_mass;

pub use areas::{face_areas, triangle_area, vertex_areas};
pub use cotan_laplacian::{cotan_laplacian, triangle_cotangents};
pub use dense_evd::sym_eig;
pub use dirichlet::{dirichlet_laplacian, restrict_symmetric, DirichletLaplacian};
pub use divergence::divergence;
pub use error::DecError;
pub use fem_mass::fem_mass;
pub use gradient::{gradient, triangle_hat_gradients};
pub use inner_products::{diagonal_matrix, h1_inner_product, l2_inner_product, MassKind};
pub use intrinsic_delaunay::{
    intrinsic_delaunay, intrinsic_delaunay_laplacian, make_delaunay, IdtReport, DELAUNAY_TOL,
};
pub use intrinsic_triangulation::{
    cot_from_lengths, triangle_area_from_lengths, IntrinsicTriangulation,
};
pub use lumped_mass::lumped_mass;
pub use mesh_geometry::MeshGeometry;
pub use mls_projection::mls_project;
pub use nearest_neighbors::nearest_neighbors;
pub use normals::{face_normals, vertex_normals};
pub use point_cloud_laplacian::{
    point_cloud_laplacian, PointCloudLaplacianOptions, PointCloudOperators, PointCloudReport,
};
pub use point_cloud_surface::{point_cloud_surface, PointCloudSurfaceReport};
pub use robust_laplacian::{
    robust_laplacian, RobustLaplacianOptions, RobustOperators, RobustReport,
};
pub use topology::boundary_vertices;
pub use validate::validate_mesh;
pub use voronoi_mass::{triangle_mixed_areas, voronoi_mass};
