//! Intrinsic triangulations: a halfedge mesh carrying edge lengths only, with
//! intrinsic edge flips (Fisher, Springborn, Bobenko & Schröder 2007).

use crate::topology::edge_uses;
use crate::DecError;
use faer::sparse::{SparseColMat, Triplet};
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;

/// Marker for "no twin" (boundary halfedge).
const NONE: usize = usize::MAX;

/// A triangulation of the mesh's vertex set described only by edge lengths
/// (a Δ-complex: after flips two edges may join the same vertex pair and a
/// face may use a vertex twice).
///
/// Halfedges `3f, 3f+1, 3f+2` form face `f` in order; halfedge `h` goes from
/// `tail(h)` to `tail(next(h))`; the corner opposite `h` is `tail(prev(h))`.
#[derive(Clone, Debug)]
pub struct IntrinsicTriangulation {
    n_vertices: usize,
    /// Tail vertex of each halfedge (`3·n_faces`).
    tail: Vec<u32>,
    /// Opposite halfedge, `NONE` on the boundary (`3·n_faces`).
    twin: Vec<usize>,
    /// Edge id of each halfedge (`3·n_faces`).
    edge: Vec<usize>,
    /// One halfedge of each edge (`n_edges`).
    edge_halfedge: Vec<usize>,
    /// Intrinsic length of each edge (`n_edges`).
    length: Vec<f64>,
}

#[inline]
fn next(h: usize) -> usize {
    3 * (h / 3) + (h % 3 + 1) % 3
}

#[inline]
fn prev(h: usize) -> usize {
    3 * (h / 3) + (h % 3 + 2) % 3
}

/// Area of a triangle from its edge lengths (Kahan's stable Heron formula);
/// 0 when the lengths violate the triangle inequality by round-off.
pub fn triangle_area_from_lengths(a: f64, b: f64, c: f64) -> f64 {
    let mut s = [a, b, c];
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if p > 0.0 && p.is_finite() {
        0.25 * p.sqrt()
    } else {
        0.0
    }
}

/// Cotangent of the angle opposite side `a` in a triangle with sides `a, b,
/// c`: `(b² + c² − a²) / (4·area)`; 0 for a degenerate triangle (the same
/// convention as [`triangle_cotangents`](crate::cotan_laplacian::triangle_cotangents)).
pub fn cot_from_lengths(a: f64, b: f64, c: f64) -> f64 {
    let area = triangle_area_from_lengths(a, b, c);
    if area > 0.0 {
        (b * b + c * c - a * a) / (4.0 * area)
    } else {
        0.0
    }
}

