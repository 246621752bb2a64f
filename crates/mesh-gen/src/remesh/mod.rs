//! General remeshing and perturbation of arbitrary triangle meshes, and the
//! ground-truth transport between a mesh and its variants: the machinery
//! behind `cargo xtask variants` / `bench-invariance` (unseen variants of
//! known shapes, issue #17).
//!
//! - [`remesh_isotropic`]: Botsch–Kobbelt isotropic remeshing to a vertex
//!   count or edge length, projected onto the input surface, topology
//!   preserving, never non-manifold or degenerate, deterministic;
//! - [`remesh_anisotropic`]: the same in a space stretched along one
//!   direction, then unstretched (elongated triangles);
//! - [`decimate`]: quadric-error edge collapse onto a subset of the input
//!   vertices (subsampling);
//! - perturbations, each a small pure function: [`random_rotation`],
//!   [`rotate`], [`scale`], [`translate`], [`normal_noise`],
//!   [`permute_vertices`], [`add_fins`] (non-manifold edges);
//! - [`transport`]: vertex maps original → variant and variant → original
//!   (closest point on the other surface, nearest corner), and ground truth
//!   carried through them;
//! - [`quality`]: angle and edge-length statistics.
//!
//! Conventions: a vertex map `m` from mesh `P` to mesh `Q` has one entry
//! per vertex of `P`, `m[p]` a 0-based vertex of `Q`.

mod anisotropic;
mod decimate;
mod isotropic;
mod nonmanifold;
mod perturb;
pub mod projector;
pub mod quality;
pub mod transport;
mod work_mesh;

pub use anisotropic::{principal_axis, remesh_anisotropic, AnisotropicParams};
pub use decimate::decimate;
pub use isotropic::{remesh_isotropic, IsotropicParams, Resolution};
pub use nonmanifold::add_fins;
pub use perturb::{normal_noise, permute_vertices, random_rotation, rotate, scale, translate};
