//! The triangle-mesh type shared by every crate of the workspace.

/// A triangle mesh with `f64` vertex positions and `u32` triangle indices.
///
/// # Conventions
/// - Indices are **0-based** into `positions`.
/// - Triangles are oriented counter-clockwise when seen from outside
///   (right-hand rule gives the outward normal) whenever the source file was.
/// - `normals`, `colors` and `uvs`, when present, have one entry per vertex.
/// - `uvs` are texture coordinates `(u, v)` with `v` pointing up in the
///   image (OpenGL / OBJ convention; glTF's `TEXCOORD_0` has `v` down and is
///   flipped on read and write).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, `n_vertices` entries.
    pub positions: Vec<[f64; 3]>,
    /// Triangles as triples of 0-based vertex indices, `n_faces` entries.
    pub faces: Vec<[u32; 3]>,
    /// Optional per-vertex normals (`n_vertices` entries).
    pub normals: Option<Vec<[f64; 3]>>,
    /// Optional per-vertex RGB colors (`n_vertices` entries).
    pub colors: Option<Vec<[u8; 3]>>,
    /// Optional per-vertex texture coordinates (`n_vertices` entries).
    pub uvs: Option<Vec<[f64; 2]>>,
}

impl TriMesh {
    /// Builds a mesh from positions and faces, without normals or colors.
    pub fn new(positions: Vec<[f64; 3]>, faces: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            faces,
            normals: None,
            colors: None,
            uvs: None,
        }
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// Total surface area (sum of triangle areas). Cost: O(n_faces).
    pub fn surface_area(&self) -> f64 {
        self.faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| self.positions[i as usize]);
                let u = sub(b, a);
                let v = sub(c, a);
                0.5 * norm(cross(u, v))
            })
            .sum()
    }
}

/// `a - b` for 3-vectors.
#[inline]
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Cross product `a × b`.
#[inline]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Dot product.
#[inline]
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Euclidean norm.
#[inline]
pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
