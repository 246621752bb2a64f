//! The point-cloud Laplacian of Sharp & Crane 2020 (§5.3 of "A Laplacian
//! for Nonmanifold Triangle Meshes", as in `robust_laplacian`'s
//! `point_cloud_laplacian`): a local Delaunay triangulation of every
//! point's k-nearest-neighbourhood in its tangent plane, the union of the
//! triangles at the centre points, then the robust (tufted-cover,
//! intrinsic Delaunay) Laplacian of that triangle soup.

use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;

use crate::robust_laplacian::{robust_laplacian_of_copies, RobustLaplacianOptions, RobustReport};
use crate::DecError;

/// Options of [`point_cloud_laplacian`](fn@point_cloud_laplacian).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct PointCloudLaplacianOptions {
    /// Neighbours per point for the local triangulations. Default 30 (as
    /// `robust_laplacian`); at least 3, at most the number of points − 1.
    pub n_neighbors: usize,
    /// Mollification of the triangle soup
    /// ([`RobustLaplacianOptions::mollify_factor`]). Default `1e-5`.
    pub mollify_factor: f64,
}

impl Default for PointCloudLaplacianOptions {
    fn default() -> Self {
        Self {
            n_neighbors: 30,
            mollify_factor: 1e-5,
        }
    }
}

impl PointCloudLaplacianOptions {
    /// Options with `n_neighbors` neighbours, default mollification.
    pub fn with_neighbors(n_neighbors: usize) -> Self {
        Self {
            n_neighbors,
            ..Self::default()
        }
    }
}

/// Diagnostics of [`point_cloud_laplacian`](fn@point_cloud_laplacian).
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct PointCloudReport {
    /// Triangles of the soup (every local triangle at every centre).
    pub n_triangles: usize,
    /// Points whose local triangulation had no triangle at the centre
    /// (isolated or degenerate neighbourhoods); they get zero mass.
    pub n_points_without_triangles: usize,
    /// The robust Laplacian's report on the soup.
    pub robust: RobustReport,
}

/// What [`point_cloud_laplacian`](fn@point_cloud_laplacian) returns:
/// `(W, lumped mass diagonal, report)`.
pub type PointCloudOperators = (
    faer::sparse::SparseColMat<usize, f64>,
    Vec<f64>,
    PointCloudReport,
);

/// Cotangent-style stiffness `W` (`n × n`) and lumped mass (`n` entries) of
/// a point cloud (`n` points, file order), with the conventions of
/// [`cotan_laplacian`](fn@crate::cotan_laplacian): `W` symmetric PSD,
/// `W·1 = 0`, off-diagonals `≤ 0`, eigenproblem `W φ = λ A φ`; the mass
/// approximates the area of the sampled surface.
///
/// Algorithm (Sharp & Crane 2020): for every point `p`, its
/// `n_neighbors` nearest neighbours (Euclidean, k-d tree); the tangent
/// plane by PCA of the neighbourhood (normal = the covariance's smallest
/// eigenvector, [`crate::sym_eig`]); the neighbours projected into it; the
/// Delaunay triangles of the projected neighbourhood that contain `p`
/// (computed as the Voronoi cell of `p`: by polar duality its neighbours
/// are the convex-hull vertices of `{0} ∪ {2q/|q|²}`, consecutive hull
/// vertices not separated by the origin giving one triangle each). The
/// union of those triangles (each surface triangle appears up to three
/// times, once per corner) goes through
/// [`robust_laplacian`](fn@crate::robust_laplacian), divided by 3.
/// Neighbours that coincide with `p` in the tangent plane (duplicate
/// points) are skipped. Deterministic.
///
/// ```
/// use dec_operators::{point_cloud_laplacian, PointCloudLaplacianOptions};
/// // a jittered 12 × 12 grid of the unit square
/// let pts: Vec<[f64; 3]> = (0..144)
///     .map(|i| {
///         let (a, b) = ((i % 12) as f64, (i / 12) as f64);
///         [a / 11.0 + 0.01 * (b * 1.3).sin(), b / 11.0 + 0.01 * (a * 0.7).cos(), 0.0]
///     })
///     .collect();
/// let (w, mass, report) =
///     point_cloud_laplacian(&pts, &PointCloudLaplacianOptions::default()).unwrap();
/// assert_eq!(report.n_points_without_triangles, 0);
/// let area: f64 = mass.iter().sum();
/// assert!((area - 1.0).abs() < 0.05, "{area}");
/// let w = w.to_dense();
/// assert!((0..144).all(|i| (0..144).map(|j| w[(i, j)]).sum::<f64>().abs() < 1e-10));
/// ```
///
/// # Errors
/// [`DecError::NonFiniteCoordinate`]; [`DecError::NeighbourSearch`] if the
/// k-d tree cannot be built; [`DecError::InvalidOption`] for
/// `n_neighbors < 3` or fewer than 4 points, or a bad `mollify_factor`;
/// the robust Laplacian's errors.
///
/// # Performance
/// `O(n·(k log n + k log k))` for the neighbourhoods and local
/// triangulations, then [`robust_laplacian`](fn@crate::robust_laplacian) on
/// about `3n·2` triangles (two per point and corner on a surface).
pub fn point_cloud_laplacian(
    points: &[[f64; 3]],
    opts: &PointCloudLaplacianOptions,
) -> Result<PointCloudOperators, DecError> {
    let local = local_triangulations(points, opts.n_neighbors)?;
    let faces = local.faces;
    let without = local.n_without;
    let n_triangles = faces.len();
    let soup = TriMesh::new(points.to_vec(), faces);
    let (w, mass, robust) = robust_laplacian_of_copies(
        &soup,
        &RobustLaplacianOptions::with_mollify_factor(opts.mollify_factor),
        3.0,
    )?;
    Ok((
        w,
        mass,
        PointCloudReport {
            n_triangles,
            n_points_without_triangles: without,
            robust,
        },
    ))
}

