//! Isotropic remeshing (Botsch & Kobbelt 2004): split long edges, collapse
//! short ones, flip towards valence 6, relax tangentially and project back
//! onto the input surface, repeated; the target edge length is calibrated
//! so that the output has a requested vertex count.

use super::projector::Projector;
use super::work_mesh::WorkMesh;
use crate::error::MeshGenError;
use crate::vec3::{add, dot, norm, scale, sub, V3};
use mesh_io::TriMesh;

/// How fine the output should be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resolution {
    /// About this many vertices: the target edge length is re-calibrated
    /// between iterations until the count is within 2 % (within 5 % is
    /// guaranteed unless the iteration budget runs out, which the tests
    /// check never happens on their shapes).
    Vertices(usize),
    /// This target edge length (edges end up between `4/5` and `4/3` of
    /// it wherever the operations' safety checks allow).
    EdgeLength(f64),
}

/// Parameters of [`remesh_isotropic`].
#[derive(Clone, Debug, PartialEq)]
pub struct IsotropicParams {
    /// Output size.
    pub resolution: Resolution,
    /// Iterations of split / collapse / flip / relax + project (Botsch and
    /// Kobbelt use 5–10). With [`Resolution::Vertices`] up to 8 more run
    /// while the count is off by more than 3 %.
    pub iterations: usize,
    /// No operation creates a triangle with an angle below
    /// `min(angle_floor_deg, the replaced triangles' smallest angle)`.
    pub angle_floor_deg: f64,
    /// Boundary vertices of the input where the boundary turns by more than
    /// this are kept exactly (corners of an open grid).
    pub corner_angle_deg: f64,
}

impl IsotropicParams {
    /// 10 iterations, 5° angle floor, 30° corners, to `resolution`.
    pub fn new(resolution: Resolution) -> Self {
        IsotropicParams {
            resolution,
            iterations: 10,
            angle_floor_deg: 5.0,
            corner_angle_deg: 30.0,
        }
    }
}

