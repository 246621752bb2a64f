//! Exact nearest-neighbour search among the rows of a matrix.
//!
//! [`NnIndex`] is built once over `n` points (the rows of an `n × d`
//! matrix) and queried many times (ICP and ZoomOut rebuild it per
//! iteration, but query it with all `n_Y` rows at once).
//!
//! Two exact backends:
//! - a `kiddo` k-d tree ([`NnBackend::KdTree`]) for `d ≤ 10`;
//! - a blocked brute force ([`NnBackend::BruteForce`]) that evaluates
//!   `‖q − p‖² = ‖p‖² − 2 p·q + ‖q‖²` with one dense GEMM `P Q_bᵀ`
//!   per tile of [`BRUTE_POINT_TILE`] points × [`BRUTE_QUERY_BLOCK`] queries
//!   (1 MiB, stays in cache), then a vectorised argmin per column with a
//!   running best across tiles. Memory `O(tile)` per thread.
//!
//! - a cluster-pruned search ([`NnBackend::Clustered`]) for large `n`:
//!   the points are split into `≈ √n` clusters (strided centres, every
//!   point in its nearest centre's cluster, radius `R_j` measured); the
//!   queries are grouped by their nearest centre, and each group is
//!   compared (one GEMM per cluster, as the brute force's tiles) with its
//!   home cluster, then only with the clusters whose lower bound
//!   `‖q − c_j‖ − R_j` (triangle inequality, with a rounding slack) does
//!   not exceed some query's best distance so far. Exact like the others
//!   (the same indices as the brute force on the tests' data and on the
//!   TOSCA cat0 → cat6 map, byte for byte); how many clusters a group
//!   visits depends on the data: on spectral embeddings of a surface a
//!   fraction, so ZoomOut's final full-resolution search on a 172k-vertex
//!   FAUST pair went from 72 s to 11.8 s (2 threads, docs/BENCHMARKS.md);
//!   on data with no structure it degrades to the brute force plus the
//!   clustering. Memory: a second copy of the points (`n·d` values).
//!
//! [`NnBackend::Auto`] uses the k-d tree for `d ≤` [`KD_TREE_MAX_DIM`], the
//! brute force above, and the clustered search from [`CLUSTER_MIN_POINTS`]
//! points on. The crossover was MEASURED on this machine
//! (`cargo bench -p fmap-core --bench nn_crossover`, release, 1 thread,
//! rows of real LB embeddings of two FAUST_r shapes; see the constant).
//!
//! # Ties
//! Both backends return the lowest index among points at exactly the same
//! (computed) squared distance. The brute force's `‖p‖² − 2p·q` form has
//! rounding error `≈ 1e-16·(‖p‖² + ‖q‖²)`, so two points whose exact
//! distances differ by less than that may be ordered differently than an
//! exact evaluation would order them.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZero;

/// Largest dimension for which [`NnBackend::Auto`] picks the k-d tree.
///
/// Measured with `benches/nn_crossover.rs` (release, 1 thread, n = m =
/// 5 000 rows of FAUST_r LB eigenvectors, build + all queries), in ms:
///
/// | d        | 4   | 8   | 12  | 16  | 32  | 64   | 100  |
/// |----------|-----|-----|-----|-----|-----|------|------|
/// | k-d tree | 8.6 | 19  | 65  | 121 | 364 | 1090 | 1614 |
/// | brute    | 18  | 21  | 24  | 27  | 40  | 66   | 139  |
///
/// so the two cross at d ≈ 8 (at n = 1 000 brute force is as fast from
/// d = 4 on). Single runs on a shared 2-core machine: ±30 %.
pub const KD_TREE_MAX_DIM: usize = 7;

/// Queries per brute-force block (one rayon task).
pub const BRUTE_QUERY_BLOCK: usize = 128;

/// Points per brute-force tile: each GEMM writes a
/// `BRUTE_POINT_TILE × BRUTE_QUERY_BLOCK` tile (1 MiB, cache-resident).
pub const BRUTE_POINT_TILE: usize = 1024;

/// Smallest number of indexed points from which [`NnBackend::Auto`] uses
/// the clustered search in `d > KD_TREE_MAX_DIM` dimensions. Below it the
/// brute force is kept, so the meshes of the benchmarks up to SCAPE's
/// 12.5k vertices (and the 1 000 ZoomOut samples) go the same way as
/// before the clustered search existed. Above it, measured with
/// `cargo xtask bench-scale --data ../shared/data/FAUST --subdivide M
/// --threads 2` (the ZoomOut column, which ends with the full-resolution
/// search at `d = 100`): 27.5k vertices 2.21 → 1.41 s, 62k 9.67 → 3.12 s,
/// 110k 29.6 → 6.7 s, 172k 72.0 → 11.8 s, the same error and ZoomOut
/// residual at every size. Not tuned further.
pub const CLUSTER_MIN_POINTS: usize = 20_000;

