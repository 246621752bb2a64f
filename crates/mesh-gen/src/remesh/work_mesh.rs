//! A mutable, always-manifold triangle mesh with the three local edge
//! operations of remeshing (split, collapse, flip), each guarded by
//! topological and geometric checks so that no sequence of operations can
//! produce a non-manifold, folded or degenerate mesh.
//!
//! Storage: a face list with alive flags and, per vertex, its incident alive
//! faces (valences are ≈ 6, so every local query is a short scan).
//! Everything is in index order, never in hash order: results are
//! deterministic.

use crate::error::MeshGenError;
use crate::vec3::{cross, dot, norm, scale, sub, V3};
use mesh_io::TriMesh;

/// Faces whose normal turns by more than this (cosine) during an operation
/// reject it (60°).
const FOLD_COS: f64 = 0.5;

/// The effect of a flip ([`WorkMesh::flip_eval`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FlipEval {
    /// Change of `Σ |valence − target|` over the four corners (target 6,
    /// 4 on the boundary); negative is better.
    pub valence_gain: i64,
    /// Cosine of the smallest angle of the two faces before…
    pub old_max_cos: f64,
    /// …and after the flip.
    pub new_max_cos: f64,
}

/// The remesher's working mesh (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct WorkMesh {
    pub pos: Vec<V3>,
    pub faces: Vec<[u32; 3]>,
    pub face_alive: Vec<bool>,
    /// Incident alive faces per vertex.
    pub vf: Vec<Vec<u32>>,
    pub vert_alive: Vec<bool>,
    /// Locked vertices are never moved or removed (boundary corners).
    pub locked: Vec<bool>,
    /// Boundary vertices. Invariant under the operations: a split of a
    /// boundary edge makes a boundary vertex, a collapse keeps the
    /// surviving vertex's status (an interior vertex is never merged into
    /// the interior from the boundary), flips only touch interior edges.
    boundary: Vec<bool>,
    n_alive: usize,
}

