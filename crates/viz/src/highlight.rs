//! Figures of functions on a shape collection (the highlight functions of
//! the paper's Algorithm 1): per-shape renders, a contact sheet per run, the
//! spectrum plot of Figure 4, and coloured PLY files.
//!
//! The input is plain data ([`HighlightFigures`]: meshes, per-vertex fields
//! and a [`LinePlot`]), so callers compute the fields (crate `consistency`)
//! and this module only draws and saves them.

use crate::plot::{LinePlot, Series};
use crate::render::{render_mesh, RenderOptions, UpAxis, View};
use crate::sheet::contact_sheet;
use crate::{Colormap, Image, VizError};
use mesh_io::TriMesh;
use std::path::{Path, PathBuf};

/// Options for [`write_highlight_figures`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct FigureOptions {
    /// Tile size in pixels of one view (default 256).
    pub tile: u32,
    /// Views drawn side by side for every shape (default front and back).
    pub views: Vec<View>,
    /// Up axis of the meshes (default +y).
    pub up: UpAxis,
    /// Also write per-vertex-coloured PLY files (default true).
    pub write_ply: bool,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            tile: 256,
            views: vec![View::Front, View::Back],
            up: UpAxis::Y,
            write_ply: true,
        }
    }
}

/// What [`write_highlight_figures`] draws: one entry per shape in `shapes`
/// and in every inner list.
#[derive(Clone, Debug)]
pub struct HighlightFigures<'a> {
    /// Per shape: its name (used in file names, characters other than
    /// `[A-Za-z0-9_-]` replaced by `_`) and its mesh.
    pub shapes: Vec<(&'a str, &'a TriMesh)>,
    /// `functions[t][i]`: per-vertex values of function `t` on shape `i`;
    /// drawn as their squares `f_t²`.
    pub functions: Vec<Vec<Vec<f64>>>,
    /// Per shape: the compact view `Σ s_t f_t²` (drawn as given).
    pub compact: Vec<Vec<f64>>,
    /// The spectrum plot (see [`spectrum_plot`]).
    pub spectrum: LinePlot,
}

/// The files written by [`write_highlight_figures`].
#[derive(Clone, Debug)]
pub struct FigureIndex {
    /// `highlights[t][i]`: PNG of highlight function `t` on shape `i`.
    pub highlights: Vec<Vec<PathBuf>>,
    /// Per shape: PNG of the compact view `Σ s_t f_t²`.
    pub compact: Vec<PathBuf>,
    /// Per shape: coloured PLY of the compact view (when enabled).
    pub compact_ply: Vec<PathBuf>,
    /// Contact sheet: one row per highlight function (then one row with the
    /// compact views), one column per shape, each tile showing `views`.
    pub contact_sheet: PathBuf,
    /// Spectrum plot (SVG and PNG): low spectrum of `W^C` and the scores.
    pub spectrum_svg: PathBuf,
    /// PNG version of the spectrum plot.
    pub spectrum_png: PathBuf,
}

fn views_tile(
    mesh: &TriMesh,
    field: &[f64],
    range: (f64, f64),
    opts: &FigureOptions,
) -> Result<Image, VizError> {
    let mut tiles = Vec::new();
    for &view in &opts.views {
        let ro = RenderOptions {
            width: opts.tile,
            height: opts.tile,
            view,
            up: opts.up,
            colormap: Colormap::Viridis,
            range: Some(range),
            ..RenderOptions::default()
        };
        tiles.push(render_mesh(mesh, Some(field), &ro)?);
    }
    Ok(contact_sheet(&tiles, tiles.len(), 0, [255, 255, 255]))
}

fn squared(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| x * x).collect()
}

