//! Per-vertex geodesic errors of a pointwise map.

use super::GroundTruth;
use crate::error::FmapError;
use crate::geodesic::rows::map_par;
use crate::geodesic::{distance_rows, fps, DistanceSolver, Metric};
use crate::PointMap;
use faer::Par;
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;

/// Geodesic error of every ground-truth pair `(y, x*)`, in pair order:
///
/// `e_k = d_X(T(y_k), x*_k) / sqrt(area_x)`,
///
/// with `d_X` from `solver_x`, a solver **on X** (the shape the map lands
/// on) and `area_x` the surface area of X.
///
/// Pairs are grouped by `x*` (distinct ground-truth targets); each group is
/// one multi-target query `solver_x.distances_to_targets(&[x*], T(y)…)`, run
/// in parallel over groups. With [`crate::geodesic::ExactGeodesic`] each query
/// stops once its farthest target is settled, so the cost scales with the
/// errors themselves (small errors are cheap) and the result is exact.
///
/// # Errors
/// Size mismatches ([`FmapError::SizeMismatch`]: map target count vs
/// `solver_x`), out-of-range pairs, `area_x` not positive.
pub fn geodesic_errors<S: DistanceSolver + ?Sized>(
    solver_x: &S,
    area_x: f64,
    map: &PointMap,
    gt: &GroundTruth,
    par: Par,
) -> Result<Vec<f64>, FmapError> {
    let pairs = checked_pairs(solver_x, area_x, map, gt)?;
    let groups = group_by_x(&pairs);
    let scale = 1.0 / area_x.sqrt();
    let results = map_par(groups.len(), par, |g| {
        let (x, ks) = &groups[g];
        let targets: Vec<u32> = ks
            .iter()
            .map(|&k| map.target[pairs[k].0 as usize])
            .collect();
        solver_x.distances_to_targets(&[*x], &targets)
    });
    let mut errors = vec![0.0; pairs.len()];
    for ((_, ks), res) in groups.iter().zip(results) {
        let d = res?;
        for (&k, dk) in ks.iter().zip(d) {
            errors[k] = dk * scale;
        }
    }
    Ok(errors)
}

/// The checks shared by [`geodesic_errors`] and [`geodesic_error_bounds`];
/// returns the `(y, x*)` pairs.
fn checked_pairs<S: DistanceSolver + ?Sized>(
    solver_x: &S,
    area_x: f64,
    map: &PointMap,
    gt: &GroundTruth,
) -> Result<Vec<(u32, u32)>, FmapError> {
    let n_x = solver_x.n_vertices();
    if map.n_target != n_x {
        return Err(FmapError::SizeMismatch {
            what: "point map target shape (n_X)",
            expected: n_x,
            got: map.n_target,
        });
    }
    if !(area_x.is_finite() && area_x > 0.0) {
        return Err(FmapError::DegenerateMesh {
            reason: "target shape area must be positive",
        });
    }
    gt.check(map.n_source(), n_x)?;
    Ok(gt.pairs())
}

/// Pair indices grouped by `x*` (ascending), pair order inside a group.
fn group_by_x(pairs: &[(u32, u32)]) -> Vec<(u32, Vec<usize>)> {
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by_key(|&k| (pairs[k].1, k));
    let mut groups: Vec<(u32, Vec<usize>)> = Vec::new();
    for k in order {
        let x = pairs[k].1;
        match groups.last_mut() {
            Some((gx, ks)) if *gx == x => ks.push(k),
            _ => groups.push((x, vec![k])),
        }
    }
    groups
}

/// Number of landmark rows behind the bounds of [`geodesic_error_bounds`]
/// (Euclidean farthest-point samples of X, one exact full row each).
pub const BOUND_LANDMARKS: usize = 8;

/// First-tier exact radius of [`geodesic_error_bounds`] (√area units):
/// every query is first propagated to `min(cutoff, FIRST_RADIUS)`.
pub const FIRST_RADIUS: f64 = 0.05;

/// Work budget of the second tier, in first-tier queries per sample: the
/// `m` pairs not settled by the first tier are propagated to the radius
/// `r₁ = min(cutoff, FIRST_RADIUS · √(SECOND_TIER_BUDGET · N / m))`, i.e.
/// a total ball area of at most `SECOND_TIER_BUDGET · N` first-tier balls
/// (ball area ∝ radius²). A good map (≤ 12 % of its errors above 0.05)
/// keeps `r₁ = 0.25`, the curve's full range; a random map gets
/// `r₁ ≈ 0.09`.
pub const SECOND_TIER_BUDGET: f64 = 3.0;

/// Geodesic errors with a cost that does not depend on how bad the map is:
/// exact up to `exact_cutoff`, bounded above it.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorBounds {
    /// Per pair (pair order): the exact error `e_k` when `e_k ≤
    /// exact_cutoff`, otherwise a lower bound `lo_k > exact_cutoff` of it.
    pub lower: Vec<f64>,
    /// Per pair: `e_k` when exact, otherwise an upper bound `hi_k ≥ e_k`.
    pub upper: Vec<f64>,
    /// Per pair: whether `lower` is the exact error.
    pub exact: Vec<bool>,
    /// Pairs whose error is only bounded.
    pub n_bounded: usize,
    /// Every error `≤` this (√area units) is exact.
    pub exact_cutoff: f64,
}

