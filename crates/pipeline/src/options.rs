//! What [`crate::match_shapes`] runs: the estimator, the refinement, the
//! pointwise recovery and the sizes.

use crate::option_names::{named_option, OptionValue, ValueName};
use faer::Par;

/// Estimator of the initial `k_init × k_init` map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The paper's adjoint-coupled bidirectional fit (§5) inside fmap-core's
    /// orientation-aware pipeline (WKS, orientation term, flip check
    /// between the orientation-preserving and -reversing candidates):
    /// `coupled_solve::match_shapes_adjoint` with
    /// `coupled_solve::joint::default_fits`. The default.
    Adjoint,
    /// The one-directional least-squares fit in the same pipeline
    /// (`fmap_core::pipeline::match_shapes`).
    Standard,
    /// Coupled functional maps (Eynard et al. 2016) on WKS, no orientation
    /// term (`coupled_solve::estimate_pair`).
    Ergb16,
    /// The paper's §5 energy exactly as published (WKS, no orientation
    /// term, no flip check): `coupled_solve::estimate_pair`.
    PaperAdjoint,
}

impl Method {
    /// Whether the method runs inside fmap-core's orientation-aware pipeline.
    pub fn is_pipeline(self) -> bool {
        matches!(self, Method::Adjoint | Method::Standard)
    }
}

impl OptionValue for Method {
    const OPTION: &'static str = "method";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new(
            "adjoint",
            Method::Adjoint,
            "The paper's adjoint-regularised bidirectional estimate (§5) inside the \
             orientation-aware pipeline (WKS, orientation term, flip check)",
        ),
        ValueName::new(
            "standard",
            Method::Standard,
            "One-directional least squares (OBCS*12) in the same pipeline",
        )
        .aliases(&["pipeline"]),
        ValueName::new(
            "ergb16",
            Method::Ergb16,
            "Coupled functional maps (Eynard et al. 2016) on WKS, no orientation term",
        ),
        ValueName::new(
            "paper-adjoint",
            Method::PaperAdjoint,
            "The paper's §5 energy exactly as published (WKS, no orientation term, \
             no flip check), as in the paper's benchmark protocol",
        ),
    ];
}
named_option!(Method);

/// Refinement of the initial map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refine {
    /// ZoomOut from `k_init` to `k_final` (the default).
    Zoomout,
    /// Spectral ICP at `k_init`.
    Icp,
    /// None.
    None,
}

impl OptionValue for Refine {
    const OPTION: &'static str = "refine";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new("zoomout", Refine::Zoomout, "ZoomOut from k-init to k-final"),
        ValueName::new("icp", Refine::Icp, "Spectral ICP at k-init"),
        ValueName::new("none", Refine::None, "No refinement"),
    ];
}
named_option!(Refine);

/// How the final pointwise map is read off the functional map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointRecovery {
    /// Nearest neighbours in the spectral embedding \[OBCS*12\] (ZoomOut and
    /// ICP produce their own map; the default).
    Nn,
    /// The paper's adjoint-driven change of basis (§7,
    /// `pointwise::recover_from_fmap`); only without ZoomOut, whose own map
    /// is kept otherwise.
    BasisChange,
}

impl OptionValue for PointRecovery {
    const OPTION: &'static str = "recovery";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new(
            "nn",
            PointRecovery::Nn,
            "Nearest neighbours in the spectral embedding (OBCS*12)",
        ),
        ValueName::new(
            "basis-change",
            PointRecovery::BasisChange,
            "The paper's Section 7 basis change (adjoint estimate + PSD fit)",
        ),
    ];
}
named_option!(PointRecovery);

/// The landmark restart of a ZoomOut match with landmarks: ZoomOut again
/// from the `k₀ × k₀` pull-back of its map, at every vertex (no sampling),
/// up to `k₁ × k₁`, the landmarks held at every step and every step's
/// correspondences recovered by the adjoint embedding
/// (`fmap_core::convert::Recovery::Adjoint`: rows of `Φ_SRC C` against rows
/// of `Φ_TGT`), with `(k₀, k₁) =` [`LANDMARK_RESTART_SIZES`] (capped at
/// `k_final`).
///
/// Chosen on TOSCA_nonIso_r gorilla_01 → its 6 listed targets with 5
/// landmarks (docs/BENCHMARKS.md "Landmarks on non-isometric pairs",
/// reports `docs/reports/landmarks/restart_grid-train.json` and
/// `tosca_noniso.json`): mean geodesic error 0.114 → 0.076; held out
/// (gorilla_02, gorilla_03, 12 pairs) 0.140 → 0.122. On near-isometric
/// pairs it costs accuracy (the 22 FAUST_r training pairs with 5
/// landmarks: 0.0197 → 0.0274, `faust_r-train.json`), so
/// [`LandmarkRestart::Auto`] runs it only when the map's conformality gap
/// (the paper's adjoint-vs-inverse test, Prop. 3.2: `‖C_{Y,X} −
/// Δ_X⁺C_{X,Y}ᵀΔ_Y‖/‖C_{Y,X}‖`, 0 for a conformal map) exceeds
/// [`LANDMARK_RESTART_MIN_CONFORMALITY_GAP`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LandmarkRestart {
    /// Restart when the conformality gap says the pair is not isometric.
    #[default]
    Auto,
    /// Always restart (with landmarks).
    Always,
    /// Never restart.
    Never,
}

