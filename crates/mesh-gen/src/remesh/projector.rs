//! Exact closest-point queries on a fixed set of triangles (and boundary
//! segments): a bounding-volume hierarchy over the primitives.
//!
//! The remesher projects its vertices back onto the *input* surface with
//! it, and the ground-truth transport finds, for a vertex of one mesh, the
//! closest triangle of another.

use crate::vec3::{add, cross, dot, norm, scale, sub, V3};
use mesh_io::TriMesh;

/// One primitive: a triangle, or a segment when `c == b` (boundary edges).
#[derive(Clone, Copy, Debug)]
struct Prim {
    p: [V3; 3],
    /// Unit normal (zero for segments and degenerate triangles).
    n: V3,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: V3,
    hi: V3,
    /// Leaf: `count > 0`, primitives `first..first + count` of `order`;
    /// inner: children `first` and `first + 1`.
    first: u32,
    count: u32,
}

/// Closest point found by [`Projector::closest`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Index of the primitive (the face index for [`Projector::triangles`],
    /// the position in the edge list for [`Projector::segments`]).
    pub prim: u32,
    /// The closest point.
    pub point: [f64; 3],
    /// Squared distance from the query.
    pub dist2: f64,
    /// Barycentric weights of `point` on the primitive's corners
    /// (segments: weights on `a`, `b`, and 0).
    pub bary: [f64; 3],
}

/// A bounding-volume hierarchy over triangles or segments for exact
/// Euclidean closest-point queries.
///
/// Build cost `O(m log² m)` for `m` primitives, memory `O(m)`; a query
/// visits `O(log m)` nodes on surface-like sets. Deterministic: the tree
/// depends only on the input order, ties in a query go to the lowest
/// primitive index.
#[derive(Clone, Debug)]
pub struct Projector {
    prims: Vec<Prim>,
    order: Vec<u32>,
    nodes: Vec<Node>,
}

const LEAF: usize = 4;

impl Projector {
    /// A hierarchy over the faces of `mesh` (face `f` is primitive `f`).
    /// Degenerate faces are kept (their closest point is found on their
    /// edges; their normal is zero, so they pass every normal filter).
    pub fn triangles(mesh: &TriMesh) -> Self {
        let prims = mesh
            .faces
            .iter()
            .map(|f| {
                let p = f.map(|v| mesh.positions[v as usize]);
                let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
                let l = norm(n);
                Prim {
                    p,
                    n: if l > 0.0 { scale(n, 1.0 / l) } else { [0.0; 3] },
                }
            })
            .collect();
        Self::build(prims)
    }

    /// A hierarchy over segments `(positions[a], positions[b])`.
    pub fn segments(positions: &[[f64; 3]], edges: &[[u32; 2]]) -> Self {
        let prims = edges
            .iter()
            .map(|&[a, b]| {
                let (pa, pb) = (positions[a as usize], positions[b as usize]);
                Prim {
                    p: [pa, pb, pb],
                    n: [0.0; 3],
                }
            })
            .collect();
        Self::build(prims)
    }

    /// Number of primitives.
    pub fn len(&self) -> usize {
        self.prims.len()
    }

    /// `true` when there are no primitives.
    pub fn is_empty(&self) -> bool {
        self.prims.is_empty()
    }

