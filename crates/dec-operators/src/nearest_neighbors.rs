//! The k nearest neighbours of every point of a point cloud (k-d tree):
//! the neighbourhoods of the point-cloud Laplacian, its proxy
//! triangulation, the MLS projection and fmap-core's k-NN graph geodesics.

use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};

use crate::DecError;

/// Every point's `min(k, n − 1)` nearest neighbours (itself excluded) as
/// `(squared distance, index)`, nearest first, ties by index
/// (deterministic); `n` lists for `n` points.
///
/// ```
/// let pts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]];
/// let nn = dec_operators::nearest_neighbors(&pts, 1).unwrap();
/// assert_eq!(nn[2], vec![(4.0, 1)]);
/// ```
///
/// # Errors
/// [`DecError::NonFiniteCoordinate`] naming the first bad point,
/// [`DecError::InvalidOption`] for `k = 0` or fewer than 2 points,
/// [`DecError::NeighbourSearch`] if the k-d tree cannot be built.
///
/// # Performance
/// One k-d tree build and one query per point: `O(n·k log n)`; `n·k`
/// entries out.
pub fn nearest_neighbors(
    points: &[[f64; 3]],
    k: usize,
) -> Result<Vec<Vec<(f64, usize)>>, DecError> {
    let n = points.len();
    if let Some(v) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(DecError::NonFiniteCoordinate { vertex: v });
    }
    if k == 0 || n < 2 {
        return Err(DecError::InvalidOption {
            name: if n < 2 {
                "number of points (at least 2)"
            } else {
                "neighbours k (at least 1)"
            },
            value: if n < 2 { n as f64 } else { k as f64 },
        });
    }
    let k = k.min(n - 1);
    let tree = ImmutableKdTree::<f64, 3>::new_from_slice(points).map_err(|e| {
        DecError::NeighbourSearch {
            reason: format!("{e:?}"),
        }
    })?;
    Ok(points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let found = tree
                .query(p)
                .nearest_n::<SquaredEuclidean<f64>>(
                    NonZero::new(k + 1).unwrap_or(NonZero::<usize>::MIN),
                )
                .execute();
            let mut neigh: Vec<(f64, usize)> = found
                .iter()
                .map(|r| (r.distance, r.item as usize))
                .filter(|&(_, j)| j != i)
                .collect();
            neigh.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            neigh.truncate(k);
            neigh
        })
        .collect())
}
