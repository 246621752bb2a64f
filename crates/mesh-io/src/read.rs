//! Readers dispatched by file extension, with the strictness option.

use std::path::Path;

use crate::error::{MeshIoError, Result};
use crate::{MeshFormat, TriMesh};

/// Options for [`read_mesh_with`].
///
/// # NaN / infinity policy
/// By default readers **keep** non-finite coordinates exactly as written so
/// that [`crate::validate()`] can report them and vertex numbering is never
/// disturbed. With `reject_non_finite = true` ([`ReadOptions::strict`], used by
/// [`read_mesh_strict`]) the first NaN/±inf position or normal is an error
/// ([`MeshIoError::NonFinite`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct ReadOptions {
    /// Error on NaN/±inf positions or normals. Default `false`.
    pub reject_non_finite: bool,
}

impl ReadOptions {
    /// Options that reject non-finite coordinates.
    pub fn strict() -> Self {
        ReadOptions {
            reject_non_finite: true,
        }
    }
}

/// Reads a mesh, picking the format from the extension (case-insensitive).
/// Keeps NaN/inf coordinates (see [`ReadOptions`]).
///
/// # Errors
/// [`MeshIoError::UnknownFormat`], [`MeshIoError::Io`], and any parse error of
/// the format's reader. Never panics.
pub fn read_mesh(path: impl AsRef<Path>) -> Result<TriMesh> {
    let path = path.as_ref();
    read_mesh_with(path, MeshFormat::from_path(path)?, ReadOptions::default())
}

/// Like [`read_mesh`] but rejects NaN/inf coordinates
/// ([`MeshIoError::NonFinite`]).
///
/// # Errors
/// As [`read_mesh`], plus [`MeshIoError::NonFinite`].
pub fn read_mesh_strict(path: impl AsRef<Path>) -> Result<TriMesh> {
    let path = path.as_ref();
    read_mesh_with(path, MeshFormat::from_path(path)?, ReadOptions::strict())
}

/// Reads a mesh in an explicit format (extension ignored).
///
/// # Errors
/// As [`read_mesh`].
pub fn read_mesh_as(path: impl AsRef<Path>, format: MeshFormat) -> Result<TriMesh> {
    read_mesh_with(path, format, ReadOptions::default())
}

/// Reads a mesh in an explicit format with options.
///
/// # Errors
/// As [`read_mesh`], plus [`MeshIoError::NonFinite`] when
/// `options.reject_non_finite`.
pub fn read_mesh_with(
    path: impl AsRef<Path>,
    format: MeshFormat,
    options: ReadOptions,
) -> Result<TriMesh> {
    let path = path.as_ref();
    // Devices, FIFOs and oversized files are refused before any read.
    crate::check_input_file(path)?;
    let read = || crate::read_input(path);
    let mesh = match format {
        // Streaming readers (same results and errors as parse_off/parse_ply).
        MeshFormat::Off => crate::off::read_off_path(path)?,
        MeshFormat::Ply => crate::ply::read_ply_path(path)?,
        MeshFormat::Obj => crate::obj::parse_obj(&read()?, path)?,
        MeshFormat::Gltf | MeshFormat::Glb => {
            let base = path.parent().unwrap_or(Path::new("."));
            crate::gltf_io::parse_gltf(&read()?, path, Some(base))?
        }
        MeshFormat::Xyz => crate::xyz::parse_xyz(&read()?, path)?,
    };
    if options.reject_non_finite {
        check_finite(&mesh, path)?;
    }
    Ok(mesh)
}

/// Returns the first NaN/inf position or normal as [`MeshIoError::NonFinite`].
///
/// # Errors
/// [`MeshIoError::NonFinite`] naming `name`.
pub fn check_finite(mesh: &TriMesh, name: impl AsRef<Path>) -> Result<()> {
    let all = mesh.positions.iter().chain(mesh.normals.iter().flatten());
    for (i, p) in all.enumerate() {
        if let Some(&v) = p.iter().find(|v| !v.is_finite()) {
            return Err(MeshIoError::NonFinite {
                file: name.as_ref().to_path_buf(),
                vertex: i % mesh.n_vertices().max(1),
                value: v,
            });
        }
    }
    Ok(())
}
