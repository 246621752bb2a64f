//! Geodesic distance rows (exact, or heat-method for quick fixture runs)
//! shared by every method and pair that lands on the same target shape.

use fmap_core::geodesic::{DistanceSolver, ExactGeodesic, HeatSolver};
use fmap_core::FmapError;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Which distances the protocols evaluate with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Geodesics {
    /// Exact polyhedral geodesics (improved Chen–Han); the protocol's default.
    Exact,
    /// Heat method (Crane et al. 2013): ≈ 1–2 % mean relative error, one
    /// prefactored solve per row, for quick runs.
    Heat,
}

/// A distance solver that memoises single-source rows. Evaluation queries
/// one source (a ground-truth target vertex) at a time; the sampled protocol
/// uses the same sources for every method and every pair with this target,
/// so each row is computed once per run.
pub struct CachedGeodesic {
    inner: Box<dyn DistanceSolver>,
    n: usize,
    rows: Mutex<HashMap<u32, Arc<Vec<f64>>>>,
}

impl CachedGeodesic {
    /// Wraps an exact solver for a mesh with `n` vertices.
    pub fn new(inner: ExactGeodesic, n: usize) -> Self {
        Self {
            inner: Box::new(inner),
            n,
            rows: Mutex::new(HashMap::new()),
        }
    }

    /// The solver of kind `kind` for `mesh`, memoised.
    ///
    /// # Errors
    /// Degenerate meshes (see [`ExactGeodesic::new`], [`HeatSolver::new`]).
    pub fn for_mesh(mesh: &mesh_io::TriMesh, kind: Geodesics) -> Result<Self, FmapError> {
        let inner: Box<dyn DistanceSolver> = match kind {
            Geodesics::Exact => Box::new(ExactGeodesic::new(mesh)?),
            Geodesics::Heat => Box::new(HeatSolver::new(mesh)?),
        };
        Ok(Self {
            inner,
            n: mesh.n_vertices(),
            rows: Mutex::new(HashMap::new()),
        })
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
