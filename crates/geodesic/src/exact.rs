//! Exact polyhedral geodesic distances by window propagation (the improved
//! Chen–Han algorithm, Xin & Wang 2009, with rigorous filters).
//!
//! # Method
//! A *window* is an interval `[b0, b1]` of a half-edge `h` together with the
//! planar unfolding `s = (s_x, s_y)`, `s_y ≤ 0`, of the (pseudo-)source it is
//! lit from and that source's geodesic distance `σ`, in the frame of `h`
//! (see the `topology` module). The distance it certifies at a point `P` of
//! the interval is `σ + |s − P|`. Windows are processed in increasing order
//! of their minimum distance and propagated through the face of `h`,
//! producing at most two children on the other two edges. Vertices where
//! shortest paths may bend (saddles, flat vertices, non-convex boundary
//! vertices) become *pseudo-sources* that emit windows over their whole
//! one-ring when their distance improves; windows of an outdated
//! pseudo-source distance are discarded ("birth time").
//!
//! Pruning (each rule only drops windows that are *strictly* dominated by a
//! realised path, so the result is exact up to the tolerance `1e-11` relative):
//! - *one angle, one split*: of the windows on an edge that see the opposite
//!   vertex `v`, the one with the shortest distance to `v` splits freely; a
//!   worse window loses the part of its rays that would cross the best
//!   path's last segment into `v`;
//! - *vertex filter*: a window is dropped if for a vertex `q` of its face,
//!   of its parent face, or of its edge, `d(q) + |qP| < σ + |sP|` for **every**
//!   `P` of the interval. The minimum of `|sP| − |qP|` over the interval is
//!   computed exactly (endpoint or the line through `q` and `s`).
//!
//! After a full run, a Dijkstra relaxation over the edges checks the
//! triangle inequality `d(u) ≤ d(v) + ℓ(u, v)`; [`ExactInfo::relaxed_vertices`]
//! counts vertices it had to lower (zero on every mesh tested; if it is not
//! zero the result is still a finite upper bound).

use super::radix_heap::RadixHeap;
use super::topology::{check_sources, Topology, NONE};
use crate::error::GeodesicError;
use mesh_io::TriMesh;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Relative tolerance of all strict comparisons (pruning, improvements).
const TOL_REL: f64 = 1e-11;
/// Relative width (of the edge length) below which a window is dropped.
const MIN_WIDTH: f64 = 1e-12;
/// Relative distance (of the edge length) at which a window end touches a vertex.
const ENDPOINT_EPS: f64 = 1e-10;

/// Counters of one exact run (diagnostics, not part of the result).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExactInfo {
    /// Windows pushed on the queue.
    pub windows_created: usize,
    /// Windows popped and propagated through a face.
    pub windows_propagated: usize,
    /// Pseudo-source (and source) expansions.
    pub pseudo_expansions: usize,
    /// Vertices whose distance the final edge relaxation had to lower by more
    /// than the tolerance (0 = the window propagation was self-consistent).
    pub relaxed_vertices: usize,
}

/// Reusable exact geodesic solver on one mesh (connectivity and planar
/// frames precomputed once; every query is independent and `&self`, so rows
/// can be computed in parallel).
///
/// # Performance
/// Construction O(n_faces). A full single-source query is typically
/// O(n^1.5) windows (worst case quadratic), ~O(n) memory per query.
///
/// # Example
/// ```
/// use geodesic::ExactGeodesic;
/// let mesh = mesh_gen::grid(4, 4, 1.0, 1.0); // flat unit square
/// let solver = ExactGeodesic::new(&mesh).unwrap();
/// let d = solver.distances(&[0]).unwrap();
/// // the far corner (4, 4) is at Euclidean distance √2 on a flat mesh
/// assert!((d[24] - 2f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct ExactGeodesic {
    topo: Topology,
}

impl ExactGeodesic {
    /// Precomputes connectivity and frames.
    ///
    /// # Errors
    /// Empty mesh, out-of-range or repeated face corners, NaN positions,
    /// zero-length edges ([`GeodesicError`]).
    pub fn new(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Ok(Self {
            topo: Topology::new(mesh)?,
        })
    }

