//! NnIndex: every backend against the naive oracle, Seq vs rayon, ties, and
//! the clustered search on near-ties and on clustered and spread-out data.
mod common;

use common::random_mat;
use faer::{Mat, Par};
use fmap_core::nn_search::{nearest_naive, NnBackend, NnIndex};

#[test]
fn backends_match_naive_oracle_all_dims() {
    for d in 1..=12 {
        let pts = random_mat(700, d, 10 + d as u64);
        let qs = random_mat(333, d, 100 + d as u64);
        let oracle = nearest_naive(pts.as_ref(), qs.as_ref());
        for backend in [
            NnBackend::Auto,
            NnBackend::KdTree,
            NnBackend::BruteForce,
            NnBackend::Clustered,
        ] {
            let idx = NnIndex::new(pts.as_ref(), backend);
            let got = idx.nearest(qs.as_ref(), Par::Seq);
            assert_eq!(
                got,
                oracle,
                "d = {d}, backend {backend:?} (used {:?})",
                idx.backend()
            );
        }
    }
}

#[test]
fn sequential_and_parallel_agree() {
    let pts = random_mat(3000, 20, 1);
    let qs = random_mat(2500, 20, 2);
    for backend in [
        NnBackend::KdTree,
        NnBackend::BruteForce,
        NnBackend::Clustered,
    ] {
        let p3 = pts.as_ref().subcols(0, 3);
        let q3 = qs.as_ref().subcols(0, 3);
        let (p, q) = if backend == NnBackend::KdTree {
            (p3, q3)
        } else {
            (pts.as_ref(), qs.as_ref())
        };
        let idx = NnIndex::new(p, backend);
        let (a, da) = idx.nearest_with_dist(q, Par::Seq);
        let (b, db) = idx.nearest_with_dist(q, Par::rayon(2));
        assert_eq!(a, b);
        assert_eq!(da, db);
    }
}

#[test]
fn distances_are_squared_euclidean() {
    let pts = random_mat(200, 5, 3);
    let qs = random_mat(50, 5, 4);
    for backend in [
        NnBackend::KdTree,
        NnBackend::BruteForce,
        NnBackend::Clustered,
    ] {
        let (i, d) = NnIndex::new(pts.as_ref(), backend).nearest_with_dist(qs.as_ref(), Par::Seq);
        for q in 0..50 {
            let exact: f64 = (0..5)
                .map(|j| (pts[(i[q] as usize, j)] - qs[(q, j)]).powi(2))
                .sum();
            assert!(
                (exact - d[q]).abs() < 1e-12,
                "{backend:?}: {exact} vs {}",
                d[q]
            );
        }
    }
}

#[test]
fn exact_ties_pick_lowest_index() {
    // Duplicated points: points 0..50 repeated as 50..100 (reversed order).
    let base = random_mat(50, 3, 7);
    let pts = Mat::<f64>::from_fn(100, 3, |i, j| {
        if i < 50 {
            base[(49 - i, j)]
        } else {
            base[(i - 50, j)]
        }
    });
    for backend in [
        NnBackend::KdTree,
        NnBackend::BruteForce,
        NnBackend::Clustered,
    ] {
        let idx = NnIndex::new(pts.as_ref(), backend);
        let got = idx.nearest(base.as_ref(), Par::Seq);
        for (q, &g) in got.iter().enumerate() {
            assert_eq!(g as usize, 49 - q, "{backend:?}");
        }
    }
    // Equidistant distinct points on a grid: query at the centre of a cell.
    let grid = Mat::<f64>::from_fn(4, 2, |i, j| {
        [[1.0, 1.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]][i][j]
    });
    let q = Mat::<f64>::from_fn(1, 2, |_, _| 0.5);
    for backend in [
        NnBackend::KdTree,
        NnBackend::BruteForce,
        NnBackend::Clustered,
    ] {
        assert_eq!(
            NnIndex::new(grid.as_ref(), backend).nearest(q.as_ref(), Par::Seq),
            vec![0]
        );
    }
}

#[test]
fn auto_picks_the_backend_by_dimension_and_size() {
    let low = random_mat(10, 3, 1);
    let high = random_mat(10, 30, 1);
    assert_eq!(
        NnIndex::new(low.as_ref(), NnBackend::Auto).backend(),
        NnBackend::KdTree
    );
    assert_eq!(
        NnIndex::new(high.as_ref(), NnBackend::Auto).backend(),
        NnBackend::BruteForce
    );
    assert_eq!(
        NnIndex::new(high.as_ref(), NnBackend::KdTree).backend(),
        NnBackend::BruteForce
    );
    // from CLUSTER_MIN_POINTS points on, the clustered search above 7 dims
    let n = fmap_core::nn_search::CLUSTER_MIN_POINTS;
    let large = random_mat(n, 30, 2);
    let large_low = random_mat(n, 3, 3);
    let below = random_mat(n - 1, 30, 4);
    assert_eq!(
        NnIndex::new(large.as_ref(), NnBackend::Auto).backend(),
        NnBackend::Clustered
    );
    assert_eq!(
        NnIndex::new(large_low.as_ref(), NnBackend::Auto).backend(),
        NnBackend::KdTree
    );
    assert_eq!(
        NnIndex::new(below.as_ref(), NnBackend::Auto).backend(),
        NnBackend::BruteForce
    );
}

