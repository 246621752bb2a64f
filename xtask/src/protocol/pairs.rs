//! Choosing and sharding the evaluation pairs.

use super::dataset::Dataset;
use anyhow::{bail, Result};
use rand::seq::SliceRandom;
use rand::SeedableRng;

/// A slice `index/count` of the pair list (`--shard i/n`, 0-based `i`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (a, b) = s.split_once('/').ok_or("expected i/n, e.g. 0/4")?;
        let index: usize = a.parse().map_err(|_| format!("bad shard index `{a}`"))?;
        let count: usize = b.parse().map_err(|_| format!("bad shard count `{b}`"))?;
        if count == 0 || index >= count {
            return Err(format!("shard {index}/{count}: need 0 ≤ i < n"));
        }
        Ok(Shard { index, count })
    }
}

/// The ordered pairs `(source, target)` (shape indices) to evaluate.
///
/// - `n_pairs = Some(N)`: the paper's protocol — `N` distinct random ordered
///   pairs of different shapes drawn with a ChaCha8 generator seeded by
///   `seed` (all pairs when `N` exceeds their number).
/// - otherwise the dataset's listed test pairs if any, else all ordered
///   pairs of different shapes.
///
/// Random and "all" pairs only join shapes whose ground truth is comparable
/// (same `.vts` length: the same class of TOSCA, the same template).
///
/// Then the shard's slice (every `count`-th pair starting at `index`).
///
/// # Errors
/// When fewer than two shapes are available.
pub fn select_pairs(
    ds: &Dataset,
    n_pairs: Option<usize>,
    seed: u64,
    shard: Option<Shard>,
) -> Result<Vec<(usize, usize)>> {
    let n = ds.shapes.len();
    if n < 2 {
        bail!("{}: need at least 2 shapes, found {n}", ds.name);
    }
    // Only pairs with ground truth between them: equal `.vts` lengths (same
    // class / template) in the corres layout.
    let related = |i: usize, j: usize| ds.shapes[i].gt_len == ds.shapes[j].gt_len;
    let all: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
        .filter(|&(i, j)| related(i, j))
        .collect();
    let mut pairs = match (n_pairs, &ds.test_pairs) {
        (Some(k), _) => {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut v = all;
            v.shuffle(&mut rng);
            v.truncate(k);
            v
        }
        (None, Some(listed)) if !listed.is_empty() => listed
            .iter()
            .filter_map(|(a, b)| Some((ds.index_of(a)?, ds.index_of(b)?)))
            .collect(),
        _ => all,
    };
    if let Some(s) = shard {
        pairs = pairs.into_iter().skip(s.index).step_by(s.count).collect();
    }
    Ok(pairs)
}