/// Remeshes `mesh` isotropically (equilateral-ish triangles of one edge
/// length, valences near 6) to the requested resolution.
///
/// Input: an oriented 2-manifold triangle mesh, closed or with boundary,
/// any genus and number of components, without repeated-index faces
/// (unreferenced vertices are dropped). Output: a new mesh whose vertices
/// lie on the input surface (every vertex is projected onto the closest
/// input triangle whose normal agrees with the vertex normal; boundary
/// vertices onto the input boundary), with the same number of components,
/// boundary loops and Euler characteristic (checked before returning),
/// consistently oriented like the input, manifold, and free of degenerate
/// faces (every operation is checked, see `work_mesh`). Boundary corners
/// of the input are kept exactly. Vertex order: surviving input vertices
/// first, in input order, then new vertices in creation order.
/// Deterministic: identical bytes on every run and platform.
///
/// Cost: `O(iterations · n log n)` for `n` output vertices (FAUST 7k →
/// 15k: about a second in release).
///
/// # Errors
/// [`MeshGenError::RemeshInput`] for input it cannot work on (non-manifold,
/// inconsistently oriented, repeated-index faces, non-finite coordinates)
/// and [`MeshGenError::InvalidParameter`] for a zero vertex count or a
/// non-positive edge length. A topology check failing after remeshing
/// (an internal bug) is reported as [`MeshGenError::RemeshInput`] too.
///
/// ```
/// use mesh_gen::remesh::{remesh_isotropic, IsotropicParams, Resolution};
/// let s = mesh_gen::icosphere(3); // 642 vertices
/// let r = remesh_isotropic(&s, &IsotropicParams::new(Resolution::Vertices(1500))).unwrap();
/// assert!((r.n_vertices() as f64 / 1500.0 - 1.0).abs() < 0.05);
/// assert_eq!(mesh_io::validate(&r).euler_characteristic, 2);
/// ```
pub fn remesh_isotropic(mesh: &TriMesh, params: &IsotropicParams) -> Result<TriMesh, MeshGenError> {
    let mut w = WorkMesh::new(mesh)?;
    let area = mesh.surface_area();
    let mut len = match params.resolution {
        Resolution::Vertices(n) => {
            if n == 0 {
                return Err(MeshGenError::InvalidParameter(
                    "target vertex count must be positive".into(),
                ));
            }
            // equilateral triangles, F ≈ 2V: A = 2V·(√3/4)L²
            (2.0 * area / (3f64.sqrt() * n as f64)).sqrt()
        }
        Resolution::EdgeLength(l) => {
            if !(l > 0.0 && l.is_finite()) {
                return Err(MeshGenError::InvalidParameter(format!(
                    "target edge length {l} must be positive and finite"
                )));
            }
            l
        }
    };
    if !(len > 0.0 && len.is_finite()) {
        return Err(MeshGenError::RemeshInput(format!(
            "surface area {area:e} gives no usable edge length"
        )));
    }
    let floor = params.angle_floor_deg.to_radians();
    let surface = Projector::triangles(mesh);
    lock_corners(&mut w, params.corner_angle_deg.to_radians());
    let boundary_edges: Vec<[u32; 2]> = w
        .edges()
        .into_iter()
        .filter(|&[a, b]| w.is_boundary_edge(a, b))
        .collect();
    let boundary = Projector::segments(&mesh.positions, &boundary_edges);
    let before = mesh_io::validate(mesh);

    let extra = if matches!(params.resolution, Resolution::Vertices(_)) {
        8
    } else {
        0
    };
    for it in 0..params.iterations + extra {
        let high = 4.0 / 3.0 * len;
        let low = 4.0 / 5.0 * len;
        split_long(&mut w, high);
        collapse_short(&mut w, low, high, floor);
        flip_to_valence(&mut w, floor);
        relax_and_project(&mut w, &surface, &boundary, floor);
        if let Resolution::Vertices(n) = params.resolution {
            let ratio = w.n_alive() as f64 / n as f64;
            if it + 1 >= params.iterations && (ratio - 1.0).abs() <= 0.03 {
                break;
            }
            if (ratio - 1.0).abs() > 0.01 {
                // n ∝ 1/L²
                len *= ratio.sqrt();
            }
        }
    }
    let high = 4.0 / 3.0 * len;
    // repair the worst faces; the last repair is not followed by a
    // relaxation that could undo it
    for pass in 0..3 {
        if fix_slivers(&mut w, high, floor) == 0 || pass == 2 {
            break;
        }
        relax_and_project(&mut w, &surface, &boundary, floor);
    }
    let (out, _) = w.to_mesh();
    check_topology(&before, &out)?;
    Ok(out)
}

/// Faces with an angle below this are repaired by [`fix_slivers`].
const SLIVER_DEG: f64 = 25.0;

/// Repairs faces with an angle below [`SLIVER_DEG`], worst first: flips
/// one of their edges where that raises the smallest angle of the two
/// faces (valence ignored), else collapses their shortest edge (no edge
/// longer than `high`). Returns the number of operations.
fn fix_slivers(w: &mut WorkMesh, high: f64, floor: f64) -> usize {
    let cos_sliver = SLIVER_DEG.to_radians().cos();
    let face_cos =
        |w: &WorkMesh, f: usize| super::work_mesh::max_cos(w.faces[f].map(|v| w.pos[v as usize]));
    let mut bad: Vec<(f64, usize)> = (0..w.faces.len())
        .filter(|&f| w.face_alive[f])
        .map(|f| (face_cos(w, f), f))
        .filter(|&(c, _)| c > cos_sliver)
        .collect();
    bad.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut ops = 0;
    for (_, f) in bad {
        if !w.face_alive[f] || face_cos(w, f) <= cos_sliver {
            continue;
        }
        let face = w.faces[f];
        let mut edges: Vec<(f64, u32, u32)> = (0..3)
            .map(|c| {
                let (a, b) = (face[c], face[(c + 1) % 3]);
                (len2(w, a, b), a, b)
            })
            .collect();
        // longest first for flips (the edge opposite a wide angle)
        edges.sort_by(|x, y| y.0.total_cmp(&x.0).then((x.1, x.2).cmp(&(y.1, y.2))));
        let flipped = edges.iter().any(|&(_, a, b)| {
            let ok = w
                .flip_eval(a, b, floor)
                .is_some_and(|e| e.new_max_cos < e.old_max_cos - 1e-9);
            if ok {
                w.flip(a, b);
            }
            ok
        });
        if flipped {
            ops += 1;
            continue;
        }
        let &(_, a, b) = edges.last().expect("three edges");
        for (remove, keep, p) in collapse_candidates(w, a, b) {
            if w.collapse_ok(remove, keep, p, Some(high * high), floor) {
                w.collapse(remove, keep, p);
                ops += 1;
                break;
            }
        }
    }
    ops
}

