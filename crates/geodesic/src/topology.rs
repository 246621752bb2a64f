//! Half-edge connectivity and per-half-edge planar frames shared by the
//! geodesic solvers.
//!
//! Half-edge `h = 3·f + i` of face `f = [a, b, c]` runs from corner `i` to
//! corner `i + 1 (mod 3)`; the corner `i + 2` is its opposite vertex. Each
//! half-edge carries a planar frame: `from(h)` at the origin, `to(h)` at
//! `(ℓ_h, 0)` and the opposite vertex at `opp2d[h] = (x, y)` with `y ≥ 0`, so
//! face `f` lies in the upper half-plane of its own half-edges' frames.

use crate::error::GeodesicError;
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;
use std::collections::HashMap;

/// Marker for "no twin" (boundary or non-manifold edge).
pub(crate) const NONE: u32 = u32::MAX;

/// Connectivity, edge lengths, corner angles and planar frames of a mesh.
#[derive(Clone, Debug)]
pub(crate) struct Topology {
    /// Number of vertices.
    pub n_vertices: usize,
    /// Face corners (copied from the mesh).
    pub faces: Vec<[u32; 3]>,
    /// `twin[h]`: the half-edge of the neighbouring face on the same edge,
    /// or [`NONE`] on boundary / non-manifold edges. `3·n_faces` entries.
    pub twin: Vec<u32>,
    /// Length of every half-edge.
    pub len: Vec<f64>,
    /// Opposite vertex of every half-edge in that half-edge's frame (`y ≥ 0`).
    pub opp2d: Vec<[f64; 2]>,
    /// CSR offsets into [`Topology::vertex_corners`], `n_vertices + 1` entries.
    pub vertex_corner_offsets: Vec<u32>,
    /// Corners `3·f + i` incident to each vertex.
    pub vertex_corners: Vec<u32>,
    /// CSR offsets into [`Topology::neighbors`], `n_vertices + 1` entries.
    pub neighbor_offsets: Vec<u32>,
    /// Edge-adjacent vertices with the edge length, per vertex.
    pub neighbors: Vec<(u32, f64)>,
    /// `true` for vertices where shortest paths may bend (pseudo-sources of
    /// the exact method): interior angle sum ≥ 2π (saddles and flat
    /// vertices), boundary vertices with angle sum ≥ π, and vertices on
    /// non-manifold edges.
    pub is_pseudo: Vec<bool>,
    /// Mean edge length (each undirected edge once).
    pub mean_edge: f64,
    /// Interior angle at every corner `3·f + i` (radians).
    pub corner_angle: Vec<f64>,
    /// Sum of corner angles at every vertex (radians).
    pub angle_sum: Vec<f64>,
    /// `true` for interior vertices whose fan is a single consistently
    /// oriented cycle (the exact method restricts pseudo-source windows to
    /// the shadow cone there).
    pub regular_fan: Vec<bool>,
}

