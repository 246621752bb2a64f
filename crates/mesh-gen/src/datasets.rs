//! The procedural benchmark sets: FAUST-, SCAPE- and TOSCA-style.

use crate::error::MeshGenError;
use crate::humanoid::{self, HumanoidParams};
use crate::nearest::NearestPoints;
use crate::polygonise::{polygonise, PolygoniseParams};
use crate::quadruped::{self, QuadrupedParams};
use crate::rig::Rig;
use crate::size::Size;
use crate::skeleton::Pose;
use crate::topology::bbox;
use mesh_io::TriMesh;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A mesh with ground truth to a shared template index space:
/// `corres[k]` is the (0-based) vertex of `mesh` corresponding to template
/// point `k`. For two shapes `A`, `B` of one set, `A.corres[k] ↔ B.corres[k]`
/// (written 1-based as `.vts`, like SCAPE_a / TOSCA_r).
#[derive(Clone, Debug, PartialEq)]
pub struct Corresponded {
    /// File stem (`mesh003`, `human2`, …).
    pub name: String,
    /// The shape.
    pub mesh: TriMesh,
    /// Template point → vertex of `mesh` (0-based), one entry per template point.
    pub corres: Vec<u32>,
    /// Left–right symmetric ground truth (BCICP's `.sym.vts`):
    /// `sym_corres[k] = corres[mirror(k)]`, with `mirror` the template's
    /// `x ↦ −x` map of [`mirror_map`]; `A.corres[k] ↔ B.sym_corres[k]` is the
    /// symmetric correspondence.
    pub sym_corres: Vec<u32>,
}

/// Output of [`scape_style`].
#[derive(Clone, Debug, PartialEq)]
pub struct ScapeSet {
    /// The rest-pose template (denser than the shapes, like SCAPE's 12 500
    /// vertex template); `shapes[i].corres` has one entry per template vertex.
    pub template: TriMesh,
    /// Independently polygonised poses (different connectivity each).
    pub shapes: Vec<Corresponded>,
}

/// Output of [`tosca_style`].
#[derive(Clone, Debug, PartialEq)]
pub struct ToscaSet {
    /// Within-class isometric sets (`human<i>`, `dog<i>`): one connectivity
    /// per class, vertex order randomly permuted per shape (seeded), dense
    /// ground truth within a class (template = class rest mesh).
    pub isometric: Vec<Corresponded>,
    /// Non-isometric pair set (`slim_<i>`, `stocky_<i>`): two body
    /// proportions of the humanoid, vertex order permuted per shape, sparse
    /// ground truth (farthest-point samples of the rest mesh, about 1/6 of
    /// the vertices, like TOSCA_nonIso_r's 900 of 5000).
    pub non_isometric: Vec<Corresponded>,
}