/// The local Delaunay stars of every point (the first half of
/// [`point_cloud_laplacian`](fn@point_cloud_laplacian), shared with
/// [`point_cloud_surface`](fn@crate::point_cloud_surface)).
pub(crate) struct LocalTriangulations {
    /// Star triangles, centre first, counter-clockwise about `normals[centre]`.
    pub faces: Vec<[u32; 3]>,
    /// `faces[star[i]..star[i + 1]]` are the triangles at centre `i`.
    pub star: Vec<usize>,
    /// PCA normal per point (sign arbitrary); `None` for a degenerate
    /// neighbourhood.
    pub normals: Vec<Option<[f64; 3]>>,
    /// The `k` nearest neighbours of each point (itself excluded), nearest first.
    pub neighbors: Vec<Vec<u32>>,
    /// Points without a triangle at the centre.
    pub n_without: usize,
}

/// Validates `points` and `n_neighbors` for the local triangulations and
/// returns [`nearest_neighbors`](fn@crate::nearest_neighbors).
///
/// # Errors
/// As [`point_cloud_laplacian`](fn@point_cloud_laplacian) before the
/// robust Laplacian.
pub(crate) fn neighbourhoods(
    points: &[[f64; 3]],
    n_neighbors: usize,
) -> Result<Vec<Vec<(f64, usize)>>, DecError> {
    let n = points.len();
    if let Some(v) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(DecError::NonFiniteCoordinate { vertex: v });
    }
    if n_neighbors < 3 || n < 4 {
        return Err(DecError::InvalidOption {
            name: if n < 4 {
                "number of points (at least 4)"
            } else {
                "n_neighbors (at least 3)"
            },
            value: if n < 4 { n as f64 } else { n_neighbors as f64 },
        });
    }
    crate::nearest_neighbors(points, n_neighbors)
}

/// Validates `points` and `n_neighbors` and computes the local
/// triangulations (see [`point_cloud_laplacian`](fn@point_cloud_laplacian)).
///
/// # Errors
/// As [`neighbourhoods`].
pub(crate) fn local_triangulations(
    points: &[[f64; 3]],
    n_neighbors: usize,
) -> Result<LocalTriangulations, DecError> {
    let n = points.len();
    let all = neighbourhoods(points, n_neighbors)?;
    let mut out = LocalTriangulations {
        faces: Vec::new(),
        star: Vec::with_capacity(n + 1),
        normals: Vec::with_capacity(n),
        neighbors: Vec::with_capacity(n),
        n_without: 0,
    };
    out.star.push(0);
    for (i, neigh) in all.iter().enumerate() {
        let before = out.faces.len();
        let normal = local_star(points, i, neigh, &mut out.faces);
        if out.faces.len() == before {
            out.n_without += 1;
        }
        out.star.push(out.faces.len());
        out.normals.push(normal);
        out.neighbors
            .push(neigh.iter().map(|&(_, j)| j as u32).collect());
    }
    Ok(out)
}

/// An edge `(a, b)` of the dual hull whose triangle with the origin has
/// `|a × b| ≤ COLLINEAR_TOL·|a||b|` (an angle below ~1e-9 rad at the centre,
/// i.e. the centre on a straight boundary up to round-off) gives no
/// triangle: it would be a sliver that forces mollification everywhere.
const COLLINEAR_TOL: f64 = 1e-9;

