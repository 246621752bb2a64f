//! Exact geodesic distance rows shared by every method and pair that lands
//! on the same target shape.

use fmap_core::geodesic::{DistanceSolver, ExactGeodesic};
use fmap_core::FmapError;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// An [`ExactGeodesic`] solver that memoises single-source rows. Evaluation
/// queries one source (a ground-truth target vertex) at a time; the sampled
/// protocol uses the same sources for every method and every pair with this
/// target, so each row is computed once per run.
pub struct CachedGeodesic {
    inner: ExactGeodesic,
    n: usize,
    rows: Mutex<HashMap<u32, Arc<Vec<f64>>>>,
}

impl CachedGeodesic {
    /// Wraps an exact solver for a mesh with `n` vertices.
    pub fn new(inner: ExactGeodesic, n: usize) -> Self {
        Self {
            inner,
            n,
            rows: Mutex::new(HashMap::new()),
        }
    }

    fn row(&self, s: u32) -> Result<Arc<Vec<f64>>, FmapError> {
        if let Some(r) = self.rows.lock().expect("cache lock").get(&s) {
            return Ok(r.clone());
        }
        let r = Arc::new(self.inner.distances_from(&[s])?);
        self.rows.lock().expect("cache lock").insert(s, r.clone());
        Ok(r)
    }
}

impl DistanceSolver for CachedGeodesic {
    fn n_vertices(&self) -> usize {
        self.n
    }

    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, FmapError> {
        match sources {
            [s] => Ok(self.row(*s)?.as_ref().clone()),
            _ => self.inner.distances_from(sources),
        }
    }

    fn distances_to_targets(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, FmapError> {
        match sources {
            [s] => {
                let row = self.row(*s)?;
                targets
                    .iter()
                    .map(|&t| {
                        row.get(t as usize)
                            .copied()
                            .ok_or(FmapError::IndexOutOfRange {
                                what: "geodesic target",
                                index: t as usize,
                                bound: self.n,
                            })
                    })
                    .collect()
            }
            _ => self.inner.distances_to_targets(sources, targets),
        }
    }
}