/// Largest X (vertices) on which [`LandmarkRows`] takes its rows from the
/// evaluation's own solver when that solver's full rows are expensive
/// ([`DistanceSolver::expensive_full_rows`]: exact window propagation).
/// Above it the rows are edge-graph Dijkstra distances, which give the
/// upper bounds only. Why: 8 exact full rows cost ~`8 · 57 ms · (n /
/// 5000)^1.5` (FAUST_r 5k: 57 ms a row, `cargo run --release -p geodesic
/// --example exact_rows`), about 20 s on 2 cores at 100k vertices and
/// many minutes at 441k, where they made one `adjmap match --gt` of a
/// failed map spend over ten minutes in its evaluation
/// (docs/BENCHMARKS.md "Progress and ETA"). The benchmark meshes (≤ 28k
/// vertices) keep exact rows. Not tuned on results.
pub const LANDMARK_EXACT_MAX_VERTICES: usize = 100_000;

/// Full rows from a few landmarks of X, for triangle-inequality bounds
/// (built once, reused by every call of [`geodesic_error_bounds`] on the
/// same X): exact rows, or on X above [`LANDMARK_EXACT_MAX_VERTICES`]
/// with an exact solver, edge-graph rows (`d_G ≥ d`), which bound from
/// above only.
#[derive(Clone, Debug, Default)]
pub struct LandmarkRows {
    rows: Vec<Vec<f64>>,
    /// The rows are the solver's distances (else upper bounds of them).
    exact: bool,
}

impl LandmarkRows {
    /// [`BOUND_LANDMARKS`] Euclidean FPS landmarks of `mesh_x`, one row
    /// each. Cost: that many full queries of `solver_x`, or of an edge
    /// graph (`O(n log n)` each) as in the type's docs.
    ///
    /// # Errors
    /// As [`crate::geodesic::fps`] and [`distance_rows`].
    pub fn new<S: DistanceSolver + ?Sized>(
        solver_x: &S,
        mesh_x: &TriMesh,
        par: Par,
    ) -> Result<Self, FmapError> {
        if solver_x.expensive_full_rows()
            && mesh_x.n_vertices() > LANDMARK_EXACT_MAX_VERTICES
            && mesh_x.n_faces() > 0
        {
            return Self::edge_graph(mesh_x, par);
        }
        Ok(Self {
            rows: distance_rows(solver_x, &Self::landmarks(mesh_x)?, par)?,
            exact: true,
        })
    }

    /// The [`BOUND_LANDMARKS`] Euclidean farthest-point landmarks of X.
    fn landmarks(mesh_x: &TriMesh) -> Result<Vec<u32>, FmapError> {
        let n_l = BOUND_LANDMARKS.min(mesh_x.n_vertices());
        Ok(fps(mesh_x, n_l, 0, Metric::Euclidean)?)
    }

    /// The rows [`LandmarkRows::new`] takes on large meshes: edge-graph
    /// Dijkstra distances from the same landmarks (`d_G ≥ d`, upper bounds
    /// only), whatever the size. Cost: [`BOUND_LANDMARKS`] Dijkstras,
    /// `O(n log n)` each.
    ///
    /// # Errors
    /// As [`crate::geodesic::fps`], [`crate::geodesic::EdgeGraph::new`] and
    /// [`distance_rows`].
    pub fn edge_graph(mesh_x: &TriMesh, par: Par) -> Result<Self, FmapError> {
        let graph = crate::geodesic::EdgeGraph::new(mesh_x)?;
        Ok(Self {
            rows: distance_rows(&graph, &Self::landmarks(mesh_x)?, par)?,
            exact: false,
        })
    }

    /// Whether the rows are exact (lower and upper bounds) or edge-graph
    /// upper bounds (upper bounds only).
    pub fn is_exact(&self) -> bool {
        self.exact
    }

    /// `(max_l |d(l,a) − d(l,b)|, min_l d(l,a) + d(l,b))`; the first is 0
    /// for edge-graph rows (`|d_G(l,a) − d_G(l,b)|` bounds nothing).
    fn bounds(&self, a: usize, b: usize) -> (f64, f64) {
        let (lo, hi) = self
            .rows
            .iter()
            .fold((0.0f64, f64::INFINITY), |(lo, hi), r| {
                (lo.max((r[a] - r[b]).abs()), hi.min(r[a] + r[b]))
            });
        (if self.exact { lo } else { 0.0 }, hi)
    }
}

