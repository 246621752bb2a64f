//! Refinement of functional maps and the shape-difference operators.
//!
//! - [`icp`]: spectral ICP of \[OBCS*12\] (nearest neighbours ↔ orthogonal
//!   Procrustes).
//! - [`zoomout`]: ZoomOut (Melzi et al. 2019), spectral upsampling
//!   `k0 → k1`.
//! - [`shape_difference`]: area and conformal shape differences \[ROA*13\].

pub mod icp;
pub mod shape_difference;
pub mod zoomout;

pub use icp::{icp_refine, icp_refine_from, IcpOptions, IcpResult};
pub use shape_difference::{ShapeDifference, ShapeDifferenceKind};
pub use zoomout::{zoomout_refine, ZoomOutOptions, ZoomOutResult};
