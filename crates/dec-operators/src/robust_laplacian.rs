//! The robust Laplacian for non-manifold triangle meshes (Sharp & Crane 2020,
//! "A Laplacian for Nonmanifold Triangle Meshes"): intrinsic mollification,
//! the tufted cover, intrinsic Delaunay flips on the cover.

use crate::intrinsic_delaunay::make_delaunay;
use crate::intrinsic_triangulation::IntrinsicTriangulation;
use crate::topology::{edge_uses_any, EdgeUse};
use crate::DecError;
use faer::sparse::SparseColMat;
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;

/// Options of [`robust_laplacian`](fn@robust_laplacian).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct RobustLaplacianOptions {
    /// Mollification strength relative to the mean edge length: every edge is
    /// lengthened by the smallest `δ ≥ 0` that gives every triangle a
    /// triangle-inequality slack of at least `mollify_factor × mean edge
    /// length`. Default `1e-5` (as `robust_laplacian`); `0` only repairs
    /// round-off violations. Must be finite and `≥ 0`.
    pub mollify_factor: f64,
}

impl Default for RobustLaplacianOptions {
    fn default() -> Self {
        Self {
            mollify_factor: 1e-5,
        }
    }
}

impl RobustLaplacianOptions {
    /// Options with the given [`mollify_factor`](Self::mollify_factor).
    ///
    /// ```
    /// use dec_operators::RobustLaplacianOptions;
    /// let opts = RobustLaplacianOptions::with_mollify_factor(0.0);
    /// assert_eq!(opts.mollify_factor, 0.0);
    /// assert_eq!(RobustLaplacianOptions::default().mollify_factor, 1e-5);
    /// ```
    pub fn with_mollify_factor(mollify_factor: f64) -> Self {
        Self { mollify_factor }
    }
}

/// Diagnostics of [`robust_laplacian`](fn@robust_laplacian).
#[derive(Clone, Debug, Default, PartialEq)]
#[non_exhaustive]
pub struct RobustReport {
    /// Intrinsic edge flips performed on the tufted cover (each original
    /// face appears twice there, so a manifold mesh needs twice the flips of
    /// [`intrinsic_delaunay`](fn@crate::intrinsic_delaunay)).
    pub n_flips: usize,
    /// The length `δ` added to every edge by mollification (`0` when every
    /// triangle already has enough slack).
    pub mollify_delta: f64,
    /// Undirected input edges with more than two incident faces.
    pub n_non_manifold_edges: usize,
    /// Undirected input edges with exactly one incident face.
    pub n_boundary_edges: usize,
    /// Edges of the tufted cover (`3 × n_faces` of the input).
    pub n_cover_edges: usize,
    /// Minimum of `cot α + cot β` over the cover's edges before flipping.
    pub min_interior_cot_sum_before: f64,
    /// Minimum of `cot α + cot β` over the cover's edges after flipping
    /// (`≥ −DELAUNAY_TOL`, so every off-diagonal of `W` is `≤ 0` up to
    /// round-off).
    pub min_interior_cot_sum_after: f64,
}

/// What [`robust_laplacian`](fn@robust_laplacian) returns: `(W, lumped mass
/// diagonal, report)`, a plain tuple.
pub type RobustOperators = (SparseColMat<usize, f64>, Vec<f64>, RobustReport);