/// As [`geodesic_errors`] (same units, `√area_x`), at a cost bounded
/// whatever the map: exact queries stop at a geodesic radius
/// ([`DistanceSolver::distances_to_targets_within`]) in two tiers — every
/// pair to `FIRST_RADIUS`, then the pairs left over to the radius
/// `r₁ ≤ cutoff` the budget [`SECOND_TIER_BUDGET`] allows — and a pair
/// whose error exceeds the radius it was given gets the rigorous bounds
///
/// `max(r·√A, |p_a − p_b|, max_l |d(l,a) − d(l,b)|) ≤ d(a, b) ≤ min_l (d(l,a) + d(l,b))`
///
/// (triangle inequalities with exact rows from the landmarks `l`,
/// `landmarks`, built on first need; on meshes above
/// [`LANDMARK_EXACT_MAX_VERTICES`] with an exact solver, edge-graph rows,
/// which keep the upper bound and drop the `max_l` term of the lower
/// one). Every error `≤ exact_cutoff = r₁`
/// is exact. Solvers that do not stop at a radius (full rows, row tables)
/// give every error exactly.
///
/// # Errors
/// As [`geodesic_errors`], plus a NaN `cutoff` or a mesh/solver size
/// mismatch.
///
/// # Performance
/// At most `(1 + SECOND_TIER_BUDGET) · N` exact propagations over balls
/// of radius `FIRST_RADIUS·√A` (in area), plus [`BOUND_LANDMARKS`] full
/// rows once per X if some pair is bounded (Dijkstras above
/// [`LANDMARK_EXACT_MAX_VERTICES`]; `docs/BENCHMARKS.md`, "Evaluation of
/// bad maps").
#[allow(clippy::too_many_arguments)]
pub fn geodesic_error_bounds<S: DistanceSolver + ?Sized>(
    solver_x: &S,
    mesh_x: &TriMesh,
    area_x: f64,
    map: &PointMap,
    gt: &GroundTruth,
    cutoff: f64,
    landmarks: &mut Option<LandmarkRows>,
    par: Par,
) -> Result<ErrorBounds, FmapError> {
    if cutoff.is_nan() {
        return Err(FmapError::NonFinite { what: "cutoff" });
    }
    let pairs = checked_pairs(solver_x, area_x, map, gt)?;
    if mesh_x.n_vertices() != solver_x.n_vertices() {
        return Err(FmapError::SizeMismatch {
            what: "mesh X vs geodesic solver",
            expected: solver_x.n_vertices(),
            got: mesh_x.n_vertices(),
        });
    }
    let root = area_x.sqrt();
    // Same rounding as `geodesic_errors`: exact pairs agree bit for bit.
    let scale = 1.0 / root;
    let n = pairs.len();
    let mut lower = vec![0.0; n];
    let mut exact = vec![false; n];
    // One tier: the listed pairs at radius `r` (√area units).
    let mut tier = |ks: &[usize], r: f64| -> Result<Vec<usize>, FmapError> {
        let sub: Vec<(u32, u32)> = ks.iter().map(|&k| pairs[k]).collect();
        let groups = group_by_x(&sub);
        let results = map_par(groups.len(), par, |g| {
            let (x, js) = &groups[g];
            let targets: Vec<u32> = js.iter().map(|&j| map.target[sub[j].0 as usize]).collect();
            solver_x.distances_to_targets_within(&[*x], &targets, r * root)
        });
        let mut left = Vec::new();
        for ((_, js), res) in groups.iter().zip(results) {
            for (&j, dj) in js.iter().zip(res?) {
                match dj {
                    Some(d) => {
                        lower[ks[j]] = d * scale;
                        exact[ks[j]] = true;
                    }
                    None => left.push(ks[j]),
                }
            }
        }
        left.sort_unstable();
        Ok(left)
    };
    // An infinite cutoff asks for every error exactly: no budget.
    let r0 = if cutoff == f64::INFINITY {
        cutoff
    } else {
        cutoff.min(FIRST_RADIUS)
    };
    let all: Vec<usize> = (0..n).collect();
    let mut left = tier(&all, r0)?;
    let mut reached = r0;
    if !left.is_empty() && cutoff > r0 {
        let grow = (SECOND_TIER_BUDGET * n as f64 / left.len() as f64).sqrt();
        let r1 = cutoff.min(r0 * grow);
        left = tier(&left, r1)?;
        reached = r1;
    }
    let mut upper = lower.clone();
    if !left.is_empty() {
        if landmarks.is_none() {
            *landmarks = Some(LandmarkRows::new(solver_x, mesh_x, par)?);
        }
        let lm = landmarks.as_ref().expect("set above");
        for &k in &left {
            let (a, b) = (
                map.target[pairs[k].0 as usize] as usize,
                pairs[k].1 as usize,
            );
            let chord = norm(sub(mesh_x.positions[a], mesh_x.positions[b]));
            let (llo, lhi) = lm.bounds(a, b);
            let lo = (reached * root).max(chord).max(llo);
            lower[k] = lo * scale;
            upper[k] = lhi.max(lo) * scale;
        }
    }
    Ok(ErrorBounds {
        lower,
        upper,
        exact,
        n_bounded: left.len(),
        exact_cutoff: if left.is_empty() { cutoff } else { reached },
    })
}