/// Largest query group of the clustered search (its scratch is
/// `2·K·g` values, `K ≈ √n` clusters).
const CLUSTER_GROUP_MAX: usize = 2048;

/// `min_i (g_i + s_i)` and its lowest index, in 8 independent lanes so the
/// loop vectorises; run through `pulp`'s runtime dispatch, which compiles it
/// for AVX2 when the CPU has it (the baseline build is SSE2). Comparisons
/// and one addition per entry only, so the result is the same on every
/// instruction set.
fn argmin_lanes(g: &[f64], s: &[f64]) -> (f64, usize) {
    struct Op<'a>(&'a [f64], &'a [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = (f64, usize);
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _simd: S) -> (f64, usize) {
            argmin_lanes_scalar(self.0, self.1)
        }
    }
    pulp::Arch::new().dispatch(Op(g, s))
}

#[inline(always)]
fn argmin_lanes_scalar(g: &[f64], s: &[f64]) -> (f64, usize) {
    // Two passes that vectorise: the minimum in 8 lanes (`v < m ? v : m`,
    // one `minpd`; NaN entries never win), then the first index holding it
    // (the same sums, so the same values). Smallest index on ties; `(∞, 0)`
    // when no entry is below `+∞`.
    const L: usize = 8;
    let mut mv = [f64::INFINITY; L];
    let (gc, sc) = (g.chunks_exact(L), s.chunks_exact(L));
    let (gt, st) = (gc.remainder(), sc.remainder());
    for (gl, sl) in gc.zip(sc) {
        for l in 0..L {
            let v = gl[l] + sl[l];
            mv[l] = if v < mv[l] { v } else { mv[l] };
        }
    }
    let mut best = mv
        .iter()
        .copied()
        .fold(f64::INFINITY, |a, b| if b < a { b } else { a });
    for (&x, &y) in gt.iter().zip(st) {
        let v = x + y;
        best = if v < best { v } else { best };
    }
    if best == f64::INFINITY {
        return (best, 0);
    }
    let i = g
        .iter()
        .zip(s)
        .position(|(&x, &y)| x + y == best)
        .expect("the minimum is attained");
    (best, i)
}

/// Which search structure an [`NnIndex`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NnBackend {
    /// k-d tree for `d ≤ KD_TREE_MAX_DIM`, brute force otherwise.
    #[default]
    Auto,
    /// Force the k-d tree (falls back to brute force for `d > 10` or `d = 0`).
    KdTree,
    /// Force the blocked GEMM brute force.
    BruteForce,
    /// Force the cluster-pruned search (any `d ≥ 1`; build `O(n^{3/2} d)`).
    Clustered,
}

macro_rules! kd_variants {
    ($($name:ident = $k:literal),*) => {
        enum KdAny { $($name(ImmutableKdTree<f64, $k>)),* }

        impl KdAny {
            fn build(points: MatRef<'_, f64>) -> Option<Self> {
                match points.ncols() {
                    $($k => {
                        let pts: Vec<[f64; $k]> = (0..points.nrows())
                            .map(|i| std::array::from_fn(|j| points[(i, j)]))
                            .collect();
                        ImmutableKdTree::<f64, $k>::new_from_slice(&pts).ok().map(KdAny::$name)
                    })*
                    _ => None,
                }
            }

            /// Nearest point to `q`, lowest index on exact ties.
            fn nearest(&self, q: &[f64]) -> (u32, f64) {
                match self {
                    $(KdAny::$name(t) => {
                        let qa: [f64; $k] = std::array::from_fn(|j| q[j]);
                        let two = t
                            .query(&qa)
                            .nearest_n::<SquaredEuclidean<f64>>(NonZero::new(2).expect("2 > 0"))
                            .execute();
                        let best = &two[0];
                        if two.len() > 1 && two[1].distance == best.distance {
                            // Exact tie: collect every point at that distance.
                            let all = t
                                .query(&qa)
                                .within::<SquaredEuclidean<f64>>(best.distance)
                                .execute();
                            let item = all
                                .iter()
                                .filter(|r| r.distance == best.distance)
                                .map(|r| r.item)
                                .min()
                                .unwrap_or(best.item);
                            (item, best.distance)
                        } else {
                            (best.item, best.distance)
                        }
                    })*
                }
            }
        }
    };
}

