//! `adjmap highlight MANIFEST -o DIR`: Algorithm 1 (highlighting
//! deformations across a collection) with its contact sheet and spectrum plot.

use anyhow::{Context, Result};
use consistency::manifest::{
    parse_manifest, vts_pairs, CollectionManifest, Correspondence, Up, MAX_FIT_CONDITION,
};
use consistency::{CollectionShape, ShapeCollection};
use serde_json::Value;
use spectral_basis::{BasisCache, BasisOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use viz::highlight::{spectrum_plot, write_highlight_figures, FigureOptions, HighlightFigures};
use viz::render::UpAxis;

use crate::args::{Cli, HighlightArgs};
use crate::common;
use crate::output::OutputSet;

/// A hidden scratch directory next to the output directory, removed with
/// everything in it when dropped.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `p` with the prefix `from` replaced by `to`.
fn rebase(p: &Path, from: &Path, to: &Path) -> PathBuf {
    p.strip_prefix(from)
        .map(|r| to.join(r))
        .unwrap_or_else(|_| p.to_path_buf())
}

/// `path: message`, the manifest loader's one error shape (names the file).
fn file_err(path: &Path, e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("{}: {e}", path.display())
}

/// Reads and parses a manifest ([`parse_manifest`]: at least 2 shapes,
/// `m` in `3..=MAX_M`, `n_functions` in `1..=m`).
fn read_manifest(path: &Path) -> Result<CollectionManifest> {
    let data = mesh_io::read_input(path).map_err(|e| file_err(path, e))?;
    Ok(parse_manifest(&data, path)?)
}

/// Loads the meshes (paths relative to the manifest's folder), computes (or
/// reads from `cache`) their bases with `m` eigenpairs, and builds the
/// collection's maps from the ground truth: the identity for shared
/// connectivity, a least-squares fit on the listed pairs for `.vts`
/// ([`ShapeCollection::from_correspondences`]).
fn load_collection(
    manifest_path: &Path,
    manifest: &CollectionManifest,
    cache: Option<&BasisCache>,
) -> Result<ShapeCollection> {
    let dir = manifest_path.parent().unwrap_or(Path::new("."));
    if manifest.shapes.len() < 2 {
        return Err(file_err(
            manifest_path,
            format!(
                "{} shape(s); a collection needs at least 2",
                manifest.shapes.len()
            ),
        ));
    }
    let opts = BasisOptions::default();
    let mut shapes = Vec::new();
    for p in &manifest.shapes {
        let path = dir.join(p);
        let mesh = mesh_io::read_mesh(&path).map_err(|e| file_err(&path, e))?;
        let (basis, _report) = match cache {
            Some(c) => c.get_or_compute(&mesh, manifest.m, &opts),
            None => spectral_basis::compute_basis(&mesh, manifest.m, &opts),
        }
        .map_err(|e| file_err(&path, e))?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        shapes.push(CollectionShape {
            name,
            basis,
            mesh: Some(mesh),
        });
    }
    Ok(match &manifest.correspondence {
        Correspondence::Identity => {
            let n0 = shapes[0].basis.n_vertices();
            if let Some(bad) = shapes.iter().find(|s| s.basis.n_vertices() != n0) {
                return Err(file_err(
                    &dir.join(&bad.name),
                    format!(
                        "identity correspondence needs equal vertex counts ({} vs {n0})",
                        bad.basis.n_vertices()
                    ),
                ));
            }
            let id: Vec<u32> = (0..n0 as u32).collect();
            ShapeCollection::from_pointwise(shapes, manifest.m, |_, _| id.clone())?
        }
        Correspondence::Vts(files) => {
            let mut vts = Vec::new();
            for (f, s) in files.iter().zip(&shapes) {
                let path = dir.join(f);
                let n = s.basis.n_vertices();
                vts.push(mesh_io::read_vts(&path, Some(n)).map_err(|e| file_err(&path, e))?);
            }
            ShapeCollection::from_correspondences(shapes, manifest.m, MAX_FIT_CONDITION, |i, j| {
                vts_pairs(&vts[i], &vts[j])
            })?
            .0
        }
    })
}

/// A path as a JSON string (an error for a path that is not UTF-8, as
/// serde's `Path` serialisation).
fn path_json(p: &Path) -> Result<Value> {
    p.to_str()
        .map(|s| Value::String(s.into()))
        .context("path contains invalid UTF-8 characters")
}

/// `index.json`: the files of a [`viz::highlight::FigureIndex`].
fn index_json(idx: &viz::highlight::FigureIndex) -> Result<Value> {
    let list = |ps: &[PathBuf]| -> Result<Value> {
        Ok(Value::Array(
            ps.iter().map(|p| path_json(p)).collect::<Result<_>>()?,
        ))
    };
    let highlights = idx
        .highlights
        .iter()
        .map(|row| list(row))
        .collect::<Result<Vec<_>>>()?;
    let mut o = serde_json::Map::new();
    o.insert("highlights".into(), Value::Array(highlights));
    o.insert("compact".into(), list(&idx.compact)?);
    o.insert("compact_ply".into(), list(&idx.compact_ply)?);
    o.insert("contact_sheet".into(), path_json(&idx.contact_sheet)?);
    o.insert("spectrum_svg".into(), path_json(&idx.spectrum_svg)?);
    o.insert("spectrum_png".into(), path_json(&idx.spectrum_png)?);
    Ok(Value::Object(o))
}

/// Runs `adjmap highlight`.
pub fn run(cli: &Cli, a: &HighlightArgs) -> Result<ExitCode> {
    if a.out.exists() && !a.out.is_dir() {
        crate::limits::usage!(
            "-o {}: exists and is not a directory; --out names the output directory",
            a.out.display()
        );
    }
    let m = read_manifest(&a.manifest)?;
    let pb = common::spinner(
        cli,
        format!("loading {} shapes and bases (m = {})", m.shapes.len(), m.m),
    );
    let cache = (!cli.no_cache).then(|| BasisCache::new(common::cache_dir(cli)));
    let col = load_collection(&a.manifest, &m, cache.as_ref())?;
    pb.set_message("Algorithm 1");
    let h = consistency::highlight_deformations(&col, &m.highlight_options())
        .with_context(|| format!("{}: highlighting deformations", a.manifest.display()))?;
    pb.set_message("figures");
    let mut fo = FigureOptions::default();
    fo.up = match m.up {
        Up::Y => UpAxis::Y,
        Up::Z => UpAxis::Z,
    };
    // The figures are drawn into a scratch directory, then staged into the
    // output directory as one set (nothing new is left behind on failure).
    let mut set = OutputSet::new();
    set.dir(&a.out)?;
    let scratch = Scratch(
        a.out
            .join(format!(".adjmap-tmp-highlight-{}", std::process::id())),
    );
    let figs = HighlightFigures {
        shapes: col.named_meshes()?,
        functions: h.vertex_fields(&col),
        compact: h.compact_views(&col),
        spectrum: spectrum_plot(&h.wc_spectrum, &h.scores, h.epsilon, h.k, col.m),
    };
    let mut idx = write_highlight_figures(&figs, &scratch.0, &fo)?;
    for entry in std::fs::read_dir(&scratch.0)
        .with_context(|| format!("{}: cannot list", scratch.0.display()))?
    {
        let from = entry?.path();
        let to = rebase(&from, &scratch.0, &a.out);
        set.write(&to, |p| Ok(std::fs::rename(&from, p)?))?;
    }
    let (s, o) = (&scratch.0, &a.out);
    for row in &mut idx.highlights {
        for p in row {
            *p = rebase(p, s, o);
        }
    }
    for p in idx.compact.iter_mut().chain(&mut idx.compact_ply) {
        *p = rebase(p, s, o);
    }
    for p in [
        &mut idx.contact_sheet,
        &mut idx.spectrum_svg,
        &mut idx.spectrum_png,
    ] {
        *p = rebase(p, s, o);
    }
    pb.finish_and_clear();
    let v = index_json(&idx)?;
    set.write_bytes(
        &a.out.join("index.json"),
        serde_json::to_string_pretty(&v)?.as_bytes(),
    )?;
    set.commit()?;
    drop(scratch);
    if cli.json {
        outln!("{v}");
    } else {
        outln!("contact sheet: {}", idx.contact_sheet.display());
        outln!("spectrum: {}", idx.spectrum_svg.display());
    }
    Ok(ExitCode::SUCCESS)
}
