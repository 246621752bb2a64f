//! `mesh-gen`: deterministic synthetic shapes for tests, fixtures and benchmarks.
//!
//! Scope: closed-form primitives (icospheres, grids) whose spectra and
//! geodesics are known, and the procedural benchmark shapes of the xtask
//! fixtures. Not for: file IO (see `mesh-io`).
//!
//! ```
//! let s = mesh_gen::icosphere(2);
//! assert_eq!(s.n_vertices(), 162);
//! ```
#![warn(missing_docs)]

pub mod primitives;

pub use primitives::{grid, icosphere};