kd_variants!(
    D1 = 1,
    D2 = 2,
    D3 = 3,
    D4 = 4,
    D5 = 5,
    D6 = 6,
    D7 = 7,
    D8 = 8,
    D9 = 9,
    D10 = 10
);

enum Inner {
    Kd(KdAny),
    Brute { sq_norms: Vec<f64> },
    Clustered(Clusters),
}

/// The clusters of [`NnBackend::Clustered`].
struct Clusters {
    /// `‖c_j‖²` per centre.
    center_sq: Vec<f64>,
    /// Brute-force index over the `K` centres (points of the index; it
    /// assigns the points at build time and groups the queries at query
    /// time; its rows are the centres `c_j`).
    center_index: Box<NnIndex>,
    /// Radius per cluster: the largest member distance to its centre
    /// (computed as `‖p − c‖`, enlarged by `1e-12` relative).
    radius: Vec<f64>,
    /// Members of each cluster (`n_j × d`), original indices increasing.
    members: Vec<Mat<f64>>,
    /// `‖p‖²` of the members.
    member_sq: Vec<Vec<f64>>,
    /// Original indices of the members.
    member_idx: Vec<Vec<u32>>,
    /// Largest `‖p‖²` (for the rounding slack).
    max_sq: f64,
}

impl Clusters {
    /// `O(n·K·d)` for the assignment (the brute force against the
    /// centres), `K = ⌈√n⌉`.
    fn new(points: MatRef<'_, f64>) -> Self {
        let (n, d) = (points.nrows(), points.ncols());
        let k = ((n as f64).sqrt().ceil() as usize).clamp(1, n);
        // strided centres: deterministic, spread along the input order
        let picks: Vec<usize> = (0..k).map(|j| j * n / k).collect();
        let centers = Mat::<f64>::from_fn(k, d, |j, c| points[(picks[j], c)]);
        let center_index = Box::new(NnIndex::new(centers.as_ref(), NnBackend::BruteForce));
        let assign = center_index.nearest(points, Par::Seq);
        let mut member_idx: Vec<Vec<u32>> = vec![Vec::new(); k];
        for (i, &a) in assign.iter().enumerate() {
            member_idx[a as usize].push(i as u32);
        }
        let mut radius = vec![0.0f64; k];
        let mut members = Vec::with_capacity(k);
        let mut member_sq = Vec::with_capacity(k);
        for (j, idx) in member_idx.iter().enumerate() {
            let m = Mat::<f64>::from_fn(idx.len(), d, |r, c| points[(idx[r] as usize, c)]);
            for r in 0..idx.len() {
                let r2: f64 = (0..d).map(|c| (m[(r, c)] - centers[(j, c)]).powi(2)).sum();
                radius[j] = radius[j].max(r2.sqrt() * (1.0 + 1e-12));
            }
            member_sq.push(row_sq_norms(m.as_ref()));
            members.push(m);
        }
        let max_sq = member_sq.iter().flatten().copied().fold(0.0, f64::max);
        Self {
            center_sq: row_sq_norms(centers.as_ref()),
            center_index,
            radius,
            members,
            member_sq,
            member_idx,
            max_sq,
        }
    }