fn jitter_pose(pose: &Pose, seed: u64, degrees: f64) -> Pose {
    if degrees == 0.0 {
        return pose.clone();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = pose.clone();
    for r in &mut p.rotations {
        r.angle += rng.random_range(-degrees..=degrees).to_radians();
    }
    p
}

/// Pose `i` of a library of `lib.len()` poses, cycled with a seeded jitter
/// of ±4° per joint on every pass after the first.
fn library_pose(lib: &[Pose], i: usize, seed: u64) -> Pose {
    let base = &lib[i % lib.len()];
    let pass = i / lib.len();
    let mut p = jitter_pose(
        base,
        seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
        4.0 * pass as f64,
    );
    if pass > 0 {
        p.name = format!("{}_{pass}", base.name);
    }
    p
}

/// FAUST-style set: `n_subjects` body proportions (see
/// [`humanoid::subject_proportions`]) × `n_poses` poses of the humanoid,
/// all with the SAME connectivity and vertex order (identity ground truth,
/// like FAUST's registrations). Names `tr_reg_{10 s + p:03}` (FAUST's
/// "subject = index / 10"; `s · n_poses + p` if `n_poses > 10`). Subject
/// `s > 0` gets a seeded ±5° jitter of every joint angle.
///
/// # Errors
/// If polygonising the rest body fails (see [`humanoid::rest`]).
///
/// # Performance
/// One polygonisation plus `O(nV · n_bones)` per shape (≈ 0.5 s for
/// 10 × 2 Full shapes in release).
pub fn faust_style(
    n_poses: usize,
    n_subjects: usize,
    size: Size,
) -> Result<Vec<(String, TriMesh)>, MeshGenError> {
    let base = humanoid::rest(HumanoidParams::new(size))?;
    let lib = humanoid::poses(&base.skeleton);
    let mut out = Vec::with_capacity(n_poses * n_subjects);
    for s in 0..n_subjects {
        let rig = base.with_proportions(&humanoid::subject_proportions(&base.skeleton, s));
        for p in 0..n_poses {
            let pose = library_pose(&lib, p, 17);
            let pose = if s > 0 {
                jitter_pose(&pose, 1000 * s as u64 + p as u64, 5.0)
            } else {
                pose
            };
            let index = if n_poses <= 10 {
                10 * s + p
            } else {
                s * n_poses + p
            };
            out.push((format!("tr_reg_{index:03}"), rig.pose(&pose)));
        }
    }
    Ok(out)
}

/// SCAPE-style set: one humanoid in `n_poses` poses, each pose polygonised
/// independently from the POSED implicit solid (primitives moved rigidly
/// with their bones), on a grid whose spacing (±6 %) and offset vary per
/// pose, so every shape has its own connectivity. Ground truth: the
/// template (rest mesh polygonised at a 1.45× finer grid, ≈ 2× vertices) is
/// posed by linear blend skinning and each template vertex is mapped to the
/// nearest vertex of the pose's mesh. Names `mesh{i:03}`.
///
/// # Errors
/// If a polygonisation fails.
///
/// # Performance
/// One polygonisation per pose (≈ 0.3 s each at `Full` in release).
pub fn scape_style(n_poses: usize, size: Size) -> Result<ScapeSet, MeshGenError> {
    let params = HumanoidParams::new(size);
    let mut tp = params;
    tp.h_rel = params.h_rel / 1.45;
    let template_rig = humanoid::rest(tp)?;
    let lib = humanoid::poses(&template_rig.skeleton);
    let mirror = mirror_map(&template_rig.mesh);
    let mut shapes = Vec::with_capacity(n_poses);
    let mut rng = ChaCha8Rng::seed_from_u64(0x5CA9E);
    for i in 0..n_poses {
        let pose = library_pose(&lib, i, 29);
        let h = params.h_rel * params.height * rng.random_range(0.94..1.06);
        let offset = [
            rng.random::<f64>(),
            rng.random::<f64>(),
            rng.random::<f64>(),
        ];
        let mesh = polygonise_posed(&template_rig, &pose, h, offset)?;
        let posed_template = template_rig.pose(&pose);
        let nn = NearestPoints::new(&mesh.positions);
        let corres: Vec<u32> = posed_template
            .positions
            .iter()
            .map(|&p| nn.nearest(p))
            .collect();
        let sym_corres = mirror.iter().map(|&k| corres[k as usize]).collect();
        shapes.push(Corresponded {
            name: format!("mesh{i:03}"),
            mesh,
            corres,
            sym_corres,
        });
    }
    Ok(ScapeSet {
        template: template_rig.mesh,
        shapes,
    })
}

/// Polygonise `rig`'s implicit solid in `pose` at spacing `h`.
///
/// # Errors
/// [`MeshGenError::InvalidParameter`] if the rig has no solid; polygonise
/// errors otherwise.
pub fn polygonise_posed(
    rig: &Rig,
    pose: &Pose,
    h: f64,
    offset: [f64; 3],
) -> Result<TriMesh, MeshGenError> {
    let field = rig
        .posed_field(pose)
        .ok_or_else(|| MeshGenError::InvalidParameter("rig has no implicit solid".into()))?;
    let posed = rig.pose(pose);
    let (mut lo, mut hi) = bbox(&posed.positions);
    for a in 0..3 {
        lo[a] -= 3.0 * h;
        hi[a] += 3.0 * h;
    }
    let mut pp = PolygoniseParams::new(h);
    pp.offset = offset;
    polygonise(&field, lo, hi, &pp)
}

/// Left–right mirror map of a mesh symmetric under `x ↦ −x`: vertex `v` ↦
/// the vertex nearest to `(−x_v, y_v, z_v)` (exact nearest neighbour; the
/// polygonisation grid is not mirror-symmetric, so this is a nearest-vertex
/// approximation of the symmetry, accurate to about half an edge).
pub fn mirror_map(mesh: &TriMesh) -> Vec<u32> {
    let nn = NearestPoints::new(&mesh.positions);
    mesh.positions
        .iter()
        .map(|p| nn.nearest([-p[0], p[1], p[2]]))
        .collect()
}

/// `m` vertices of `mesh` by Euclidean farthest-point sampling from vertex 0
/// (deterministic; ties: lowest index). `O(m · nV)`.
pub fn farthest_point_samples(mesh: &TriMesh, m: usize) -> Vec<u32> {
    let n = mesh.n_vertices();
    let m = m.min(n);
    let mut out = Vec::with_capacity(m);
    if m == 0 {
        return out;
    }
    let mut dist = vec![f64::INFINITY; n];
    let mut cur = 0usize;
    for _ in 0..m {
        out.push(cur as u32);
        let c = mesh.positions[cur];
        let mut best = (-1.0, 0usize);
        for (v, p) in mesh.positions.iter().enumerate() {
            let d = (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
            if d < dist[v] {
                dist[v] = d;
            }
            if dist[v] > best.0 {
                best = (dist[v], v);
            }
        }
        cur = best.1;
    }
    out
}

/// TOSCA-style sets: classes `human` (humanoid, subject proportions 3) and
/// `dog` (quadruped), `n_poses` poses each (pose 0 = rest); and the
/// non-isometric pair set `slim_<i>` / `stocky_<i>` (humanoid subjects 1
/// and 2, `n_poses.min(3)` poses each, sparse ground truth). Every shape's
/// vertex order is permuted with its own seed, so identity is NOT the
/// ground truth; `corres` gives it.
///
/// # Errors
/// If a rest-body polygonisation fails.
pub fn tosca_style(n_poses: usize, size: Size) -> Result<ToscaSet, MeshGenError> {
    let human_base = humanoid::rest(HumanoidParams::new(size))?;
    let human_lib = humanoid::poses(&human_base.skeleton);
    let human =
        human_base.with_proportions(&humanoid::subject_proportions(&human_base.skeleton, 3));
    let dog = quadruped::rest(QuadrupedParams::new(size))?;
    let dog_lib = quadruped::poses(&dog.skeleton);
    let mut isometric = Vec::new();
    let mut seed = 0x7005_CA00u64;
    for (class, rig, lib) in [("human", &human, &human_lib), ("dog", &dog, &dog_lib)] {
        let mirror = mirror_map(&rig.mesh);
        for i in 0..n_poses {
            // shape i > 0 uses library pose 2i − 1 (cycled), so that even a
            // few shapes per class show varied poses.
            let j = if i == 0 { 0 } else { 2 * i - 1 };
            let pose = library_pose(lib, j, 41);
            seed += 1;
            let (mesh, new_of_old) = crate::remesh::permute_vertices(&rig.pose(&pose), seed);
            let sym_corres = mirror.iter().map(|&k| new_of_old[k as usize]).collect();
            isometric.push(Corresponded {
                name: format!("{class}{i}"),
                mesh,
                corres: new_of_old,
                sym_corres,
            });
        }
    }
    let samples = farthest_point_samples(&human_base.mesh, human_base.mesh.n_vertices() / 6);
    let mirror = mirror_map(&human_base.mesh);
    let mut non_isometric = Vec::new();
    for (class, subject) in [("slim", 1usize), ("stocky", 2usize)] {
        let rig = human_base.with_proportions(&humanoid::subject_proportions(
            &human_base.skeleton,
            subject,
        ));
        for i in 0..n_poses.min(3) {
            let pose = library_pose(&human_lib, [0usize, 3, 8][i], 43);
            seed += 1;
            let (mesh, new_of_old) = crate::remesh::permute_vertices(&rig.pose(&pose), seed);
            non_isometric.push(Corresponded {
                name: format!("{class}_{:02}", i + 1),
                mesh,
                corres: samples.iter().map(|&k| new_of_old[k as usize]).collect(),
                sym_corres: samples
                    .iter()
                    .map(|&k| new_of_old[mirror[k as usize] as usize])
                    .collect(),
            });
        }
    }
    Ok(ToscaSet {
        isometric,
        non_isometric,
    })
}
