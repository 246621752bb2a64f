//! `fmap-core`: functional maps end to end. (Being filled in by issue #4.)
#![warn(missing_docs)]

pub mod eval;
pub mod geodesic;
pub mod types;

pub use types::{FunctionalMap, PointMap};
