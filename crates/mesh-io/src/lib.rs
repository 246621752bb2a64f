//! `mesh-io`: triangle meshes and correspondence files in, validated meshes out.
//!
//! This crate owns all file IO of the workspace. (Being filled in by issue #2.)
#![warn(missing_docs)]

pub mod mesh;

pub use mesh::TriMesh;
