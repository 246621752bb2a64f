//! Anisotropic remeshing: isotropic remeshing in a space stretched by a
//! factor `ratio` along one direction, then mapped back, so that the
//! triangles are `ratio` times shorter along that direction than across it.

use super::isotropic::{remesh_isotropic, IsotropicParams, Resolution};
use crate::error::MeshGenError;
use crate::vec3::{dot, norm, scale, V3};
use mesh_io::TriMesh;

/// Parameters of [`remesh_anisotropic`].
#[derive(Clone, Debug, PartialEq)]
pub struct AnisotropicParams {
    /// Elongation of the triangles (`> 1`: shorter along `direction`,
    /// longer across it; `1` is isotropic).
    pub ratio: f64,
    /// Stretch direction (normalised internally); `None`: the principal
    /// axis of the vertex positions ([`principal_axis`]), so the result
    /// does not depend on how the input is rotated.
    pub direction: Option<[f64; 3]>,
    /// The isotropic remesher's settings in the stretched space; a vertex
    /// count applies unchanged, an edge length is measured there.
    pub isotropic: IsotropicParams,
}

impl AnisotropicParams {
    /// `ratio` along the principal axis, to `resolution`, default
    /// isotropic settings.
    pub fn new(ratio: f64, resolution: Resolution) -> Self {
        AnisotropicParams {
            ratio,
            direction: None,
            isotropic: IsotropicParams::new(resolution),
        }
    }
}

/// Remeshes `mesh` with triangles elongated by `params.ratio` across
/// `params.direction` (every guarantee of
/// [`remesh_isotropic`](super::remesh_isotropic) holds: vertices on the
/// input surface, same topology, manifold, no degenerate faces,
/// deterministic). Cost: one isotropic remesh.
///
/// # Errors
/// [`MeshGenError::InvalidParameter`] for `ratio` not finite and `≥ 1`, or
/// a zero direction; the isotropic remesher's errors otherwise.
///
/// ```
/// use mesh_gen::remesh::{remesh_anisotropic, AnisotropicParams, Resolution, quality};
/// let g = mesh_gen::grid(30, 30, 1.0, 1.0);
/// let mut p = AnisotropicParams::new(3.0, Resolution::Vertices(900));
/// p.direction = Some([1.0, 0.0, 0.0]);
/// let r = remesh_anisotropic(&g, &p).unwrap();
/// let q = quality::quality(&r);
/// assert!(q.mean_aspect > 2.0); // elongated triangles
/// ```
pub fn remesh_anisotropic(
    mesh: &TriMesh,
    params: &AnisotropicParams,
) -> Result<TriMesh, MeshGenError> {
    let r = params.ratio;
    if !(r.is_finite() && r >= 1.0) {
        return Err(MeshGenError::InvalidParameter(format!(
            "anisotropy ratio {r} must be finite and at least 1"
        )));
    }
    let d = match params.direction {
        Some(d) => {
            let l = norm(d);
            if !(l > 0.0 && l.is_finite()) {
                return Err(MeshGenError::InvalidParameter(
                    "anisotropy direction must be a non-zero finite vector".into(),
                ));
            }
            scale(d, 1.0 / l)
        }
        None => principal_axis(&mesh.positions),
    };
    let stretched = stretch(mesh, d, r);
    let out = remesh_isotropic(&stretched, &params.isotropic)?;
    Ok(stretch(&out, d, 1.0 / r))
}

/// `x ↦ x + (s − 1)(x·d) d` on every vertex (positions only).
fn stretch(mesh: &TriMesh, d: V3, s: f64) -> TriMesh {
    let positions = mesh
        .positions
        .iter()
        .map(|&x| {
            let t = (s - 1.0) * dot(x, d);
            [x[0] + t * d[0], x[1] + t * d[1], x[2] + t * d[2]]
        })
        .collect();
    TriMesh::new(positions, mesh.faces.clone())
}

/// Unit eigenvector of the largest eigenvalue of the covariance of
/// `points` (power iteration from the covariance's largest column, 200
/// steps; sign: largest component positive). A fixed axis `x` for fewer than 2 points.
/// Cost `O(n)`.
pub fn principal_axis(points: &[[f64; 3]]) -> [f64; 3] {
    if points.len() < 2 {
        return [1.0, 0.0, 0.0];
    }
    let n = points.len() as f64;
    let mut mean = [0.0; 3];
    for p in points {
        for a in 0..3 {
            mean[a] += p[a] / n;
        }
    }
    let mut c = [[0.0; 3]; 3];
    for p in points {
        let q = [p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] += q[i] * q[j] / n;
            }
        }
    }
    // the largest column has a component along the top eigenvector
    let mut v = c[(0..3)
        .max_by(|&i, &j| norm(c[i]).total_cmp(&norm(c[j])))
        .unwrap_or(0)];
    for _ in 0..200 {
        let w = [dot(c[0], v), dot(c[1], v), dot(c[2], v)];
        let l = norm(w);
        if l == 0.0 || !l.is_finite() {
            return [1.0, 0.0, 0.0];
        }
        v = scale(w, 1.0 / l);
    }
    let big = (0..3)
        .max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs()))
        .unwrap_or(0);
    if v[big] < 0.0 {
        v = scale(v, -1.0);
    }
    v
}
