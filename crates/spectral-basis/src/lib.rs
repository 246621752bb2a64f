//! `spectral-basis`: the Laplace–Beltrami eigenbasis `W φ = λ A φ`.
//! (Being filled in by issue #3.)
#![warn(missing_docs)]

pub mod basis;
pub mod dense;
pub mod descriptors;

pub use basis::LbBasis;