impl IntrinsicTriangulation {
    /// The mesh's own triangulation with Euclidean edge lengths.
    ///
    /// # Errors
    /// As [`validate_mesh`](crate::validate_mesh);
    /// [`DecError::RepeatedVertexInFace`], [`DecError::NonManifoldEdge`],
    /// [`DecError::InconsistentOrientation`] (halfedge twins need opposite
    /// directions).
    ///
    /// # Performance
    /// O(n_vertices + n_faces) expected.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, DecError> {
        let uses = edge_uses(mesh)?;
        let nh = 3 * mesh.n_faces();
        let mut tail = vec![0u32; nh];
        for (f, tri) in mesh.faces.iter().enumerate() {
            for c in 0..3 {
                tail[3 * f + c] = tri[c];
            }
        }
        let mut twin = vec![NONE; nh];
        let mut edge = vec![0usize; nh];
        let mut edge_halfedge = Vec::with_capacity(uses.len());
        let mut length = Vec::with_capacity(uses.len());
        // deterministic edge numbering: sort the keys
        let mut keys: Vec<&(u32, u32)> = uses.keys().collect();
        keys.sort_unstable();
        for key in keys {
            let u = &uses[key];
            // halfedge opposite corner c of face f starts at corner c+1
            let hs: Vec<usize> = u.iter().map(|x| 3 * x.face + (x.corner + 1) % 3).collect();
            if u.len() == 2 && u[0].forward == u[1].forward {
                return Err(DecError::InconsistentOrientation {
                    a: key.0,
                    b: key.1,
                    face_a: u[0].face,
                    face_b: u[1].face,
                });
            }
            let e = edge_halfedge.len();
            for &h in &hs {
                edge[h] = e;
            }
            if hs.len() == 2 {
                twin[hs[0]] = hs[1];
                twin[hs[1]] = hs[0];
            }
            edge_halfedge.push(hs[0]);
            let (pa, pb) = (
                mesh.positions[key.0 as usize],
                mesh.positions[key.1 as usize],
            );
            length.push(norm(sub(pa, pb)));
        }
        Ok(Self {
            n_vertices: mesh.n_vertices(),
            tail,
            twin,
            edge,
            edge_halfedge,
            length,
        })
    }

    /// A Δ-complex from explicit halfedge arrays (crate-internal builders such
    /// as the tufted cover): `tail[h]` for the halfedges `3f, 3f+1, 3f+2` of
    /// each face `f`, `twin[h]` (`usize::MAX` on the boundary) and the length
    /// of each halfedge's edge. Edge ids are numbered in order of their first
    /// halfedge; the length is taken from that halfedge.
    ///
    /// The caller guarantees: `tail.len() == twin.len() == len.len()` is a
    /// multiple of 3, `twin` is a fixed-point-free involution on its
    /// non-boundary entries, twins run in opposite directions and every tail
    /// is `< n_vertices` (checked in debug builds).
    pub(crate) fn from_halfedges(
        n_vertices: usize,
        tail: Vec<u32>,
        twin: Vec<usize>,
        len: &[f64],
    ) -> Self {
        let nh = tail.len();
        debug_assert!(nh % 3 == 0 && twin.len() == nh && len.len() == nh);
        let mut edge = vec![NONE; nh];
        let mut edge_halfedge = Vec::with_capacity(nh / 2);
        let mut length = Vec::with_capacity(nh / 2);
        for h in 0..nh {
            if edge[h] != NONE {
                continue;
            }
            let t = twin[h];
            debug_assert!(t == NONE || (t != h && twin[t] == h));
            debug_assert!(t == NONE || tail[t] == tail[next(h)]);
            let e = edge_halfedge.len();
            edge[h] = e;
            if t != NONE {
                edge[t] = e;
            }
            edge_halfedge.push(h);
            length.push(len[h]);
        }
        debug_assert!(tail.iter().all(|&v| (v as usize) < n_vertices));
        Self {
            n_vertices,
            tail,
            twin,
            edge,
            edge_halfedge,
            length,
        }
    }

    /// Number of vertices (unchanged by flips).
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// Number of faces (unchanged by flips).
    pub fn n_faces(&self) -> usize {
        self.tail.len() / 3
    }

    /// Number of edges (unchanged by flips).
    pub fn n_edges(&self) -> usize {
        self.length.len()
    }

    /// Intrinsic edge lengths (`n_edges`).
    pub fn edge_lengths(&self) -> &[f64] {
        &self.length
    }

    /// Whether edge `e` has two incident faces.
    pub fn is_interior_edge(&self, e: usize) -> bool {
        self.twin[self.edge_halfedge[e]] != NONE
    }

    fn len_of(&self, h: usize) -> f64 {
        self.length[self.edge[h]]
    }

    /// Cotangent of the angle opposite halfedge `h` in its face.
    fn cot_opposite(&self, h: usize) -> f64 {
        cot_from_lengths(self.len_of(h), self.len_of(next(h)), self.len_of(prev(h)))
    }

    /// `cot α + cot β` of edge `e` (one term on the boundary): twice the
    /// negated off-diagonal weight it contributes to `W`.
    pub fn cotan_weight_sum(&self, e: usize) -> f64 {
        let h = self.edge_halfedge[e];
        let t = self.twin[h];
        self.cot_opposite(h) + if t == NONE { 0.0 } else { self.cot_opposite(t) }
    }

    /// Whether the angle opposite `h` is degenerate-obtuse (`≥ π` for a
    /// zero-area face whose longest side is `h`).
    fn degenerate_obtuse(&self, h: usize) -> bool {
        let (a, b, c) = (self.len_of(h), self.len_of(next(h)), self.len_of(prev(h)));
        triangle_area_from_lengths(a, b, c) == 0.0 && b * b + c * c - a * a < 0.0
    }

    /// Whether interior edge `e` violates the (intrinsic) Delaunay condition
    /// `cot α + cot β ≥ −tol`, or is the long side of a zero-area face whose
    /// neighbour across `e` has positive area. Edges between two zero-area
    /// faces are never flipped (no flip can help there).
    pub(crate) fn is_non_delaunay(&self, e: usize, tol: f64) -> bool {
        let h = self.edge_halfedge[e];
        let t = self.twin[h];
        if t == NONE || h / 3 == t / 3 {
            return false;
        }
        let area = |h: usize| {
            triangle_area_from_lengths(self.len_of(h), self.len_of(next(h)), self.len_of(prev(h)))
        };
        let (ah, at) = (area(h), area(t));
        if ah == 0.0 && at == 0.0 {
            // a flat collinear quad: flipping cannot create area; leave it
            return false;
        }
        if self.degenerate_obtuse(h) || self.degenerate_obtuse(t) {
            return true;
        }
        self.cotan_weight_sum(e) < -tol
    }

    /// Length of the other diagonal of the quad around interior edge `e`
    /// (unfold both triangles into the plane).
    fn flipped_length(&self, e: usize) -> f64 {
        let h0 = self.edge_halfedge[e];
        let t0 = self.twin[h0];
        // face (a, b, c) on h0 = a→b, face (b, a, d) on t0 = b→a
        let l_ab = self.len_of(h0);
        let (l_bc, l_ca) = (self.len_of(next(h0)), self.len_of(prev(h0)));
        let (l_ad, l_db) = (self.len_of(next(t0)), self.len_of(prev(t0)));
        let cx = (l_ab * l_ab + l_ca * l_ca - l_bc * l_bc) / (2.0 * l_ab);
        let cy = (l_ca * l_ca - cx * cx).max(0.0).sqrt();
        let dx = (l_ab * l_ab + l_ad * l_ad - l_db * l_db) / (2.0 * l_ab);
        let dy = -(l_ad * l_ad - dx * dx).max(0.0).sqrt();
        (cx - dx).hypot(cy - dy)
    }

    /// Flips interior edge `e` to the other diagonal of its quad.
    ///
    /// # Panics
    /// If `e` is a boundary edge or both its sides lie in the same face.
    pub(crate) fn flip(&mut self, e: usize) {
        let h0 = self.edge_halfedge[e];
        let t0 = self.twin[h0];
        assert!(t0 != NONE && h0 / 3 != t0 / 3, "edge {e} is not flippable");
        let new_len = self.flipped_length(e);
        let (f0, f1) = (h0 / 3, t0 / 3);
        let (h1, h2) = (next(h0), prev(h0)); // b→c, c→a
        let (t1, t2) = (next(t0), prev(t0)); // a→d, d→b
        let c = self.tail[h2];
        let d = self.tail[t2];
        // New faces: f0 = (c→d, d→b, b→c), f1 = (d→c, c→a, a→d).
        let moves = [
            (t2, 3 * f0 + 1),
            (h1, 3 * f0 + 2),
            (h2, 3 * f1 + 1),
            (t1, 3 * f1 + 2),
        ];
        let relocate = |h: usize| moves.iter().find(|m| m.0 == h).map_or(h, |m| m.1);
        let saved: Vec<(u32, usize, usize)> = moves
            .iter()
            .map(|&(old, _)| (self.tail[old], self.edge[old], self.twin[old]))
            .collect();
        for (&(_, new), &(tail, edge, twin)) in moves.iter().zip(&saved) {
            self.tail[new] = tail;
            self.edge[new] = edge;
            self.edge_halfedge[edge] = new;
            let tw = if twin == NONE { NONE } else { relocate(twin) };
            self.twin[new] = tw;
            if tw != NONE {
                self.twin[tw] = new;
            }
        }
        let (n0, n1) = (3 * f0, 3 * f1);
        self.tail[n0] = c;
        self.tail[n1] = d;
        self.edge[n0] = e;
        self.edge[n1] = e;
        self.twin[n0] = n1;
        self.twin[n1] = n0;
        self.edge_halfedge[e] = n0;
        self.length[e] = new_len;
    }

    /// The four outer edges of the quad around interior edge `e`.
    pub(crate) fn quad_edges(&self, e: usize) -> [usize; 4] {
        let h = self.edge_halfedge[e];
        let t = self.twin[h];
        [
            self.edge[next(h)],
            self.edge[prev(h)],
            self.edge[next(t)],
            self.edge[prev(t)],
        ]
    }

    /// Cotangent stiffness matrix `W` of this triangulation
    /// (`n_vertices × n_vertices`, same sign convention as
    /// [`cotan_laplacian`](fn@crate::cotan_laplacian); degenerate faces add 0).
    ///
    /// # Performance
    /// O(n_faces).
    pub fn cotan_laplacian(&self) -> SparseColMat<usize, f64> {
        self.scaled_cotan_laplacian(1.0)
    }

    /// `scale ×` [`cotan_laplacian`](Self::cotan_laplacian), scaled per
    /// triplet (exact for powers of two).
    pub(crate) fn scaled_cotan_laplacian(&self, scale: f64) -> SparseColMat<usize, f64> {
        let n = self.n_vertices;
        let mut trip = Vec::with_capacity(4 * self.tail.len());
        for h in 0..self.tail.len() {
            let w = scale * 0.5 * self.cot_opposite(h);
            let (i, j) = (self.tail[h] as usize, self.tail[next(h)] as usize);
            trip.push(Triplet::new(i, j, -w));
            trip.push(Triplet::new(j, i, -w));
            trip.push(Triplet::new(i, i, w));
            trip.push(Triplet::new(j, j, w));
        }
        crate::assembly::csc_from_triplets(n, n, &trip)
    }

    /// Lumped (barycentric) mass of this triangulation, `n_vertices` entries:
    /// a third of each intrinsic face area (Heron) to each corner. Same total
    /// as the extrinsic [`lumped_mass`](fn@crate::lumped_mass) up to round-off.
    pub fn lumped_mass(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.n_vertices];
        for f in 0..self.n_faces() {
            let h = 3 * f;
            let a =
                triangle_area_from_lengths(self.len_of(h), self.len_of(h + 1), self.len_of(h + 2));
            for c in 0..3 {
                m[self.tail[h + c] as usize] += a / 3.0;
            }
        }
        m
    }

    /// The (non-zero) off-diagonal weight `½(cot α + cot β)` of each edge.
    pub fn edge_weights(&self) -> Vec<f64> {
        (0..self.n_edges())
            .map(|e| 0.5 * self.cotan_weight_sum(e))
            .collect()
    }
}
