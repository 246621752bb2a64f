//! `adjmap highlight MANIFEST -o DIR`: Algorithm 1 (highlighting
//! deformations across a collection) with its contact sheet and spectrum plot.

use anyhow::{Context, Result};
use consistency::figures::{write_highlight_figures, FigureOptions};
use consistency::manifest::{load_collection, read_manifest, Up};
use spectral_basis::BasisCache;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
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
    let mut idx = write_highlight_figures(&col, &h, &scratch.0, &fo)?;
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
    let v = serde_json::to_value(&idx)?;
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
