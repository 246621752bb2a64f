//! Which Laplacian a shape gets when the caller says "auto" (`adjmap
//! match --laplacian auto`, the Python package's default).

use mesh_io::{TriMesh, ValidationReport};
use spectral_basis::Laplacian;

/// Largest fraction of non-manifold edges the cotangent Laplacian is used
/// for (with a warning); above it "auto" picks the robust Laplacian. A few
/// isolated defects (real scans: SCAPE_a has 2 in ~19k edges) leave the
/// cotangent Laplacian well defined; 1 % is a round threshold, not tuned on
/// results.
pub const NON_MANIFOLD_TOLERANCE: f64 = 0.01;

/// What "auto" picks for a mesh and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AutoLaplacian {
    /// A (nearly) manifold mesh: the cotangent Laplacian.
    Cotan,
    /// A few non-manifold edges (at most [`NON_MANIFOLD_TOLERANCE`]): the
    /// cotangent Laplacian, and the caller should warn.
    CotanWithDefects,
    /// More than [`NON_MANIFOLD_TOLERANCE`] of the edges non-manifold: the
    /// robust Laplacian (tufted cover + intrinsic Delaunay).
    Robust,
    /// No faces: the point-cloud Laplacian (`spectral_basis` solves a
    /// face-less mesh with it).
    PointCloud,
}

impl AutoLaplacian {
    /// The `spectral_basis::Laplacian` of [`spectral_basis::BasisOptions`]
    /// (a point cloud's is chosen by `spectral_basis` from the missing
    /// faces; `Robust` is what the CLI records for it).
    pub fn laplacian(self) -> Laplacian {
        match self {
            AutoLaplacian::Cotan | AutoLaplacian::CotanWithDefects => Laplacian::Cotan,
            AutoLaplacian::Robust | AutoLaplacian::PointCloud => Laplacian::Robust,
        }
    }
}

/// "auto" for a mesh with validation report `r` (`mesh_io::validate`).
///
/// # Cost
/// O(1) given the report.
pub fn auto_laplacian(mesh: &TriMesh, r: &ValidationReport) -> AutoLaplacian {
    if mesh.n_faces() == 0 {
        return AutoLaplacian::PointCloud;
    }
    if r.non_manifold_edges == 0 && r.non_manifold_vertices == 0 {
        return AutoLaplacian::Cotan;
    }
    if r.non_manifold_edges as f64 > NON_MANIFOLD_TOLERANCE * r.n_edges.max(1) as f64 {
        AutoLaplacian::Robust
    } else {
        AutoLaplacian::CotanWithDefects
    }
}
