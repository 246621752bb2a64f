//! Intrinsic Delaunay cotangent Laplacian (Bobenko & Springborn 2007).

use crate::intrinsic_triangulation::IntrinsicTriangulation;
use crate::DecError;
use faer::sparse::SparseColMat;
use mesh_io::TriMesh;
use std::collections::VecDeque;

/// An interior edge is flipped when `cot α + cot β < −DELAUNAY_TOL`
/// (dimensionless). Edges within the tolerance (co-circular quads, e.g. the
/// diagonals of a regular grid) are left alone.
pub const DELAUNAY_TOL: f64 = 1e-12;

/// Diagnostics of [`intrinsic_delaunay`](fn@intrinsic_delaunay).
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct IdtReport {
    /// Number of intrinsic edge flips performed.
    pub n_flips: usize,
    /// Number of edges (unchanged by flips).
    pub n_edges: usize,
    /// Interior edges that violated the Delaunay condition before flipping.
    pub n_non_delaunay_before: usize,
    /// Minimum of `cot α + cot β` over interior edges before flipping.
    pub min_interior_cot_sum_before: f64,
    /// Minimum of `cot α + cot β` over interior edges after flipping
    /// (`≥ −DELAUNAY_TOL`).
    pub min_interior_cot_sum_after: f64,
    /// Boundary edges whose single cotangent is negative (opposite angle
    /// obtuse) after flipping. Boundary edges cannot be flipped, so these keep
    /// a positive off-diagonal entry in `W`; only vertex insertion would fix
    /// them (out of scope).
    pub n_negative_boundary_edges: usize,
}

/// Makes the triangulation intrinsically Delaunay by edge flips and returns it
/// with its report.
///
/// Algorithm: queue every interior edge; pop `e`; if `cot α + cot β <
/// −DELAUNAY_TOL` (or `e` is the long side of a zero-area face), flip it and
/// queue the four outer edges of its quad. Terminates (Bobenko–Springborn);
/// the vertex set and the flat metric are unchanged, only the triangulation
/// changes, so the resulting `W` discretises the same Laplace–Beltrami
/// operator but with non-negative interior edge weights (maximum principle).
///
/// # Errors
/// As [`IntrinsicTriangulation::from_mesh`]; [`DecError::FlipBudgetExceeded`]
/// after `100·n_edges + 1000` flips (not expected).
///
/// # Performance
/// O(n_edges + n_flips) expected; typically `n_flips` is a small multiple of
/// the number of non-Delaunay edges.
pub fn intrinsic_delaunay(mesh: &TriMesh) -> Result<(IntrinsicTriangulation, IdtReport), DecError> {
    let mut tri = IntrinsicTriangulation::from_mesh(mesh)?;
    let report = make_delaunay(&mut tri)?;
    Ok((tri, report))
}

/// Flips the edges of any intrinsic triangulation (e.g. one built with
/// [`IntrinsicTriangulation::from_mesh`], or the tufted cover inside
/// [`robust_laplacian`](fn@crate::robust_laplacian)) until it is intrinsically
/// Delaunay; the flip loop of [`intrinsic_delaunay`](fn@intrinsic_delaunay).
///
/// ```
/// use dec_operators::{make_delaunay, IntrinsicTriangulation};
/// let mut tri = IntrinsicTriangulation::from_mesh(&mesh_gen::icosphere(1)).unwrap();
/// let report = make_delaunay(&mut tri).unwrap();
/// assert_eq!(report.n_flips, 0); // an icosphere is already Delaunay
/// ```
///
/// # Errors
/// [`DecError::FlipBudgetExceeded`] after `100·n_edges + 1000` flips (not
/// expected).
///
/// # Performance
/// O(n_edges + n_flips) expected.
pub fn make_delaunay(tri: &mut IntrinsicTriangulation) -> Result<IdtReport, DecError> {
    let n_edges = tri.n_edges();
    let interior: Vec<usize> = (0..n_edges).filter(|&e| tri.is_interior_edge(e)).collect();
    let min_sum = |t: &IntrinsicTriangulation| {
        interior
            .iter()
            .map(|&e| t.cotan_weight_sum(e))
            .fold(f64::INFINITY, f64::min)
    };
    let mut report = IdtReport {
        n_edges,
        n_non_delaunay_before: interior
            .iter()
            .filter(|&&e| tri.is_non_delaunay(e, DELAUNAY_TOL))
            .count(),
        min_interior_cot_sum_before: min_sum(tri),
        ..IdtReport::default()
    };
    report.n_flips = flip_until_delaunay(tri, &interior)?;
    report.min_interior_cot_sum_after = min_sum(tri);
    report.n_negative_boundary_edges = (0..n_edges)
        .filter(|&e| !tri.is_interior_edge(e) && tri.cotan_weight_sum(e) < -DELAUNAY_TOL)
        .count();
    Ok(report)
}

/// The queue-based flip loop; returns the number of flips.
fn flip_until_delaunay(
    tri: &mut IntrinsicTriangulation,
    interior: &[usize],
) -> Result<usize, DecError> {
    let n_edges = tri.n_edges();
    let max_flips = 100 * n_edges + 1000;
    let mut n_flips = 0;
    let mut queued = vec![false; n_edges];
    let mut queue: VecDeque<usize> = VecDeque::with_capacity(interior.len());
    for &e in interior {
        queued[e] = true;
        queue.push_back(e);
    }
    while let Some(e) = queue.pop_front() {
        queued[e] = false;
        if !tri.is_non_delaunay(e, DELAUNAY_TOL) {
            continue;
        }
        if n_flips == max_flips {
            return Err(DecError::FlipBudgetExceeded { max_flips });
        }
        tri.flip(e);
        n_flips += 1;
        for n in tri.quad_edges(e) {
            if !queued[n] && tri.is_interior_edge(n) {
                queued[n] = true;
                queue.push_back(n);
            }
        }
    }
    Ok(n_flips)
}

/// Intrinsic Delaunay cotangent Laplacian `W_IDT` (`n_vertices ×
/// n_vertices`, symmetric PSD, `W·1 = 0`, same sign convention as
/// [`cotan_laplacian`](fn@crate::cotan_laplacian)) and the flip report.
///
/// After flipping, every off-diagonal entry coming from interior edges is
/// `≤ DELAUNAY_TOL/2` (i.e. non-positive up to round-off); boundary edges with
/// an obtuse opposite angle are counted in
/// [`IdtReport::n_negative_boundary_edges`]. On an already Delaunay mesh no
/// flip happens and `W_IDT` equals `cotan_laplacian` up to round-off
/// (cotangents from lengths instead of coordinates). Pair it with
/// [`IntrinsicTriangulation::lumped_mass`] (from [`intrinsic_delaunay`](fn@intrinsic_delaunay)) or
/// with the extrinsic masses.
///
/// # Errors
/// As [`intrinsic_delaunay`](fn@intrinsic_delaunay).
pub fn intrinsic_delaunay_laplacian(
    mesh: &TriMesh,
) -> Result<(SparseColMat<usize, f64>, IdtReport), DecError> {
    let (tri, report) = intrinsic_delaunay(mesh)?;
    Ok((tri.cotan_laplacian(), report))
}
