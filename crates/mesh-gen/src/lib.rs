//! `mesh-gen`: deterministic synthetic shapes for tests, fixtures and benchmarks.
//!
//! Scope:
//! - closed-form primitives ([`icosphere`], [`grid`]) whose spectra and
//!   geodesics are known;
//! - procedural benchmark shapes: a rigged [`humanoid`] and [`quadruped`]
//!   (smooth unions of ellipsoids/round cones, polygonised by
//!   [`surface_nets`] with sign disambiguation, relaxed onto the implicit
//!   surface, checked by [`topology::check_closed_manifold`]), posed by
//!   linear blend skinning ([`Rig::pose`]) and re-proportioned without
//!   changing connectivity ([`Rig::with_proportions`]);
//! - the datasets built from them: [`faust_style`] (shared connectivity,
//!   identity ground truth), [`scape_style`] (every pose remeshed, `.vts`-like
//!   ground truth to a denser template), [`tosca_style`] (two classes with
//!   permuted vertex orders, plus a sparse non-isometric pair set), and the
//!   paper's Figure 4 sphere pair ([`figure4_spheres`]);
//! - a [`Size`] knob: `Tiny` (~1–1.5k vertices, unit tests) and `Full`
//!   (~5–7k vertices, benchmarks).
//!
//! Everything is deterministic (seeded `rand_chacha`, fixed grid offsets):
//! the same call returns bit-identical meshes. Coordinates are metres, y up.
//!
//! - [`remesh`]: general isotropic / anisotropic remeshing, decimation and
//!   perturbations (rotation, scale, noise, vertex order, non-manifold fins)
//!   of arbitrary input meshes, with ground-truth transport to the variants
//!   (`cargo xtask variants`, `cargo xtask bench-invariance`).
//!
//! Not for: file IO (see `mesh-io`; `cargo xtask fixtures` writes these sets
//! to disk).
//!
//! ```
//! use mesh_gen::humanoid::{self, HumanoidParams};
//! use mesh_gen::topology::check_closed_manifold;
//! use mesh_gen::Size;
//!
//! let s = mesh_gen::icosphere(2);
//! assert_eq!(s.n_vertices(), 162);
//!
//! let rig = humanoid::rest(HumanoidParams::new(Size::Tiny)).unwrap();
//! let poses = humanoid::poses(&rig.skeleton);
//! let posed = rig.pose(&poses[1]); // arms up
//! assert_eq!(posed.faces, rig.mesh.faces); // identity correspondence
//! let report = check_closed_manifold(&posed).unwrap();
//! assert_eq!(report.euler, 2);
//! assert!(report.signed_volume > 0.0);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod datasets;
pub mod deformed_spheres;
pub mod error;
pub mod figure4;
pub mod humanoid;
pub mod implicit;
pub mod nearest;
pub mod polygonise;
pub mod primitives;
pub mod quadruped;
pub mod remesh;
pub mod rig;
pub mod size;
pub mod skeleton;
pub mod skinning;
pub mod subdivide;
pub mod surface_nets;
pub mod topology;
mod vec3;

pub use datasets::{faust_style, scape_style, tosca_style, Corresponded, ScapeSet, ToscaSet};
pub use error::MeshGenError;
pub use figure4::figure4_spheres;
pub use primitives::{grid, icosphere, torus};
pub use rig::{Proportions, Rig};
pub use size::Size;
pub use skeleton::{Pose, Skeleton};
pub use subdivide::subdivide;
