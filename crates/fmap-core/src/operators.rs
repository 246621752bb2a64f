//! Reduced operators used as commutativity constraints: multiplication by a
//! descriptor (\[NO17\]) and the orientation-aware operator of Ren et al. 2018.
//!
//! All are `k × k` matrices acting on spectral coefficients of one shape.

use crate::error::FmapError;
use dec_operators::{face_areas, face_normals, gradient, triangle_hat_gradients};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{Accum, Mat, MatRef, Par};
use mesh_io::mesh::{cross, dot, norm};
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

/// Per-face unit normals and areas (`dec-operators`' [`face_normals`],
/// [`face_areas`]); errors on degenerate faces (those to which
/// [`triangle_hat_gradients`] gives zero gradients).
fn face_frames(mesh: &TriMesh) -> Result<(Vec<[f64; 3]>, Vec<f64>), FmapError> {
    let areas = face_areas(mesh);
    if areas
        .iter()
        .any(|&a| !(2.0 * a > f64::MIN_POSITIVE && a.is_finite()))
    {
        return Err(FmapError::DegenerateMesh {
            reason: "zero-area face",
        });
    }
    Ok((face_normals(mesh), areas))
}

/// Per-face gradient of a per-vertex function (piecewise linear): the
/// `n_faces` blocks `(G f)[3t..3t + 3]` of `dec-operators`' [`gradient`] `G`,
/// i.e. `∇f|_t = Σ_i f_i (n × e_i) / (2 A_t)`, `e_i` the edge opposite
/// vertex `i` (counter-clockwise).
///
/// # Errors
/// [`FmapError::DegenerateMesh`] on a zero-area face.
///
/// # Panics
/// If `f.len() != mesh.n_vertices()`.
///
/// # Performance
/// O(n_faces): assembles `G` (9 non-zeros per face) and applies it once.
pub fn face_gradients(mesh: &TriMesh, f: &[f64]) -> Result<Vec<[f64; 3]>, FmapError> {
    assert_eq!(f.len(), mesh.n_vertices());
    face_frames(mesh)?;
    let g = gradient(mesh);
    let mut out = Mat::<f64>::zeros(g.nrows(), 1);
    sparse_dense_matmul(
        out.as_mut(),
        Accum::Replace,
        g.as_ref(),
        MatRef::from_column_major_slice(f, f.len(), 1),
        1.0,
        Par::Seq,
    );
    Ok((0..mesh.n_faces())
        .map(|t| [out[(3 * t, 0)], out[(3 * t + 1, 0)], out[(3 * t + 2, 0)]])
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
    let grads = face_gradients(mesh, f)?;
    let (normals, areas) = face_frames(mesh)?;
    let wphi = orientation_apply(
        mesh,
        (&normals, &areas),
        &grads,
        phi,
        scaling == GradientScaling::Unit,
    );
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
    (normals, areas): (&[[f64; 3]], &[f64]),
    grads: &[[f64; 3]],
    phi: MatRef<'_, f64>,
    normalize: bool,
) -> Mat<f64> {
    let k = phi.ncols();
    let mut out = Mat::<f64>::zeros(phi.nrows(), k);
    let mut v = vec![0.0; k];
    for (t, (fc, g)) in mesh.faces.iter().zip(grads).enumerate() {
        let mut gf = *g;
        if normalize {
            let l = norm(gf);
            if l > 0.0 {
                gf = gf.map(|x| x / l);
            }
        }
        let r = cross(normals[t], gf);
        let hat = triangle_hat_gradients(fc.map(|x| mesh.positions[x as usize]));
        v.iter_mut().for_each(|x| *x = 0.0);
        for (i, hat_i) in hat.iter().enumerate() {
            // |t| ∇φ_i · (n × ∇f) / 3: the vertex average (weights |t|/3)
            let s = areas[t] * dot(*hat_i, r) / 3.0;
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