/// Renders every function (as `f_t²`, one colour range per function shared
/// by all shapes so they are comparable) and the compact view on every
/// shape, and writes the files into `out_dir` (created): `highlight_{t}_{name}.png`,
/// `compact_{name}.png` (and `.ply`), `contact_sheet.png`, `spectrum.svg`
/// and `spectrum.png`.
///
/// # Errors
/// [`VizError::Io`] / [`VizError::Mesh`] naming the file that could not be
/// created or written, and rendering errors (e.g. a field with the wrong
/// number of values).
pub fn write_highlight_figures(
    figs: &HighlightFigures<'_>,
    out_dir: &Path,
    opts: &FigureOptions,
) -> Result<FigureIndex, VizError> {
    std::fs::create_dir_all(out_dir).map_err(|e| VizError::Io {
        path: out_dir.to_path_buf(),
        source: e,
    })?;
    let n = figs.shapes.len();
    let mut sheet_tiles = Vec::new();
    let mut highlights = Vec::new();
    for (t, function) in figs.functions.iter().enumerate() {
        let fields: Vec<Vec<f64>> = function.iter().map(|f| squared(f)).collect();
        let hi = fields.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
        let mut row = Vec::new();
        for (i, &(name, mesh)) in figs.shapes.iter().enumerate() {
            let img = views_tile(mesh, &fields[i], (0.0, hi.max(f64::MIN_POSITIVE)), opts)?;
            let path = out_dir.join(format!("highlight_{t}_{}.png", safe(name)));
            img.save_png(&path)?;
            sheet_tiles.push(img);
            row.push(path);
        }
        highlights.push(row);
    }
    let mut compact = Vec::new();
    let mut compact_ply = Vec::new();
    let fields = &figs.compact;
    let hi = fields.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    for (i, &(name, mesh)) in figs.shapes.iter().enumerate() {
        let range = (0.0, hi.max(f64::MIN_POSITIVE));
        let img = views_tile(mesh, &fields[i], range, opts)?;
        let name = safe(name);
        let path = out_dir.join(format!("compact_{name}.png"));
        img.save_png(&path)?;
        sheet_tiles.push(img);
        compact.push(path);
        if opts.write_ply {
            let mut mesh = mesh.clone();
            mesh.colors = Some(crate::colorize(&fields[i], Colormap::Viridis, Some(range)));
            let ply = out_dir.join(format!("compact_{name}.ply"));
            mesh_io::write_mesh(&ply, &mesh).map_err(|e| VizError::Mesh {
                path: ply.clone(),
                source: e,
            })?;
            compact_ply.push(ply);
        }
    }
    let sheet = contact_sheet(&sheet_tiles, n, 8, [255, 255, 255]);
    let contact = out_dir.join("contact_sheet.png");
    sheet.save_png(&contact)?;

    let plot = &figs.spectrum;
    let spectrum_svg = out_dir.join("spectrum.svg");
    mesh_io::write_bytes_atomic(&spectrum_svg, plot.to_svg(640, 420).as_bytes()).map_err(|e| {
        VizError::Io {
            path: spectrum_svg.clone(),
            source: e,
        }
    })?;
    let spectrum_png = out_dir.join("spectrum.png");
    plot.to_image(640, 420).save_png(&spectrum_png)?;
    Ok(FigureIndex {
        highlights,
        compact,
        compact_ply,
        contact_sheet: contact,
        spectrum_svg,
        spectrum_png,
    })
}

/// The spectrum plot of Algorithm 1: the lowest `2m` values of
/// `wc_spectrum` (the eigenvalues of `W^C`) with `epsilon` marked, and the
/// highlight `scores` (eigenvalues of `Fᵀ V^X F`, descending); `k` is the
/// number of eigenvalues below `epsilon`, shown in the title.
pub fn spectrum_plot(
    wc_spectrum: &[f64],
    scores: &[f64],
    epsilon: f64,
    k: usize,
    m: usize,
) -> LinePlot {
    let low: Vec<(f64, f64)> = wc_spectrum
        .iter()
        .take(2 * m)
        .enumerate()
        .map(|(i, &v)| (i as f64, v))
        .collect();
    let scores: Vec<(f64, f64)> = scores
        .iter()
        .enumerate()
        .map(|(i, &v)| (i as f64, v))
        .collect();
    LinePlot {
        title: format!("W^C low spectrum (eps = {epsilon:.3e}, k = {k}) and F^T V^X F scores"),
        x_label: "index".into(),
        y_label: "eigenvalue".into(),
        x_range: None,
        y_range: None,
        series: vec![
            Series {
                name: "W^C eigenvalues".into(),
                points: low,
                markers: true,
            },
            Series {
                name: "eps".into(),
                points: vec![(0.0, epsilon), ((2 * m) as f64, epsilon)],
                markers: false,
            },
            Series {
                name: "highlight scores".into(),
                points: scores,
                markers: true,
            },
        ],
    }
}

fn safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
