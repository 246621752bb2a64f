//! Point clouds: the typed view of a file with points and no faces.
//!
//! A PLY with only a `vertex` element, an OBJ with `v` lines and no `f`, an
//! OFF with zero faces and every `.xyz` file read as [`Shape::Cloud`] by
//! [`read_shape`]; everything else as [`Shape::Mesh`]. Point `i` is vertex
//! `i` of the file (file order), so maps of a point cloud are indexed like
//! those of a mesh.

use std::path::Path;

use crate::error::Result;
use crate::TriMesh;

/// Points with optional per-point normals and colours, in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions (`n` entries).
    pub positions: Vec<[f64; 3]>,
    /// Optional per-point normals (`n` entries; not necessarily unit).
    pub normals: Option<Vec<[f64; 3]>>,
    /// Optional per-point RGB colours (`n` entries).
    pub colors: Option<Vec<[u8; 3]>>,
}

impl PointCloud {
    /// Number of points.
    pub fn n_points(&self) -> usize {
        self.positions.len()
    }

    /// The points as a [`TriMesh`] without faces (for the writers and for
    /// code that takes meshes).
    pub fn into_mesh(self) -> TriMesh {
        let mut m = TriMesh::new(self.positions, Vec::new());
        m.normals = self.normals;
        m.colors = self.colors;
        m
    }
}

/// What a shape file holds.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A triangle mesh (at least one face).
    Mesh(TriMesh),
    /// Points without faces.
    Cloud(PointCloud),
}

impl Shape {
    /// A mesh without faces becomes a [`Shape::Cloud`] (its texture
    /// coordinates are dropped: they mean nothing without a surface).
    pub fn from_mesh(mesh: TriMesh) -> Shape {
        if mesh.faces.is_empty() {
            Shape::Cloud(PointCloud {
                positions: mesh.positions,
                normals: mesh.normals,
                colors: mesh.colors,
            })
        } else {
            Shape::Mesh(mesh)
        }
    }

    /// Number of vertices or points.
    pub fn n_points(&self) -> usize {
        match self {
            Shape::Mesh(m) => m.n_vertices(),
            Shape::Cloud(c) => c.n_points(),
        }
    }
}

/// Reads a mesh or a point cloud, the format from the extension (every
/// format of [`crate::read_mesh`], and `.xyz`); see [`Shape::from_mesh`].
///
/// # Errors
/// As [`crate::read_mesh`].
///
/// ```
/// let dir = std::env::temp_dir().join(format!("mesh_io_shape_{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let p = dir.join("scan.xyz");
/// std::fs::write(&p, "0 0 0\n1 0 0\n0 1 0\n").unwrap();
/// match mesh_io::read_shape(&p).unwrap() {
///     mesh_io::Shape::Cloud(c) => assert_eq!(c.n_points(), 3),
///     mesh_io::Shape::Mesh(_) => unreachable!(),
/// }
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn read_shape(path: impl AsRef<Path>) -> Result<Shape> {
    Ok(Shape::from_mesh(crate::read_mesh(path)?))
}
