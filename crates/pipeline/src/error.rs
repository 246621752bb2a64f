//! The pipeline's one error type.

use thiserror::Error;

/// What went wrong in [`crate::match_shapes`] or [`crate::evaluate`]: an
/// invalid option, or a stage's own error (its message is the `source`;
/// `Display` names the stage, so a chain printer shows `stage: cause`).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// An option or an input size out of range (the message names it).
    #[error("{0}")]
    InvalidOption(String),
    /// The orientation-aware pipeline with the adjoint-coupled fit.
    #[error("adjoint-coupled matching pipeline")]
    AdjointPipeline(#[source] coupled_solve::CoupledError),
    /// The orientation-aware pipeline with the one-directional fit.
    #[error("matching pipeline")]
    StandardPipeline(#[source] fmap_core::FmapError),
    /// The raw estimators (`ergb16`, `paper-adjoint`).
    #[error("map estimation")]
    Estimate(#[source] coupled_solve::CoupledError),
    /// Descriptors, refinement, conversions, evaluation.
    #[error(transparent)]
    Fmap(#[from] fmap_core::FmapError),
    /// Adjoint operators and their diagnostics.
    #[error(transparent)]
    Adjoint(#[from] adjoint::AdjointError),
    /// The basis-change recovery (§7).
    #[error("basis-change recovery")]
    Pointwise(#[source] pointwise::PointwiseError),
    /// The orientation check of the final map.
    #[error("orientation check of the final map")]
    Orientation(#[source] fmap_core::FmapError),
    /// Geodesics (the evaluation's k-NN graph).
    #[error(transparent)]
    Geodesic(#[from] fmap_core::geodesic::GeodesicError),
    /// Operators of a point cloud (its area for the evaluation).
    #[error(transparent)]
    Operators(#[from] dec_operators::DecError),
}
