//! Consistent signs for the PCA normals of a point cloud's local stars
//! (the orientation step of [`point_cloud_surface`](fn@crate::point_cloud_surface)).
//!
//! A sign `xᵢ = ±1` per point says whether star `i` keeps the winding of
//! its raw PCA normal (`+1`) or is reversed (`−1`). Two sources of
//! evidence:
//!
//! - **Pairwise relations**: a triangle that the raw stars of `i` and `j`
//!   both contain is wound the same way by both (`+1`) or oppositely
//!   (`−1`); `wᵢⱼ` sums these over the shared triangles, plus a weak
//!   `NORMAL_RELATION_WEIGHT · nᵢ·nⱼ` on the graph of the
//!   [`ORIENTATION_NEIGHBORS`] nearest neighbours (it only matters where
//!   stars share no triangle).
//! - **A centroid prior**: on a convex piece of surface (a limb's or a
//!   torso's cross-section) the centroid of a point's neighbourhood lies on
//!   the inner side, so a normal pointing away from it is probably outward;
//!   `bᵢ = clamp(−4 nᵢ·(cᵢ − pᵢ)/ρᵢ, −1, 1)` with `cᵢ` the centroid of the
//!   star's `k` neighbours and `ρᵢ` the farthest one's distance.
//!
//! The signs maximise `Σ wᵢⱼ xᵢxⱼ + μ Σ bᵢxᵢ` (`μ =`
//! [`CENTROID_PRIOR_WEIGHT`]), relaxed to the screened linear system
//! `(D − W + μ|B| + δI) x = μ b` (`D` the absolute row sums, one sparse
//! Cholesky), rounded, then single-point flips while they raise the
//! objective. The relations make a region agree with its neighbours; the
//! prior, summed over a region, decides which way a whole region points
//! where the relations along its border are wrong — which is what breaks a
//! single spanning tree (Hoppe's propagation) on real bodies: where an arm
//! touches the torso, or a foot the other knee, neighbourhoods span both
//! surfaces and their relations are reversed.
//!
//! Chosen on FAUST_r tr_reg_000–019 as clouds (each mesh's vertices,
//! proxy normals scored against the mesh's; example `cloud_orientation`):
//! Hoppe's tree alone reverses 8.7–23.3 % of the vertices in regions of up
//! to 609; the relations alone (no prior) 6.6–17.7 %, regions up to 608;
//! with the prior at `μ = 0.1`, 6.4–9.5 %, no region above 84 vertices (what
//! remains are hands, ears, toes and contact zones such as armpits);
//! `μ = 0.03` and `0.3` give the same within 0.5 points, `μ = 1` reverses
//! more (mean 9.5 %, regions up to 164), `μ = 10` 14.7 %. On shapes not
//! used for the choice (report `docs/reports/clouds/cloud-orientation-heldout.jsonl`):
//! FAUST_r tr_reg_020–039 6.0–10.8 % (Hoppe alone 8.6–24.7 %), SCAPE_a
//! mesh052–056 1.1–1.5 % (Hoppe 1.0–5.9 %). What it does not fix: parts
//! in contact closer than the sampling spacing are glued by the
//! neighbourhoods themselves, whatever the orientation (docs/BENCHMARKS.md).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymmetricOrdering,
};
use faer::sparse::Triplet;
use faer::{Conj, Mat, Par, Side};
use mesh_io::mesh::{dot, sub};

use crate::point_cloud_laplacian::LocalTriangulations;
use crate::point_cloud_surface::canonical;

/// Neighbours per point of the graph along which Hoppe's propagation (the
/// starting signs) and the weak normal relations run: the nearest ones
/// only, so that the graph does not jump across thin parts (two sides of a
/// limb), where a wide neighbourhood's normals disagree. Chosen on the
/// FAUST-style fixture humanoid (`mesh_gen`, not on real data): 30 (the
/// triangulation's) flips limbs, 8–12 do not.
pub const ORIENTATION_NEIGHBORS: usize = 10;

/// Weight `μ` of the centroid prior against one shared star triangle
/// (weight 1). Chosen on FAUST_r tr_reg_000–019 (see the module docs).
pub const CENTROID_PRIOR_WEIGHT: f64 = 0.1;

/// Weight of one k-NN normal relation `nᵢ·nⱼ` against one shared star
/// triangle: small, a tie-breaker where stars share no triangle (not
/// tuned: at 0, FAUST_r tr_reg_000–019 come out 6.2–9.3 % reversed with
/// regions up to 100 vertices, against 6.4–9.5 % and 84 at 0.05).
pub const NORMAL_RELATION_WEIGHT: f64 = 0.05;

