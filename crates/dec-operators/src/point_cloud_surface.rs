//! A consistently oriented triangle mesh on the points of a point cloud:
//! the local Delaunay stars of [`point_cloud_laplacian`](fn@crate::point_cloud_laplacian),
//! each wound about a normal field made consistent by Hoppe's propagation
//! (Hoppe et al. 1992, "Surface reconstruction from unorganized points",
//! §3.3), duplicates removed.
//!
//! It is a *proxy*, not a reconstruction: triangles of neighbouring stars
//! may overlap or leave gaps, edges may be non-manifold. What it gives the
//! callers that need faces (face gradients and normals for the orientation
//! term, geodesic patches for orientation checks, pictures) is the local
//! geometry of the samples with one orientation, on the points themselves
//! (vertex `i` = point `i`, file order).

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use mesh_io::mesh::{cross, dot, sub};
use mesh_io::TriMesh;

use crate::point_cloud_laplacian::{local_triangulations, PointCloudLaplacianOptions};
use crate::DecError;

/// Diagnostics of [`point_cloud_surface`](fn@point_cloud_surface).
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct PointCloudSurfaceReport {
    /// Distinct triangles of the proxy mesh.
    pub n_faces: usize,
    /// Points whose local triangulation had no triangle (isolated or
    /// degenerate neighbourhoods): vertices of the proxy without faces.
    pub n_points_without_triangles: usize,
    /// Connected components of the symmetrised k-NN graph (each oriented
    /// on its own).
    pub n_components: usize,
    /// Triangles that two stars wind in opposite directions (kept with the
    /// winding of the lowest-index centre): a measure of how far the
    /// normal field is from consistent, 0 on a clean closed sampling.
    pub n_orientation_conflicts: usize,
}

