//! Pictures of highlight functions: per-shape renders, a contact sheet per
//! run, the spectrum plot of Figure 4, and coloured PLY files.

use crate::collection::ShapeCollection;
use crate::highlight::Highlights;
use crate::ConsistencyError;
use std::path::{Path, PathBuf};
use viz::plot::{LinePlot, Series};
use viz::render::{render_mesh, RenderOptions, UpAxis, View};
use viz::sheet::contact_sheet;
use viz::{Colormap, Image};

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

/// The files written by [`write_highlight_figures`].
#[derive(Clone, Debug, serde::Serialize)]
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
    mesh: &mesh_io::TriMesh,
    field: &[f64],
    range: (f64, f64),
    opts: &FigureOptions,
) -> Result<Image, ConsistencyError> {
    let mut tiles = Vec::new();
    for &view in &opts.views {
        let mut ro = RenderOptions::default();
        ro.width = opts.tile;
        ro.height = opts.tile;
        ro.view = view;
        ro.up = opts.up;
        ro.colormap = Colormap::Viridis;
        ro.range = Some(range);
        tiles.push(render_mesh(mesh, Some(field), &ro).map_err(viz_err)?);
    }
    Ok(contact_sheet(&tiles, tiles.len(), 0, [255, 255, 255]))
}

fn viz_err(e: viz::VizError) -> ConsistencyError {
    ConsistencyError::Figure(e.to_string())
}

fn squared(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(|x| x * x).collect()
}

/// Renders every highlight function (as `f_t²`, one colour range per
/// function shared by all shapes so they are comparable) and the compact
/// view on every shape, and writes the files into `out_dir` (created).
///
/// # Errors
/// [`ConsistencyError::MissingMesh`] when a shape has no mesh, and file or
/// rendering errors.
pub fn write_highlight_figures(
    col: &ShapeCollection,
    h: &Highlights,
    out_dir: &Path,
    opts: &FigureOptions,
) -> Result<FigureIndex, ConsistencyError> {
    std::fs::create_dir_all(out_dir).map_err(|e| ConsistencyError::Io {
        path: out_dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let meshes: Vec<&mesh_io::TriMesh> = col
        .shapes
        .iter()
        .enumerate()
        .map(|(i, s)| s.mesh.as_ref().ok_or(ConsistencyError::MissingMesh(i)))
        .collect::<Result<_, _>>()?;
    let n = col.len();
    let mut sheet_tiles = Vec::new();
    let mut highlights = Vec::new();
    for t in 0..h.coefficients.len() {
        let fields: Vec<Vec<f64>> = (0..n)
            .map(|i| squared(h.vertex_values(col, t, i)))
            .collect();
        let hi = fields.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
        let mut row = Vec::new();
        for i in 0..n {
            let img = views_tile(
                meshes[i],
                &fields[i],
                (0.0, hi.max(f64::MIN_POSITIVE)),
                opts,
            )?;
            let path = out_dir.join(format!("highlight_{t}_{}.png", safe(&col.shapes[i].name)));
            img.save_png(&path).map_err(viz_err)?;
            sheet_tiles.push(img);
            row.push(path);
        }
        highlights.push(row);
    }
    let mut compact = Vec::new();
    let mut compact_ply = Vec::new();
    let fields: Vec<Vec<f64>> = (0..n).map(|i| h.compact_view(col, i)).collect();
    let hi = fields.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
    for i in 0..n {
        let range = (0.0, hi.max(f64::MIN_POSITIVE));
        let img = views_tile(meshes[i], &fields[i], range, opts)?;
        let name = safe(&col.shapes[i].name);
        let path = out_dir.join(format!("compact_{name}.png"));
        img.save_png(&path).map_err(viz_err)?;
        sheet_tiles.push(img);
        compact.push(path);
        if opts.write_ply {
            let mut mesh = meshes[i].clone();
            mesh.colors = Some(viz::colorize(&fields[i], Colormap::Viridis, Some(range)));
            let ply = out_dir.join(format!("compact_{name}.ply"));
            mesh_io::write_mesh(&ply, &mesh).map_err(|e| ConsistencyError::Io {
                path: ply.clone(),
                message: e.to_string(),
            })?;
            compact_ply.push(ply);
        }
    }
    let sheet = contact_sheet(&sheet_tiles, n, 8, [255, 255, 255]);
    let contact = out_dir.join("contact_sheet.png");
    sheet.save_png(&contact).map_err(viz_err)?;

    let plot = spectrum_plot(h, col.m);
    let spectrum_svg = out_dir.join("spectrum.svg");
    mesh_io::write_bytes_atomic(&spectrum_svg, plot.to_svg(640, 420).as_bytes()).map_err(|e| {
        viz_err(viz::VizError::Io {
            path: spectrum_svg.clone(),
            source: e,
        })
    })?;
    let spectrum_png = out_dir.join("spectrum.png");
    plot.to_image(640, 420)
        .save_png(&spectrum_png)
        .map_err(viz_err)?;
    Ok(FigureIndex {
        highlights,
        compact,
        compact_ply,
        contact_sheet: contact,
        spectrum_svg,
        spectrum_png,
    })
}

/// The spectrum plot: the lowest `2m` eigenvalues of `W^C` with ε marked,
/// and the highlight scores (eigenvalues of `Fᵀ V^X F`, descending).
pub fn spectrum_plot(h: &Highlights, m: usize) -> LinePlot {
    let low: Vec<(f64, f64)> = h
        .wc_spectrum
        .iter()
        .take(2 * m)
        .enumerate()
        .map(|(i, &v)| (i as f64, v))
        .collect();
    let scores: Vec<(f64, f64)> = h
        .scores
        .iter()
        .enumerate()
        .map(|(i, &v)| (i as f64, v))
        .collect();
    LinePlot {
        title: format!(
            "W^C low spectrum (eps = {:.3e}, k = {}) and F^T V^X F scores",
            h.epsilon, h.k
        ),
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
                points: vec![(0.0, h.epsilon), ((2 * m) as f64, h.epsilon)],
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
