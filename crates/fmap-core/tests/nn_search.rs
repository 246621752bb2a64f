//! NnIndex: both backends against the naive oracle, Seq vs rayon, ties.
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
        for backend in [NnBackend::Auto, NnBackend::KdTree, NnBackend::BruteForce] {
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
    for backend in [NnBackend::KdTree, NnBackend::BruteForce] {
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
    for backend in [NnBackend::KdTree, NnBackend::BruteForce] {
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
    for backend in [NnBackend::KdTree, NnBackend::BruteForce] {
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
    for backend in [NnBackend::KdTree, NnBackend::BruteForce] {
        assert_eq!(
            NnIndex::new(grid.as_ref(), backend).nearest(q.as_ref(), Par::Seq),
            vec![0]
        );
    }
}

#[test]
fn auto_picks_tree_in_low_dims_only() {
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
}