    /// Nearest points of the queries `qg` (`g × d`, all with cluster `home`
    /// as their nearest centre): cluster `home` first, then every cluster
    /// whose lower bound `‖q − c_j‖ − R_j` does not exceed some query's best
    /// distance so far (plus a rounding slack), each as one GEMM against
    /// the whole group. Returns `(‖p − q‖², index)` per query, computed as
    /// `max(0, ‖p‖² − 2p·q + ‖q‖²)` (lowest index on ties).
    fn group(&self, home: usize, qg: MatRef<'_, f64>) -> Vec<(f64, u32)> {
        let (g, k) = (qg.nrows(), self.center_index.len());
        let qn = row_sq_norms(qg);
        let slack: Vec<f64> = qn.iter().map(|&v| 1e-10 * (v + self.max_sq)).collect();
        // distances to every centre (difference form is not needed: the
        // slack covers the expansion's rounding)
        let mut cd = Mat::<f64>::zeros(k, g);
        matmul(
            cd.as_mut(),
            Accum::Replace,
            self.center_index.points.as_ref(),
            qg.transpose(),
            -2.0,
            Par::Seq,
        );
        let mut lb = Mat::<f64>::zeros(k, g);
        for q in 0..g {
            for j in 0..k {
                let d2 = (cd[(j, q)] + self.center_sq[j] + qn[q]).max(0.0);
                lb[(j, q)] = (d2 - slack[q]).max(0.0).sqrt() - self.radius[j];
            }
        }
        let mut best = vec![(f64::INFINITY, u32::MAX); g];
        let mut tile = Mat::<f64>::zeros(0, 0);
        self.scan(home, qg, &mut best, &mut tile);
        // the other clusters by their smallest bound over the group
        let mut order: Vec<(f64, usize)> = (0..k)
            .filter(|&j| j != home)
            .map(|j| ((0..g).map(|q| lb[(j, q)]).fold(f64::INFINITY, f64::min), j))
            .collect();
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(_, j) in &order {
            let needed = (0..g).any(|q| {
                let lo = lb[(j, q)];
                lo <= 0.0 || lo * lo <= best[q].0 + qn[q] + slack[q]
            });
            if needed {
                self.scan(j, qg, &mut best, &mut tile);
            }
        }
        for (b, &q) in best.iter_mut().zip(&qn) {
            b.0 = (b.0 + q).max(0.0);
        }
        best
    }

    /// One GEMM of cluster `j`'s members against the group, then the best
    /// `(v, index)` per query updated (lowest index on ties).
    fn scan(&self, j: usize, qg: MatRef<'_, f64>, best: &mut [(f64, u32)], tile: &mut Mat<f64>) {
        let m = &self.members[j];
        if m.nrows() == 0 {
            return;
        }
        if tile.nrows() < m.nrows() || tile.ncols() < qg.nrows() {
            *tile = Mat::zeros(m.nrows().max(tile.nrows()), qg.nrows().max(tile.ncols()));
        }
        let mut t = tile.as_mut().submatrix_mut(0, 0, m.nrows(), qg.nrows());
        matmul(
            t.as_mut(),
            Accum::Replace,
            m.as_ref(),
            qg.transpose(),
            -2.0,
            Par::Seq,
        );
        let sq = &self.member_sq[j];
        let idx = &self.member_idx[j];
        for (q, bq) in best.iter_mut().enumerate() {
            let col = t
                .as_ref()
                .col(q)
                .try_as_col_major()
                .expect("contiguous column");
            let (v, i) = argmin_lanes(col.as_slice(), sq);
            let i = idx[i];
            if v < bq.0 || (v == bq.0 && i < bq.1) {
                *bq = (v, i);
            }
        }
    }
}

/// An exact nearest-neighbour index over the `n` rows of an `n × d` matrix.
///
/// Built once ([`NnIndex::new`], cost `O(n log n)` for the tree, `O(n·d)`
/// for brute force, `O(n^{3/2} d)` for the clustered search), queried with
/// [`NnIndex::nearest`].
pub struct NnIndex {
    points: Mat<f64>,
    inner: Inner,
}

impl std::fmt::Debug for NnIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NnIndex")
            .field("n", &self.points.nrows())
            .field("d", &self.points.ncols())
            .field("backend", &self.backend())
            .finish()
    }
}

impl NnIndex {
    /// Builds an index over the rows of `points` (`n × d`).
    ///
    /// # Panics
    /// If `points` has no rows (a caller bug: nothing to search) or contains
    /// non-finite values.
    pub fn new(points: MatRef<'_, f64>, backend: NnBackend) -> Self {
        assert!(points.nrows() > 0, "NnIndex over zero points");
        assert!(
            (0..points.ncols()).all(|j| (0..points.nrows()).all(|i| points[(i, j)].is_finite())),
            "NnIndex points must be finite"
        );
        let d = points.ncols();
        let use_kd = match backend {
            NnBackend::Auto => (1..=KD_TREE_MAX_DIM).contains(&d),
            NnBackend::KdTree => (1..=10).contains(&d),
            NnBackend::BruteForce | NnBackend::Clustered => false,
        };
        let clustered = match backend {
            NnBackend::Auto => !use_kd && points.nrows() >= CLUSTER_MIN_POINTS,
            NnBackend::Clustered => d > 0,
            NnBackend::KdTree | NnBackend::BruteForce => false,
        };
        let inner = if clustered {
            Inner::Clustered(Clusters::new(points))
        } else if use_kd {
            match KdAny::build(points) {
                Some(t) => Inner::Kd(t),
                None => Inner::Brute {
                    sq_norms: row_sq_norms(points),
                },
            }
        } else {
            Inner::Brute {
                sq_norms: row_sq_norms(points),
            }
        };
        Self {
            points: points.to_owned(),
            inner,
        }
    }

