//! `adjmap highlight MANIFEST -o DIR`: Algorithm 1 (highlighting
//! deformations across a collection) with its contact sheet and spectrum plot.

use anyhow::{Context, Result};
use consistency::figures::{write_highlight_figures, FigureOptions};
use consistency::manifest::{load_collection, read_manifest, Up};
use spectral_basis::BasisCache;
use std::process::ExitCode;
use viz::render::UpAxis;

use crate::args::{Cli, HighlightArgs};
use crate::common;

/// Runs `adjmap highlight`.
pub fn run(cli: &Cli, a: &HighlightArgs) -> Result<ExitCode> {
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
    let idx = write_highlight_figures(&col, &h, &a.out, &fo)?;
    pb.finish_and_clear();
    let v = serde_json::to_value(&idx)?;
    std::fs::write(a.out.join("index.json"), serde_json::to_string_pretty(&v)?)
        .with_context(|| format!("{}: cannot write index.json", a.out.display()))?;
    if cli.json {
        println!("{v}");
    } else {
        println!("contact sheet: {}", idx.contact_sheet.display());
        println!("spectrum: {}", idx.spectrum_svg.display());
    }
    Ok(ExitCode::SUCCESS)
}
