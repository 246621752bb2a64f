//! Stage notifications of the long computations, for progress displays.
//!
//! A [`StageHook`] is told the name of each stage of
//! [`crate::pipeline::match_shapes`] (and of the pipelines built on it) as
//! it **starts**; the names are the constants of [`stage`]. It only
//! observes: the results are the same with and without a hook, and two
//! options that differ only in their hooks compare equal.
//!
//! ```
//! use fmap_core::progress::{stage, StageHook};
//! use std::sync::{Arc, Mutex};
//! let seen = Arc::new(Mutex::new(Vec::new()));
//! let log = Arc::clone(&seen);
//! let hook = StageHook::new(move |s| log.lock().unwrap().push(s));
//! hook.start(stage::DESCRIPTORS);
//! hook.start(stage::ZOOMOUT);
//! assert_eq!(*seen.lock().unwrap(), [stage::DESCRIPTORS, stage::ZOOMOUT]);
//! assert_eq!(hook, StageHook::none()); // hooks never change what options mean
//! ```

use std::fmt;
use std::sync::Arc;

/// Stage names passed to a [`StageHook`], in the order the default
/// pipeline runs them.
pub mod stage {
    /// Descriptors, their projections and the orientation operators.
    pub const DESCRIPTORS: &str = "descriptors";
    /// Farthest-point samples for ZoomOut.
    pub const SAMPLING: &str = "sampling";
    /// The initial fits of every candidate.
    pub const FIT: &str = "fit";
    /// Each candidate refined to the check size.
    pub const CHECK: &str = "check";
    /// ZoomOut of the winner to `k_final`, ending with the full-resolution
    /// nearest-neighbour search.
    pub const ZOOMOUT: &str = "zoomout";
    /// With landmarks: the restart decision (one reverse search) and, on a
    /// non-isometric pair, ZoomOut again at every vertex
    /// (`adjmap_pipeline::LandmarkRestart`).
    pub const LANDMARK_RESTART: &str = "landmark_restart";
    /// ICP or no refinement of a single estimate, and its pointwise map
    /// (the non-ZoomOut settings of `adjmap_pipeline::match_shapes`).
    pub const REFINE: &str = "refine";
    /// The reverse map read off the adjoint and the map diagnostics
    /// (`adjmap_pipeline::match_shapes`).
    pub const DIAGNOSTICS: &str = "diagnostics";
}

/// A callback told each stage's name (a [`stage`] constant) when it starts.
/// `Default` is no callback.
#[derive(Clone, Default)]
pub struct StageHook(Option<Arc<dyn Fn(&'static str) + Send + Sync>>);

impl StageHook {
    /// A hook calling `f` at every stage start (from the calling thread of
    /// the pipeline, never from a worker).
    pub fn new(f: impl Fn(&'static str) + Send + Sync + 'static) -> Self {
        Self(Some(Arc::new(f)))
    }

    /// No callback.
    pub fn none() -> Self {
        Self(None)
    }

    /// Tells the callback, if any, that `stage` starts. Cost: one call.
    pub fn start(&self, stage: &'static str) {
        if let Some(f) = &self.0 {
            f(stage);
        }
    }
}

impl fmt::Debug for StageHook {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() {
            "StageHook(set)"
        } else {
            "StageHook(none)"
        })
    }
}

/// Always equal: a hook observes and never changes a result.
impl PartialEq for StageHook {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
