//! The crate's error type.

/// Invalid input to a `dec-operators` constructor.
///
/// Returned by [`validate_mesh`](crate::validate_mesh) and by the operators
/// that need more than a triangle soup (Dirichlet restriction, intrinsic
/// Delaunay). Sizes are element counts, indices 0-based.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DecError {
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// Offending vertex.
        vertex: usize,
    },
    /// A face references a vertex that does not exist.
    #[error("face {face} references vertex {index}, but the mesh has {n_vertices} vertices")]
    FaceIndexOutOfRange {
        /// Offending face.
        face: usize,
        /// The out-of-range index.
        index: u32,
        /// Number of vertices of the mesh.
        n_vertices: usize,
    },
    /// A face uses the same vertex twice (combinatorially degenerate).
    #[error("face {face} repeats a vertex")]
    RepeatedVertexInFace {
        /// Offending face.
        face: usize,
    },
    /// An edge is shared by more than two faces.
    #[error("edge ({a}, {b}) is shared by {count} faces (non-manifold)")]
    NonManifoldEdge {
        /// First endpoint.
        a: u32,
        /// Second endpoint.
        b: u32,
        /// Number of incident faces (> 2).
        count: usize,
    },
    /// Two faces traverse a shared edge in the same direction (the mesh is not
    /// consistently oriented there).
    #[error("faces {face_a} and {face_b} traverse edge ({a}, {b}) in the same direction")]
    InconsistentOrientation {
        /// First endpoint.
        a: u32,
        /// Second endpoint.
        b: u32,
        /// One face.
        face_a: usize,
        /// The other face.
        face_b: usize,
    },
    /// The mesh has no faces.
    #[error("the mesh has no faces")]
    NoFaces,
    /// Every vertex lies on the boundary (or is unreferenced), so a Dirichlet
    /// problem has no unknowns.
    #[error("no interior vertex: all {n_vertices} vertices are on the boundary or unreferenced")]
    NoInteriorVertices {
        /// Number of vertices of the mesh.
        n_vertices: usize,
    },
    /// An option value is out of its documented range (e.g. a negative or
    /// non-finite
    /// [`RobustLaplacianOptions::mollify_factor`](crate::RobustLaplacianOptions::mollify_factor)).
    #[error("option {name} = {value} is out of range")]
    InvalidOption {
        /// Name of the option field.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The k-d tree of a point cloud could not be built.
    #[error("nearest-neighbour search structure: {reason}")]
    NeighbourSearch {
        /// The k-d tree's reason.
        reason: String,
    },
    /// The intrinsic edge-flip algorithm exceeded its flip budget (should not
    /// happen: Delaunay flipping terminates; indicates corrupted lengths).
    #[error("intrinsic Delaunay flipping did not terminate within {max_flips} flips")]
    FlipBudgetExceeded {
        /// The budget that was exhausted.
        max_flips: usize,
    },
}
