//! What [`crate::match_shapes`] returns.

use adjoint::AdjointDiagnostics;
use coupled_solve::PairReport;
use fmap_core::map_orientation::OrientationReport;
use fmap_core::{FunctionalMap, PointMap};
use serde::Serialize;

/// The result of [`crate::match_shapes`]. Directions: `X = TGT`, `Y = SRC`.
#[derive(Clone, Debug)]
pub struct Correspondence {
    /// `T : SRC → TGT`: `target[i]` is the TGT vertex of SRC vertex `i`
    /// (`n_target = n_TGT`). The map `adjmap match` writes as `map.map`.
    pub src_to_tgt: PointMap,
    /// `T' : TGT → SRC`, read off the area adjoint `C_{X,Y}ᵀ`
    /// (`map_tgt_to_src.map`).
    pub tgt_to_src: PointMap,
    /// `C_{X,Y} : L²(TGT) → L²(SRC)` (`k_SRC × k_TGT`), induced by `T`
    /// (`C_tgt_to_src.txt`).
    pub c_xy: FunctionalMap,
    /// `C_{Y,X} : L²(SRC) → L²(TGT)` (`k_TGT × k_SRC`), the pull-back by
    /// `T'` (`C_src_to_tgt.txt`).
    pub c_yx: FunctionalMap,
    /// Size of the initial map.
    pub k_init: usize,
    /// Size of the final functional maps (the landmark restart's `k₁` when it ran).
    pub k_final: usize,
    /// How the initial map was made.
    pub init: InitReport,
    /// Properties of the final maps.
    pub diagnostics: Diagnostics,
    /// Wall-clock seconds per stage, in order (`pipeline` or `descriptors`
    /// / `estimate`, then `refine` if separate, `landmark_restart` when it
    /// was considered, `pointwise`, `diagnostics`).
    pub stage_seconds: Vec<(&'static str, f64)>,
    /// Results that are usable but that the caller should report (a solve
    /// that ended above its tolerance, a likely flip).
    pub warnings: Vec<String>,
    /// The landmark restart's decision (`summary.json`
    /// `"landmark_restart"`); `None` when it was not considered (no
    /// landmarks, no ZoomOut, or [`crate::LandmarkRestart::Never`]).
    pub landmark_restart: Option<LandmarkRestartReport>,
}

/// What [`crate::LandmarkRestart`] decided and on what.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct LandmarkRestartReport {
    /// Conformality gap of the ZoomOut map before the restart.
    pub conformality_gap: f64,
    /// The `Auto` threshold it was compared with.
    pub threshold: f64,
    /// Whether the restart ran (and produced the output maps).
    pub applied: bool,
    /// `(k₀, k₁)` of the restart (capped at `k_final`).
    pub sizes: (usize, usize),
}

/// How the initial map was made (`summary.json` `"init"`).
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum InitReport {
    /// The orientation-aware pipeline (`Method::Adjoint`, `Standard`).
    Pipeline {
        /// Every candidate fit, in the pipeline's order.
        orientation_candidates: Vec<CandidateSummary>,
        /// ZoomOut's final residual of the winner.
        zoomout_residual: f64,
        /// The pipeline's stage seconds.
        stage_seconds: PipelineSeconds,
    },
    /// The raw estimators (`Method::Ergb16`, `PaperAdjoint`).
    Raw {
        /// The solver's report.
        solver: PairReport,
        /// Adjoint-vs-inverse gaps of the initial pair `(C_{X,Y}, C_{Y,X})`.
        adjoint_diagnostics: AdjointDiagnostics,
    },
}

/// One candidate of the orientation-aware pipeline.
#[derive(Clone, Debug, Serialize)]
pub struct CandidateSummary {
    /// Whether the candidate used the orientation-reversing term.
    pub reversing: bool,
    /// Index into the fit list (for a twin: of the fit it twins).
    pub fit_index: usize,
    /// Whether this is an orientation twin ([`fmap_core::pipeline`] module
    /// docs).
    pub twin: bool,
    /// `E₊/(E₊+E₋)` at the check size (lower is better).
    pub orientation_score: f64,
    /// Scores after refinement (only for refined candidates).
    pub refined: Option<RefinedSummary>,
}

/// Scores of a refined candidate.
#[derive(Clone, Debug, Serialize)]
pub struct RefinedSummary {
    /// Descriptor-preservation error of the refined map.
    pub descriptor_error: f64,
    /// Local orientation check: fraction of patches reversed.
    pub reversed_fraction: f64,
    /// Fraction preserved.
    pub preserved_fraction: f64,
    /// Fraction torn apart.
    pub torn_fraction: f64,
    /// Mean signed conformality of the local orientation check (the
    /// default selection rule picks the highest).
    pub mean_conformality: f64,
    /// The selection rule's score.
    pub selection_score: f64,
    /// ZoomOut's final residual.
    pub zoomout_residual: f64,
}

/// Stage seconds inside the orientation-aware pipeline.
#[derive(Clone, Debug, Serialize)]
pub struct PipelineSeconds {
    /// Descriptors.
    pub descriptors: f64,
    /// Farthest-point sampling for ZoomOut.
    pub sampling: f64,
    /// The candidate fits.
    pub fit: f64,
    /// The flip check.
    pub check: f64,
    /// ZoomOut and the full-resolution map.
    pub zoomout: f64,
}

/// Properties of the final maps, independent of how they were made.
/// Serialises as `summary.json`'s `"diagnostics"` (the orientation report
/// as its fractions and the patch count).
#[derive(Clone, Debug, Serialize)]
pub struct Diagnostics {
    /// `C_{X,Y}ᵀ` against `C_{Y,X}`: how far `T` is from area-preserving /
    /// conformal (paper Prop. 3.1, 3.2).
    pub adjoint_vs_inverse: AdjointDiagnostics,
    /// Area fraction of TGT hit by `T`.
    pub coverage: f64,
    /// Vertex fraction of TGT hit by `T`.
    pub surjectivity: f64,
    /// Fraction of SRC vertices with `T'(T(i)) = i`.
    pub round_trip: f64,
    /// Local orientation check of `T` on geodesic patches of SRC.
    #[serde(serialize_with = "orientation_summary")]
    pub orientation: OrientationReport,
}

/// The orientation report's summary: preserved / reversed / torn
/// fractions, mean signed conformality, number of patches.
fn orientation_summary<S: serde::Serializer>(
    o: &OrientationReport,
    s: S,
) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut st = s.serialize_struct("Orientation", 5)?;
    st.serialize_field("preserved_fraction", &o.preserved)?;
    st.serialize_field("reversed_fraction", &o.reversed)?;
    st.serialize_field("torn_fraction", &o.torn)?;
    st.serialize_field("mean_signed_conformality", &o.mean_conformality)?;
    st.serialize_field("patches", &o.patches.len())?;
    st.end()
}
