//! Reduced operators used as commutativity constraints: multiplication by a
//! descriptor (\[NO17\]) and the orientation-aware operator of Ren et al. 2018.
//!
//! All are `k × k` matrices acting on spectral coefficients of one shape.

use crate::error::FmapError;
use faer::{Mat, MatRef};
use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;
use spectral_basis::LbBasis;

/// Multiplication operator by a per-vertex function `f` in the first `k`
/// basis functions: `D_f = Φ_kᵀ A diag(f) Φ_k` (`k × k`, symmetric), the
/// reduced version of `g ↦ f·g`. The workspace's one implementation (the
/// descriptor-commutativity terms of the fits; `adjoint` re-exports it for
/// `M_κ`, Prop. 3.2).
///
/// # Errors
/// [`FmapError::SizeMismatch`] when `f.len() != n` or `k > basis.k()`,
/// [`FmapError::NonFinite`] for NaN / infinite values of `f`.
///
/// # Performance
/// `O(n·k²)`.
pub fn multiplication_operator(
    basis: &LbBasis,
    f: &[f64],
    k: usize,
) -> Result<Mat<f64>, FmapError> {
    if f.len() != basis.n_vertices() {
        return Err(FmapError::SizeMismatch {
            what: "function length (n vertices)",
            expected: basis.n_vertices(),
            got: f.len(),
        });
    }
    if k > basis.k() {
        return Err(FmapError::SizeMismatch {
            what: "k (basis size)",
            expected: basis.k(),
            got: k,
        });
    }
    if !f.iter().all(|x| x.is_finite()) {
        return Err(FmapError::NonFinite {
            what: "multiplication operator function",
        });
    }
    let phi = basis.truncated(k);
    let weighted = Mat::<f64>::from_fn(phi.nrows(), k, |i, j| basis.mass[i] * f[i] * phi[(i, j)]);
    Ok(phi.transpose() * weighted)
}

/// Per-face unit normals and areas; errors on zero-area faces.
fn face_frames(mesh: &TriMesh) -> Result<Vec<([f64; 3], f64)>, FmapError> {
    mesh.faces
        .iter()
        .map(|f| {
            let p = f.map(|v| mesh.positions[v as usize]);
            let nn = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let l = norm(nn);
            if l.is_nan() || l <= 0.0 {
                return Err(FmapError::DegenerateMesh {
                    reason: "zero-area face",
                });
            }
            Ok((nn.map(|x| x / l), 0.5 * l))
        })
        .collect()
}

/// Per-face gradient of a per-vertex function (piecewise linear):
/// `∇f = Σ_i f_i (n × e_i) / (2 A_f)`, `e_i` the edge opposite vertex `i`
/// (counter-clockwise). Returns `n_faces` vectors.
///
/// (Private to this crate: `dec-operators` has no gradient yet.)
///
/// # Errors
/// [`FmapError::DegenerateMesh`] on a zero-area face.
pub fn face_gradients(mesh: &TriMesh, f: &[f64]) -> Result<Vec<[f64; 3]>, FmapError> {
    assert_eq!(f.len(), mesh.n_vertices());
    let frames = face_frames(mesh)?;
    Ok(mesh
        .faces
        .iter()
        .zip(&frames)
        .map(|(fc, (n, a))| {
            let p = fc.map(|v| mesh.positions[v as usize]);
            let mut g = [0.0; 3];
            for i in 0..3 {
                let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
                let r = cross(*n, e);
                let fi = f[fc[i] as usize];
                for c in 0..3 {
                    g[c] += fi * r[c] / (2.0 * a);
                }
            }
            g
        })
        .collect())
}

/// Orientation operator of Ren et al. 2018 (as in pyFM), reduced:
/// `O_f = Φ_kᵀ A · A⁻¹ W_f · Φ_k = Φ_kᵀ W_f Φ_k` (`k × k`), where
/// `(A⁻¹ W_f g)(v)` is the vertex average (weights `A_face/3`) of
/// `⟨n × ∇f, ∇g⟩ = ⟨∇f × ∇g, n⟩` over the faces at `v`.
///
/// An orientation-preserving map commutes with it (`C O_f^X ≈ O_g^Y C`); an
/// orientation-reversing one anti-commutes — pass [`OrientationSign::Reversing`]
/// on the target shape to get `−O`. With [`GradientScaling::Unit`], `∇f`
/// is normalised to unit length per face (faces with `∇f = 0` contribute
/// nothing).
///
/// Face orientation must be consistent (outward normals) on both shapes.
///
/// # Errors
/// [`FmapError::DegenerateMesh`] on a zero-area face.
///
/// # Performance
/// `O(n_faces·k + n·k²)`.
pub fn orientation_operator(
    mesh: &TriMesh,
    basis: &LbBasis,
    k: usize,
    f: &[f64],
    scaling: GradientScaling,
    sign: OrientationSign,
) -> Result<Mat<f64>, FmapError> {
    let phi = basis.truncated(k);
    let frames = face_frames(mesh)?;
    let grads = face_gradients(mesh, f)?;
    let wphi = orientation_apply(mesh, &frames, &grads, phi, scaling == GradientScaling::Unit);
    let mut op = phi.transpose() * wphi;
    if sign == OrientationSign::Reversing {
        op = -op;
    }
    Ok(op)
}

/// How `∇f` enters [`orientation_operator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GradientScaling {
    /// As computed (pyFM's default; the pipeline's).
    #[default]
    AsIs,
    /// Normalised to unit length per face.
    Unit,
}

/// Which operator [`orientation_operator`] returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OrientationSign {
    /// `O_f`, commuting with orientation-preserving maps.
    #[default]
    Preserving,
    /// `−O_f`, commuting with orientation-reversing maps.
    Reversing,
}

fn orientation_apply(
    mesh: &TriMesh,
    frames: &[([f64; 3], f64)],
    grads: &[[f64; 3]],
    phi: MatRef<'_, f64>,
    normalize: bool,
) -> Mat<f64> {
    let k = phi.ncols();
    let mut out = Mat::<f64>::zeros(phi.nrows(), k);
    let mut v = vec![0.0; k];
    for ((fc, (n, _a)), g) in mesh.faces.iter().zip(frames).zip(grads) {
        let mut gf = *g;
        if normalize {
            let l = norm(gf);
            if l > 0.0 {
                gf = gf.map(|x| x / l);
            }
        }
        let r = cross(*n, gf);
        let p = fc.map(|x| mesh.positions[x as usize]);
        v.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..3 {
            // Jc_i = (n × e_i)/2 with e_i opposite vertex i.
            let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
            let jc = cross(*n, e).map(|x| 0.5 * x);
            let s = dot(jc, r) / 3.0;
            let row = fc[i] as usize;
            for (j, vj) in v.iter_mut().enumerate() {
                *vj += s * phi[(row, j)];
            }
        }
        for &vert in fc {
            for (j, vj) in v.iter().enumerate() {
                out[(vert as usize, j)] += vj;
            }
        }
    }
    out
}
