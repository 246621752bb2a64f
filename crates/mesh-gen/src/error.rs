//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong while generating or checking a shape.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MeshGenError {
    /// An undirected edge `{a, b}` is not shared by exactly two faces with
    /// opposite orientations (`uses` = number of faces using it as `a → b`
    /// plus `b → a`).
    #[error("edge ({a}, {b}) is used {uses} times (expected once in each direction)")]
    NonManifoldEdge {
        /// First endpoint.
        a: u32,
        /// Second endpoint.
        b: u32,
        /// Number of face sides on the edge.
        uses: usize,
    },
    /// The faces around `vertex` form more than one fan.
    #[error("vertex {vertex} is non-manifold (its link is not a single cycle)")]
    NonManifoldVertex {
        /// Offending vertex.
        vertex: u32,
    },
    /// A vertex is referenced by no face.
    #[error("vertex {vertex} is not used by any face")]
    UnusedVertex {
        /// Offending vertex.
        vertex: u32,
    },
    /// A face has a repeated vertex, an out-of-range index or (near) zero area.
    #[error("face {face} is degenerate (area {area:e})")]
    DegenerateFace {
        /// Offending face.
        face: usize,
        /// Its area.
        area: f64,
    },
    /// The mesh has several connected components.
    #[error("mesh has {components} connected components (expected 1)")]
    Components {
        /// Number of components.
        components: usize,
    },
    /// Euler characteristic differs from 2 (not a topological sphere).
    #[error("Euler characteristic {euler} (expected 2 for a sphere)")]
    Genus {
        /// `V − E + F`.
        euler: i64,
    },
    /// Orientation is inward (negative signed volume).
    #[error("signed volume {volume:e} is not positive (faces oriented inwards)")]
    InwardOrientation {
        /// Signed volume.
        volume: f64,
    },
    /// A non-finite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// Offending vertex.
        vertex: u32,
    },
    /// Polygonisation kept failing the manifold checks on every grid tried.
    #[error("polygonisation failed after {tries} grids: {last}")]
    Polygonise {
        /// Number of grids tried.
        tries: usize,
        /// The last check failure.
        last: Box<MeshGenError>,
    },
    /// Invalid generator parameter.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// A mesh given to [`crate::remesh`] that it cannot work on (not an
    /// oriented manifold, repeated-index faces, non-finite coordinates, …).
    #[error("cannot remesh this mesh: {0}")]
    RemeshInput(String),
}
