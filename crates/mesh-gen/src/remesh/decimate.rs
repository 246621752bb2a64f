//! Decimation by quadric-error half-edge collapses (Garland & Heckbert
//! 1997, with the vertex kept at one endpoint): the output's vertices are a
//! subset of the input's, at their exact positions (a subsampling).

use super::isotropic::check_topology;
use super::work_mesh::WorkMesh;
use crate::error::MeshGenError;
use crate::vec3::{cross, dot, norm, scale, sub, V3};
use mesh_io::TriMesh;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Symmetric 4 × 4 quadric `[a², ab, ac, ad, b², bc, bd, c², cd, d²]` of
/// planes `ax + by + cz + d = 0`.
#[derive(Clone, Copy, Debug, Default)]
struct Quadric([f64; 10]);

impl Quadric {
    /// `w · (n·x + d)²` for the plane through `p` with unit normal `n`.
    fn plane(n: V3, p: V3, w: f64) -> Self {
        let d = -dot(n, p);
        let [a, b, c] = n;
        Quadric([
            w * a * a,
            w * a * b,
            w * a * c,
            w * a * d,
            w * b * b,
            w * b * c,
            w * b * d,
            w * c * c,
            w * c * d,
            w * d * d,
        ])
    }
    fn add(&mut self, o: &Quadric) {
        for (x, y) in self.0.iter_mut().zip(o.0) {
            *x += y;
        }
    }
    fn eval(&self, p: V3) -> f64 {
        let q = &self.0;
        let [x, y, z] = p;
        q[0] * x * x
            + 2.0 * q[1] * x * y
            + 2.0 * q[2] * x * z
            + 2.0 * q[3] * x
            + q[4] * y * y
            + 2.0 * q[5] * y * z
            + 2.0 * q[6] * y
            + q[7] * z * z
            + 2.0 * q[8] * z
            + q[9]
    }
}

/// A candidate collapse `remove → keep`, ordered cheapest first, then by
/// indices (deterministic).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    cost: f64,
    remove: u32,
    keep: u32,
    stamp: [u32; 2],
}

impl PartialEq for Candidate {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Candidate {
    fn cmp(&self, o: &Self) -> Ordering {
        // BinaryHeap is a max-heap: reverse so the smallest cost pops first
        o.cost
            .total_cmp(&self.cost)
            .then(o.remove.cmp(&self.remove))
            .then(o.keep.cmp(&self.keep))
    }
}

/// Decimates `mesh` to about `target` vertices by half-edge collapses of
/// least quadric error (face planes weighted by area, boundary edges held
/// by perpendicular planes of weight 10), each collapse checked like the
/// isotropic remesher's (link condition, no fold, no new angle below
/// `min(1°, old)`, boundary vertices stay on the boundary). Output vertices
/// are input vertices at their exact positions, in input order; same
/// topology (checked), manifold, deterministic. Returns the input's
/// (non-decimated) copy when `target ≥` its vertex count; stops above
/// `target` when no allowed collapse is left.
///
/// Cost `O(F log F)`.
///
/// # Errors
/// As [`remesh_isotropic`](super::remesh_isotropic) for unusable input;
/// [`MeshGenError::InvalidParameter`] for `target < 4`.
///
/// ```
/// let s = mesh_gen::icosphere(4); // 2562 vertices
/// let d = mesh_gen::remesh::decimate(&s, 800).unwrap();
/// assert_eq!(d.n_vertices(), 800);
/// assert_eq!(mesh_io::validate(&d).euler_characteristic, 2);
/// ```
pub fn decimate(mesh: &TriMesh, target: usize) -> Result<TriMesh, MeshGenError> {
    if target < 4 {
        return Err(MeshGenError::InvalidParameter(format!(
            "decimation target {target} must be at least 4 vertices"
        )));
    }
    let mut w = WorkMesh::new(mesh)?;
    let before = mesh_io::validate(mesh);
    let floor = 1f64.to_radians();
    let mut q = vec![Quadric::default(); w.pos.len()];
    for (f, face) in mesh.faces.iter().enumerate() {
        let n = w.face_normal(f as u32);
        let l = norm(n);
        if l == 0.0 {
            continue;
        }
        let plane = Quadric::plane(scale(n, 1.0 / l), mesh.positions[face[0] as usize], 0.5 * l);
        for &v in face {
            q[v as usize].add(&plane);
        }
    }
    for [a, b] in w.edges() {
        let (ef, k) = w.edge_faces(a, b);
        if k != 1 {
            continue;
        }
        let (pa, pb) = (w.pos[a as usize], w.pos[b as usize]);
        let e = sub(pb, pa);
        let c = cross(e, w.face_normal(ef[0]));
        let l = norm(c);
        if l == 0.0 {
            continue;
        }
        let plane = Quadric::plane(scale(c, 1.0 / l), pa, 10.0 * dot(e, e));
        q[a as usize].add(&plane);
        q[b as usize].add(&plane);
    }
    let mut stamp = vec![0u32; w.pos.len()];
    let mut heap = BinaryHeap::new();
    let push = |heap: &mut BinaryHeap<Candidate>,
                q: &[Quadric],
                w: &WorkMesh,
                stamp: &[u32],
                r: u32,
                k: u32| {
        let mut s = q[r as usize];
        s.add(&q[k as usize]);
        heap.push(Candidate {
            cost: s.eval(w.pos[k as usize]),
            remove: r,
            keep: k,
            stamp: [stamp[r as usize], stamp[k as usize]],
        });
    };
    for [a, b] in w.edges() {
        push(&mut heap, &q, &w, &stamp, a, b);
        push(&mut heap, &q, &w, &stamp, b, a);
    }
    while w.n_alive() > target {
        let Some(c) = heap.pop() else { break };
        let (r, k) = (c.remove, c.keep);
        if !w.vert_alive[r as usize]
            || !w.vert_alive[k as usize]
            || c.stamp != [stamp[r as usize], stamp[k as usize]]
            || w.edge_faces(r, k).1 == 0
        {
            continue;
        }
        let p = w.pos[k as usize];
        if !w.collapse_ok(r, k, p, None, floor) {
            continue;
        }
        w.collapse(r, k, p);
        let qr = q[r as usize];
        q[k as usize].add(&qr);
        stamp[k as usize] += 1;
        for u in w.neighbors(k) {
            push(&mut heap, &q, &w, &stamp, u, k);
            push(&mut heap, &q, &w, &stamp, k, u);
        }
    }
    let (out, _) = w.to_mesh();
    check_topology(&before, &out)?;
    Ok(out)
}