/// Components, boundary loops and Euler characteristic equal, manifold,
/// oriented and without degenerate faces.
pub(crate) fn check_topology(
    before: &mesh_io::ValidationReport,
    out: &TriMesh,
) -> Result<(), MeshGenError> {
    let r = mesh_io::validate(out);
    let problem = if !r.is_manifold() {
        Some(format!(
            "{} non-manifold edges, {} vertices",
            r.non_manifold_edges, r.non_manifold_vertices
        ))
    } else if !r.consistently_oriented {
        Some("inconsistent orientation".to_string())
    } else if r.degenerate_faces.total() > 0 {
        Some(format!("{} degenerate faces", r.degenerate_faces.total()))
    } else if r.components.len() != before.components.len()
        || r.boundary_loops.len() != before.boundary_loops.len()
        || r.euler_characteristic != before.euler_characteristic
    {
        Some(format!(
            "topology changed: components {} → {}, boundary loops {} → {}, Euler {} → {}",
            before.components.len(),
            r.components.len(),
            before.boundary_loops.len(),
            r.boundary_loops.len(),
            before.euler_characteristic,
            r.euler_characteristic
        ))
    } else {
        None
    };
    match problem {
        Some(p) => Err(MeshGenError::RemeshInput(format!(
            "remeshing produced an invalid mesh ({p}); this is a bug, please report the input"
        ))),
        None => Ok(()),
    }
}

fn lock_corners(w: &mut WorkMesh, corner: f64) {
    for v in 0..w.pos.len() as u32 {
        if !w.vert_alive[v as usize] {
            continue;
        }
        let (b, k) = w.boundary_neighbors(v);
        if k == 0 {
            continue;
        }
        if k != 2 {
            w.locked[v as usize] = true;
            continue;
        }
        let p = w.pos[v as usize];
        let d1 = sub(p, w.pos[b[0] as usize]);
        let d2 = sub(w.pos[b[1] as usize], p);
        // the two boundary edges in walking order: b0 → v → b1 (or reverse)
        let c = dot(d1, d2) / (norm(d1) * norm(d2));
        let turn = c.clamp(-1.0, 1.0).acos();
        if turn > corner {
            w.locked[v as usize] = true;
        }
    }
}

fn len2(w: &WorkMesh, a: u32, b: u32) -> f64 {
    let d = sub(w.pos[a as usize], w.pos[b as usize]);
    dot(d, d)
}

fn midpoint(a: V3, b: V3) -> V3 {
    scale(add(a, b), 0.5)
}

/// Splits every edge longer than `high` at its midpoint, longest first,
/// until none is left (at most 12 passes).
pub(crate) fn split_long(w: &mut WorkMesh, high: f64) {
    let h2 = high * high;
    for _ in 0..12 {
        let mut long: Vec<(f64, [u32; 2])> = w
            .edges()
            .into_iter()
            .map(|[a, b]| (len2(w, a, b), [a, b]))
            .filter(|&(l, _)| l > h2)
            .collect();
        if long.is_empty() {
            return;
        }
        long.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        for (_, [a, b]) in long {
            if w.edge_faces(a, b).1 == 0 || len2(w, a, b) <= h2 {
                continue;
            }
            let p = midpoint(w.pos[a as usize], w.pos[b as usize]);
            w.split(a, b, p);
        }
    }
}

