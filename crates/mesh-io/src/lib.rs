//! `mesh-io`: triangle meshes and correspondence files in, validated meshes out.
//!
//! This crate owns all file IO of the workspace: it reads and writes
//! [`TriMesh`] in the formats below, reads and writes vertex correspondences
//! (`.vts`, plain maps, our `adjmap-map` files), reports what is wrong with a
//! mesh ([`validate()`]) and offers opt-in cleaning that tells you how vertices
//! were renumbered ([`clean`]).
//!
//! **Not for:** mesh processing beyond cleaning (no remeshing, no repair of
//! holes or orientation), rendering or colormaps (`viz`), operators
//! (`dec-operators`). Materials, textures, UVs, animation and scene graphs
//! beyond node transforms are ignored.
//!
//! # Conventions
//! - Indices in a [`TriMesh`] are **0-based**; file readers convert (OBJ
//!   and `.vts` are 1-based on disk).
//! - Vertex order is the file's order, always: readers never renumber,
//!   merge or drop vertices (ground truth is indexed by file order).
//!   Polygons are fan-triangulated `(v₀, v_j, v_{j+1})`, which keeps their
//!   orientation. Cleaning is separate and returns a [`clean::Reindex`].
//! - Orientation: faces are kept as written; [`validate()`] reports whether
//!   they are consistently oriented.
//! - NaN/inf coordinates are kept by default (so [`validate()`] can report
//!   them); [`read_mesh_strict`] rejects them. See [`ReadOptions`].
//! - Map direction: a map `T: Y → X` is stored as `target[y] = x`
//!   (`fmap_core::PointMap`); [`gt_dense_from_vts`] returns `B → A`.
//! - Every reader error names the file and a line or byte offset
//!   ([`MeshIoError`]); no input makes a reader panic, and headers that claim
//!   more elements than the file can hold fail before allocating.
//! - Every writer is atomic (temp file in the same directory, fsync, rename).
//! - Point clouds: a file without faces (vertex-only PLY, OBJ without `f`,
//!   OFF with 0 faces, every `.xyz`) reads as a faceless [`TriMesh`];
//!   [`read_shape`] gives the typed view ([`Shape::Cloud`] /
//!   [`PointCloud`]), points in file order.
//!
//! # Formats
//! | format | read | write | notes |
//! |---|---|---|---|
//! | OFF (`.off`) | `OFF`/`COFF`/`NOFF`/`CNOFF`/`STOFF`, headerless; polygons; comments, CRLF | ASCII, shortest round-trip floats (bit-exact) | [`off`] |
//! | OBJ (`.obj`) | `v`, `f` (`a`, `a/b`, `a//c`, `a/b/c`, negative), polygons, `v` colors | `v`/`vn`/`f`, bit-exact | [`obj`] (own parser; `tobj` renumbers vertices) |
//! | PLY (`.ply`) | ASCII, binary LE/BE, any property order and types, lists, colors, normals | binary LE (default), BE or ASCII; `double` positions (bit-exact) | [`ply`] (own parser) |
//! | glTF (`.gltf`, `.glb`) | all triangle primitives, node transforms, indexed or not, data URIs and relative files | one primitive, `COLOR_0` u8, buffer embedded | [`gltf_io`]; `f32` positions |
//! | XYZ (`.xyz`) | `x y z [nx ny nz]` per line, blanks or commas, `#` comments | the same, bit-exact; refuses faces | [`xyz`] (points only) |
//! | `.vts` | 1-based index per line | 1-based | [`correspondence`] |
//! | plain map | 0-based index per line | 0-based | [`correspondence`] |
//! | `adjmap-map` | header `# adjmap-map v1 from=… to=… base=…` | `base=0` | [`correspondence`] |
//!
//! # Example
//! ```
//! use mesh_io::{read_mesh, validate, write_mesh, TriMesh};
//!
//! // A tetrahedron with outward-facing triangles.
//! let mesh = TriMesh::new(
//!     vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
//!     vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
//! );
//! let dir = std::env::temp_dir().join(format!("mesh-io-doctest-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! for ext in ["off", "obj", "ply", "glb"] {
//!     let path = dir.join(format!("tet.{ext}"));
//!     write_mesh(&path, &mesh).unwrap();
//!     let back = read_mesh(&path).unwrap();
//!     assert_eq!(back.faces, mesh.faces);
//!     assert_eq!(back.positions, mesh.positions); // exact: these values are f32-representable
//! }
//! let report = validate(&mesh);
//! assert!(report.is_closed() && report.consistently_oriented);
//! assert_eq!(report.genus, Some(0));
//! assert_eq!(report.euler_characteristic, 2);
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

mod atomic;
pub mod clean;
pub mod correspondence;
mod error;
mod format;
pub mod gltf_io;
mod input;
pub mod mesh;
pub mod obj;
pub mod off;
pub mod ply;
mod point_cloud;
mod pow5;
mod read;
mod stream;
mod text;
mod union_find;
mod validate;
mod write;
pub mod xyz;

pub use atomic::{write_atomic, write_bytes_atomic};
pub use clean::{apply_reindex, apply_reindex_pairs, Reindex};
pub use correspondence::{
    gt_dense_from_vts, gt_pairs_from_vts, parse_columns, parse_landmarks, parse_map_file,
    parse_pair_list, parse_vertex_map, parse_vts, read_landmarks, read_map_file, read_pair_list,
    read_vertex_map, read_vts, write_map_file, write_vertex_map, write_vts, MapFile,
};
pub use error::{error_report, Location, MeshIoError, Result};
pub use format::MeshFormat;
pub use gltf_io::{parse_gltf, read_gltf_from, write_gltf_to, GltfContainer};
pub use input::{check_input_file, read_input, read_input_to_string, MAX_INPUT_BYTES};
pub use mesh::TriMesh;
pub use obj::{parse_obj, read_obj_from, write_obj_to, write_obj_with_material};
pub use off::{parse_off, read_off_from, write_off_to};
pub use ply::{parse_ply, read_ply_from, write_ply_to, PlyEncoding};
pub use point_cloud::{read_shape, PointCloud, Shape};
pub use read::{
    check_finite, read_mesh, read_mesh_as, read_mesh_strict, read_mesh_with, ReadOptions,
};
pub use validate::{
    validate, ComponentSize, DegenerateFaces, ValidationReport, NEAR_COLLINEAR_TOL,
};
pub use write::{write_mesh, write_mesh_as, write_ply};
pub use xyz::{parse_xyz, read_xyz_from, write_xyz_to};
