//! Writers dispatched by file extension; all writes are atomic.

use std::path::Path;

use crate::atomic::write_atomic;
use crate::error::{MeshIoError, Result};
use crate::gltf_io::{write_gltf_to, GltfContainer};
use crate::ply::{write_ply_to, PlyEncoding};
use crate::{MeshFormat, TriMesh};

/// Checks that a mesh can be written: indices in range, attribute lengths
/// equal to the vertex count.
pub(crate) fn check_mesh(mesh: &TriMesh, file: &Path) -> Result<()> {
    let n = mesh.n_vertices();
    if let Some((fi, f)) = mesh
        .faces
        .iter()
        .enumerate()
        .find(|(_, f)| f.iter().any(|&i| i as usize >= n))
    {
        return Err(MeshIoError::invalid(
            file,
            format!("face {fi} = {f:?} indexes past {n} vertices"),
        ));
    }
    if mesh.normals.as_ref().is_some_and(|v| v.len() != n) {
        return Err(MeshIoError::invalid(file, "normals length != vertex count"));
    }
    if mesh.colors.as_ref().is_some_and(|v| v.len() != n) {
        return Err(MeshIoError::invalid(file, "colors length != vertex count"));
    }
    if mesh.uvs.as_ref().is_some_and(|v| v.len() != n) {
        return Err(MeshIoError::invalid(file, "uvs length != vertex count"));
    }
    if mesh
        .uvs
        .as_ref()
        .is_some_and(|v| v.iter().any(|t| !(t[0].is_finite() && t[1].is_finite())))
    {
        return Err(MeshIoError::invalid(file, "non-finite texture coordinate"));
    }
    Ok(())
}

/// Writes `mesh` to `path` atomically, in the format given by the extension
/// (case-insensitive; PLY is written binary little-endian).
///
/// # Errors
/// [`MeshIoError::UnknownFormat`], [`MeshIoError::InvalidInput`],
/// [`MeshIoError::Io`].
pub fn write_mesh(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<()> {
    let path = path.as_ref();
    write_mesh_as(path, mesh, MeshFormat::from_path(path)?)
}

/// Writes `mesh` to `path` atomically in `format` (extension ignored).
///
/// # Errors
/// [`MeshIoError::InvalidInput`], [`MeshIoError::Io`].
pub fn write_mesh_as(path: impl AsRef<Path>, mesh: &TriMesh, format: MeshFormat) -> Result<()> {
    let path = path.as_ref();
    check_mesh(mesh, path)?;
    write_atomic(path, |w| match format {
        MeshFormat::Off => crate::off::write_off_to(w, mesh, path),
        MeshFormat::Obj => crate::obj::write_obj_to(w, mesh, path),
        MeshFormat::Ply => write_ply_to(w, mesh, PlyEncoding::BinaryLittleEndian, path),
        MeshFormat::Gltf => write_gltf_to(w, mesh, GltfContainer::Json, path),
        MeshFormat::Glb => write_gltf_to(w, mesh, GltfContainer::Binary, path),
        MeshFormat::Xyz => crate::xyz::write_xyz_to(w, mesh, path),
    })
}

/// Writes `mesh` to `path` atomically as PLY with the given encoding.
///
/// # Errors
/// [`MeshIoError::InvalidInput`], [`MeshIoError::Io`].
pub fn write_ply(path: impl AsRef<Path>, mesh: &TriMesh, encoding: PlyEncoding) -> Result<()> {
    let path = path.as_ref();
    check_mesh(mesh, path)?;
    write_atomic(path, |w| write_ply_to(w, mesh, encoding, path))
}
