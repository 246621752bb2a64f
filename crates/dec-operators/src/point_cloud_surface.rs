//! A consistently oriented triangle mesh on the points of a point cloud:
//! the local Delaunay stars of [`point_cloud_laplacian`](fn@crate::point_cloud_laplacian),
//! each wound about a normal field made consistent by a global sign
//! synchronisation ([`cloud_orientation`](crate::cloud_orientation), started
//! from Hoppe et al. 1992's propagation), duplicates removed.
//!
//! It is a *proxy*, not a reconstruction: triangles of neighbouring stars
//! may overlap or leave gaps, edges may be non-manifold. What it gives the
//! callers that need faces (face gradients and normals for the orientation
//! term, geodesic patches for orientation checks, pictures) is the local
//! geometry of the samples with one orientation, on the points themselves
//! (vertex `i` = point `i`, file order).

use std::collections::HashMap;

use mesh_io::mesh::{cross, dot, sub};
use mesh_io::TriMesh;

use crate::cloud_orientation::oriented_star_signs;
use crate::point_cloud_laplacian::{local_triangulations, PointCloudLaplacianOptions};
use crate::DecError;

pub use crate::cloud_orientation::ORIENTATION_NEIGHBORS;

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
/// Orientation: the PCA normals of the stars (as in the point-cloud
/// Laplacian) get one sign each from [`cloud_orientation`](crate::cloud_orientation):
/// Hoppe's propagation along a minimum spanning tree of the
/// [`ORIENTATION_NEIGHBORS`]-nearest-neighbour graph as the start, then a
/// global synchronisation of the stars' shared triangles with a centroid
/// prior (one sparse Cholesky) and single-point flips; then each component is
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
/// algorithm on the `≤ 2nk` graph edges (`O(nk log(nk))`), one sort and
/// one hash of the `≈ 6n` star triangles and one sparse Cholesky of an
/// `n × n` matrix with `≈ 7n` non-zeros in its lower triangle.
pub fn point_cloud_surface(
    points: &[[f64; 3]],
    opts: &PointCloudLaplacianOptions,
) -> Result<(TriMesh, PointCloudSurfaceReport), DecError> {
    let local = local_triangulations(points, opts.n_neighbors)?;
    let n = points.len();
    let (mut flip, comp) = oriented_star_signs(points, &local);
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
pub(crate) fn canonical(f: [u32; 3]) -> ([u32; 3], bool) {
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
