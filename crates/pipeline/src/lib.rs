//! `adjmap-pipeline`: two shapes to a correspondence — the library
//! pipeline that `adjmap match` and the Python package drive.
//!
//! # Conventions
//! - **Directions.** The caller names the shapes SRC and TGT; the pipeline
//!   computes `T : SRC → TGT` (one TGT vertex per SRC vertex). In the
//!   workspace's `C_{X,Y}` grammar (docs/ARCHITECTURE.md) `X = TGT`,
//!   `Y = SRC`: `C_{X,Y} : L²(TGT) → L²(SRC)` is the pull-back by `T`
//!   (`k_SRC × k_TGT`). The reverse map `T' : TGT → SRC` is read off the
//!   area adjoint `C_{X,Y}ᵀ` (paper eq. 10; `adjoint::area_adjoint_lb`).
//! - **Bases** are `spectral_basis::LbBasis` with `ΦᵀAΦ = I`, computed by
//!   the caller (`spectral_basis::compute_basis` or its cache), so the CLI
//!   and a library user with the same basis get the same maps bit for bit.
//! - **Point clouds** enter as their proxy surfaces
//!   (`dec_operators::point_cloud_surface`) with point-cloud Laplacian
//!   bases; [`evaluate`] then uses k-NN graph geodesics on a TGT cloud.
//!
//! # Entry points
//! - [`match_shapes`] with [`MatchOptions`] → [`Correspondence`].
//! - [`evaluate`]: the exact-geodesic evaluation `adjmap eval` runs.
//! - [`auto_laplacian`]: the Laplacian "auto" picks for a shape.
//!
//! # Example
//! ```
//! use adjmap_pipeline::{match_shapes, MatchOptions};
//! use spectral_basis::{compute_basis, BasisOptions};
//!
//! let src = mesh_gen::icosphere(3); // 642 vertices
//! let mut tgt = src.clone();
//! for p in &mut tgt.positions {
//!     *p = [1.3 * p[0], p[1], 0.8 * p[2]]; // an ellipsoid
//! }
//! let mut opts = MatchOptions::default();
//! opts.k_init = 10;
//! opts.k_final = 30;
//! let k = opts.basis_size();
//! let (bs, _) = compute_basis(&src, k, &BasisOptions::default()).unwrap();
//! let (bt, _) = compute_basis(&tgt, k, &BasisOptions::default()).unwrap();
//! let r = match_shapes(&src, &bs, &tgt, &bt, &opts).unwrap();
//! assert_eq!(r.src_to_tgt.target.len(), 642); // T : SRC → TGT
//! assert_eq!(r.tgt_to_src.target.len(), 642); // T' : TGT → SRC
//! assert_eq!((r.c_xy.k_to(), r.c_xy.k_from()), (30, 30)); // k_SRC × k_TGT
//! assert!(r.diagnostics.coverage > 0.3);
//! ```

mod cloud_orientation;
mod cloud_smoothing;
mod error;
mod evaluate;
mod input_check;
mod laplacian_choice;
mod option_names;
mod options;
mod report;
mod run;

pub use cloud_orientation::{cloud_orientation_warning, CLOUD_CONFLICT_WARNING};
pub use cloud_smoothing::{CloudSmoothing, CLOUD_SMOOTHING_NEIGHBORS};
pub use error::PipelineError;
pub use evaluate::{eval_params, evaluate, ShapeKind};
pub use input_check::{
    check_cloud, check_input, InputDecision, InputProblem, LaplacianOption, NonManifold, Notice,
};
pub use laplacian_choice::{auto_laplacian, AutoLaplacian, NON_MANIFOLD_TOLERANCE};
pub use option_names::{OptionValue, UnknownValue, ValueName};
pub use options::{
    LandmarkRestart, MatchOptions, Method, PointRecovery, Refine,
    LANDMARK_RESTART_MIN_CONFORMALITY_GAP, LANDMARK_RESTART_SIZES,
};
pub use report::{
    CandidateSummary, Correspondence, Diagnostics, InitReport, LandmarkRestartReport,
    PipelineSeconds, RefinedSummary,
};
pub use run::{match_shapes, REVERSED_WARNING};
