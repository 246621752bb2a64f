//! Geodesic distance rows (exact, or heat-method for quick fixture runs)
//! shared by every method and pair that lands on the same target shape.

use fmap_core::geodesic::GeodesicError;
use fmap_core::geodesic::{DistanceSolver, ExactGeodesic, HeatSolver};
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

/// The entries `targets` of a distance row (typed error for an index past
/// the row).
fn pick_targets(row: &[f64], targets: &[u32]) -> Result<Vec<f64>, GeodesicError> {
    targets
        .iter()
        .map(|&t| {
            row.get(t as usize)
                .copied()
                .ok_or(GeodesicError::IndexOutOfRange {
                    what: "geodesic target",
                    index: t as usize,
                    bound: row.len(),
                })
        })
        .collect()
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

    fn row(&self, s: u32) -> Result<Arc<Vec<f64>>, GeodesicError> {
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

    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        match sources {
            [s] => Ok(self.row(*s)?.as_ref().clone()),
            _ => self.inner.distances_from(sources),
        }
    }

    fn distances_to_targets(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, GeodesicError> {
        match sources {
            [s] => pick_targets(&self.row(*s)?, targets),
            _ => self.inner.distances_to_targets(sources, targets),
        }
    }
}

/// Full distance rows of one target shape from a fixed set of sources (the
/// ground-truth images `x*` of the sampled pairs), shared by every method
/// and every pair that lands on this shape.
///
/// The protocols sample the ground-truth pairs on the **target** side
/// (farthest points among the `x*`), so the sources depend on the target
/// shape only: a 100-pair FAUST run computes `9 × 1000` rows instead of
/// `100 × 1000`, and the rows are stored in the cache folder keyed by the
/// mesh content and the geodesic kind, so a second run computes none.
pub struct RowTable {
    n: usize,
    rows: HashMap<u32, Vec<f64>>,
}

/// What [`RowTable::build`] did.
#[derive(Clone, Copy, Debug, Default)]
pub struct RowStats {
    /// Rows read from the cache file.
    pub loaded: usize,
    /// Rows computed in this run.
    pub computed: usize,
}

/// File magic and version of the row cache.
const ROWS_MAGIC: &[u8; 8] = b"ADJGEOR1";

fn rows_key(mesh: &mesh_io::TriMesh, kind: Geodesics) -> u64 {
    let mut h = spectral_basis::cache::Fnv1a64::default();
    h.write(b"xtask/geodesic-rows/");
    h.write(ROWS_MAGIC);
    h.write_u64(match kind {
        Geodesics::Exact => 1,
        Geodesics::Heat => 2,
    });
    h.write_mesh(mesh);
    h.finish()
}

/// Reads a row file: `ROWS_MAGIC`, `n: u64`, `count: u64`, then `count`
/// records `(source: u32, n × f64)`, little endian. Anything that does not
/// match exactly (size, `n`, a source `≥ n`) is ignored: the rows are then
/// recomputed.
fn read_rows(path: &std::path::Path, n: usize) -> HashMap<u32, Vec<f64>> {
    let mut out = HashMap::new();
    let Ok(bytes) = std::fs::read(path) else {
        return out;
    };
    let rec = 4 + 8 * n;
    if bytes.len() < 24 || &bytes[..8] != ROWS_MAGIC {
        return out;
    }
    let u64_at = |o: usize| u64::from_le_bytes(bytes[o..o + 8].try_into().expect("8 bytes"));
    let (fn_, count) = (u64_at(8) as usize, u64_at(16) as usize);
    if fn_ != n || count.checked_mul(rec).and_then(|b| b.checked_add(24)) != Some(bytes.len()) {
        return out;
    }
    for r in 0..count {
        let o = 24 + r * rec;
        let s = u32::from_le_bytes(bytes[o..o + 4].try_into().expect("4 bytes"));
        if s as usize >= n {
            return HashMap::new();
        }
        let row = bytes[o + 4..o + rec]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        out.insert(s, row);
    }
    out
}

fn write_rows(
    path: &std::path::Path,
    n: usize,
    rows: &HashMap<u32, Vec<f64>>,
) -> std::io::Result<()> {
    let mut keys: Vec<u32> = rows.keys().copied().collect();
    keys.sort_unstable();
    let mut buf = Vec::with_capacity(24 + keys.len() * (4 + 8 * n));
    buf.extend_from_slice(ROWS_MAGIC);
    buf.extend_from_slice(&(n as u64).to_le_bytes());
    buf.extend_from_slice(&(keys.len() as u64).to_le_bytes());
    for s in keys {
        buf.extend_from_slice(&s.to_le_bytes());
        for d in &rows[&s] {
            buf.extend_from_slice(&d.to_le_bytes());
        }
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    mesh_io::write_bytes_atomic(path, &buf)
}

impl RowTable {
    /// Rows of `mesh` from every vertex in `sources` (deduplicated), read
    /// from `cache_dir` where present and computed (in parallel, one
    /// single-source solve each) otherwise; the file is rewritten atomically
    /// when rows were added. `cache_dir = None` keeps everything in memory.
    ///
    /// Memory `8 · n · #sources` bytes (FAUST: 1000 sources × 6890 vertices
    /// = 55 MB). Cost per computed row: one exact window propagation over the
    /// whole mesh (≈ 0.1–0.25 s at 5–7k vertices) or one heat-method solve.
    ///
    /// # Errors
    /// Degenerate meshes, sources `≥ n`.
    pub fn build(
        mesh: &mesh_io::TriMesh,
        kind: Geodesics,
        sources: &[u32],
        cache_dir: Option<&std::path::Path>,
    ) -> Result<(Self, RowStats), GeodesicError> {
        use rayon::prelude::*;
        let n = mesh.n_vertices();
        let path = cache_dir.map(|d| d.join(format!("{:016x}.georows", rows_key(mesh, kind))));
        let mut rows = path.as_deref().map(|p| read_rows(p, n)).unwrap_or_default();
        let mut want = sources.to_vec();
        want.sort_unstable();
        want.dedup();
        if let Some(&s) = want.iter().find(|&&s| s as usize >= n) {
            return Err(GeodesicError::IndexOutOfRange {
                what: "geodesic source",
                index: s as usize,
                bound: n,
            });
        }
        let missing: Vec<u32> = want
            .iter()
            .copied()
            .filter(|s| !rows.contains_key(s))
            .collect();
        let stats = RowStats {
            loaded: want.len() - missing.len(),
            computed: missing.len(),
        };
        if !missing.is_empty() {
            let solver: Box<dyn DistanceSolver> = match kind {
                Geodesics::Exact => Box::new(ExactGeodesic::new(mesh)?),
                Geodesics::Heat => Box::new(HeatSolver::new(mesh)?),
            };
            let new: Vec<(u32, Vec<f64>)> = missing
                .par_iter()
                .map(|&s| solver.distances_from(&[s]).map(|r| (s, r)))
                .collect::<Result<_, _>>()?;
            rows.extend(new);
            if let Some(p) = &path {
                // A failed cache write only costs the next run the rows again.
                if let Err(e) = write_rows(p, n, &rows) {
                    eprintln!("warning: geodesic row cache {}: {e}", p.display());
                }
            }
        }
        Ok((Self { n, rows }, stats))
    }

    fn row(&self, s: u32) -> Result<&[f64], GeodesicError> {
        self.rows
            .get(&s)
            .map(Vec::as_slice)
            .ok_or(GeodesicError::IndexOutOfRange {
                what: "geodesic source without a precomputed row",
                index: s as usize,
                bound: self.n,
            })
    }
}

impl DistanceSolver for RowTable {
    fn n_vertices(&self) -> usize {
        self.n
    }

    /// Single-source rows only (the evaluator's queries).
    fn distances_from(&self, sources: &[u32]) -> Result<Vec<f64>, GeodesicError> {
        match sources {
            [s] => Ok(self.row(*s)?.to_vec()),
            _ => Err(GeodesicError::Empty {
                what: "RowTable answers single-source queries only",
            }),
        }
    }

    fn distances_to_targets(
        &self,
        sources: &[u32],
        targets: &[u32],
    ) -> Result<Vec<f64>, GeodesicError> {
        let [s] = sources else {
            return Err(GeodesicError::Empty {
                what: "RowTable answers single-source queries only",
            });
        };
        pick_targets(self.row(*s)?, targets)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_table_round_trips_through_the_cache_and_matches_the_solver() {
        let mesh = mesh_gen::icosphere(2);
        let dir = std::env::temp_dir().join(format!("xtask-georows-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let sources = [5u32, 0, 17, 5, 40];
        let (a, st) = RowTable::build(&mesh, Geodesics::Exact, &sources, Some(&dir)).unwrap();
        assert_eq!((st.loaded, st.computed), (0, 4));
        let (b, st) = RowTable::build(&mesh, Geodesics::Exact, &sources, Some(&dir)).unwrap();
        assert_eq!((st.loaded, st.computed), (4, 0));
        let exact = ExactGeodesic::new(&mesh).unwrap();
        for s in [0u32, 5, 17, 40] {
            let want = exact.distances(&[s]).unwrap();
            assert_eq!(a.distances_from(&[s]).unwrap(), want);
            assert_eq!(b.distances_from(&[s]).unwrap(), want);
        }
        assert_eq!(b.distances_to_targets(&[17], &[17, 3]).unwrap()[0], 0.0);
        // a source without a row and a target out of range are errors
        assert!(b.distances_from(&[1]).is_err());
        assert!(b.distances_to_targets(&[17], &[u32::MAX]).is_err());
        // a truncated file is ignored and the rows are recomputed
        let file = std::fs::read_dir(&dir)
            .unwrap()
            .next()
            .unwrap()
            .unwrap()
            .path();
        let bytes = std::fs::read(&file).unwrap();
        std::fs::write(&file, &bytes[..bytes.len() - 3]).unwrap();
        let (_, st) = RowTable::build(&mesh, Geodesics::Exact, &sources, Some(&dir)).unwrap();
        assert_eq!((st.loaded, st.computed), (0, 4));
        // out-of-range sources are typed errors
        assert!(RowTable::build(&mesh, Geodesics::Exact, &[10_000], None).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