    /// Number of vertices `n` of the mesh.
    pub fn n_vertices(&self) -> usize {
        self.topo.n_vertices
    }

    /// Exact geodesic distance from the nearest of `sources` to every vertex
    /// (`n` entries; `+∞` only for vertices in components without a source).
    ///
    /// # Errors
    /// Empty `sources` or an index `≥ n`.
    pub fn distances(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        self.distances_with_info(sources).map(|(d, _)| d)
    }

    /// [`ExactGeodesic::distances`] plus run counters.
    ///
    /// # Errors
    /// As [`ExactGeodesic::distances`].
    pub fn distances_with_info(
        &self,
        sources: &[u32],
    ) -> Result<(Vec<f64>, ExactInfo), GeodesicError> {
        check_sources(sources, self.topo.n_vertices)?;
        let mut run = Run::new(&self.topo, sources, false);
        run.propagate(&mut Stop::Never);
        let relaxed = relax_edges(&self.topo, &mut run.dist);
        run.info.relaxed_vertices = relaxed;
        Ok((run.dist, run.info))
    }

    /// Reference mode for tests: as [`ExactGeodesic::distances_with_info`]
    /// but pseudo-sources emit windows over their whole one-ring instead of
    /// only their shadow cone (slower, simpler, same result).
    #[doc(hidden)]
    pub fn distances_full_fan(
        &self,
        sources: &[u32],
    ) -> Result<(Vec<f64>, ExactInfo), GeodesicError> {
        check_sources(sources, self.topo.n_vertices)?;
        let mut run = Run::new(&self.topo, sources, true);
        run.propagate(&mut Stop::Never);
        run.info.relaxed_vertices = relax_edges(&self.topo, &mut run.dist);
        Ok((run.dist, run.info))
    }

    /// Distances exact for every vertex with geodesic distance `≤ radius`;
    /// farther vertices hold an upper bound `> radius` or `+∞`. Stops the
    /// propagation at `radius`, so the cost scales with the area of the ball.
    ///
    /// # Errors
    /// As [`ExactGeodesic::distances`], or a NaN `radius`.
    pub fn distances_within(
        &self,
        sources: &[u32],
        radius: f64,
    ) -> Result<Vec<f64>, GeodesicError> {
        check_sources(sources, self.topo.n_vertices)?;
        if radius.is_nan() {
            return Err(GeodesicError::NonFinite { what: "radius" });
        }
        let mut run = Run::new(&self.topo, sources, false);
        run.propagate(&mut Stop::Radius(radius));
        Ok(run.dist)
    }