impl WorkMesh {
    /// Checks that `mesh` is an oriented 2-manifold (boundaries allowed)
    /// without repeated-index faces, and builds the working copy.
    /// Unreferenced vertices are carried along dead (not in the output).
    ///
    /// # Errors
    /// [`MeshGenError::RemeshInput`] naming the first problem.
    pub fn new(mesh: &TriMesh) -> Result<Self, MeshGenError> {
        let n = mesh.n_vertices();
        if mesh.faces.iter().flatten().any(|&v| v as usize >= n) {
            return Err(MeshGenError::RemeshInput(
                "a face index is out of range".into(),
            ));
        }
        if mesh.faces.is_empty() {
            return Err(MeshGenError::RemeshInput("the mesh has no faces".into()));
        }
        if let Some(v) = mesh
            .positions
            .iter()
            .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(MeshGenError::RemeshInput(format!(
                "vertex {v} has a non-finite coordinate"
            )));
        }
        let r = mesh_io::validate(mesh);
        if r.degenerate_faces.repeated_index > 0 {
            return Err(MeshGenError::RemeshInput(format!(
                "{} faces repeat a vertex index",
                r.degenerate_faces.repeated_index
            )));
        }
        if !r.is_manifold() {
            return Err(MeshGenError::RemeshInput(format!(
                "{} non-manifold edges and {} non-manifold vertices (remove them first)",
                r.non_manifold_edges, r.non_manifold_vertices
            )));
        }
        if !r.consistently_oriented {
            return Err(MeshGenError::RemeshInput(
                "faces are not consistently oriented".into(),
            ));
        }
        if r.duplicate_faces > 0 {
            return Err(MeshGenError::RemeshInput(format!(
                "{} duplicate faces",
                r.duplicate_faces
            )));
        }
        let mut vf = vec![Vec::new(); n];
        for (f, face) in mesh.faces.iter().enumerate() {
            for &v in face {
                vf[v as usize].push(f as u32);
            }
        }
        let vert_alive: Vec<bool> = vf.iter().map(|l| !l.is_empty()).collect();
        let n_alive = vert_alive.iter().filter(|&&a| a).count();
        let mut w = WorkMesh {
            pos: mesh.positions.clone(),
            faces: mesh.faces.clone(),
            face_alive: vec![true; mesh.n_faces()],
            vf,
            vert_alive,
            locked: vec![false; n],
            boundary: vec![false; n],
            n_alive,
        };
        for v in 0..n as u32 {
            w.boundary[v as usize] = w.touches_boundary_edge(v);
        }
        Ok(w)
    }

    /// Alive vertices.
    pub fn n_alive(&self) -> usize {
        self.n_alive
    }

    /// The compacted mesh (alive vertices and faces in index order) and, per
    /// output vertex, its index in the working mesh.
    pub fn to_mesh(&self) -> (TriMesh, Vec<u32>) {
        let mut map = vec![u32::MAX; self.pos.len()];
        let mut back = Vec::with_capacity(self.n_alive);
        let mut positions = Vec::with_capacity(self.n_alive);
        for (v, m) in map.iter_mut().enumerate() {
            if self.vert_alive[v] {
                *m = positions.len() as u32;
                positions.push(self.pos[v]);
                back.push(v as u32);
            }
        }
        let faces = self
            .faces
            .iter()
            .zip(&self.face_alive)
            .filter(|(_, &a)| a)
            .map(|(f, _)| f.map(|v| map[v as usize]))
            .collect();
        (TriMesh::new(positions, faces), back)
    }

    /// Undirected edges `[a, b]` (`a < b`) of alive faces, sorted.
    pub fn edges(&self) -> Vec<[u32; 2]> {
        let mut e: Vec<[u32; 2]> = Vec::with_capacity(3 * self.faces.len() / 2 + 3);
        for (f, alive) in self.faces.iter().zip(&self.face_alive) {
            if !alive {
                continue;
            }
            for c in 0..3 {
                let (a, b) = (f[c], f[(c + 1) % 3]);
                e.push([a.min(b), a.max(b)]);
            }
        }
        e.sort_unstable();
        e.dedup();
        e
    }

    /// Faces containing both `a` and `b` (at most 2 on a manifold) and
    /// their number.
    pub fn edge_faces(&self, a: u32, b: u32) -> ([u32; 2], usize) {
        let mut out = [u32::MAX; 2];
        let mut k = 0;
        for &f in &self.vf[a as usize] {
            if self.faces[f as usize].contains(&b) {
                if k < 2 {
                    out[k] = f;
                }
                k += 1;
            }
        }
        (out, k)
    }

    /// Sorted distinct neighbours of `v`.
    pub fn neighbors(&self, v: u32) -> Vec<u32> {
        let mut n: Vec<u32> = self.vf[v as usize]
            .iter()
            .flat_map(|&f| self.faces[f as usize])
            .filter(|&u| u != v)
            .collect();
        n.sort_unstable();
        n.dedup();
        n
    }

    /// Whether the edge `{a, b}` has exactly one face.
    pub fn is_boundary_edge(&self, a: u32, b: u32) -> bool {
        self.edge_faces(a, b).1 == 1
    }

    /// Number of faces around `v` containing `u`.
    fn faces_with(&self, v: u32, u: u32) -> usize {
        self.vf[v as usize]
            .iter()
            .filter(|&&f| self.faces[f as usize].contains(&u))
            .count()
    }

    /// The neighbours of `v` across boundary edges and their number (0 or
    /// 2 on a manifold). No allocation.
    pub fn boundary_neighbors(&self, v: u32) -> ([u32; 2], usize) {
        let mut out = [u32::MAX; 2];
        let mut k = 0;
        for &f in &self.vf[v as usize] {
            for u in self.faces[f as usize] {
                if u != v && self.faces_with(v, u) == 1 {
                    if k < 2 {
                        out[k] = u;
                    }
                    k += 1;
                }
            }
        }
        (out, k)
    }

    /// Whether `v` lies on the boundary (stored flag, see the field).
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        self.boundary[v as usize]
    }

    /// Whether some edge at `v` has one face (computed).
    fn touches_boundary_edge(&self, v: u32) -> bool {
        self.vf[v as usize].iter().any(|&f| {
            self.faces[f as usize]
                .iter()
                .any(|&u| u != v && self.faces_with(v, u) == 1)
        })
    }

    /// Number of distinct neighbours of `v` (faces, plus one on the boundary).
    pub fn valence(&self, v: u32) -> usize {
        self.vf[v as usize].len() + self.is_boundary_vertex(v) as usize
    }

    /// Whether `a` and `b` share an edge.
    pub fn adjacent(&self, a: u32, b: u32) -> bool {
        self.faces_with(a, b) > 0
    }

    /// Third corner of face `f` opposite the edge `{a, b}`.
    fn third(&self, f: u32, a: u32, b: u32) -> u32 {
        let face = self.faces[f as usize];
        face.into_iter()
            .find(|&x| x != a && x != b)
            .unwrap_or(face[0])
    }

    /// Unnormalised normal (twice the area vector) of face `f`.
    pub fn face_normal(&self, f: u32) -> V3 {
        let p = self.faces[f as usize].map(|v| self.pos[v as usize]);
        cross(sub(p[1], p[0]), sub(p[2], p[0]))
    }

    /// Unit area-weighted vertex normal (zero if the faces cancel).
    pub fn vertex_normal(&self, v: u32) -> V3 {
        let mut n = [0.0; 3];
        for &f in &self.vf[v as usize] {
            let fnrm = self.face_normal(f);
            for a in 0..3 {
                n[a] += fnrm[a];
            }
        }
        let l = norm(n);
        if l > 0.0 {
            scale(n, 1.0 / l)
        } else {
            n
        }
    }

    /// Splits the edge `{a, b}` at `p`; returns the new vertex. Every face on
    /// the edge becomes two with the same orientation.
    pub fn split(&mut self, a: u32, b: u32, p: V3) -> u32 {
        let (ef, k) = self.edge_faces(a, b);
        let m = self.pos.len() as u32;
        self.pos.push(p);
        self.vf.push(Vec::new());
        self.vert_alive.push(true);
        self.locked.push(false);
        self.boundary.push(k == 1);
        self.n_alive += 1;
        for &f in &ef[..k.min(2)] {
            let face = self.faces[f as usize];
            // the directed edge u → w of this face, c the third corner
            let i = (0..3)
                .find(|&i| {
                    let (x, y) = (face[i], face[(i + 1) % 3]);
                    (x == a && y == b) || (x == b && y == a)
                })
                .unwrap_or(0);
            let (u, w, c) = (face[i], face[(i + 1) % 3], face[(i + 2) % 3]);
            let g = self.faces.len() as u32;
            self.faces[f as usize] = [u, m, c];
            self.faces.push([m, w, c]);
            self.face_alive.push(true);
            let lw = &mut self.vf[w as usize];
            if let Some(s) = lw.iter_mut().find(|x| **x == f) {
                *s = g;
            }
            self.vf[c as usize].push(g);
            self.vf[m as usize].push(f);
            self.vf[m as usize].push(g);
        }
        m
    }

    /// Whether collapsing `remove` into `keep` (moved to `p`) keeps the mesh
    /// a manifold of the same topology without folds or new degenerate
    /// faces: link condition, valences of the opposite corners, no interior
    /// edge between two boundary vertices, no face turning by more than 60°,
    /// no new face with an angle below `min(angle_floor, its old smallest
    /// angle)`, and (with `max_len2`) no edge at `keep` longer than
    /// `√max_len2`.
    pub fn collapse_ok(
        &self,
        remove: u32,
        keep: u32,
        p: V3,
        max_len2: Option<f64>,
        angle_floor: f64,
    ) -> bool {
        if self.locked[remove as usize] {
            return false;
        }
        let (ef, k) = self.edge_faces(remove, keep);
        if k == 0 || k > 2 {
            return false;
        }
        let boundary_edge = k == 1;
        let (br, bk) = (
            self.is_boundary_vertex(remove),
            self.is_boundary_vertex(keep),
        );
        if br && bk && !boundary_edge {
            return false; // would pinch the surface
        }
        if br && !bk {
            return false; // the caller collapses the other way
        }
        let closed = !br && !bk;
        if closed && self.n_alive <= 4 {
            return false;
        }
        let opp: Vec<u32> = ef[..k]
            .iter()
            .map(|&f| self.third(f, remove, keep))
            .collect();
        if k == 2 && opp[0] == opp[1] {
            return false;
        }
        let (nr, nk) = (self.neighbors(remove), self.neighbors(keep));
        // link condition: the common neighbours are exactly the opposite corners
        let common = nr.iter().filter(|v| nk.binary_search(v).is_ok()).count();
        if common != k {
            return false;
        }
        for &c in &opp {
            let val = self.valence(c);
            let min = if self.is_boundary_vertex(c) { 2 } else { 3 };
            if val <= min {
                return false;
            }
        }
        if let Some(l2) = max_len2 {
            for &u in nr.iter().chain(&nk) {
                if u != remove && u != keep {
                    let d = sub(self.pos[u as usize], p);
                    if dot(d, d) > l2 {
                        return false;
                    }
                }
            }
        }
        // geometry of every surviving face around either endpoint
        for &f in self.vf[remove as usize]
            .iter()
            .chain(&self.vf[keep as usize])
        {
            if ef[..k].contains(&f) {
                continue;
            }
            let face = self.faces[f as usize];
            let old = face.map(|v| self.pos[v as usize]);
            let new = face.map(|v| {
                if v == remove || v == keep {
                    p
                } else {
                    self.pos[v as usize]
                }
            });
            if !face_change_ok(old, new, angle_floor) {
                return false;
            }
        }
        true
    }

    /// Collapses `remove` into `keep`, which moves to `p` (check with
    /// [`Self::collapse_ok`] first).
    pub fn collapse(&mut self, remove: u32, keep: u32, p: V3) {
        let (ef, k) = self.edge_faces(remove, keep);
        for &f in &ef[..k] {
            self.face_alive[f as usize] = false;
            for v in self.faces[f as usize] {
                self.vf[v as usize].retain(|&g| g != f);
            }
        }
        let moved = std::mem::take(&mut self.vf[remove as usize]);
        for &f in &moved {
            for v in &mut self.faces[f as usize] {
                if *v == remove {
                    *v = keep;
                }
            }
            self.vf[keep as usize].push(f);
        }
        self.vert_alive[remove as usize] = false;
        self.n_alive -= 1;
        self.pos[keep as usize] = p;
    }

    /// What flipping `{a, b}` would do, if the flip is allowed: interior
    /// edge, the new edge `c d` not already present, no endpoint dropping
    /// below valence 3 (2 on the boundary), the two faces within 45° of
    /// each other before and after and of their old mean normal, no new
    /// angle below `min(angle_floor, old smallest angle)`.
    pub fn flip_eval(&self, a: u32, b: u32, angle_floor: f64) -> Option<FlipEval> {
        let (ef, k) = self.edge_faces(a, b);
        if k != 2 {
            return None;
        }
        let (f1, f2) = self.oriented_pair(ef, a, b);
        let c = self.third(f1, a, b);
        let d = self.third(f2, a, b);
        if c == d || self.adjacent(c, d) {
            return None;
        }
        let bnd = [a, b, c, d].map(|v| self.is_boundary_vertex(v));
        let [va, vb, vc, vd] = [a, b, c, d].map(|v| self.vf[v as usize].len() as i64);
        let [va, vb, vc, vd] = [
            va + bnd[0] as i64,
            vb + bnd[1] as i64,
            vc + bnd[2] as i64,
            vd + bnd[3] as i64,
        ];
        let t = bnd.map(|b| if b { 4 } else { 6 });
        let target = |i: usize| t[i];
        let (a_, b_, c_, d_) = (0, 1, 2, 3);
        let min_a = if bnd[0] { 2 } else { 3 };
        let min_b = if bnd[1] { 2 } else { 3 };
        if va - 1 < min_a || vb - 1 < min_b {
            return None;
        }
        let before = (va - target(a_)).abs()
            + (vb - target(b_)).abs()
            + (vc - target(c_)).abs()
            + (vd - target(d_)).abs();
        let after = (va - 1 - target(a_)).abs()
            + (vb - 1 - target(b_)).abs()
            + (vc + 1 - target(c_)).abs()
            + (vd + 1 - target(d_)).abs();
        let [pa, pb, pc, pd] = [a, b, c, d].map(|v| self.pos[v as usize]);
        let (n1, n2) = (
            unit(tri_normal([pa, pb, pc])),
            unit(tri_normal([pb, pa, pd])),
        );
        let (m1, m2) = (
            unit(tri_normal([pc, pa, pd])),
            unit(tri_normal([pd, pb, pc])),
        );
        let cos45 = std::f64::consts::FRAC_1_SQRT_2;
        if dot(n1, n2) < cos45 || dot(m1, m2) < cos45 {
            return None;
        }
        let nsum = unit([n1[0] + n2[0], n1[1] + n2[1], n1[2] + n2[2]]);
        if dot(m1, nsum) < cos45 || dot(m2, nsum) < cos45 {
            return None;
        }
        let old = max_cos([pa, pb, pc]).max(max_cos([pb, pa, pd]));
        let new = max_cos([pc, pa, pd]).max(max_cos([pd, pb, pc]));
        if new > angle_floor.cos().max(old) {
            return None;
        }
        Some(FlipEval {
            valence_gain: after - before,
            old_max_cos: old,
            new_max_cos: new,
        })
    }

    /// The two faces of an interior edge ordered so that the first has the
    /// directed edge `a → b`.
    fn oriented_pair(&self, ef: [u32; 2], a: u32, b: u32) -> (u32, u32) {
        let face = self.faces[ef[0] as usize];
        let has_ab = (0..3).any(|i| face[i] == a && face[(i + 1) % 3] == b);
        if has_ab {
            (ef[0], ef[1])
        } else {
            (ef[1], ef[0])
        }
    }

    /// Flips the interior edge `{a, b}` to `{c, d}` (check with
    /// [`Self::flip_eval`] first): faces `(a, b, c), (b, a, d)` become
    /// `(c, a, d), (d, b, c)`.
    pub fn flip(&mut self, a: u32, b: u32) {
        let (ef, k) = self.edge_faces(a, b);
        debug_assert_eq!(k, 2);
        let (f1, f2) = self.oriented_pair(ef, a, b);
        let c = self.third(f1, a, b);
        let d = self.third(f2, a, b);
        self.faces[f1 as usize] = [c, a, d];
        self.faces[f2 as usize] = [d, b, c];
        self.vf[b as usize].retain(|&g| g != f1);
        self.vf[a as usize].retain(|&g| g != f2);
        self.vf[d as usize].push(f1);
        self.vf[c as usize].push(f2);
    }

    /// Whether moving `v` to `p` keeps every incident face within 60° of
    /// its old normal and above `min(angle_floor, old smallest angle)`.
    pub fn move_ok(&self, v: u32, p: V3, angle_floor: f64) -> bool {
        self.vf[v as usize].iter().all(|&f| {
            let face = self.faces[f as usize];
            let old = face.map(|u| self.pos[u as usize]);
            let new = face.map(|u| if u == v { p } else { self.pos[u as usize] });
            face_change_ok(old, new, angle_floor)
        })
    }
}