impl OptionValue for LandmarkRestart {
    const OPTION: &'static str = "landmark_restart";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new(
            "auto",
            LandmarkRestart::Auto,
            "When the conformality gap exceeds its threshold",
        ),
        ValueName::new("always", LandmarkRestart::Always, "Always (with landmarks)"),
        ValueName::new("never", LandmarkRestart::Never, "Never"),
    ];
}
named_option!(LandmarkRestart);

/// `(k₀, k₁)` of [`LandmarkRestart`], chosen on the TOSCA_nonIso_r
/// training pairs (`restart_grid-train.json`, mean error): (40, 50)
/// 0.0758; its neighbours (30, 40) 0.0793, (40, 60) 0.0792, (50, 60)
/// 0.0780; (20, 60) 0.0966 and with the spectral embedding 0.1255; no
/// restart 0.1136.
pub const LANDMARK_RESTART_SIZES: (usize, usize) = (40, 50);

/// Conformality gap above which [`LandmarkRestart::Auto`] restarts, chosen
/// between the training ranges: 0.28–0.75 on the 22 FAUST_r training
/// pairs, 5.1–12.0 on gorilla_01 → human (held out: 0.25–0.76 on the 47
/// other listed FAUST_r pairs, none restarted, `faust_r-heldout.json`;
/// 2.8–9.6 on gorilla_02 and gorilla_03, all restarted).
pub const LANDMARK_RESTART_MIN_CONFORMALITY_GAP: f64 = 1.7;

/// Options of [`crate::match_shapes`]. `Default` is `adjmap match`'s
/// default: adjoint fit at `k_init = 20`, ZoomOut to `k_final = 100` on
/// 1000 farthest-point samples per shape, nearest-neighbour recovery,
/// sequential.
///
/// The defaults and where they were chosen: `k_init = 20` and the fits of
/// `coupled_solve::joint::default_fits` on the training split of FAUST_r
/// (tr_reg_000–019, docs/BENCHMARKS.md "Matcher selection"); `k_final =
/// 100` and ZoomOut's samples as in the ZoomOut paper, not tuned here.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct MatchOptions {
    /// Estimator of the initial map.
    pub method: Method,
    /// Refinement.
    pub refine: Refine,
    /// Pointwise recovery.
    pub recovery: PointRecovery,
    /// Size of the initial map (`k_init × k_init`).
    pub k_init: usize,
    /// Size after ZoomOut (ignored unless `refine == Zoomout`).
    pub k_final: usize,
    /// Euclidean farthest-point samples per shape for ZoomOut (`None`: all
    /// vertices). Default `Some(1000)`.
    pub zoomout_samples: Option<usize>,
    /// Landmark pairs `(src vertex, tgt vertex)`, 0-based: wave-kernel-map
    /// descriptors at each pair, held by ZoomOut at every step, and held
    /// by both output maps (`T(src) = tgt`, `T'(tgt) = src`).
    pub landmarks: Vec<(u32, u32)>,
    /// With landmarks and ZoomOut: whether to restart ZoomOut on a
    /// non-isometric pair (see [`LandmarkRestart`]). Default
    /// [`LandmarkRestart::Auto`]; ignored without landmarks.
    pub landmark_restart: LandmarkRestart,
    /// Parallelism of the heavy stages (results are identical for every
    /// value).
    pub par: Par,
    /// Told each stage of [`crate::match_shapes`] as it starts (the
    /// `fmap_core::progress::stage` names, ending with `diagnostics`), for
    /// progress displays. Default none; never changes a result.
    pub stages: fmap_core::progress::StageHook,
}

impl Default for MatchOptions {
    fn default() -> Self {
        Self {
            method: Method::Adjoint,
            refine: Refine::Zoomout,
            recovery: PointRecovery::Nn,
            k_init: 20,
            k_final: 100,
            zoomout_samples: Some(1000),
            landmarks: Vec::new(),
            landmark_restart: LandmarkRestart::Auto,
            par: Par::Seq,
            stages: fmap_core::progress::StageHook::none(),
        }
    }
}

impl MatchOptions {
    /// Eigenpairs needed per shape: ZoomOut needs `k_final`; the flip check
    /// of the pipeline methods `2·k_init`; the raw estimators only `k_init`.
    pub fn basis_size(&self) -> usize {
        if self.refine == Refine::Zoomout {
            self.k_final
        } else if self.method.is_pipeline() {
            2 * self.k_init
        } else {
            self.k_init
        }
        .max(self.k_init)
    }

    /// `k_final` as used: `k_final` with ZoomOut, else `k_init`.
    pub fn k_final_used(&self) -> usize {
        if self.refine == Refine::Zoomout {
            self.k_final
        } else {
            self.k_init
        }
    }
}