    fn build(prims: Vec<Prim>) -> Self {
        let mut order: Vec<u32> = (0..prims.len() as u32).collect();
        let centroids: Vec<V3> = prims
            .iter()
            .map(|p| scale(add(add(p.p[0], p.p[1]), p.p[2]), 1.0 / 3.0))
            .collect();
        let mut nodes = Vec::with_capacity(2 * prims.len() / LEAF + 1);
        if !prims.is_empty() {
            nodes.push(Node {
                lo: [0.0; 3],
                hi: [0.0; 3],
                first: 0,
                count: 0,
            });
            // explicit stack of (node, start, end)
            let mut stack = vec![(0usize, 0usize, prims.len())];
            while let Some((ni, s, e)) = stack.pop() {
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                let (mut clo, mut chi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for &i in &order[s..e] {
                    for q in prims[i as usize].p {
                        for a in 0..3 {
                            lo[a] = lo[a].min(q[a]);
                            hi[a] = hi[a].max(q[a]);
                        }
                    }
                    let c = centroids[i as usize];
                    for a in 0..3 {
                        clo[a] = clo[a].min(c[a]);
                        chi[a] = chi[a].max(c[a]);
                    }
                }
                nodes[ni].lo = lo;
                nodes[ni].hi = hi;
                if e - s <= LEAF {
                    nodes[ni].first = s as u32;
                    nodes[ni].count = (e - s) as u32;
                    continue;
                }
                let axis = (0..3)
                    .max_by(|&a, &b| (chi[a] - clo[a]).total_cmp(&(chi[b] - clo[b])))
                    .unwrap_or(0);
                order[s..e].sort_by(|&i, &j| {
                    centroids[i as usize][axis]
                        .total_cmp(&centroids[j as usize][axis])
                        .then(i.cmp(&j))
                });
                let mid = (s + e) / 2;
                let left = nodes.len();
                nodes[ni].first = left as u32;
                nodes[ni].count = 0;
                for _ in 0..2 {
                    nodes.push(Node {
                        lo: [0.0; 3],
                        hi: [0.0; 3],
                        first: 0,
                        count: 0,
                    });
                }
                stack.push((left + 1, mid, e));
                stack.push((left, s, mid));
            }
        }
        Projector {
            prims,
            order,
            nodes,
        }
    }

    /// The primitive closest to `q` and the closest point on it; `None`
    /// only when there are no primitives.
    ///
    /// With `normal = Some(n)`, triangles whose unit normal `m` has
    /// `m · n ≤ 0` are skipped (so a vertex is not projected onto the
    /// facing side of a nearly touching part); when every triangle is
    /// skipped, the unfiltered closest point is returned.
    pub fn closest(&self, q: [f64; 3], normal: Option<[f64; 3]>) -> Option<Hit> {
        if self.prims.is_empty() {
            return None;
        }
        if let Some(n) = normal {
            if let Some(h) = self.search(q, |p: &Prim| dot(p.n, n) > 0.0 || p.n == [0.0; 3]) {
                return Some(h);
            }
        }
        self.search(q, |_| true)
    }

    fn search(&self, q: V3, accept: impl Fn(&Prim) -> bool) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut best_d2 = f64::INFINITY;
        let mut stack: Vec<(f64, u32)> = vec![(box_dist2(&self.nodes[0], q), 0)];
        while let Some((d2, ni)) = stack.pop() {
            if d2 > best_d2 {
                continue;
            }
            let node = self.nodes[ni as usize];
            if node.count > 0 {
                for &pi in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    let prim = &self.prims[pi as usize];
                    if !accept(prim) {
                        continue;
                    }
                    let (point, bary) = closest_on_prim(prim, q);
                    let d = sub(point, q);
                    let dd = dot(d, d);
                    let better = match &best {
                        None => true,
                        Some(b) => dd < b.dist2 || (dd == b.dist2 && pi < b.prim),
                    };
                    if better {
                        best_d2 = dd;
                        best = Some(Hit {
                            prim: pi,
                            point,
                            dist2: dd,
                            bary,
                        });
                    }
                }
            } else {
                let (l, r) = (node.first, node.first + 1);
                let (dl, dr) = (
                    box_dist2(&self.nodes[l as usize], q),
                    box_dist2(&self.nodes[r as usize], q),
                );
                // push the farther child first so the nearer is popped next
                if dl <= dr {
                    stack.push((dr, r));
                    stack.push((dl, l));
                } else {
                    stack.push((dl, l));
                    stack.push((dr, r));
                }
            }
        }
        best
    }
}

fn box_dist2(n: &Node, q: V3) -> f64 {
    (0..3)
        .map(|a| {
            let d = (n.lo[a] - q[a]).max(q[a] - n.hi[a]).max(0.0);
            d * d
        })
        .sum()
}