    /// The backend actually in use (never `Auto`).
    pub fn backend(&self) -> NnBackend {
        match self.inner {
            Inner::Kd(_) => NnBackend::KdTree,
            Inner::Brute { .. } => NnBackend::BruteForce,
            Inner::Clustered(_) => NnBackend::Clustered,
        }
    }

    /// Number of indexed points `n`.
    pub fn len(&self) -> usize {
        self.points.nrows()
    }

    /// Always `false` (an index has at least one point).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Dimension `d` of the points.
    pub fn dim(&self) -> usize {
        self.points.ncols()
    }

    /// For each row of `queries` (`m × d`), the index of the nearest point
    /// (lowest index on ties). Returns `m` indices.
    ///
    /// # Panics
    /// If `queries.ncols() != self.dim()`.
    ///
    /// # Performance
    /// Tree: `O(m log n)` expected. Brute force: `O(m·n·d)` flops in GEMMs.
    /// Clustered: `O(m·√n·d)` for the centres plus one `n_j × d × g` GEMM
    /// per visited cluster and query group. `par` splits the queries into
    /// blocks (the clustered search: groups) processed by rayon; each runs
    /// single-threaded, so the result is the same for every thread count.
    pub fn nearest(&self, queries: MatRef<'_, f64>, par: Par) -> Vec<u32> {
        self.nearest_with_dist(queries, par).0
    }

    /// Like [`NnIndex::nearest`], also returning the squared distances
    /// (clamped at 0 for the brute force's rounding).
    pub fn nearest_with_dist(&self, queries: MatRef<'_, f64>, par: Par) -> (Vec<u32>, Vec<f64>) {
        assert_eq!(
            queries.ncols(),
            self.dim(),
            "query dimension {} != index dimension {}",
            queries.ncols(),
            self.dim()
        );
        let m = queries.nrows();
        let mut idx = vec![0u32; m];
        let mut dist = vec![0f64; m];
        let parallel = matches!(par, Par::Rayon(n) if n.get() > 1);
        match &self.inner {
            Inner::Kd(tree) => {
                let d = self.dim();
                let work = |(start, (ic, dc)): (usize, (&mut [u32], &mut [f64]))| {
                    let mut q = vec![0.0; d];
                    for (r, (io, dout)) in ic.iter_mut().zip(dc.iter_mut()).enumerate() {
                        for (j, qj) in q.iter_mut().enumerate() {
                            *qj = queries[(start + r, j)];
                        }
                        let (i, dd) = tree.nearest(&q);
                        *io = i;
                        *dout = dd;
                    }
                };
                const CH: usize = 1024;
                if parallel {
                    idx.par_chunks_mut(CH)
                        .zip(dist.par_chunks_mut(CH))
                        .enumerate()
                        .for_each(|(c, pair)| work((c * CH, pair)));
                } else {
                    idx.chunks_mut(CH)
                        .zip(dist.chunks_mut(CH))
                        .enumerate()
                        .for_each(|(c, pair)| work((c * CH, pair)));
                }
            }
            Inner::Clustered(cl) => {
                // every query's nearest centre, then one group per centre
                let home = cl.center_index.nearest(queries, par);
                let k = cl.center_index.len();
                let mut groups: Vec<Vec<u32>> = vec![Vec::new(); k];
                for (q, &h) in home.iter().enumerate() {
                    groups[h as usize].push(q as u32);
                }
                // groups of at most CLUSTER_GROUP_MAX queries (bounded
                // K × g scratch even when many queries share a centre)
                let chunks: Vec<(usize, &[u32])> = groups
                    .iter()
                    .enumerate()
                    .flat_map(|(j, qs)| qs.chunks(CLUSTER_GROUP_MAX).map(move |c| (j, c)))
                    .collect();
                let d = self.dim();
                let run = |&(j, qs): &(usize, &[u32])| -> Vec<(f64, u32)> {
                    let qg = Mat::<f64>::from_fn(qs.len(), d, |r, c| queries[(qs[r] as usize, c)]);
                    cl.group(j, qg.as_ref())
                };
                let results: Vec<Vec<(f64, u32)>> = if parallel {
                    chunks.par_iter().map(run).collect()
                } else {
                    chunks.iter().map(run).collect()
                };
                for (&(_, qs), res) in chunks.iter().zip(&results) {
                    for (&q, &(d2, i)) in qs.iter().zip(res) {
                        idx[q as usize] = if i == u32::MAX { 0 } else { i };
                        dist[q as usize] = d2;
                    }
                }
            }
            Inner::Brute { sq_norms } => {
                let n = self.len();
                let b = BRUTE_QUERY_BLOCK;
                let p = self.points.as_ref();
                let work = |(c, (ic, dc)): (usize, (&mut [u32], &mut [f64])), g: &mut Mat<f64>| {
                    let start = c * b;
                    let len = ic.len();
                    let qb = queries.subrows(start, len);
                    let mut best = [(f64::INFINITY, 0usize); BRUTE_QUERY_BLOCK];
                    let mut p0 = 0;
                    while p0 < n {
                        let pl = BRUTE_POINT_TILE.min(n - p0);
                        let mut gv = g.as_mut().submatrix_mut(0, 0, pl, len);
                        matmul(
                            gv.as_mut(),
                            Accum::Replace,
                            p.subrows(p0, pl),
                            qb.transpose(),
                            -2.0,
                            Par::Seq,
                        );
                        let sq = &sq_norms[p0..p0 + pl];
                        for (r, br) in best.iter_mut().enumerate().take(len) {
                            let col = gv
                                .as_ref()
                                .col(r)
                                .try_as_col_major()
                                .expect("contiguous column");
                            let (v, i) = argmin_lanes(col.as_slice(), sq);
                            // Strict `<`: earlier tiles (lower indices) win ties.
                            if v < br.0 {
                                *br = (v, p0 + i);
                            }
                        }
                        p0 += pl;
                    }
                    for r in 0..len {
                        let qn: f64 = (0..qb.ncols()).map(|j| qb[(r, j)] * qb[(r, j)]).sum();
                        ic[r] = best[r].1 as u32;
                        dc[r] = (best[r].0 + qn).max(0.0);
                    }
                };
                let rows = BRUTE_POINT_TILE.min(n);
                if parallel {
                    idx.par_chunks_mut(b)
                        .zip(dist.par_chunks_mut(b))
                        .enumerate()
                        .for_each(|x| with_tile(rows, b, |g| work(x, g)));
                } else {
                    with_tile(rows, b, |g| {
                        for x in idx.chunks_mut(b).zip(dist.chunks_mut(b)).enumerate() {
                            work(x, g);
                        }
                    });
                }
            }
        }
        (idx, dist)
    }
}