/// Robust cotangent stiffness `W` (`n_vertices × n_vertices`), lumped mass
/// diagonal (`n_vertices` entries) and report, for any triangle mesh:
/// non-manifold edges and vertices, non-orientable, with boundary.
///
/// Algorithm (Sharp & Crane 2020): Euclidean edge lengths, lengthened by the
/// mollification `δ` (see [`RobustLaplacianOptions::mollify_factor`]); the
/// *tufted cover*: every face gets a front and a back copy, and around each
/// undirected edge with faces `F1..Fk` (face-index order) the copies are
/// glued `F1|F2, F2|F3, …, Fk|F1`, always joining the copy of `Fi` that runs
/// the edge as `b→a` with the copy of `Fi+1` that runs it as `a→b` (for
/// `k = 1` the two copies of `F1` are glued to each other), which gives a
/// closed oriented Δ-complex; then intrinsic Delaunay flips
/// ([`make_delaunay`](fn@crate::make_delaunay)). `W` is the cover's cotangent
/// matrix and the mass its lumped (barycentric, intrinsic Heron areas) mass,
/// both halved because every face appears twice.
///
/// Conventions as [`cotan_laplacian`](fn@crate::cotan_laplacian) and
/// [`lumped_mass`](fn@crate::lumped_mass): `W` symmetric PSD, `W·1 = 0`,
/// `W_ij ≤ 0` for `i ≠ j` (up to `DELAUNAY_TOL/4`), eigenproblem
/// `W φ = λ A φ`; the mass sums to the (mollified) surface area with each
/// face counted once. On a closed, consistently oriented manifold mesh the
/// cover is two copies of the mesh, so `W` equals
/// [`intrinsic_delaunay_laplacian`](fn@crate::intrinsic_delaunay_laplacian)
/// (and [`cotan_laplacian`](fn@crate::cotan_laplacian) if it is already
/// Delaunay and `δ = 0`). On a manifold mesh with boundary the boundary edges
/// become flippable (the cover doubles the mesh across them), so `W` can
/// differ from the intrinsic Delaunay Laplacian there. Unreferenced vertices
/// get zero rows and zero mass. Deterministic.
///
/// ```
/// use dec_operators::{robust_laplacian, RobustLaplacianOptions};
/// use mesh_io::TriMesh;
/// // a "book": three pages sharing the spine (0, 1), a non-manifold edge
/// let positions = vec![
///     [0.0, 0.0, 0.0], [0.0, 0.0, 1.0],
///     [1.0, 0.0, 0.5], [-0.6, 0.8, 0.5], [-0.6, -0.8, 0.5],
/// ];
/// let mesh = TriMesh::new(positions, vec![[0, 1, 2], [0, 1, 3], [1, 0, 4]]);
/// let (w, mass, report) = robust_laplacian(&mesh, &RobustLaplacianOptions::default()).unwrap();
/// assert_eq!(report.n_non_manifold_edges, 1);
/// let w = w.to_dense();
/// for i in 0..5 {
///     let row: f64 = (0..5).map(|j| w[(i, j)]).sum();
///     assert!(row.abs() < 1e-12);
///     assert!(mass[i] > 0.0);
/// }
/// assert!((mass.iter().sum::<f64>() - 1.5).abs() < 1e-4); // three faces of area 1/2
/// ```
///
/// Lengths are processed in units of the mean edge length, so tiny or huge
/// coordinates (`1e-150`, `1e150`) give the same `W` and a mass scaled by the
/// squared scale. Coordinate differences above ~1e154 overflow the
/// Euclidean lengths themselves: then `W` and the mass are not finite (no
/// panic, no error).
///
/// # Errors
/// As [`validate_mesh`](crate::validate_mesh);
/// [`DecError::RepeatedVertexInFace`]; [`DecError::InvalidOption`] for a
/// negative or non-finite `mollify_factor`; [`DecError::FlipBudgetExceeded`]
/// (not expected).
///
/// # Performance
/// O(n_vertices + n_faces·log n_faces + n_flips) expected (the log from
/// the deterministic edge sort); the cover has `2·n_faces`
/// faces and `3·n_faces` edges. Memory O(n_faces).
pub fn robust_laplacian(
    mesh: &TriMesh,
    opts: &RobustLaplacianOptions,
) -> Result<RobustOperators, DecError> {
    robust_laplacian_of_copies(mesh, opts, 1.0)
}

/// [`robust_laplacian`] of a triangle list in which every surface triangle
/// appears `copies` times (the point-cloud construction lists each local
/// triangle up to 3 times): `W` and the mass are divided by `2·copies`
/// instead of 2.
pub(crate) fn robust_laplacian_of_copies(
    mesh: &TriMesh,
    opts: &RobustLaplacianOptions,
    copies: f64,
) -> Result<RobustOperators, DecError> {
    let factor = opts.mollify_factor;
    if !(factor.is_finite() && factor >= 0.0) {
        return Err(DecError::InvalidOption {
            name: "mollify_factor",
            value: factor,
        });
    }
    let edges = sorted_edge_uses(mesh)?;
    let mut lengths: Vec<f64> = edges
        .iter()
        .map(|((a, b), _)| {
            norm(sub(
                mesh.positions[*a as usize],
                mesh.positions[*b as usize],
            ))
        })
        .collect();
    // work in units of the mean edge length (W is scale-invariant, the mass
    // scales with unit²): Heron's formula neither underflows nor overflows
    let unit = mean(&lengths);
    let unit = if unit > 0.0 && unit.is_finite() {
        unit
    } else {
        1.0
    };
    lengths.iter_mut().for_each(|l| *l /= unit);
    let delta = mollify_delta(mesh.n_faces(), &edges, &lengths, factor);
    let mut tri = tufted_cover(mesh, &edges, &lengths, delta);
    let idt = make_delaunay(&mut tri)?;
    let w = tri.scaled_cotan_laplacian(0.5 / copies);
    let mass_scale = 0.5 / copies * unit * unit;
    let mass: Vec<f64> = tri.lumped_mass().iter().map(|m| mass_scale * m).collect();
    let report = RobustReport {
        n_flips: idt.n_flips,
        mollify_delta: delta * unit,
        n_non_manifold_edges: edges.iter().filter(|(_, u)| u.len() > 2).count(),
        n_boundary_edges: edges.iter().filter(|(_, u)| u.len() == 1).count(),
        n_cover_edges: idt.n_edges,
        min_interior_cot_sum_before: idt.min_interior_cot_sum_before,
        min_interior_cot_sum_after: idt.min_interior_cot_sum_after,
    };
    Ok((w, mass, report))
}

/// Undirected edges `(min, max)` in sorted order with their uses (face order).
type EdgeList = Vec<((u32, u32), Vec<EdgeUse>)>;

