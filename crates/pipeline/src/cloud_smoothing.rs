//! Denoising of a point cloud before its Laplacian (`adjmap match
//! --cloud-smoothing`, the Python package's `Mesh.smooth_cloud`).
//!
//! ```
//! use adjmap_pipeline::CloudSmoothing;
//! let pts: Vec<[f64; 3]> = (0..200)
//!     .map(|i| {
//!         let (x, y) = ((i % 20) as f64 / 19.0, (i / 20) as f64 / 9.0);
//!         [x, y, if i % 2 == 0 { 0.01 } else { -0.01 }] // a noisy plane
//!     })
//!     .collect();
//! let s = CloudSmoothing::Mls.apply(&pts).unwrap();
//! assert_eq!(s.len(), pts.len()); // point i stays point i
//! assert!(s.iter().all(|p| p[2].abs() < 0.005));
//! assert_eq!(CloudSmoothing::None.apply(&pts).unwrap(), pts);
//! ```

use crate::option_names::{named_option, OptionValue, ValueName};

/// Neighbours of the moving-least-squares projection: as many as the
/// point-cloud Laplacian's local triangulations use (a round number, not
/// tuned on results).
pub const CLOUD_SMOOTHING_NEIGHBORS: usize = 30;

/// How a point cloud's points are denoised before its Laplacian.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CloudSmoothing {
    /// One moving-least-squares projection of every point onto the
    /// least-squares quadric of its [`CLOUD_SMOOTHING_NEIGHBORS`] nearest
    /// neighbours (`dec_operators::mls_project`).
    Mls,
    /// The points as given (the default).
    #[default]
    None,
}

impl OptionValue for CloudSmoothing {
    const OPTION: &'static str = "cloud_smoothing";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new(
            "mls",
            CloudSmoothing::Mls,
            "One moving-least-squares projection onto local quadrics",
        ),
        ValueName::new("none", CloudSmoothing::None, "The points as given"),
    ];
}
named_option!(CloudSmoothing);

impl CloudSmoothing {
    /// The denoised points, in the order given (the map of a smoothed
    /// cloud indexes the original points).
    ///
    /// # Errors
    /// `dec_operators::mls_project`'s: non-finite coordinates, fewer than 4
    /// points, a failed neighbour search.
    ///
    /// # Cost
    /// `Mls`: `O(n (k log n + k))` with `k =` [`CLOUD_SMOOTHING_NEIGHBORS`];
    /// `None`: a copy.
    pub fn apply(self, points: &[[f64; 3]]) -> Result<Vec<[f64; 3]>, dec_operators::DecError> {
        match self {
            CloudSmoothing::Mls => dec_operators::mls_project(points, CLOUD_SMOOTHING_NEIGHBORS),
            CloudSmoothing::None => Ok(points.to_vec()),
        }
    }
}