/// Runs `f` on this thread's brute-force distance tile (at least
/// `rows × cols`; its contents are scratch, every use overwrites what it
/// reads). Kept per thread between calls, so the many small searches of a
/// ZoomOut do not allocate and zero a 1 MiB tile each; at most
/// `BRUTE_POINT_TILE × BRUTE_QUERY_BLOCK` doubles per thread that searched.
/// A re-entrant use (not made by this module) gets a fresh tile.
fn with_tile<R>(rows: usize, cols: usize, f: impl FnOnce(&mut Mat<f64>) -> R) -> R {
    use std::cell::RefCell;
    thread_local! {
        static TILE: RefCell<Mat<f64>> = RefCell::new(Mat::zeros(0, 0));
    }
    TILE.with(|t| match t.try_borrow_mut() {
        Ok(mut t) => {
            if t.nrows() < rows || t.ncols() < cols {
                *t = Mat::zeros(rows.max(t.nrows()), cols.max(t.ncols()));
            }
            f(&mut t)
        }
        Err(_) => f(&mut Mat::zeros(rows, cols)),
    })
}

fn row_sq_norms(p: MatRef<'_, f64>) -> Vec<f64> {
    let mut s = vec![0.0; p.nrows()];
    for j in 0..p.ncols() {
        for (i, si) in s.iter_mut().enumerate() {
            *si += p[(i, j)] * p[(i, j)];
        }
    }
    s
}

/// Naive `O(m·n·d)` reference: exact squared distances, lowest index on ties.
/// For tests and oracles.
pub fn nearest_naive(points: MatRef<'_, f64>, queries: MatRef<'_, f64>) -> Vec<u32> {
    (0..queries.nrows())
        .map(|q| {
            let mut best = f64::INFINITY;
            let mut bi = 0u32;
            for i in 0..points.nrows() {
                let d: f64 = (0..points.ncols())
                    .map(|j| (points[(i, j)] - queries[(q, j)]).powi(2))
                    .sum();
                if d < best {
                    best = d;
                    bi = i as u32;
                }
            }
            bi
        })
        .collect()
}
