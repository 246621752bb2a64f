//! Shared machinery of the benchmark protocols: command-line arguments,
//! dataset detection, pair selection, shape loading with a basis cache, and
//! reports.

pub mod dataset;
pub mod geodesic_cache;
pub mod pairs;
pub mod provenance;
pub mod report;

use anyhow::{Context, Result};
use clap::Args;
use dataset::{Dataset, Layout};
use mesh_io::TriMesh;
use spectral_basis::{BasisCache, BasisOptions, LbBasis};
use std::path::PathBuf;

/// Arguments every protocol takes.
#[derive(Args, Clone, Debug)]
pub struct CommonArgs {
    /// Dataset folder in its public layout (FAUST originals, FAUST_r, SCAPE_a,
    /// TOSCA_r, …). Without it the protocol runs on the built-in fixtures.
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Number of random ordered pairs (the paper's protocol). Without it the
    /// dataset's `test_pairs*.txt` is used, else all pairs.
    #[arg(long)]
    pub pairs: Option<usize>,
    /// A pair list (`source target` per line, shape names, `#` comments)
    /// used instead of the dataset's `test_pairs*.txt`: a training or test
    /// split of one's own. Pairs naming absent shapes are an error.
    #[arg(long, conflicts_with = "pairs")]
    pub pair_list: Option<PathBuf>,
    /// Seed of the random pair selection.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Run one slice `i/n` of the pairs (0-based), for cluster job arrays.
    #[arg(long)]
    pub shard: Option<pairs::Shard>,
    /// Output folder for report.json, report.md and the plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cache folder for eigenbases (keyed by mesh content and settings).
    #[arg(long, default_value = "target/adjmap-cache")]
    pub cache: PathBuf,
    /// Worker threads for the pairs (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress output on stderr.
    #[arg(long)]
    pub quiet: bool,
}

impl CommonArgs {
    /// The output folder: `--out` or `target/reports/<protocol>`.
    pub fn out_dir(&self, protocol: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("target/reports").join(protocol))
    }

    /// Configures the global rayon pool once.
    pub fn init_threads(&self) {
        if let Some(t) = self.threads {
            let _ = rayon::ThreadPoolBuilder::new()
                .num_threads(t.max(1))
                .build_global();
        }
    }

    /// Replaces `ds.test_pairs` by `--pair-list` when given.
    ///
    /// # Errors
    /// Unreadable lists and pairs naming shapes that `ds` does not have.
    pub fn apply_pair_list(&self, ds: &mut dataset::Dataset) -> anyhow::Result<()> {
        let Some(path) = &self.pair_list else {
            return Ok(());
        };
        let pairs = mesh_io::read_pair_list(path)?;
        if let Some((a, b)) = pairs
            .iter()
            .find(|(a, b)| ds.index_of(a).is_none() || ds.index_of(b).is_none())
        {
            anyhow::bail!(
                "{}: pair {a} {b} names a shape that {} does not have",
                path.display(),
                ds.name
            );
        }
        if pairs.is_empty() {
            anyhow::bail!("{}: no pairs", path.display());
        }
        ds.test_pairs = Some(pairs);
        Ok(())
    }

    /// The basis cache.
    pub fn basis_cache(&self) -> BasisCache {
        BasisCache::new(self.cache.clone())
    }

    /// Progress line on stderr unless `--quiet`.
    pub fn progress(&self, msg: impl AsRef<str>) {
        if !self.quiet {
            eprintln!("{}", msg.as_ref());
        }
    }
}

/// A loaded shape: mesh, basis, area and ground-truth index lists.
pub struct LoadedShape {
    /// Shape name.
    pub name: String,
    /// The mesh.
    pub mesh: TriMesh,
    /// Its eigenbasis.
    pub basis: LbBasis,
    /// `.vts` (0-based after reading) for the corres layout.
    pub vts: Option<Vec<u32>>,
    /// Symmetric `.vts`, when present.
    pub sym_vts: Option<Vec<u32>>,
}

/// Loads shape `i` of the dataset with `k` eigenpairs (cached).
///
/// # Errors
/// Mesh, `.vts` and eigensolver errors, naming the file.
pub fn load_shape(ds: &Dataset, i: usize, k: usize, cache: &BasisCache) -> Result<LoadedShape> {
    let s = &ds.shapes[i];
    let mesh =
        mesh_io::read_mesh(&s.mesh).with_context(|| format!("loading {}", s.mesh.display()))?;
    let (basis, _) = cache
        .get_or_compute(&mesh, k, &BasisOptions::default())
        .with_context(|| format!("eigenbasis of {}", s.mesh.display()))?;
    let n = mesh.n_vertices();
    let read = |p: &Option<PathBuf>| -> Result<Option<Vec<u32>>> {
        p.as_ref()
            .map(|p| {
                // mesh-io errors name the file.
                mesh_io::read_vts(p, Some(n)).context("reading ground truth")
            })
            .transpose()
    };
    Ok(LoadedShape {
        name: s.name.clone(),
        vts: read(&s.vts)?,
        sym_vts: read(&s.sym_vts)?,
        mesh,
        basis,
    })
}

/// Ground-truth correspondences for the map `source → target`: pairs
/// `(source vertex, target vertex)`.
pub fn ground_truth(
    layout: Layout,
    src: &LoadedShape,
    tgt: &LoadedShape,
) -> Result<Vec<(u32, u32)>> {
    match layout {
        Layout::Identity => {
            anyhow::ensure!(
                src.mesh.n_vertices() == tgt.mesh.n_vertices(),
                "{} and {}: identity ground truth needs equal vertex counts",
                src.name,
                tgt.name
            );
            Ok((0..src.mesh.n_vertices() as u32).map(|v| (v, v)).collect())
        }
        Layout::Corres => {
            let s = src
                .vts
                .as_ref()
                .with_context(|| format!("{}: missing .vts", src.name))?;
            let t = tgt
                .vts
                .as_ref()
                .with_context(|| format!("{}: missing .vts", tgt.name))?;
            // gt_pairs_from_vts(a, b) returns the map B → A as (b, a) pairs:
            // B = source, A = target gives (source vertex, target vertex).
            Ok(mesh_io::gt_pairs_from_vts(t, s)?)
        }
    }
}
