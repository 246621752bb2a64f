//! `dec-operators`: discrete differential operators on triangle meshes.
//! (Being filled in by issue #3.)
#![warn(missing_docs)]

pub mod cotan_laplacian;
pub mod lumped_mass;

pub use cotan_laplacian::cotan_laplacian;
pub use lumped_mass::{face_areas, lumped_mass};