fn tri_normal(p: [V3; 3]) -> V3 {
    cross(sub(p[1], p[0]), sub(p[2], p[0]))
}

fn unit(a: V3) -> V3 {
    let l = norm(a);
    if l > 0.0 {
        scale(a, 1.0 / l)
    } else {
        [0.0; 3]
    }
}

/// A face moving from corners `old` to `new`: its normal turns by at most
/// 60° and its smallest angle stays at least `min(floor, old smallest)`.
fn face_change_ok(old: [V3; 3], new: [V3; 3], floor: f64) -> bool {
    let (no, nn) = (tri_normal(old), tri_normal(new));
    let (lo, ln) = (norm(no), norm(nn));
    if ln <= 0.0 || !ln.is_finite() {
        return false;
    }
    if lo > 0.0 && dot(no, nn) < FOLD_COS * lo * ln {
        return false;
    }
    max_cos(new) <= floor.cos().max(max_cos(old))
}

/// Cosine of the smallest interior angle of a triangle (the largest of the
/// three cosines; 1 when an edge has zero length).
pub(crate) fn max_cos(p: [V3; 3]) -> f64 {
    let e = [sub(p[1], p[0]), sub(p[2], p[1]), sub(p[0], p[2])];
    let l2 = e.map(|x| dot(x, x));
    if l2.contains(&0.0) {
        return 1.0;
    }
    // angle at corner c between −e[c−1] and e[c]
    let mut m = f64::NEG_INFINITY;
    for c in 0..3 {
        let (u, w) = (e[c], e[(c + 2) % 3]);
        m = m.max(-dot(u, w) / (l2[c] * l2[(c + 2) % 3]).sqrt());
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(w: &WorkMesh) -> mesh_io::ValidationReport {
        for v in 0..w.pos.len() as u32 {
            if w.vert_alive[v as usize] {
                assert_eq!(
                    w.is_boundary_vertex(v),
                    w.touches_boundary_edge(v),
                    "vertex {v}"
                );
            }
        }
        let (m, _) = w.to_mesh();
        let r = mesh_io::validate(&m);
        assert!(r.is_manifold() && r.consistently_oriented, "{r:?}");
        assert_eq!(r.degenerate_faces.total(), 0);
        r
    }

    #[test]
    fn split_flip_collapse_keep_a_closed_sphere() {
        let s = crate::icosphere(2);
        let mut w = WorkMesh::new(&s).unwrap();
        let (a, b) = (s.faces[0][0], s.faces[0][1]);
        let mid = scale(
            [
                w.pos[a as usize][0] + w.pos[b as usize][0],
                w.pos[a as usize][1] + w.pos[b as usize][1],
                w.pos[a as usize][2] + w.pos[b as usize][2],
            ],
            0.5,
        );
        let m = w.split(a, b, mid);
        let r = check(&w);
        assert_eq!(
            (r.n_vertices, r.n_faces, r.euler_characteristic),
            (163, 322, 2)
        );
        assert_eq!(w.neighbors(m).len(), 4);
        // flipping the edge back towards valence 6 is allowed somewhere
        let edges = w.edges();
        let e = edges
            .iter()
            .find(|e| {
                w.flip_eval(e[0], e[1], 0.1)
                    .is_some_and(|g| g.valence_gain < 0)
            })
            .copied();
        if let Some([x, y]) = e {
            w.flip(x, y);
            assert_eq!(check(&w).euler_characteristic, 2);
        }
        // collapse the new vertex away again
        assert!(w.collapse_ok(m, a, w.pos[a as usize], None, 0.0));
        w.collapse(m, a, w.pos[a as usize]);
        let r = check(&w);
        assert_eq!(
            (r.n_vertices, r.n_faces, r.euler_characteristic),
            (162, 320, 2)
        );
    }

    #[test]
    fn collapse_respects_the_link_condition() {
        // a torus whose tube is a 3-cycle: an edge of the cycle has the
        // cycle's third vertex as a common neighbour that is not opposite
        // the edge, and collapsing it would pinch the tube
        let m = 3usize;
        let id = |i: usize, j: usize| (i * m + j) as u32;
        let w = WorkMesh::new(&crate::torus(10, m, 3.0, 1.0)).unwrap();
        let (a, b) = (id(0, 0), id(0, 1));
        assert_eq!(w.edge_faces(a, b).1, 2);
        assert!(!w.collapse_ok(a, b, w.pos[b as usize], None, 0.0));
        assert!(!w.collapse_ok(b, a, w.pos[a as usize], None, 0.0));
    }

    #[test]
    fn collapse_refuses_to_break_a_tetrahedron() {
        let t = TriMesh::new(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
        );
        let w = WorkMesh::new(&t).unwrap();
        assert!(!w.collapse_ok(0, 1, [0.5, 0.0, 0.0], None, 0.0));
        assert!(w.flip_eval(0, 1, 0.0).is_none());
    }

    #[test]
    fn boundary_rules_on_a_grid() {
        let g = crate::grid(4, 4, 1.0, 1.0);
        let w = WorkMesh::new(&g).unwrap();
        // vertex 6 = (1, 1) interior, 1 = (1, 0) boundary, 0 = corner
        assert!(!w.is_boundary_vertex(6));
        assert!(w.is_boundary_vertex(1));
        let (bn, k) = w.boundary_neighbors(1);
        assert_eq!((k, bn[0].min(bn[1]), bn[0].max(bn[1])), (2, 0, 2));
        // an interior vertex may not be merged into the boundary the wrong way
        assert!(!w.collapse_ok(1, 6, w.pos[6], None, 0.0));
        // the interior vertex merged into the boundary one is fine
        let p = w.pos[1];
        assert_eq!(w.edge_faces(1, 6).1, 2);
        assert!(w.collapse_ok(6, 1, p, None, 0.0));
    }

    #[test]
    fn rejects_non_manifold_input() {
        let mut s = crate::icosphere(1);
        let f = s.faces[0];
        s.positions.push([2.0, 2.0, 2.0]);
        s.faces.push([f[0], f[1], 42]);
        assert!(matches!(
            WorkMesh::new(&s),
            Err(MeshGenError::RemeshInput(_))
        ));
    }
}