/// Appends the Delaunay triangles at `points[i]` of its projected
/// neighbourhood `neigh` (`(squared distance, index)`) to `faces`,
/// counter-clockwise about the returned PCA normal (`None`: degenerate
/// neighbourhood, no triangles).
fn local_star(
    points: &[[f64; 3]],
    i: usize,
    neigh: &[(f64, usize)],
    faces: &mut Vec<[u32; 3]>,
) -> Option<[f64; 3]> {
    let c = points[i];
    let (e1, e2) = tangent_frame(points, c, neigh)?;
    let normal = cross(e1, e2);
    // projected neighbours and their polar duals a = 2q/|q|²
    let mut duals: Vec<([f64; 2], usize)> = Vec::with_capacity(neigh.len() + 1);
    let scale = neigh
        .last()
        .map_or(1.0, |&(d, _)| d.sqrt())
        .max(f64::MIN_POSITIVE);
    for &(_, j) in neigh {
        let d = sub(points[j], c);
        let q = [dot(d, e1) / scale, dot(d, e2) / scale];
        let r2 = q[0] * q[0] + q[1] * q[1];
        if r2 > 1e-24 {
            duals.push(([2.0 * q[0] / r2, 2.0 * q[1] / r2], j));
        }
    }
    if duals.len() < 2 {
        return Some(normal);
    }
    duals.push(([0.0, 0.0], usize::MAX)); // the centre's own dual: the origin
    let hull = convex_hull(&mut duals);
    let m = hull.len();
    if m < 3 {
        return Some(normal);
    }
    for t in 0..m {
        let (a, b) = (hull[t], hull[(t + 1) % m]);
        // An edge at the origin, or one with the origin on it (dropped from
        // the hull as collinear: `p` on a straight boundary), is an
        // unbounded side of the Voronoi cell: no triangle. Otherwise the
        // origin is strictly inside that edge's half-plane.
        let (la, lb) = (a.0[0].hypot(a.0[1]), b.0[0].hypot(b.0[1]));
        if a.1 == usize::MAX
            || b.1 == usize::MAX
            || turn(a.0, b.0, [0.0, 0.0]) <= COLLINEAR_TOL * la * lb
        {
            continue;
        }
        // counter-clockwise in the tangent frame
        faces.push([i as u32, a.1 as u32, b.1 as u32]);
    }
    Some(normal)
}

/// An orthonormal basis of the tangent plane at `c`: the two largest
/// principal directions of the neighbourhood (centred at `c`); `None` for a
/// degenerate neighbourhood.
pub(crate) fn tangent_frame(
    points: &[[f64; 3]],
    c: [f64; 3],
    neigh: &[(f64, usize)],
) -> Option<([f64; 3], [f64; 3])> {
    let mut cov = faer::Mat::<f64>::zeros(3, 3);
    for &(_, j) in neigh {
        let d = sub(points[j], c);
        for r in 0..3 {
            for s in 0..3 {
                cov[(r, s)] += d[r] * d[s];
            }
        }
    }
    let (_, u) = crate::sym_eig(cov.as_ref(), faer::Par::Seq)?;
    let e1 = [u[(0, 2)], u[(1, 2)], u[(2, 2)]];
    let nrm = [u[(0, 0)], u[(1, 0)], u[(2, 0)]];
    let e2 = cross(nrm, e1);
    let l = norm(e2);
    (l > 0.5 && l.is_finite()).then(|| (e1, [e2[0] / l, e2[1] / l, e2[2] / l]))
}

/// `(a − o) × (b − o)`: positive when `o, a, b` turn counter-clockwise.
fn turn(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Counter-clockwise convex hull (Andrew's monotone chain, collinear points
/// dropped) of `pts`, as indices into the sorted `pts`.
fn convex_hull(pts: &mut [([f64; 2], usize)]) -> Vec<([f64; 2], usize)> {
    pts.sort_by(|a, b| {
        a.0[0]
            .total_cmp(&b.0[0])
            .then(a.0[1].total_cmp(&b.0[1]))
            .then(a.1.cmp(&b.1))
    });
    let mut hull: Vec<([f64; 2], usize)> = Vec::with_capacity(pts.len() + 1);
    // lower chain left to right, then the upper chain right to left; each
    // chain pops only its own points
    let chain = |hull: &mut Vec<([f64; 2], usize)>,
                 points: &mut dyn Iterator<Item = ([f64; 2], usize)>| {
        let start = hull.len();
        for p in points {
            while hull.len() >= start + 2
                && turn(hull[hull.len() - 2].0, hull[hull.len() - 1].0, p.0) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop(); // the last point starts the other chain
    };
    chain(&mut hull, &mut pts.iter().copied());
    chain(&mut hull, &mut pts.iter().rev().copied());
    hull
}