/// Points on spheres about two queries whose radii differ by a relative
/// 1e-9 … 1e-5, at offsets from the origin up to 1e3 times the radius (so
/// `‖p‖² − 2p·q` cancels heavily), shuffled so that the nearest is not the
/// first index: the clustered search, whose clusters all straddle the
/// pruning bound here, must still return the naive oracle's answer; and
/// on well-separated blobs (most clusters pruned) as well.
#[test]
fn clustered_search_is_exact_on_near_ties_and_blobs() {
    let d = 24;
    for (offset, step) in [
        (0.0, 1e-9),
        (10.0, 1e-8),
        (1e3, 1e-7),
        (1.0, 1e-6),
        (0.0, 1e-5),
    ] {
        let dirs = random_mat(3000, d, 5);
        let centres = random_mat(40, d, 6);
        let mut pts = Mat::<f64>::zeros(3000 * 2, d);
        let mut qs = Mat::<f64>::zeros(2, d);
        for c in 0..2 {
            for j in 0..d {
                qs[(c, j)] = offset + centres[(c, j)];
            }
            for i in 0..3000 {
                // radius 1 + step·((7919·i + 1234) mod 3000): a permutation
                let r = 1.0 + step * ((7919 * i + 1234) % 3000) as f64;
                let nrm: f64 = (0..d).map(|j| dirs[(i, j)].powi(2)).sum::<f64>().sqrt();
                for j in 0..d {
                    pts[(c * 3000 + i, j)] = qs[(c, j)] + r * dirs[(i, j)] / nrm;
                }
            }
        }
        let oracle = nearest_naive(pts.as_ref(), qs.as_ref());
        let first = (0..3000).find(|i| (7919 * i + 1234) % 3000 == 0).unwrap() as u32;
        assert_ne!(first, 0);
        assert_eq!(
            oracle,
            vec![first, 3000 + first],
            "offset {offset}, step {step}"
        );
        let idx = NnIndex::new(pts.as_ref(), NnBackend::Clustered);
        assert_eq!(idx.backend(), NnBackend::Clustered);
        for par in [Par::Seq, Par::rayon(2)] {
            assert_eq!(
                idx.nearest(qs.as_ref(), par),
                oracle,
                "offset {offset}, step {step}"
            );
        }
    }
    // 50 tight blobs far apart, queries near random blobs
    let d = 16;
    let blob = random_mat(50, d, 8);
    let noise = random_mat(5000, d, 9);
    let pts = Mat::<f64>::from_fn(5000, d, |i, j| 100.0 * blob[(i % 50, j)] + noise[(i, j)]);
    let qn = random_mat(700, d, 10);
    let qs = Mat::<f64>::from_fn(700, d, |i, j| {
        100.0 * blob[((i * 7) % 50, j)] + 1.5 * qn[(i, j)]
    });
    let oracle = nearest_naive(pts.as_ref(), qs.as_ref());
    let idx = NnIndex::new(pts.as_ref(), NnBackend::Clustered);
    let (got, dist) = idx.nearest_with_dist(qs.as_ref(), Par::Seq);
    assert_eq!(got, oracle);
    for (q, (&i, &dd)) in got.iter().zip(&dist).enumerate() {
        let exact: f64 = (0..d)
            .map(|j| (pts[(i as usize, j)] - qs[(q, j)]).powi(2))
            .sum();
        assert!(
            (exact - dd).abs() <= 1e-9 * exact.max(1.0),
            "{exact} vs {dd}"
        );
    }
}

/// Smooth "spectral-like" rows (products of sines of a random 3-D cloud:
/// points near a 3-manifold in `d` dimensions, like LB embeddings): the
/// clustered search returns exactly the brute force's indices, at 1 and 2
/// threads.
#[test]
fn clustered_equals_brute_force_on_smooth_embeddings() {
    let embed = |n: usize, d: usize, seed: u64| {
        let base = random_mat(n, 3, seed);
        Mat::<f64>::from_fn(n, d, |i, j| {
            let f = 1.0 + j as f64 * 0.7;
            (f * base[(i, 0)] + 0.3 * j as f64).sin() * (0.5 * f * base[(i, 1)]).cos()
                + 0.1 * (f * base[(i, 2)]).sin()
        })
    };
    let (p, q) = (embed(6000, 40, 11), embed(4000, 40, 12));
    let brute = NnIndex::new(p.as_ref(), NnBackend::BruteForce).nearest(q.as_ref(), Par::Seq);
    let idx = NnIndex::new(p.as_ref(), NnBackend::Clustered);
    assert_eq!(idx.nearest(q.as_ref(), Par::Seq), brute);
    assert_eq!(idx.nearest(q.as_ref(), Par::rayon(2)), brute);
}

/// 5 000 queries at (almost) the same place share one centre: the group is
/// split into bounded chunks and every query still gets the brute force's
/// answer.
#[test]
fn clustered_search_splits_a_crowded_group() {
    let pts = random_mat(3000, 12, 21);
    let jitter = random_mat(5000, 12, 22);
    let qs = Mat::<f64>::from_fn(5000, 12, |i, j| pts[(7, j)] + 1e-3 * jitter[(i, j)]);
    let brute = NnIndex::new(pts.as_ref(), NnBackend::BruteForce).nearest(qs.as_ref(), Par::Seq);
    let idx = NnIndex::new(pts.as_ref(), NnBackend::Clustered);
    assert_eq!(idx.nearest(qs.as_ref(), Par::rayon(2)), brute);
    assert!(brute.iter().all(|&i| i == 7));
}