fn sorted_edge_uses(mesh: &TriMesh) -> Result<EdgeList, DecError> {
    let mut edges: EdgeList = edge_uses_any(mesh)?.into_iter().collect();
    edges.sort_unstable_by_key(|(k, _)| *k);
    Ok(edges)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// `δ = max(0, max over corners of (ε − (l_ij + l_jk − l_ki)))` with `ε =
/// factor × mean edge length`.
fn mollify_delta(n_faces: usize, edges: &EdgeList, lengths: &[f64], factor: f64) -> f64 {
    let eps = factor * mean(lengths);
    // face_len[3f + c]: length of the edge opposite corner c of face f
    let mut face_len = vec![0.0; 3 * n_faces];
    for ((_, uses), &l) in edges.iter().zip(lengths) {
        for u in uses {
            face_len[3 * u.face + u.corner] = l;
        }
    }
    let mut delta = 0.0f64;
    for l in face_len.chunks_exact(3) {
        for c in 0..3 {
            let slack = l[(c + 1) % 3] + l[(c + 2) % 3] - l[c];
            delta = delta.max(eps - slack);
        }
    }
    delta
}

/// The tufted cover: front face `f` = `(v0, v1, v2)` (halfedges `3f + c`),
/// back face `n_faces + f` = `(v0, v2, v1)`; around each edge the copies are
/// glued in a cycle, orientation-consistently.
fn tufted_cover(
    mesh: &TriMesh,
    edges: &EdgeList,
    lengths: &[f64],
    delta: f64,
) -> IntrinsicTriangulation {
    let nf = mesh.n_faces();
    let nh = 6 * nf;
    let mut tail = vec![0u32; nh];
    for (f, t) in mesh.faces.iter().enumerate() {
        tail[3 * f..3 * f + 3].copy_from_slice(t);
        tail[3 * (nf + f)..3 * (nf + f) + 3].copy_from_slice(&[t[0], t[2], t[1]]);
    }
    let mut twin = vec![usize::MAX; nh];
    let mut len = vec![0.0; nh];
    for ((_, uses), &l) in edges.iter().zip(lengths) {
        let sides: Vec<(usize, usize)> = interleaved(mesh, uses)
            .into_iter()
            .map(|u| side_halfedges(nf, u))
            .collect();
        // the copy of F_i running b→a meets the copy of F_{i+1} running a→b
        for (this, following) in sides.iter().zip(sides.iter().cycle().skip(1)) {
            let (neg, pos) = (this.1, following.0);
            twin[neg] = pos;
            twin[pos] = neg;
        }
        for &(p, q) in &sides {
            len[p] = l + delta;
            len[q] = l + delta;
        }
    }
    IntrinsicTriangulation::from_halfedges(mesh.n_vertices(), tail, twin, &len)
}

/// The uses of one edge in gluing order: grouped by the face's opposite
/// vertex (ascending), the groups interleaved round-robin (within a group
/// by face index). Copies of one triangle listed several times (the
/// point-cloud soup lists each local triangle once per corner) are then
/// glued to a different triangle whenever there is one, not to each other:
/// two glued copies of the same triangle form a folded kite, whose flip
/// would join the opposite vertex to its own mirror image and break the
/// flat metric of a planar sample. With all opposite vertices distinct
/// (every mesh without repeated faces) this is face-index order.
fn interleaved<'u>(mesh: &TriMesh, uses: &'u [EdgeUse]) -> Vec<&'u EdgeUse> {
    let opposite = |u: &EdgeUse| mesh.faces[u.face][u.corner];
    let mut sorted: Vec<&EdgeUse> = uses.iter().collect();
    sorted.sort_by_key(|u| (opposite(u), u.face));
    let mut groups: Vec<Vec<&EdgeUse>> = Vec::new();
    for u in sorted {
        match groups.last_mut() {
            Some(g) if opposite(g[0]) == opposite(u) => g.push(u),
            _ => groups.push(vec![u]),
        }
    }
    if groups.len() == uses.len() {
        let mut by_face: Vec<&EdgeUse> = uses.iter().collect();
        by_face.sort_by_key(|u| u.face);
        return by_face;
    }
    let mut out = Vec::with_capacity(uses.len());
    for round in 0.. {
        let before = out.len();
        out.extend(groups.iter().filter_map(|g| g.get(round).copied()));
        if out.len() == before {
            break;
        }
    }
    out
}

/// The two cover halfedges of one edge use: `(a→b, b→a)` with `a < b`.
fn side_halfedges(nf: usize, u: &EdgeUse) -> (usize, usize) {
    // front halfedge 3f + c runs v_c → v_{c+1}; the edge opposite corner c
    // starts at corner c + 1. Back face (v0, v2, v1): that edge reversed is
    // back halfedge [1, 0, 2][c].
    let front = 3 * u.face + (u.corner + 1) % 3;
    let back = 3 * (nf + u.face) + [1, 0, 2][u.corner];
    if u.forward {
        (front, back)
    } else {
        (back, front)
    }
}