/// Collapses edges shorter than `low`, shortest first, where no edge at
/// the merged vertex gets longer than `high` and the checks of
/// `WorkMesh::collapse_ok` pass.
pub(crate) fn collapse_short(w: &mut WorkMesh, low: f64, high: f64, floor: f64) {
    let l2 = low * low;
    let mut short: Vec<(f64, [u32; 2])> = w
        .edges()
        .into_iter()
        .map(|[a, b]| (len2(w, a, b), [a, b]))
        .filter(|&(l, _)| l < l2)
        .collect();
    short.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    for (_, [a, b]) in short {
        if !w.vert_alive[a as usize] || !w.vert_alive[b as usize] {
            continue;
        }
        if w.edge_faces(a, b).1 == 0 || len2(w, a, b) >= l2 {
            continue;
        }
        for (remove, keep, p) in collapse_candidates(w, a, b) {
            if w.collapse_ok(remove, keep, p, Some(high * high), floor) {
                w.collapse(remove, keep, p);
                break;
            }
        }
    }
}

/// Ways to collapse `{a, b}`: boundary and locked vertices keep their
/// position, otherwise the midpoint (the lower index survives first).
pub(crate) fn collapse_candidates(w: &WorkMesh, a: u32, b: u32) -> Vec<(u32, u32, V3)> {
    let (la, lb) = (w.locked[a as usize], w.locked[b as usize]);
    let (ba, bb) = (w.is_boundary_vertex(a), w.is_boundary_vertex(b));
    let (pa, pb) = (w.pos[a as usize], w.pos[b as usize]);
    match (la || (ba && !bb), lb || (bb && !ba)) {
        (true, true) => Vec::new(),
        (true, false) => vec![(b, a, pa)],
        (false, true) => vec![(a, b, pb)],
        (false, false) => {
            let m = midpoint(pa, pb);
            vec![(b, a, m), (a, b, m)]
        }
    }
}

/// One pass of valence-improving flips over the interior edges.
fn flip_to_valence(w: &mut WorkMesh, floor: f64) {
    for [a, b] in w.edges() {
        if w.flip_eval(a, b, floor).is_some_and(|e| e.valence_gain < 0) {
            w.flip(a, b);
        }
    }
}

/// Tangential relaxation towards the neighbours' centroid (boundary
/// vertices along the boundary), then projection onto the input surface
/// (boundary vertices onto the input boundary). Proposals are computed
/// from the current positions, then applied in index order where
/// `WorkMesh::move_ok` allows it (else the plain projection is tried).
fn relax_and_project(w: &mut WorkMesh, surface: &Projector, boundary: &Projector, floor: f64) {
    let n = w.pos.len();
    let mut proposal: Vec<Option<(V3, V3)>> = vec![None; n];
    for v in 0..n as u32 {
        if !w.vert_alive[v as usize] || w.locked[v as usize] {
            continue;
        }
        let p = w.pos[v as usize];
        let (bn, nb_count) = w.boundary_neighbors(v);
        let on_boundary = nb_count == 2;
        let relaxed = if on_boundary {
            let q = midpoint(w.pos[bn[0] as usize], w.pos[bn[1] as usize]);
            let t = sub(w.pos[bn[1] as usize], w.pos[bn[0] as usize]);
            let tl = norm(t);
            if tl > 0.0 {
                let t = scale(t, 1.0 / tl);
                add(p, scale(t, dot(sub(q, p), t)))
            } else {
                p
            }
        } else {
            let nb = w.neighbors(v);
            let mut q = [0.0; 3];
            for &u in &nb {
                q = add(q, w.pos[u as usize]);
            }
            let q = scale(q, 1.0 / nb.len().max(1) as f64);
            let nrm = w.vertex_normal(v);
            let d = sub(q, p);
            add(p, sub(d, scale(nrm, dot(d, nrm))))
        };
        let project = |x: V3| -> V3 {
            if on_boundary {
                boundary.closest(x, None).map_or(x, |h| h.point)
            } else {
                surface
                    .closest(x, Some(w.vertex_normal(v)))
                    .map_or(x, |h| h.point)
            }
        };
        proposal[v as usize] = Some((project(relaxed), project(p)));
    }
    for v in 0..n as u32 {
        if let Some((target, fallback)) = proposal[v as usize] {
            if w.move_ok(v, target, floor) {
                w.pos[v as usize] = target;
            } else if w.move_ok(v, fallback, floor) {
                w.pos[v as usize] = fallback;
            }
        }
    }
}
