//! `viz`: headless pictures for shape analysis — a z-buffer mesh renderer
//! with colormaps, contact sheets, and SVG/PNG line plots.
//!
//! Scope: the images researchers look at (highlight functions on shapes,
//! coverage, per-vertex errors, accuracy curves, spectra), produced without a
//! GPU or a window. Not for: interactive viewing (write a coloured PLY with
//! `mesh-io` and open it in MeshLab/Blender).
//!
//! Conventions: orthographic cameras looking at the bounding-box centre;
//! `y` up by default ([`render::UpAxis`]); every file is written atomically.
//!
//! ```
//! use viz::render::{render_mesh, RenderOptions};
//! let sphere = mesh_gen::icosphere(3);
//! let height: Vec<f64> = sphere.positions.iter().map(|p| p[1]).collect();
//! let img = render_mesh(&sphere, Some(&height), &RenderOptions::default()).unwrap();
//! assert_eq!((img.width, img.height), (512, 512));
//! // the centre pixel is covered by the sphere, the corner is background
//! assert_ne!(img.get(256, 256), [255, 255, 255]);
//! assert_eq!(img.get(0, 0), [255, 255, 255]);
//! ```
#![warn(missing_docs)]

pub mod colormap;
pub mod highlight;
pub mod image;
pub mod plot;
pub mod render;
pub mod sheet;

pub use colormap::{colorize, Colormap};
pub use image::Image;

use std::path::PathBuf;

/// Errors of the `viz` crate.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// The mesh has no faces or no vertices.
    #[error("cannot render an empty mesh")]
    EmptyMesh,
    /// The scalar field does not have one value per vertex.
    #[error("field has {got} values but the mesh has {expected} vertices")]
    FieldSize {
        /// Number of vertices.
        expected: usize,
        /// Number of field values.
        got: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("mesh has NaN or infinite vertex coordinates")]
    NonFinite,
    /// A face references a vertex that does not exist.
    #[error("a face references a vertex index out of range")]
    BadIndex,
    /// The requested image is empty or larger than [`render::MAX_RENDER_PIXELS`]
    /// (after supersampling).
    #[error("image size {width}×{height} with {supersample}× supersampling is empty or too large (at most {max} pixels per side and {max_pixels} pixels after supersampling)")]
    ImageSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// Supersampling factor.
        supersample: u32,
        /// Largest side after supersampling.
        max: u32,
        /// Largest pixel count after supersampling.
        max_pixels: u64,
    },
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// Writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Writing a mesh file (a coloured PLY) failed.
    #[error("{}: {source}", path.display())]
    Mesh {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: mesh_io::MeshIoError,
    },
}