/// Per point, whether its PCA normal (and star) must be reversed, and the
/// component of every point in the symmetrised graph of the
/// [`ORIENTATION_NEIGHBORS`] nearest neighbours (see the module docs).
/// The global sign of each component is still open: the caller fixes it
/// (outward for a closed surface). Deterministic, sequential.
///
/// # Performance
/// Hoppe's tree (`O(nk log(nk))`), one sort of the `≈ 6n` star triangles,
/// one sparse Cholesky of an `n × n` matrix with about `7n` non-zeros in
/// its lower triangle
/// (AMD ordering), `≤ 20` sweeps of single
/// flips.
pub(crate) fn oriented_star_signs(
    points: &[[f64; 3]],
    local: &LocalTriangulations,
) -> (Vec<bool>, Vec<usize>) {
    let (flip, comp) = hoppe_signs(points, &local.normals, &local.neighbors);
    let n = points.len();
    let relations = relations(local);
    let prior = centroid_prior(points, local);
    let mut x: Vec<f64> = flip.iter().map(|&f| if f { -1.0 } else { 1.0 }).collect();
    if let Some(v) = screened_solve(n, &relations, &prior) {
        for (xi, vi) in x.iter_mut().zip(v) {
            if vi != 0.0 {
                *xi = vi.signum();
            }
        }
    }
    let mut adj: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for &(i, j, w) in &relations {
        adj[i as usize].push((j, w));
        adj[j as usize].push((i, w));
    }
    for _ in 0..20 {
        let mut changed = false;
        for i in 0..n {
            let g = adj[i].iter().map(|&(j, w)| w * x[j as usize]).sum::<f64>()
                + CENTROID_PRIOR_WEIGHT * prior[i];
            if g * x[i] < 0.0 {
                x[i] = -x[i];
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (x.iter().map(|&s| s < 0.0).collect(), comp)
}

/// The pairwise relations `(i, j, wᵢⱼ)`, `i < j`, sorted, one per pair.
fn relations(local: &LocalTriangulations) -> Vec<(u32, u32, f64)> {
    let n = local.normals.len();
    let mut tri: Vec<([u32; 3], bool, u32)> = Vec::with_capacity(local.faces.len());
    for i in 0..n {
        for f in &local.faces[local.star[i]..local.star[i + 1]] {
            let (key, even) = canonical(*f);
            tri.push((key, even, i as u32));
        }
    }
    tri.sort_unstable();
    let mut rel: Vec<(u32, u32, f64)> = Vec::new();
    for group in tri.chunk_by(|a, b| a.0 == b.0) {
        for (a, ta) in group.iter().enumerate() {
            for tb in group[a + 1..].iter().filter(|tb| tb.2 != ta.2) {
                let sign = if ta.1 == tb.1 { 1.0 } else { -1.0 };
                rel.push((ta.2.min(tb.2), ta.2.max(tb.2), sign));
            }
        }
    }
    for (i, nb) in local.neighbors.iter().enumerate() {
        for &j in &nb[..nb.len().min(ORIENTATION_NEIGHBORS)] {
            if let (Some(a), Some(b)) = (local.normals[i], local.normals[j as usize]) {
                let (p, q) = ((i as u32).min(j), (i as u32).max(j));
                rel.push((p, q, NORMAL_RELATION_WEIGHT * dot(a, b)));
            }
        }
    }
    rel.sort_by_key(|a| (a.0, a.1));
    let mut out: Vec<(u32, u32, f64)> = Vec::with_capacity(rel.len());
    for (i, j, w) in rel {
        match out.last_mut() {
            Some(last) if (last.0, last.1) == (i, j) => last.2 += w,
            _ => out.push((i, j, w)),
        }
    }
    out
}

/// `bᵢ` of the module docs (0 without a normal or neighbours).
fn centroid_prior(points: &[[f64; 3]], local: &LocalTriangulations) -> Vec<f64> {
    (0..points.len())
        .map(|i| {
            let (Some(nr), Some(&far)) = (local.normals[i], local.neighbors[i].last()) else {
                return 0.0;
            };
            let nb = &local.neighbors[i];
            let mut c = [0.0; 3];
            for &j in nb {
                let q = points[j as usize];
                c = [c[0] + q[0], c[1] + q[1], c[2] + q[2]];
            }
            let m = nb.len() as f64;
            let d = sub(c.map(|v| v / m), points[i]);
            let r = sub(points[far as usize], points[i]);
            let rho = dot(r, r).sqrt();
            if rho > 0.0 {
                (-4.0 * dot(nr, d) / rho).clamp(-1.0, 1.0)
            } else {
                0.0
            }
        })
        .collect()
}

/// Solves `(D − W + μ|B| + δI) x = μ b` with `δ = 10⁻⁶ max D` (symmetric
/// positive definite) by a sequential sparse Cholesky; `None` when there
/// are no relations or the factorisation fails.
fn screened_solve(n: usize, relations: &[(u32, u32, f64)], prior: &[f64]) -> Option<Vec<f64>> {
    let mut diag = vec![0.0; n];
    for &(i, j, w) in relations {
        diag[i as usize] += w.abs();
        diag[j as usize] += w.abs();
    }
    let dmax = diag.iter().copied().fold(0.0, f64::max);
    if dmax <= 0.0 || !dmax.is_finite() {
        return None;
    }
    let mut trip = Vec::with_capacity(n + relations.len());
    for (i, (&d, &b)) in diag.iter().zip(prior).enumerate() {
        trip.push(Triplet::new(
            i,
            i,
            d + CENTROID_PRIOR_WEIGHT * b.abs() + 1e-6 * dmax,
        ));
    }
    // lower triangle only (Side::Lower)
    trip.extend(
        relations
            .iter()
            .map(|&(i, j, w)| Triplet::new(j as usize, i as usize, -w)),
    );
    let k = crate::assembly::csc_from_triplets(n, n, &trip);
    let sym = factorize_symbolic_cholesky(
        k.symbolic(),
        Side::Lower,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams::default(),
    )
    .ok()?;
    let mut vals = vec![0.0; sym.len_val()];
    let mut mem = MemBuffer::try_new(
        sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(sym.solve_in_place_scratch::<f64>(1, Par::Seq)),
    )
    .ok()?;
    sym.factorize_numeric_llt::<f64>(
        &mut vals,
        k.as_ref(),
        Side::Lower,
        LltRegularization::default(),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .ok()?;
    let mut rhs = Mat::<f64>::from_fn(n, 1, |i, _| CENTROID_PRIOR_WEIGHT * prior[i]);
    LltRef::<'_, usize, f64>::new(&sym, &vals).solve_in_place_with_conj(
        Conj::No,
        rhs.as_mut(),
        Par::Seq,
        MemStack::new(&mut mem),
    );
    Some((0..n).map(|i| rhs[(i, 0)]).collect())
}

/// A heap entry of Prim's algorithm: `(weight, vertex, parent)`, popped
/// smallest weight first, ties by vertex then parent index.
#[derive(PartialEq)]
struct Edge(f64, u32, u32);
impl Eq for Edge {}
impl PartialOrd for Edge {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Edge {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
            .then(o.1.cmp(&self.1))
            .then(o.2.cmp(&self.2))
    }
}

/// Per point, whether its PCA normal must be negated for a consistent
/// orientation (Hoppe's MST propagation: the starting signs),
/// and the component of every point in the symmetrised graph of the
/// [`ORIENTATION_NEIGHBORS`] nearest neighbours.
fn hoppe_signs(
    points: &[[f64; 3]],
    normals: &[Option<[f64; 3]>],
    neighbors: &[Vec<u32>],
) -> (Vec<bool>, Vec<usize>) {
    let n = points.len();
    let near = |nb: &[u32]| nb[..nb.len().min(ORIENTATION_NEIGHBORS)].to_vec();
    let mut adj: Vec<Vec<u32>> = neighbors.iter().map(|nb| near(nb)).collect();
    for (i, nb) in neighbors.iter().enumerate() {
        for &j in &nb[..nb.len().min(ORIENTATION_NEIGHBORS)] {
            adj[j as usize].push(i as u32);
        }
    }
    for a in &mut adj {
        a.sort_unstable();
        a.dedup();
    }
    // components, each with its root: the point of largest x
    let mut comp = vec![usize::MAX; n];
    let mut roots = Vec::new();
    let mut stack = Vec::new();
    for s in 0..n {
        if comp[s] != usize::MAX {
            continue;
        }
        let c = roots.len();
        let mut root = s;
        comp[s] = c;
        stack.push(s);
        while let Some(v) = stack.pop() {
            if points[v][0] > points[root][0] || (points[v][0] == points[root][0] && v < root) {
                root = v;
            }
            for &u in &adj[v] {
                if comp[u as usize] == usize::MAX {
                    comp[u as usize] = c;
                    stack.push(u as usize);
                }
            }
        }
        roots.push(root);
    }
    let weight = |i: usize, j: usize| match (normals[i], normals[j]) {
        (Some(a), Some(b)) => 1.0 - dot(a, b).abs(),
        _ => 1.0,
    };
    // oriented normal of the tree so far (None: no normal to propagate)
    let mut oriented: Vec<Option<[f64; 3]>> = vec![None; n];
    let mut flip = vec![false; n];
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    for &root in &roots {
        if let Some(nr) = normals[root] {
            flip[root] = nr[0] < 0.0;
            oriented[root] = Some(if flip[root] { nr.map(|c| -c) } else { nr });
        }
        heap.push(Edge(0.0, root as u32, root as u32));
        while let Some(Edge(_, v, p)) = heap.pop() {
            let v = v as usize;
            if done[v] {
                continue;
            }
            done[v] = true;
            if v != p as usize {
                if let Some(nv) = normals[v] {
                    // agree with the nearest oriented ancestor's normal
                    flip[v] = oriented[p as usize].is_some_and(|np| dot(np, nv) < 0.0);
                    oriented[v] = Some(if flip[v] { nv.map(|c| -c) } else { nv });
                } else {
                    oriented[v] = oriented[p as usize];
                }
            }
            for &u in &adj[v] {
                if !done[u as usize] {
                    heap.push(Edge(weight(v, u as usize), u, v as u32));
                }
            }
        }
    }
    (flip, comp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point_cloud_laplacian::local_triangulations;

    /// `n` points of the ellipsoid with semi-axes `(1, 0.7, c)` (a
    /// Fibonacci sphere scaled per axis) and their outward normals.
    fn ellipsoid(n: usize, c: f64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        let ax = [1.0, 0.7, c];
        (0..n)
            .map(|i| {
                let z = 1.0 - (2 * i + 1) as f64 / n as f64;
                let r = (1.0 - z * z).sqrt();
                let t = i as f64 * 2.399_963;
                let s = [r * t.cos(), r * t.sin(), z];
                let p = [s[0] * ax[0], s[1] * ax[1], s[2] * ax[2]];
                (p, [s[0] / ax[0], s[1] / ax[1], s[2] / ax[2]])
            })
            .unzip()
    }

    /// Fraction of points whose oriented PCA normal points against the
    /// true outward normal, after the best global sign.
    fn reversed(flip: &[bool], local: &LocalTriangulations, truth: &[[f64; 3]]) -> f64 {
        let bad = (0..truth.len())
            .filter(|&i| local.normals[i].is_some_and(|nr| (dot(nr, truth[i]) < 0.0) != flip[i]))
            .count() as f64
            / truth.len() as f64;
        bad.min(1.0 - bad)
    }

    /// Two sides of a flattened closed shell closer than the neighbourhood
    /// radius (the mechanism of an arm touching the torso): Hoppe's tree
    /// jumps across and reverses a whole side, the synchronisation does
    /// not; on thicker shells both are exact. Measured: c = 0.05: Hoppe
    /// 0.50, synchronised 0.23; c = 0.08: 0.50 / 0.11; c = 0.16 and 0.25:
    /// 0 / 0.
    #[test]
    fn a_flat_closed_shell_is_oriented_where_a_single_tree_is_not() {
        for (c, hoppe_min, ours_max) in [
            (0.05, 0.45, 0.3),
            (0.08, 0.45, 0.15),
            (0.16, 0.0, 0.005),
            (0.25, 0.0, 0.005),
        ] {
            let (pts, truth) = ellipsoid(3000, c);
            let local = local_triangulations(&pts, 30).unwrap();
            let (hoppe, _) = hoppe_signs(&pts, &local.normals, &local.neighbors);
            let (ours, comp) = oriented_star_signs(&pts, &local);
            assert!(comp.iter().all(|&k| k == 0));
            let (h, o) = (
                reversed(&hoppe, &local, &truth),
                reversed(&ours, &local, &truth),
            );
            assert!(h >= hoppe_min, "c = {c}: Hoppe reverses only {h:.4}");
            assert!(o <= ours_max, "c = {c}: synchronised signs reverse {o:.4}");
        }
    }
}