/// The oriented proxy mesh of a point cloud (`n` points → `n` vertices,
/// file order) and its report.
///
/// Orientation: PCA normals (as in the point-cloud Laplacian) are made
/// consistent along a minimum spanning tree of the symmetrised k-NN graph
/// of the [`ORIENTATION_NEIGHBORS`] nearest neighbours, weighted by
/// `1 − |nᵢ·nⱼ|` (Hoppe's propagation, rooted in each component at its
/// point of largest `x`, ties by smallest index); then each component is
/// turned so that its triangles enclose a positive signed volume about
/// its centroid, so a closed sampled surface comes out with outward
/// normals, like a mesh with the right-hand rule. Every local star
/// is wound counter-clockwise about its centre's oriented normal; a
/// triangle appearing in several stars is kept once. Deterministic.
///
/// ```
/// use dec_operators::{point_cloud_surface, PointCloudLaplacianOptions};
/// // 400 points of the unit sphere (Fibonacci spiral)
/// let n = 400;
/// let pts: Vec<[f64; 3]> = (0..n)
///     .map(|i| {
///         let z = 1.0 - (2 * i + 1) as f64 / n as f64;
///         let r = (1.0 - z * z).sqrt();
///         let t = i as f64 * 2.399_963;
///         [r * t.cos(), r * t.sin(), z]
///     })
///     .collect();
/// let (mesh, report) = point_cloud_surface(&pts, &PointCloudLaplacianOptions::default()).unwrap();
/// assert_eq!(mesh.n_vertices(), n);
/// assert_eq!(report.n_orientation_conflicts, 0);
/// // outward: every face normal points away from the centre
/// assert!(mesh.faces.iter().all(|f| {
///     let [a, b, c] = f.map(|v| mesh.positions[v as usize]);
///     let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
///     let e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
///     let nrm = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
///     nrm[0] * a[0] + nrm[1] * a[1] + nrm[2] * a[2] > 0.0
/// }));
/// ```
///
/// # Errors
/// As [`point_cloud_laplacian`](fn@crate::point_cloud_laplacian) before the
/// Laplacian: non-finite coordinates, fewer than 4 points, `n_neighbors < 3`,
/// a k-d tree that cannot be built. (`mollify_factor` is not used.)
///
/// # Performance
/// The local triangulations (`O(n·(k log n + k log k))`), then Prim's
/// algorithm on the `≤ 2nk` graph edges (`O(nk log(nk))`) and one hash of
/// the `≈ 6n` star triangles.
pub fn point_cloud_surface(
    points: &[[f64; 3]],
    opts: &PointCloudLaplacianOptions,
) -> Result<(TriMesh, PointCloudSurfaceReport), DecError> {
    let local = local_triangulations(points, opts.n_neighbors)?;
    let n = points.len();
    let (mut flip, comp) = consistent_signs(points, &local.normals, &local.neighbors);
    let n_components = comp.iter().copied().max().map_or(0, |c| c + 1);
    // The global sign per component: positive signed volume about the
    // component's centroid (outward for a closed surface).
    let mut centroid = vec![([0.0; 3], 0usize); n_components];
    for (p, &c) in points.iter().zip(&comp) {
        let (sum, count) = &mut centroid[c];
        *sum = [sum[0] + p[0], sum[1] + p[1], sum[2] + p[2]];
        *count += 1;
    }
    let centroid: Vec<[f64; 3]> = centroid
        .iter()
        .map(|(s, m)| s.map(|x| x / *m as f64))
        .collect();
    let mut volume = vec![0.0; n_components];
    for i in 0..n {
        let o = centroid[comp[i]];
        for f in &local.faces[local.star[i]..local.star[i + 1]] {
            let [a, b, c] = f.map(|v| sub(points[v as usize], o));
            let v = dot(a, cross(b, c));
            volume[comp[i]] += if flip[i] { -v } else { v };
        }
    }
    for (f, &c) in flip.iter_mut().zip(&comp) {
        if volume[c] < 0.0 {
            *f = !*f;
        }
    }
    let mut seen: HashMap<[u32; 3], bool> = HashMap::with_capacity(local.faces.len() / 2);
    let mut faces = Vec::with_capacity(local.faces.len() / 2);
    let mut conflicts = 0;
    for (i, &flip_i) in flip.iter().enumerate() {
        for f in &local.faces[local.star[i]..local.star[i + 1]] {
            let f = if flip_i { [f[0], f[2], f[1]] } else { *f };
            let (key, even) = canonical(f);
            match seen.get(&key) {
                Some(&e) => {
                    if e != even {
                        conflicts += 1;
                    }
                }
                None => {
                    seen.insert(key, even);
                    faces.push(f);
                }
            }
        }
    }
    let report = PointCloudSurfaceReport {
        n_faces: faces.len(),
        n_points_without_triangles: local.n_without,
        n_components,
        n_orientation_conflicts: conflicts,
    };
    Ok((TriMesh::new(points.to_vec(), faces), report))
}

/// The sorted corners of `f` and whether `f` is an even permutation of them
/// (the same winding as the sorted order).
fn canonical(f: [u32; 3]) -> ([u32; 3], bool) {
    // rotate so the smallest corner comes first; the winding is then
    // given by whether the other two are increasing
    let m = (0..3).min_by_key(|&i| f[i]).unwrap_or(0);
    let r = [f[m], f[(m + 1) % 3], f[(m + 2) % 3]];
    if r[1] < r[2] {
        (r, true)
    } else {
        ([r[0], r[2], r[1]], false)
    }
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

/// Neighbours per point of the graph along which normals are propagated:
/// the nearest ones only, so that the graph does not jump across thin parts
/// (two sides of a limb), where a wide neighbourhood's normals disagree.
/// Chosen on the FAUST-style fixture humanoid (`mesh_gen`, not on real data):
/// 30 (the triangulation's) flips limbs, 8–12 do not.
pub const ORIENTATION_NEIGHBORS: usize = 10;

/// Per point, whether its PCA normal must be negated for a consistent
/// orientation (Hoppe's MST propagation, see [`point_cloud_surface`](fn@point_cloud_surface)),
/// and the component of every point in the symmetrised graph of the
/// [`ORIENTATION_NEIGHBORS`] nearest neighbours.
fn consistent_signs(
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
