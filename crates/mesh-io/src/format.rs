//! File-format selection.

use std::path::Path;

use crate::error::{MeshIoError, Result};

/// Mesh file formats known to this crate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum MeshFormat {
    /// Object File Format (`.off`), ASCII.
    Off,
    /// Wavefront OBJ (`.obj`), geometry only.
    Obj,
    /// Stanford PLY (`.ply`), ASCII or binary.
    Ply,
    /// glTF 2.0, JSON (`.gltf`).
    Gltf,
    /// glTF 2.0, binary container (`.glb`).
    Glb,
    /// XYZ points (`.xyz`), ASCII, no faces ([`crate::xyz`]).
    Xyz,
}

impl MeshFormat {
    /// All formats, in a stable order.
    pub const ALL: [MeshFormat; 6] = [
        MeshFormat::Off,
        MeshFormat::Obj,
        MeshFormat::Ply,
        MeshFormat::Gltf,
        MeshFormat::Glb,
        MeshFormat::Xyz,
    ];

    /// Format from a file extension (case-insensitive, without the dot).
    pub fn from_extension(ext: &str) -> Option<MeshFormat> {
        Some(match ext.to_ascii_lowercase().as_str() {
            "off" => MeshFormat::Off,
            "obj" => MeshFormat::Obj,
            "ply" => MeshFormat::Ply,
            "gltf" => MeshFormat::Gltf,
            "glb" => MeshFormat::Glb,
            "xyz" => MeshFormat::Xyz,
            _ => return None,
        })
    }

    /// Format from a path's extension.
    ///
    /// # Errors
    /// [`MeshIoError::UnknownFormat`] if the extension is missing or unknown.
    pub fn from_path(path: impl AsRef<Path>) -> Result<MeshFormat> {
        let p = path.as_ref();
        p.extension()
            .and_then(|e| e.to_str())
            .and_then(MeshFormat::from_extension)
            .ok_or_else(|| MeshIoError::UnknownFormat {
                file: p.to_path_buf(),
            })
    }

    /// Canonical lower-case extension.
    pub fn extension(self) -> &'static str {
        match self {
            MeshFormat::Off => "off",
            MeshFormat::Obj => "obj",
            MeshFormat::Ply => "ply",
            MeshFormat::Gltf => "gltf",
            MeshFormat::Glb => "glb",
            MeshFormat::Xyz => "xyz",
        }
    }
}
