//! The JSON manifest of a shape collection (parsed and checked here; read
//! and loaded by its caller, `adjmap highlight`) and the maps from `.vts`
//! ground truth.
//!
//! ```json
//! {
//!   "name": "faust-subject-0",
//!   "shapes": ["tr_reg_000.off", "tr_reg_001.off", "tr_reg_002.off"],
//!   "correspondence": "identity",
//!   "m": 60,
//!   "inner_product": "area",
//!   "epsilon": { "relative_residual": { "tol": 0.1, "min_k": 10 } },
//!   "n_functions": 5,
//!   "up": "y"
//! }
//! ```
//!
//! Paths are relative to the manifest's folder. `correspondence` is either
//! `"identity"` (shared connectivity: vertex `i` ↔ vertex `i`) or
//! `{ "vts": ["a.vts", "b.vts", …] }`, one 1-based `.vts` per shape into a
//! common index space (`A.vts[k] ↔ B.vts[k]`, TOSCA_r / SCAPE_a style).
//! With `.vts` ground truth the maps are fitted by area-weighted least
//! squares on the listed pairs only
//! ([`ShapeCollection::from_correspondences`](crate::ShapeCollection::from_correspondences)); no dense pointwise map is
//! invented for the unlisted vertices ([`dense_map_from_vts`] is kept for
//! comparison).

use crate::highlight::{EpsilonRule, HighlightOptions};
use crate::quadratic::InnerProduct;
use crate::ConsistencyError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Ground truth of a manifest.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Correspondence {
    /// Shared connectivity.
    Identity,
    /// One `.vts` per shape into a common index space.
    Vts(Vec<PathBuf>),
}

/// Which axis is up in the pictures.
#[derive(Clone, Copy, Debug, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Up {
    /// +y (default).
    #[default]
    Y,
    /// +z.
    Z,
}

/// The manifest file's content.
#[derive(Clone, Debug, Deserialize)]
pub struct CollectionManifest {
    /// Display name of the collection.
    #[serde(default)]
    pub name: String,
    /// Mesh files, relative to the manifest.
    pub shapes: Vec<PathBuf>,
    /// Ground truth between the shapes.
    pub correspondence: Correspondence,
    /// Reduced basis size `m` (default 60).
    #[serde(default = "default_m")]
    pub m: usize,
    /// Adjoint inner product (default area).
    #[serde(default)]
    pub inner_product: InnerProduct,
    /// ε rule (default [`EpsilonRule::RelativeResidual`], `tol = 0.1`).
    #[serde(default)]
    pub epsilon: EpsilonRule,
    /// Number of highlight functions (default 5).
    #[serde(default = "default_nf")]
    pub n_functions: usize,
    /// Up axis for pictures (default y).
    #[serde(default)]
    pub up: Up,
}

fn default_m() -> usize {
    60
}
fn default_nf() -> usize {
    5
}

impl CollectionManifest {
    /// Algorithm 1 options from the manifest.
    pub fn highlight_options(&self) -> HighlightOptions {
        HighlightOptions {
            inner_product: self.inner_product,
            epsilon: self.epsilon,
            n_functions: self.n_functions,
        }
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> ConsistencyError {
    ConsistencyError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Largest reduced basis size `m` a manifest may ask for.
pub const MAX_M: usize = 500;

/// Parses and checks a manifest's bytes; `path` is only used in messages
/// (the file is not opened and the shapes are not looked up).
///
/// # Errors
/// [`ConsistencyError::Io`] naming `path` for malformed JSON, fewer than 2
/// shapes, `m` outside `3..=MAX_M`, `n_functions` outside `1..=m`, or a
/// `.vts` list whose length is not the number of shapes.
pub fn parse_manifest(data: &[u8], path: &Path) -> Result<CollectionManifest, ConsistencyError> {
    let m: CollectionManifest = serde_json::from_slice(data).map_err(|e| io_err(path, e))?;
    if m.shapes.len() < 2 {
        return Err(io_err(
            path,
            format!(
                "\"shapes\" lists {} mesh(es); a collection needs at least 2",
                m.shapes.len()
            ),
        ));
    }
    if !(3..=MAX_M).contains(&m.m) {
        return Err(io_err(
            path,
            format!(
                "\"m\": {} must be in 3..={MAX_M} (eigenpairs per shape)",
                m.m
            ),
        ));
    }
    if m.n_functions == 0 || m.n_functions > m.m {
        return Err(io_err(
            path,
            format!(
                "\"n_functions\": {} must be in 1..=m ({})",
                m.n_functions, m.m
            ),
        ));
    }
    if let Correspondence::Vts(v) = &m.correspondence {
        if v.len() != m.shapes.len() {
            return Err(io_err(
                path,
                format!("{} shapes but {} .vts files", m.shapes.len(), v.len()),
            ));
        }
    }
    Ok(m)
}

/// Largest admitted condition number of the least-squares Gram matrix when
/// fitting maps from `.vts` pairs (see
/// [`ShapeCollection::from_correspondences`](crate::ShapeCollection::from_correspondences)); the TOSCA_r horses give ≈ 4.
pub const MAX_FIT_CONDITION: f64 = 1e6;

/// Corresponded vertex pairs `(x ∈ A, y ∈ B)` from two `.vts` lists into a
/// common index space (`a_vts[k] ↔ b_vts[k]`, 0-based after reading); the
/// shorter list bounds `k`. Cost O(K).
pub fn vts_pairs(a_vts: &[u32], b_vts: &[u32]) -> Vec<(u32, u32)> {
    a_vts.iter().copied().zip(b_vts.iter().copied()).collect()
}

/// The full pointwise map `T : B → A` (`target[y] = x`, one entry per vertex
/// of `b_mesh`) from `.vts` lists into a common index space
/// (`a_vts[k] ↔ b_vts[k]`, 0-based vertex ids after reading). Vertices of B
/// that no `k` lists take the target of their nearest listed vertex
/// (Euclidean, in B). Cost O(n_B · n_listed) worst case.
pub fn dense_map_from_vts(b_mesh: &mesh_io::TriMesh, b_vts: &[u32], a_vts: &[u32]) -> Vec<u32> {
    let n_b = b_mesh.n_vertices();
    let mut target: Vec<Option<u32>> = vec![None; n_b];
    for (&b, &a) in b_vts.iter().zip(a_vts) {
        target[b as usize].get_or_insert(a);
    }
    let listed: Vec<usize> = (0..n_b).filter(|&y| target[y].is_some()).collect();
    (0..n_b)
        .map(|y| match target[y] {
            Some(x) => x,
            None => {
                let p = b_mesh.positions[y];
                let best = listed
                    .iter()
                    .min_by(|&&u, &&v| {
                        let du = dist2(b_mesh.positions[u], p);
                        let dv = dist2(b_mesh.positions[v], p);
                        du.total_cmp(&dv)
                    })
                    .copied()
                    .unwrap_or(0);
                target[best].unwrap_or(0)
            }
        })
        .collect()
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}
