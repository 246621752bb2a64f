//! `fmap-core`: functional maps end to end — conversions between pointwise
//! and functional maps, estimation from descriptors, refinement (ICP,
//! ZoomOut), shape differences, the default matching pipeline, geodesics and
//! evaluation.
//!
//! # Direction convention (read this first)
//! `C_{X,Y} : L²(X) → L²(Y)` is a `k_Y × k_X` matrix in the LB bases of X
//! (columns) and Y (rows). It is the pull-back `f ↦ f ∘ T` of a pointwise
//! map in the **opposite** direction, `T : Y → X`, stored as
//! [`PointMap`] with `target[y] = x`. Functions are `n × m` matrices of
//! per-vertex values; bases satisfy `Φᵀ A Φ = I` (so the area adjoint of
//! `C` is `Cᵀ`).
//!
//! # Scope
//! - [`convert`]: `pointwise_to_fmap` (area-weighted and least-squares),
//!   `fmap_to_pointwise` (spectral and Dirac variants).
//! - [`nn_search`]: exact nearest neighbours (k-d tree / blocked GEMM).
//! - [`estimate`]: exact least-squares fits (row-wise closed form, dense
//!   Cholesky, CG) with named weight presets; [`operators`]: descriptor
//!   multiplication and orientation operators.
//! - [`refine`]: spectral ICP, ZoomOut, shape differences.
//! - [`pipeline`]: descriptors → fit → ZoomOut → pointwise map with a
//!   symmetry-flip check.
//! - [`eval`]: map evaluation, on the distances of the `geodesic` crate
//!   (re-exported as [`geodesic`]).
//!
//! Not in scope: file IO (`mesh-io`), eigenbases and descriptors themselves
//! (`spectral-basis`), adjoint-based and coupled solves (`adjoint`,
//! `coupled-solve`), pointwise-map optimisation (`pointwise`).
//!
//! # Example
//! A vertex permutation of a small sphere is recovered exactly from its
//! functional map at full rank:
//! ```
//! use faer::Par;
//! use fmap_core::convert::{fmap_to_pointwise, pointwise_to_fmap, Recovery};
//! use fmap_core::PointMap;
//!
//! let x = mesh_gen::icosphere(1); // 42 vertices
//! let n = x.n_vertices();
//! let w = dec_operators::cotan_laplacian(&x).to_dense();
//! let basis = spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(&x), n);
//! // T : Y → X with Y = X: a cyclic shift of the vertices.
//! let t = PointMap::new((0..n as u32).map(|i| (i + 7) % n as u32).collect(), n);
//! let c = pointwise_to_fmap(&t, &basis, n, &basis, n, Par::Seq).unwrap();
//! assert_eq!((c.k_to(), c.k_from()), (n, n));
//! let back = fmap_to_pointwise(&c, &basis, &basis, Recovery::Spectral, Par::Seq).unwrap();
//! assert_eq!(back, t);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod convert;
pub mod descriptors;
pub mod error;
pub mod estimate;
pub mod eval;
/// The `geodesic` crate (distances, farthest-point sampling), re-exported
/// so that `fmap_core::geodesic::…` paths keep working.
pub use geodesic;
pub mod map_distortion;
pub mod map_orientation;
pub mod nn_search;
pub mod operators;
pub mod pipeline;
pub mod progress;
pub mod refine;
pub mod types;

pub use convert::{fmap_to_pointwise, pointwise_to_fmap, pointwise_to_fmap_lstsq, Recovery};
pub use error::FmapError;
pub use estimate::{estimate_fmap, EstimateOptions, FmapProblem, FmapSolver, WeightPreset};
pub use nn_search::{NnBackend, NnIndex};
pub use pipeline::{match_shapes, match_shapes_with, FitRequest, MatchResult, PipelineOptions};
pub use types::{FunctionalMap, PointMap};
