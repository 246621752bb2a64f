//! Reduced operators used as commutativity constraints: multiplication by a
//! descriptor (\[NO17\]) and the orientation-aware operator of Ren et al. 2018.
//!
//! All are `k × k` matrices acting on spectral coefficients of one shape.

use crate::error::FmapError;
use dec_operators::{face_areas, face_normals, triangle_hat_gradients};
use faer::{Mat, MatRef, Par};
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
/// `n_faces` blocks `(G f)[3t..3t + 3]` of `dec-operators`' [`gradient`](fn@dec_operators::gradient) `G`,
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
/// O(n_faces), no sparse assembly.
pub fn face_gradients(mesh: &TriMesh, f: &[f64]) -> Result<Vec<[f64; 3]>, FmapError> {
    assert_eq!(f.len(), mesh.n_vertices());
    let frames = FaceFrames::new(mesh)?;
    Ok(frames.gradients(mesh, f))
}

/// The per-face geometry every orientation operator of one shape shares:
/// unit normals, areas and the hat-function gradients
/// ([`triangle_hat_gradients`]), computed once instead of once per
/// descriptor. `O(n_faces)` to build, `21·n_faces` doubles.
struct FaceFrames {
    normals: Vec<[f64; 3]>,
    areas: Vec<f64>,
    hats: Vec<[[f64; 3]; 3]>,
}

impl FaceFrames {
    fn new(mesh: &TriMesh) -> Result<Self, FmapError> {
        let (normals, areas) = face_frames(mesh)?;
        let hats = mesh
            .faces
            .iter()
            .map(|fc| triangle_hat_gradients(fc.map(|x| mesh.positions[x as usize])))
            .collect();
        Ok(FaceFrames {
            normals,
            areas,
            hats,
        })
    }

    /// `∇f` per face, summed over the corners in increasing vertex index
    /// (the order in which `G f` accumulates its CSC columns, so the values
    /// are those of `dec_operators::gradient` applied to `f`). O(n_faces).
    fn gradients(&self, mesh: &TriMesh, f: &[f64]) -> Vec<[f64; 3]> {
        mesh.faces
            .iter()
            .zip(&self.hats)
            .map(|(fc, hat)| {
                let mut order = [0usize, 1, 2];
                order.sort_by_key(|&c| fc[c]);
                let mut g = [0.0; 3];
                for c in order {
                    let fv = f[fc[c] as usize];
                    for (gd, &hd) in g.iter_mut().zip(&hat[c]) {
                        if hd != 0.0 {
                            *gd += hd * fv;
                        }
                    }
                }
                g
            })
            .collect()
    }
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
/// For several functions of one shape use [`orientation_operators`], which
/// shares the face geometry.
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
    let fs = MatRef::from_column_major_slice(f, f.len(), 1);
    let mut ops = orientation_operators(mesh, basis, k, fs, scaling, sign, Par::Seq)?;
    Ok(ops.pop().expect("one column, one operator"))
}

/// [`orientation_operator`] of every column of `fs` (`n × m`, one function
/// per column): `m` matrices `k × k`, the same values as `m` separate calls.
/// The face geometry and a vertex-major copy of `Φ_k` are built once; the
/// columns are independent and run in parallel under `par` (each one
/// sequentially, so the values do not depend on the thread count).
///
/// # Errors
/// [`FmapError::DegenerateMesh`] on a zero-area face.
///
/// # Panics
/// If `fs.nrows() != mesh.n_vertices()` or `k > basis.k()`.
///
/// # Performance
/// `O(n_faces + m·(n_faces·k + n·k²))`, `O(n·k)` scratch per column.
pub fn orientation_operators(
    mesh: &TriMesh,
    basis: &LbBasis,
    k: usize,
    fs: MatRef<'_, f64>,
    scaling: GradientScaling,
    sign: OrientationSign,
    par: Par,
) -> Result<Vec<Mat<f64>>, FmapError> {
    assert_eq!(fs.nrows(), mesh.n_vertices());
    let phi = basis.truncated(k);
    let frames = FaceFrames::new(mesh)?;
    // Φ_k vertex-major (row v at v·k..): the face loop reads and writes
    // whole rows, which column-major storage scatters over k cache lines.
    let n = phi.nrows();
    let mut phi_rows = vec![0.0; n * k];
    for j in 0..k {
        for (v, &x) in phi.col(j).iter().enumerate() {
            phi_rows[v * k + j] = x;
        }
    }
    let one = |c: usize| -> Mat<f64> {
        let f: Vec<f64> = fs.col(c).iter().copied().collect();
        let grads = frames.gradients(mesh, &f);
        let wphi = orientation_apply(
            mesh,
            &frames,
            &grads,
            &phi_rows,
            n,
            k,
            scaling == GradientScaling::Unit,
        );
        let mut op = phi.transpose() * wphi;
        if sign == OrientationSign::Reversing {
            op = -op;
        }
        op
    };
    Ok(if par.degree() > 1 {
        use rayon::prelude::*;
        (0..fs.ncols()).into_par_iter().map(one).collect()
    } else {
        (0..fs.ncols()).map(one).collect()
    })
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

/// `W_f Φ_k` (`n × k`) from the face gradients of `f`; `phi_rows` is `Φ_k`
/// vertex-major. The face loop runs under `pulp`'s runtime dispatch (AVX2
/// when present); multiplications and additions stay separate, so the
/// values are the same on every instruction set. `O(n_faces·k)`.
fn orientation_apply(
    mesh: &TriMesh,
    frames: &FaceFrames,
    grads: &[[f64; 3]],
    phi_rows: &[f64],
    n: usize,
    k: usize,
    normalize: bool,
) -> Mat<f64> {
    struct Apply<'a> {
        mesh: &'a TriMesh,
        frames: &'a FaceFrames,
        grads: &'a [[f64; 3]],
        phi_rows: &'a [f64],
        k: usize,
        normalize: bool,
        out_rows: &'a mut [f64],
    }
    impl pulp::WithSimd for Apply<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _simd: S) {
            let Apply {
                mesh,
                frames,
                grads,
                phi_rows,
                k,
                normalize,
                out_rows,
            } = self;
            let mut v = vec![0.0; k];
            for (t, (fc, g)) in mesh.faces.iter().zip(grads).enumerate() {
                let mut gf = *g;
                if normalize {
                    let l = norm(gf);
                    if l > 0.0 {
                        gf = gf.map(|x| x / l);
                    }
                }
                let r = cross(frames.normals[t], gf);
                let hat = &frames.hats[t];
                v.iter_mut().for_each(|x| *x = 0.0);
                for (i, hat_i) in hat.iter().enumerate() {
                    // |t| ∇φ_i · (n × ∇f) / 3: the vertex average (weights |t|/3)
                    let s = frames.areas[t] * dot(*hat_i, r) / 3.0;
                    let row = fc[i] as usize * k;
                    for (vj, &p) in v.iter_mut().zip(&phi_rows[row..row + k]) {
                        *vj += s * p;
                    }
                }
                for &vert in fc {
                    let row = vert as usize * k;
                    for (o, &vj) in out_rows[row..row + k].iter_mut().zip(&v) {
                        *o += vj;
                    }
                }
            }
        }
    }
    let mut out_rows = vec![0.0; n * k];
    pulp::Arch::new().dispatch(Apply {
        mesh,
        frames,
        grads,
        phi_rows,
        k,
        normalize,
        out_rows: &mut out_rows,
    });
    Mat::<f64>::from_fn(n, k, |i, j| out_rows[i * k + j])
}