    /// Exact distance from the nearest of `sources` to each of `targets`
    /// (one entry per target, in order). Stops as soon as every target is
    /// settled, so the cost scales with the area of the ball that reaches
    /// the farthest target.
    ///
    /// # Errors
    /// As [`ExactGeodesic::distances`], or a target `≥ n`.
    pub fn distances_to(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, GeodesicError> {
        self.distances_to_within(sources, targets, f64::INFINITY)
            .map(|d| d.into_iter().map(|d| d.unwrap_or(f64::INFINITY)).collect())
    }

    /// As [`ExactGeodesic::distances_to`], but the propagation also stops
    /// at `radius`: `Some(d)` (exact) for every target with `d ≤ radius`,
    /// `None` for the others. The cost is bounded by the area of the ball
    /// of that radius, whatever the targets.
    ///
    /// # Errors
    /// As [`ExactGeodesic::distances_to`], or a NaN `radius`.
    pub fn distances_to_within(
        &self,
        sources: &[u32],
        targets: &[u32],
        radius: f64,
    ) -> Result<Vec<Option<f64>>, GeodesicError> {
        check_sources(sources, self.topo.n_vertices)?;
        if radius.is_nan() {
            return Err(GeodesicError::NonFinite { what: "radius" });
        }
        if let Some(&t) = targets
            .iter()
            .find(|&&t| t as usize >= self.topo.n_vertices)
        {
            return Err(GeodesicError::IndexOutOfRange {
                what: "geodesic target",
                index: t as usize,
                bound: self.topo.n_vertices,
            });
        }
        let mut run = Run::new(&self.topo, sources, false);
        let mut unsettled: Vec<u32> = targets.to_vec();
        unsettled.sort_unstable();
        unsettled.dedup();
        run.propagate(&mut Stop::Targets(unsettled, radius));
        // Every distance ≤ the last key popped (> radius when the radius
        // stopped it) is final.
        Ok(targets
            .iter()
            .map(|&t| {
                let d = run.dist[t as usize];
                (d <= radius || radius == f64::INFINITY).then_some(d)
            })
            .collect())
    }
}

/// One-off exact geodesic distances from `sources` (see [`ExactGeodesic`]).
///
/// # Errors
/// As [`ExactGeodesic::new`] and [`ExactGeodesic::distances`].
pub fn exact_geodesic_distances(
    mesh: &TriMesh,
    sources: &[u32],
) -> Result<Vec<f64>, GeodesicError> {
    ExactGeodesic::new(mesh)?.distances(sources)
}

enum Stop {
    Never,
    Radius(f64),
    /// Until every listed target is settled or the radius is passed.
    Targets(Vec<u32>, f64),
}

#[derive(Clone, Copy, Debug)]
struct Window {
    he: u32,
    b0: f64,
    b1: f64,
    s: [f64; 2],
    sigma: f64,
    pseudo: u32,
    birth: u32,
    level: u32,
}

enum Kind {
    Vertex {
        v: u32,
        birth: u32,
    },
    /// Slot in the window arena.
    Window(u32),
}

#[inline]
fn sub2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
#[inline]
fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
#[inline]
fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
#[inline]
fn len2(a: [f64; 2]) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// `sqrt(x² + y²)` without `hypot`'s overflow guard (coordinates here are
/// mesh-sized, far from overflow) — several times faster.
#[inline]
fn hyp(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// Distance from `s` to the segment `[b0, b1]` of the x-axis.
#[inline]
fn dist_to_interval(s: [f64; 2], b0: f64, b1: f64) -> f64 {
    let x = s[0].clamp(b0, b1);
    hyp(s[0] - x, s[1])
}

/// Is `σ + min_{P ∈ [b0, b1] × {0}} (|s − P| − |q − P|) > bound`?
///
/// Exact test with early exits: the minimum is attained at an endpoint or,
/// when `s` is closer to the axis than `q` (both reflected below it), at the
/// point where the line from `q` through `s` meets the axis, with value
/// `−|s − q|`.
#[inline]
fn exceeds_everywhere(sigma: f64, s: [f64; 2], q: [f64; 2], b0: f64, b1: f64, bound: f64) -> bool {
    let fa = hyp(s[0] - b0, s[1]) - hyp(q[0] - b0, q[1]);
    if sigma + fa <= bound {
        return false;
    }
    let fb = hyp(s[0] - b1, s[1]) - hyp(q[0] - b1, q[1]);
    if sigma + fb <= bound {
        return false;
    }
    let (sy, qy) = (s[1].abs(), q[1].abs());
    if sy < qy {
        let lambda = qy / (qy - sy);
        let x = q[0] + lambda * (s[0] - q[0]);
        if x >= b0 && x <= b1 && sigma - hyp(s[0] - q[0], sy - qy) <= bound {
            return false;
        }
    }
    true
}

/// Point where the ray from `s` through `(c, 0)` meets the segment `p → q`
/// (clamped to the segment).
#[inline]
fn ray_hit(s: [f64; 2], c: f64, p: [f64; 2], q: [f64; 2]) -> [f64; 2] {
    let d = [c - s[0], -s[1]];
    let pq = sub2(q, p);
    let den = cross2(d, pq);
    let t = if den.abs() > 0.0 {
        (cross2(d, sub2(s, p)) / den).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let t = if t.is_finite() { t } else { 0.0 };
    [p[0] + t * pq[0], p[1] + t * pq[1]]
}

struct Run<'a> {
    t: &'a Topology,
    dist: Vec<f64>,
    birth: Vec<u32>,
    /// Per half-edge: best distance to the opposite vertex through this edge
    /// and where that path crosses the edge (x in the half-edge frame).
    split: Vec<(f64, f64)>,
    /// Per vertex: the corner through which its best path arrives and the
    /// angle of the back-direction inside that corner (from the edge
    /// `v → next`), or `NONE` when unknown (sources).
    entry: Vec<(u32, f64)>,
    heap: RadixHeap<Kind>,
    /// Arena of queued windows (slots are recycled when popped).
    windows: Vec<Window>,
    free: Vec<u32>,
    info: ExactInfo,
    tol_abs: f64,
    /// Emit pseudo-source windows over the whole one-ring (reference mode).
    full_fan: bool,
}

impl<'a> Run<'a> {
    fn new(t: &'a Topology, sources: &[u32], full_fan: bool) -> Self {
        let mut run = Self {
            t,
            dist: vec![f64::INFINITY; t.n_vertices],
            birth: vec![0; t.n_vertices],
            split: vec![(f64::INFINITY, 0.0); t.len.len()],
            entry: vec![(NONE, 0.0); t.n_vertices],
            heap: RadixHeap::new(),
            windows: Vec::new(),
            free: Vec::new(),
            info: ExactInfo::default(),
            tol_abs: TOL_REL * t.mean_edge,
            full_fan,
        };
        for &s in sources {
            let s = s as usize;
            if run.dist[s] > 0.0 {
                run.dist[s] = 0.0;
                run.birth[s] += 1;
                run.heap.push(
                    0.0,
                    Kind::Vertex {
                        v: s as u32,
                        birth: run.birth[s],
                    },
                );
            }
        }
        run
    }

    #[inline]
    fn tol(&self, d: f64) -> f64 {
        TOL_REL * d + self.tol_abs
    }

    /// Lowers `dist[v]` to `d` if that is a real improvement (recording the
    /// arrival corner and back-direction angle); re-expands pseudo-sources.
    fn update_vertex(&mut self, v: u32, d: f64, entry: (u32, f64)) {
        let vi = v as usize;
        let old = self.dist[vi];
        if d < old - self.tol(d) || (old.is_infinite() && d.is_finite()) {
            self.dist[vi] = d;
            self.entry[vi] = entry;
            if self.t.is_pseudo[vi] {
                self.birth[vi] += 1;
                self.heap.push(
                    d,
                    Kind::Vertex {
                        v,
                        birth: self.birth[vi],
                    },
                );
            }
        }
    }

    fn propagate(&mut self, stop: &mut Stop) {
        let mut pops = 0usize;
        while let Some((key, kind)) = self.heap.pop() {
            match stop {
                Stop::Never => {}
                Stop::Radius(r) => {
                    if key > *r {
                        break;
                    }
                }
                Stop::Targets(unsettled, r) => {
                    if key > *r {
                        break;
                    }
                    pops += 1;
                    if pops % 16 == 1 {
                        let dist = &self.dist;
                        unsettled.retain(|&t| dist[t as usize] > key);
                        if unsettled.is_empty() {
                            break;
                        }
                    }
                }
            }
            match kind {
                Kind::Vertex { v, birth } => {
                    if self.birth[v as usize] == birth {
                        self.expand_vertex(v);
                    }
                }
                Kind::Window(slot) => {
                    let w = self.windows[slot as usize];
                    self.free.push(slot);
                    if self.birth[w.pseudo as usize] == w.birth
                        && (w.level as usize) <= self.t.faces.len()
                    {
                        self.propagate_window(&w);
                    }
                }
            }
        }
    }

    /// Emits windows from (pseudo-)source `v` on every edge opposite `v`.
    fn expand_vertex(&mut self, v: u32) {
        self.info.pseudo_expansions += 1;
        let t = self.t;
        let d = self.dist[v as usize];
        let birth = self.birth[v as usize];
        let corners: Vec<usize> = match self.shadow_corners(v) {
            Some(cs) => cs,
            None => t.corners(v as usize).iter().map(|&c| c as usize).collect(),
        };
        // one-ring neighbours along the incident edges (all of them: cheap
        // upper bounds)
        for &c in t.corners(v as usize) {
            let c = c as usize;
            let (f, i) = (c / 3, c % 3);
            let h = 3 * f + (i + 1) % 3;
            let cu = 3 * f + (i + 1) % 3; // corner of from(h): back-direction along u → prev = v
            let cw = 3 * f + (i + 2) % 3; // corner of to(h): back-direction along w → next = v
            self.update_vertex(t.from(h), d + t.len[c], (cu as u32, t.corner_angle[cu]));
            self.update_vertex(t.to(h), d + t.len[cw], (cw as u32, 0.0));
        }
        for c in corners {
            let (f, i) = (c / 3, c % 3);
            let h = 3 * f + (i + 1) % 3; // the edge opposite corner i
            let g = t.twin[h];
            if g == NONE {
                continue;
            }
            let g = g as usize;
            let lh = t.len[h];
            let vp = t.opp2d[h];
            let (a, b) = if t.from(g) == t.to(h) {
                ([lh, 0.0], [0.0, 0.0])
            } else {
                ([0.0, 0.0], [lh, 0.0])
            };
            let u = [(b[0] - a[0]) / lh, 0.0];
            let rel = sub2(vp, a);
            let s = [dot2(rel, u), -cross2(u, rel).abs()];
            let w = Window {
                he: g as u32,
                b0: 0.0,
                b1: t.len[g],
                s,
                sigma: d,
                pseudo: v,
                birth,
                level: 0,
            };
            self.push_window(w, (v, s));
        }
    }

    /// Corners of `v` whose angular range meets the shadow cone
    /// `[π, Θ − π]` (ccw from the back-direction of the best path into `v`):
    /// only there can shortest paths bend at `v`. `None` = use all corners
    /// (sources, boundary or irregular fans, reference mode).
    fn shadow_corners(&self, v: u32) -> Option<Vec<usize>> {
        let t = self.t;
        let vi = v as usize;
        let (c0, alpha) = self.entry[vi];
        if self.full_fan || c0 == NONE || !t.regular_fan[vi] {
            return None;
        }
        let theta = t.angle_sum[vi];
        let margin = 1e-9;
        let lo = std::f64::consts::PI - margin;
        let hi = theta - std::f64::consts::PI + margin;
        let fan = t.fan_ccw(c0 as usize)?;
        let mut start = -alpha;
        let mut out = Vec::new();
        for c in fan {
            let end = start + t.corner_angle[c];
            if end >= lo && start <= hi {
                out.push(c);
            }
            start = end;
        }
        Some(out)
    }

    /// Is window `w` strictly dominated at every point by vertex `q` at
    /// frame position `qp`?
    #[inline]
    fn dominated_by(&self, w: &Window, q: u32, qp: [f64; 2]) -> bool {
        let dq = self.dist[q as usize];
        if !dq.is_finite() {
            return false;
        }
        exceeds_everywhere(w.sigma, w.s, qp, w.b0, w.b1, dq + self.tol(dq))
    }

    fn filtered(&self, w: &Window, extra: Option<(u32, [f64; 2])>) -> bool {
        // `extra`: a vertex of the parent face (off the edge), in this frame
        let t = self.t;
        let h = w.he as usize;
        let l = t.len[h];
        if self.dominated_by(w, t.from(h), [0.0, 0.0])
            || self.dominated_by(w, t.to(h), [l, 0.0])
            || self.dominated_by(w, t.opp(h), t.opp2d[h])
        {
            return true;
        }
        if let Some((q, qp)) = extra {
            return self.dominated_by(w, q, qp);
        }
        false
    }

    /// Back-direction entry of end vertex `v` of window half-edge `h`
    /// reached by the ray from `s`: the ray crosses the parent face (the face
    /// of `twin(h)`, whose third vertex is at `third` in this frame).
    fn endpoint_entry(
        &self,
        h: usize,
        v: u32,
        vpos: [f64; 2],
        third: [f64; 2],
        s: [f64; 2],
    ) -> (u32, f64) {
        let t = self.t;
        let p = t.twin[h];
        if p == NONE {
            return (NONE, 0.0);
        }
        let pf = p as usize / 3;
        let Some(i) = (0..3).find(|&i| t.faces[pf][i] == v) else {
            return (NONE, 0.0);
        };
        let next = t.faces[pf][(i + 1) % 3];
        let l = t.len[h];
        let npos = if next == t.from(h) {
            [0.0, 0.0]
        } else if next == t.to(h) {
            [l, 0.0]
        } else {
            third
        };
        let e = sub2(npos, vpos);
        let d = sub2(s, vpos);
        let c = 3 * pf + i;
        let a = cross2(e, d).abs().atan2(dot2(e, d));
        (c as u32, a.clamp(0.0, t.corner_angle[c]))
    }

    /// Clamps, updates touched end vertices, filters and queues a window.
    /// `third`: the vertex of the parent face off this edge (for pseudo-source
    /// windows the pseudo-source itself), in this frame.
    fn push_window(&mut self, mut w: Window, third: (u32, [f64; 2])) {
        let t = self.t;
        let h = w.he as usize;
        let l = t.len[h];
        w.b0 = w.b0.clamp(0.0, l);
        w.b1 = w.b1.clamp(0.0, l);
        if !(w.s[0].is_finite() && w.s[1].is_finite()) {
            return;
        }
        if w.b0 <= ENDPOINT_EPS * l {
            let v = t.from(h);
            let d = w.sigma + len2(w.s);
            if d < self.dist[v as usize] {
                let e = self.endpoint_entry(h, v, [0.0, 0.0], third.1, w.s);
                self.update_vertex(v, d, e);
            }
        }
        if w.b1 >= l * (1.0 - ENDPOINT_EPS) {
            let v = t.to(h);
            let d = w.sigma + len2(sub2(w.s, [l, 0.0]));
            if d < self.dist[v as usize] {
                let e = self.endpoint_entry(h, v, [l, 0.0], third.1, w.s);
                self.update_vertex(v, d, e);
            }
        }
        if w.b1 - w.b0 <= MIN_WIDTH * l {
            return;
        }
        if self.filtered(&w, Some(third)) {
            return;
        }
        self.info.windows_created += 1;
        let key = w.sigma + dist_to_interval(w.s, w.b0, w.b1);
        let slot = match self.free.pop() {
            Some(slot) => {
                self.windows[slot as usize] = w;
                slot
            }
            None => {
                self.windows.push(w);
                (self.windows.len() - 1) as u32
            }
        };
        self.heap.push(key, Kind::Window(slot));
    }

    fn propagate_window(&mut self, w: &Window) {
        if self.filtered(w, None) {
            return;
        }
        self.info.windows_propagated += 1;
        let t = self.t;
        let h = w.he as usize;
        let f = h / 3;
        let l = t.len[h];
        let p0 = [0.0, 0.0];
        let p1 = [l, 0.0];
        let p2 = t.opp2d[h];
        let s = w.s;
        let den = p2[1] - s[1];
        let xp = if den > 0.0 {
            s[0] + (p2[0] - s[0]) * (-s[1]) / den
        } else {
            p2[0]
        };
        // ranges of base-edge x whose rays go left of p2 (to edge p0–p2)
        // and right of p2 (to edge p1–p2); `true` marks an end at the split
        let mut left: Option<(f64, f64)> = None;
        let mut right: Option<(f64, f64)> = None;
        let mut left_hits_p2 = false;
        let mut right_hits_p2 = false;
        if xp <= w.b0 {
            right = Some((w.b0, w.b1));
        } else if xp >= w.b1 {
            left = Some((w.b0, w.b1));
        } else {
            let dv = w.sigma + len2(sub2(p2, s));
            let (best, x1) = self.split[h];
            if dv <= best + self.tol(best.min(dv)) || best.is_infinite() {
                if dv < best {
                    self.split[h] = (dv, xp);
                }
                let c = 3 * f + (h % 3 + 2) % 3; // corner of p2; its next is p0
                let e = sub2(p0, p2);
                let dback = sub2(s, p2);
                let a = cross2(e, dback).abs().atan2(dot2(e, dback));
                self.update_vertex(t.opp(h), dv, (c as u32, a.clamp(0.0, t.corner_angle[c])));
                left = Some((w.b0, xp));
                right = Some((xp, w.b1));
                left_hits_p2 = true;
                right_hits_p2 = true;
            } else if x1 <= xp {
                // rays through (x1, xp) going left would cross the best
                // path's segment (x1, 0) → p2: dominated
                right = Some((xp, w.b1));
                right_hits_p2 = true;
                if x1 > w.b0 {
                    left = Some((w.b0, x1));
                }
            } else {
                left = Some((w.b0, xp));
                left_hits_p2 = true;
                if x1 < w.b1 {
                    right = Some((x1, w.b1));
                }
            }
        }
        let v0 = t.from(h);
        let v1 = t.to(h);
        let v2 = t.opp(h);
        if let Some((c0, c1)) = left {
            // edge p0–p2 is prev(h)
            let e = 3 * f + (h % 3 + 2) % 3;
            let g = t.twin[e];
            if g != NONE {
                let h0 = ray_hit(s, c0, p0, p2);
                let h1 = if left_hits_p2 {
                    p2
                } else {
                    ray_hit(s, c1, p0, p2)
                };
                self.push_child(w, g as usize, (v0, p0), (v2, p2), (v1, p1), h0, h1);
            }
        }
        if let Some((c0, c1)) = right {
            // edge p1–p2 is next(h)
            let e = 3 * f + (h % 3 + 1) % 3;
            let g = t.twin[e];
            if g != NONE {
                let h0 = if right_hits_p2 {
                    p2
                } else {
                    ray_hit(s, c0, p1, p2)
                };
                let h1 = ray_hit(s, c1, p1, p2);
                self.push_child(w, g as usize, (v1, p1), (v2, p2), (v0, p0), h0, h1);
            }
        }
    }

    /// Re-expresses the part `[hit0, hit1]` of the edge `ea–eb` (current
    /// frame) as a window on half-edge `g` (the twin across that edge).
    #[allow(clippy::too_many_arguments)]
    fn push_child(
        &mut self,
        w: &Window,
        g: usize,
        ea: (u32, [f64; 2]),
        eb: (u32, [f64; 2]),
        third: (u32, [f64; 2]),
        hit0: [f64; 2],
        hit1: [f64; 2],
    ) {
        let t = self.t;
        let (a, b) = if t.from(g) == ea.0 {
            (ea.1, eb.1)
        } else {
            (eb.1, ea.1)
        };
        let ab = sub2(b, a);
        let lab = len2(ab);
        let u = [ab[0] / lab, ab[1] / lab];
        let ct = cross2(u, sub2(third.1, a));
        let sign = if ct > 0.0 { -1.0 } else { 1.0 };
        let to_frame = |p: [f64; 2]| {
            let r = sub2(p, a);
            [dot2(r, u), sign * cross2(u, r)]
        };
        let x0 = dot2(sub2(hit0, a), u);
        let x1 = dot2(sub2(hit1, a), u);
        let child = Window {
            he: g as u32,
            b0: x0.min(x1),
            b1: x0.max(x1),
            s: to_frame(w.s),
            sigma: w.sigma,
            pseudo: w.pseudo,
            birth: w.birth,
            level: w.level + 1,
        };
        self.push_window(child, (third.0, to_frame(third.1)));
    }
}

/// Dijkstra relaxation seeded with `dist`: enforces `d(u) ≤ d(v) + ℓ(u, v)`.
/// Returns how many vertices were lowered by more than the tolerance.
fn relax_edges(t: &Topology, dist: &mut [f64]) -> usize {
    #[derive(PartialEq)]
    struct E(f64, u32);
    impl Eq for E {}
    impl PartialOrd for E {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for E {
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let mut heap: BinaryHeap<E> = dist
        .iter()
        .enumerate()
        .filter(|(_, d)| d.is_finite())
        .map(|(v, &d)| E(d, v as u32))
        .collect();
    let mut lowered = vec![false; dist.len()];
    while let Some(E(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &(u, l) in t.neighbors(v as usize) {
            let nd = d + l;
            let old = dist[u as usize];
            if nd < old - (TOL_REL * nd + TOL_REL * t.mean_edge) {
                dist[u as usize] = nd;
                lowered[u as usize] = true;
                heap.push(E(nd, u));
            }
        }
    }
    lowered.iter().filter(|&&x| x).count()
}