/// Closest point on segment `a b` and its weight on `b`.
pub(crate) fn closest_on_segment(a: V3, b: V3, q: V3) -> (V3, f64) {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(q, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (add(a, scale(ab, t)), t)
}

fn closest_on_prim(prim: &Prim, q: V3) -> (V3, [f64; 3]) {
    let [a, b, c] = prim.p;
    if prim.n == [0.0; 3] {
        // segment or degenerate triangle: closest over the three sides
        let mut best = (f64::INFINITY, a, [1.0, 0.0, 0.0]);
        for (i, j) in [(0usize, 1usize), (1, 2), (2, 0)] {
            let (p, t) = closest_on_segment(prim.p[i], prim.p[j], q);
            let d = sub(p, q);
            let dd = dot(d, d);
            if dd < best.0 {
                let mut w = [0.0; 3];
                w[i] += 1.0 - t;
                w[j] += t;
                best = (dd, p, w);
            }
        }
        let mut w = best.2;
        if prim.p[2] == prim.p[1] {
            // a segment: report its weights on (a, b, ·)
            w = [w[0], w[1] + w[2], 0.0];
        }
        return (best.1, w);
    }
    closest_on_triangle(a, b, c, q)
}

/// Closest point on the non-degenerate triangle `a b c` to `q` and its
/// barycentric weights (Ericson, *Real-Time Collision Detection*, §5.1.5).
fn closest_on_triangle(a: V3, b: V3, c: V3, q: V3) -> (V3, [f64; 3]) {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(q, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = sub(q, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (add(a, scale(ab, v)), [1.0 - v, v, 0.0]);
    }
    let cp = sub(q, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (add(a, scale(ac, w)), [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (add(b, scale(sub(c, b), w)), [0.0, 1.0 - w, w]);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (add(a, add(scale(ab, v), scale(ac, w))), [1.0 - v - w, v, w])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force_on_a_sphere() {
        let m = crate::icosphere(2);
        let pr = Projector::triangles(&m);
        let mut s = 0x1234_5678u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..200 {
            let q = [rnd(), rnd(), rnd()];
            let h = pr.closest(q, None).unwrap();
            let brute = (0..m.n_faces())
                .map(|f| {
                    let (p, _) = closest_on_prim(&pr.prims[f], q);
                    let d = sub(p, q);
                    dot(d, d)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (h.dist2 - brute).abs() <= 1e-12 * (1.0 + brute),
                "{h:?} vs {brute}"
            );
            // the barycentric weights reproduce the point
            let f = m.faces[h.prim as usize].map(|v| m.positions[v as usize]);
            let r = add(
                add(scale(f[0], h.bary[0]), scale(f[1], h.bary[1])),
                scale(f[2], h.bary[2]),
            );
            assert!(norm(sub(r, h.point)) < 1e-12);
        }
    }

    #[test]
    fn normal_filter_picks_the_compatible_sheet() {
        // two parallel unit squares at z = 0 (normal +z) and z = 0.1 (normal −z)
        let pos = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 0.1],
            [1.0, 0.0, 0.1],
            [0.0, 1.0, 0.1],
        ];
        let m = TriMesh::new(pos, vec![[0, 1, 2], [3, 5, 4]]);
        let pr = Projector::triangles(&m);
        let q = [0.2, 0.2, 0.07];
        assert_eq!(pr.closest(q, None).unwrap().prim, 1);
        assert_eq!(pr.closest(q, Some([0.0, 0.0, 1.0])).unwrap().prim, 0);
        // nothing compatible: falls back to the unfiltered answer
        assert_eq!(pr.closest(q, Some([1.0, 0.0, 0.0])).unwrap().prim, 1);
    }

    #[test]
    fn segments_project_onto_the_polyline() {
        let pos = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
        let pr = Projector::segments(&pos, &[[0, 1], [1, 2]]);
        let h = pr.closest([0.5, -0.3, 0.0], None).unwrap();
        assert_eq!(h.prim, 0);
        assert!(norm(sub(h.point, [0.5, 0.0, 0.0])) < 1e-15);
        let h = pr.closest([1.4, 0.6, 0.0], None).unwrap();
        assert_eq!(h.prim, 1);
        assert!(norm(sub(h.point, [1.0, 0.6, 0.0])) < 1e-15);
    }
}
