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
//! [`NnBackend::Auto`] uses the k-d tree for `d ≤` [`KD_TREE_MAX_DIM`] and
//! the brute force above. The crossover was MEASURED on this machine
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

/// `min_i (g_i + s_i)` and its lowest index, in 8 independent lanes so the
/// loop vectorises.
fn argmin_lanes(g: &[f64], s: &[f64]) -> (f64, usize) {
    const L: usize = 8;
    let mut mv = [f64::INFINITY; L];
    let mut mi = [0usize; L];
    let chunks = g.len() / L;
    for c in 0..chunks {
        let (gc, sc) = (&g[c * L..c * L + L], &s[c * L..c * L + L]);
        for l in 0..L {
            let v = gc[l] + sc[l];
            let better = v < mv[l];
            mv[l] = if better { v } else { mv[l] };
            mi[l] = if better { c * L + l } else { mi[l] };
        }
    }
    let mut best = (f64::INFINITY, usize::MAX);
    for l in 0..L {
        if mv[l] < best.0 || (mv[l] == best.0 && mi[l] < best.1) {
            best = (mv[l], mi[l]);
        }
    }
    for i in chunks * L..g.len() {
        let v = g[i] + s[i];
        if v < best.0 {
            best = (v, i);
        }
    }
    if best.1 == usize::MAX {
        best.1 = 0;
    }
    best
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
}

/// An exact nearest-neighbour index over the `n` rows of an `n × d` matrix.
///
/// Built once ([`NnIndex::new`], cost `O(n log n)` for the tree, `O(n·d)`
/// for brute force), queried with [`NnIndex::nearest`].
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
            NnBackend::BruteForce => false,
        };
        let inner = if use_kd {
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
    /// `par` splits the queries into blocks processed by rayon; each block
    /// runs single-threaded.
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
                let tile = || Mat::<f64>::zeros(BRUTE_POINT_TILE.min(n), b);
                if parallel {
                    idx.par_chunks_mut(b)
                        .zip(dist.par_chunks_mut(b))
                        .enumerate()
                        .for_each_init(tile, |g, x| work(x, g));
                } else {
                    let mut g = tile();
                    for x in idx.chunks_mut(b).zip(dist.chunks_mut(b)).enumerate() {
                        work(x, &mut g);
                    }
                }
            }
        }
        (idx, dist)
    }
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