impl Topology {
    /// Builds the connectivity. Cost O(n_faces) expected (one hash map).
    ///
    /// # Errors
    /// [`GeodesicError::Empty`] without faces, [`GeodesicError::IndexOutOfRange`]
    /// for a bad face index, [`GeodesicError::NonFinite`] for NaN positions and
    /// [`GeodesicError::DegenerateMesh`] for repeated corners or zero-length edges.
    pub fn new(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        let n = mesh.n_vertices();
        let nf = mesh.n_faces();
        if nf == 0 || n == 0 {
            return Err(GeodesicError::Empty { what: "mesh faces" });
        }
        if mesh.positions.iter().flatten().any(|x| !x.is_finite()) {
            return Err(GeodesicError::NonFinite {
                what: "mesh positions",
            });
        }
        for f in &mesh.faces {
            for &v in f {
                if v as usize >= n {
                    return Err(GeodesicError::IndexOutOfRange {
                        what: "face corner",
                        index: v as usize,
                        bound: n,
                    });
                }
            }
            if f[0] == f[1] || f[1] == f[2] || f[0] == f[2] {
                return Err(GeodesicError::DegenerateMesh {
                    reason: "face with a repeated vertex",
                });
            }
        }
        let faces = mesh.faces.clone();
        let nh = 3 * nf;
        let mut len = vec![0.0; nh];
        let mut opp2d = vec![[0.0; 2]; nh];
        let mut angle_sum = vec![0.0; n];
        let mut corner_angle = vec![0.0; nh];
        for (fi, f) in faces.iter().enumerate() {
            let p = f.map(|v| mesh.positions[v as usize]);
            let l = [
                norm(sub(p[1], p[0])),
                norm(sub(p[2], p[1])),
                norm(sub(p[0], p[2])),
            ];
            if l.iter().any(|&x| x <= 0.0 || !x.is_finite()) {
                return Err(GeodesicError::DegenerateMesh {
                    reason: "zero-length edge",
                });
            }
            for i in 0..3 {
                let h = 3 * fi + i;
                let lh = l[i];
                // a = |opp - from|, b = |opp - to|
                let a = l[(i + 2) % 3];
                let b = l[(i + 1) % 3];
                let x = (lh * lh + a * a - b * b) / (2.0 * lh);
                let y = (a * a - x * x).max(0.0).sqrt();
                len[h] = lh;
                opp2d[h] = [x, y];
                // angle at corner i (between edges to i+1 and to i+2)
                let (e_next, e_prev, e_opp) = (l[i], l[(i + 2) % 3], l[(i + 1) % 3]);
                let c = ((e_next * e_next + e_prev * e_prev - e_opp * e_opp)
                    / (2.0 * e_next * e_prev))
                    .clamp(-1.0, 1.0);
                angle_sum[f[i] as usize] += c.acos();
                corner_angle[h] = c.acos();
            }
        }
        // twins
        let mut by_edge: HashMap<(u32, u32), Vec<u32>> = HashMap::with_capacity(nh);
        for (fi, f) in faces.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (f[i], f[(i + 1) % 3]);
                by_edge
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push((3 * fi + i) as u32);
            }
        }
        let mut twin = vec![NONE; nh];
        let mut boundary = vec![false; n];
        let mut nonmanifold = vec![false; n];
        let mut n_edges = 0usize;
        let mut nbr_lists: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
        for (&(a, b), hs) in &by_edge {
            let l = len[hs[0] as usize];
            n_edges += 1;
            nbr_lists[a as usize].push((b, l));
            nbr_lists[b as usize].push((a, l));
            match hs.len() {
                2 => {
                    twin[hs[0] as usize] = hs[1];
                    twin[hs[1] as usize] = hs[0];
                }
                1 => {
                    boundary[a as usize] = true;
                    boundary[b as usize] = true;
                }
                _ => {
                    nonmanifold[a as usize] = true;
                    nonmanifold[b as usize] = true;
                }
            }
        }
        // vertex -> corners CSR
        let mut counts = vec![0u32; n + 1];
        for f in &faces {
            for &v in f {
                counts[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut vertex_corners = vec![0u32; 3 * nf];
        for (fi, f) in faces.iter().enumerate() {
            for (i, &v) in f.iter().enumerate() {
                vertex_corners[fill[v as usize] as usize] = (3 * fi + i) as u32;
                fill[v as usize] += 1;
            }
        }
        let mut neighbor_offsets = vec![0u32; n + 1];
        let mut neighbors = Vec::with_capacity(2 * n_edges);
        for (v, list) in nbr_lists.iter_mut().enumerate() {
            list.sort_by_key(|e| e.0);
            neighbors.extend_from_slice(list);
            neighbor_offsets[v + 1] = neighbors.len() as u32;
        }
        // deterministic summation order (half-edge order, each edge once)
        let edge_len_sum: f64 = (0..nh)
            .filter(|&h| twin[h] == NONE || (h as u32) < twin[h])
            .map(|h| len[h])
            .sum();
        let n_counted = (0..nh)
            .filter(|&h| twin[h] == NONE || (h as u32) < twin[h])
            .count();
        let two_pi = 2.0 * std::f64::consts::PI;
        let eps = 1e-9;
        let is_pseudo = (0..n)
            .map(|v| {
                nonmanifold[v]
                    || if boundary[v] {
                        angle_sum[v] >= std::f64::consts::PI - eps
                    } else {
                        angle_sum[v] >= two_pi - eps
                    }
            })
            .collect();
        let mut topo = Self {
            n_vertices: n,
            faces,
            twin,
            len,
            opp2d,
            vertex_corner_offsets: counts,
            vertex_corners,
            neighbor_offsets,
            neighbors,
            is_pseudo,
            mean_edge: edge_len_sum / n_counted as f64,
            corner_angle,
            angle_sum,
            regular_fan: Vec::new(),
        };
        topo.regular_fan = (0..n)
            .map(|v| {
                !boundary[v] && !nonmanifold[v] && {
                    let cs = topo.corners(v);
                    !cs.is_empty()
                        && topo
                            .fan_ccw(cs[0] as usize)
                            .is_some_and(|fan| fan.len() == cs.len())
                }
            })
            .collect();
        Ok(topo)
    }

    /// Corner after corner `c` counter-clockwise around its vertex: the
    /// corner of the same vertex in the face across the edge `v → prev`.
    /// `None` at a boundary or where the orientation is inconsistent.
    #[inline]
    pub fn rotate_ccw(&self, c: usize) -> Option<usize> {
        let (f, i) = (c / 3, c % 3);
        let v = self.faces[f][i];
        let incoming = 3 * f + (i + 2) % 3; // prev → v
        let g = self.twin[incoming];
        if g == NONE {
            return None;
        }
        let g = g as usize;
        // the twin must leave v (consistent orientation)
        (self.from(g) == v).then_some(g)
    }

    /// The cyclic fan of corners around the vertex of corner `c`, starting
    /// at `c` and going counter-clockwise; `None` unless it closes up.
    pub fn fan_ccw(&self, c: usize) -> Option<Vec<usize>> {
        let v = self.faces[c / 3][c % 3] as usize;
        let limit = self.corners(v).len();
        let mut fan = vec![c];
        let mut cur = c;
        loop {
            cur = self.rotate_ccw(cur)?;
            if cur == c {
                return Some(fan);
            }
            if fan.len() >= limit {
                return None;
            }
            fan.push(cur);
        }
    }

    /// Start vertex of half-edge `h`.
    #[inline]
    pub fn from(&self, h: usize) -> u32 {
        self.faces[h / 3][h % 3]
    }

    /// End vertex of half-edge `h`.
    #[inline]
    pub fn to(&self, h: usize) -> u32 {
        self.faces[h / 3][(h % 3 + 1) % 3]
    }

    /// Vertex opposite half-edge `h` in its face.
    #[inline]
    pub fn opp(&self, h: usize) -> u32 {
        self.faces[h / 3][(h % 3 + 2) % 3]
    }

    /// Corners (`3·f + i`) incident to vertex `v`.
    #[inline]
    pub fn corners(&self, v: usize) -> &[u32] {
        let (a, b) = (
            self.vertex_corner_offsets[v] as usize,
            self.vertex_corner_offsets[v + 1] as usize,
        );
        &self.vertex_corners[a..b]
    }

    /// Edge neighbours of vertex `v` with edge lengths.
    #[inline]
    pub fn neighbors(&self, v: usize) -> &[(u32, f64)] {
        let (a, b) = (
            self.neighbor_offsets[v] as usize,
            self.neighbor_offsets[v + 1] as usize,
        );
        &self.neighbors[a..b]
    }
}

/// Checks a source list: non-empty, every index `< n`.
pub(crate) fn check_sources(sources: &[u32], n: usize) -> Result<(), GeodesicError> {
    if sources.is_empty() {
        return Err(GeodesicError::Empty {
            what: "geodesic sources",
        });
    }
    if let Some(&s) = sources.iter().find(|&&s| s as usize >= n) {
        return Err(GeodesicError::IndexOutOfRange {
            what: "geodesic source",
            index: s as usize,
            bound: n,
        });
    }
    Ok(())
}
