//! Detecting benchmark datasets in their usual public layouts.
//!
//! Supported layouts (the folder given to `--data`):
//! - **identity** (FAUST originals, our FAUST-style fixtures): a folder of
//!   meshes with identical connectivity (`tr_reg_XXX.off`); ground truth is
//!   the identity `i ↔ i`.
//! - **corres** (FAUST_r, SCAPE_a, TOSCA_r, TOSCA_nonIso_r, SMAL_r, our
//!   SCAPE/TOSCA-style fixtures): meshes in `vtx_5k/`, `shapes_test/`,
//!   `shapes/` or `off/` (or the folder itself), and `corres/<stem>.vts`
//!   (1-based) next to the meshes or at the dataset root; shapes `A`, `B`
//!   correspond through `A.vts[k] ↔ B.vts[k]`. Optional `<stem>.sym.vts` gives
//!   the left–right symmetric ground truth; optional `test_pairs*.txt`
//!   (tab- or space-separated stems) lists the evaluation pairs.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// How ground truth is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Layout {
    /// Same connectivity, vertex `i` ↔ vertex `i`.
    Identity,
    /// Per-shape `.vts` files into a common index space.
    Corres,
}

/// One shape of a dataset.
#[derive(Clone, Debug)]
pub struct ShapeRef {
    /// File stem (`tr_reg_000`, `cat0`, …).
    pub name: String,
    /// Mesh file.
    pub mesh: PathBuf,
    /// `corres/<stem>.vts` for the corres layout.
    pub vts: Option<PathBuf>,
    /// `corres/<stem>.sym.vts` when present.
    pub sym_vts: Option<PathBuf>,
    /// Number of ground-truth entries (lines of the `.vts`; vertex count is
    /// not known before loading, so `None` for the identity layout). Two
    /// shapes have ground truth between them only when these agree (TOSCA
    /// classes have different template sizes).
    pub gt_len: Option<usize>,
}

/// A detected dataset.
#[derive(Clone, Debug)]
pub struct Dataset {
    /// Folder name (e.g. `FAUST_r`).
    pub name: String,
    /// Ground-truth layout found.
    pub layout: Layout,
    /// Shapes, sorted by name.
    pub shapes: Vec<ShapeRef>,
    /// Evaluation pairs from `test_pairs_in_this_split.txt` or
    /// `test_pairs.txt` (restricted to shapes present), if any.
    pub test_pairs: Option<Vec<(String, String)>>,
    /// Human-readable description of what was found.
    pub description: String,
}

impl Dataset {
    /// Index of the shape called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.shapes.iter().position(|s| s.name == name)
    }
}

const MESH_EXT: &[&str] = &["off", "obj", "ply", "glb", "gltf"];

fn meshes_in(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let p = e?.path();
        let ok = p
            .extension()
            .and_then(|x| x.to_str())
            .is_some_and(|x| MESH_EXT.contains(&x.to_ascii_lowercase().as_str()));
        if ok && p.is_file() {
            out.push(p);
        }
    }
    out.sort();
    Ok(out)
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Detects the layout of `root` and lists its shapes.
///
/// # Errors
/// When the folder does not exist or holds no meshes.
pub fn detect(root: &Path) -> Result<Dataset> {
    if !root.is_dir() {
        bail!("{}: not a folder", root.display());
    }
    let name = root
        .canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| root.display().to_string());
    let mesh_dir = ["vtx_5k", "shapes_test", "shapes", "off"]
        .iter()
        .map(|d| root.join(d))
        .find(|d| d.is_dir())
        .unwrap_or_else(|| root.to_path_buf());
    let corres = [mesh_dir.join("corres"), root.join("corres")]
        .into_iter()
        .find(|d| d.is_dir());
    let files = meshes_in(&mesh_dir)?;
    if files.is_empty() {
        bail!(
            "{}: no mesh files (.off/.obj/.ply/.glb) found",
            mesh_dir.display()
        );
    }
    let mut shapes = Vec::new();
    for f in files {
        let s = stem(&f);
        let (vts, sym) = match &corres {
            Some(c) => {
                let v = c.join(format!("{s}.vts"));
                let sv = c.join(format!("{s}.sym.vts"));
                (v.is_file().then_some(v), sv.is_file().then_some(sv))
            }
            None => (None, None),
        };
        let gt_len = vts.as_ref().and_then(|v| std::fs::read(v).ok()).map(|b| {
            b.split(|&c| c == b'\n')
                .filter(|l| l.iter().any(|c| c.is_ascii_digit()))
                .count()
        });
        shapes.push(ShapeRef {
            name: s,
            mesh: f,
            vts,
            sym_vts: sym,
            gt_len,
        });
    }
    let layout = if corres.is_some() {
        let missing: Vec<_> = shapes
            .iter()
            .filter(|s| s.vts.is_none())
            .map(|s| s.name.clone())
            .collect();
        if !missing.is_empty() {
            // Keep only shapes with ground truth (e.g. SCAPE template meshes).
            shapes.retain(|s| s.vts.is_some());
            if shapes.len() < 2 {
                bail!(
                    "{}: corres/ found but fewer than 2 meshes have a .vts",
                    root.display()
                );
            }
        }
        Layout::Corres
    } else {
        Layout::Identity
    };
    let test_pairs = ["test_pairs_in_this_split.txt", "test_pairs.txt"]
        .iter()
        .map(|f| root.join(f))
        .find(|p| p.is_file())
        .map(|p| read_pairs(&p, &shapes))
        .transpose()?;
    let description = format!(
        "{} layout, {} shapes in {}{}{}",
        match layout {
            Layout::Identity => "identity (shared connectivity)",
            Layout::Corres => "corres/*.vts (1-based)",
        },
        shapes.len(),
        mesh_dir.display(),
        if shapes.iter().any(|s| s.sym_vts.is_some()) {
            ", symmetric ground truth"
        } else {
            ""
        },
        match &test_pairs {
            Some(p) => format!(", {} listed test pairs", p.len()),
            None => String::new(),
        }
    );
    Ok(Dataset {
        name,
        layout,
        shapes,
        test_pairs,
        description,
    })
}

/// The listed pairs whose two shapes are both in `shapes`.
fn read_pairs(path: &Path, shapes: &[ShapeRef]) -> Result<Vec<(String, String)>> {
    let known = |n: &str| shapes.iter().any(|s| s.name == n);
    let mut pairs = mesh_io::read_pair_list(path)?;
    pairs.retain(|(a, b)| known(a) && known(b));
    Ok(pairs)
}
