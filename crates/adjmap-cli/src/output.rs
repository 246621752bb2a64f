//! Output writers: pointwise maps in three formats, dense matrices as text,
//! JSON and accuracy-curve plots.

use anyhow::{Context, Result};
use faer::Mat;
use fmap_core::PointMap;
use std::fmt::Write as _;
use std::path::Path;

/// Writes `bytes` to `path`, naming the file on failure.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("{}: cannot write", path.display()))
}

/// Writes `T: SRC → TGT` as `map.map` (adjmap-map v1, 0-based), `map.vts`
/// (1-based, one line per SRC vertex) and `map.txt` (0-based plain) in `dir`.
pub fn write_maps(dir: &Path, t: &PointMap) -> Result<()> {
    let mf = mesh_io::MapFile {
        n_from: t.n_source(),
        n_to: t.n_target,
        target: t.target.clone(),
    };
    mesh_io::write_map_file(dir.join("map.map"), &mf)?;
    mesh_io::write_vts(dir.join("map.vts"), &t.target)?;
    mesh_io::write_vertex_map(dir.join("map.txt"), &t.target)?;
    Ok(())
}

/// Writes a dense matrix as text: a `# rows cols` header line, then one row
/// per line, entries separated by single spaces, in `{:e}` (round-trip) form.
pub fn write_matrix(path: &Path, m: &Mat<f64>, comment: &str) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "# {} {} {comment}", m.nrows(), m.ncols());
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    write_bytes(path, s.as_bytes())?;
    Ok(())
}

/// Writes pretty JSON.
pub fn write_json(path: &Path, v: &serde_json::Value) -> Result<()> {
    let s = serde_json::to_string_pretty(v)?;
    write_bytes(path, s.as_bytes())?;
    Ok(())
}

/// Writes the accuracy curve (`points`: `(threshold, fraction)`) as SVG or
/// PNG by extension.
pub fn write_curve(path: &Path, points: &[[f64; 2]], label: &str) -> Result<()> {
    let plot = viz::plot::LinePlot {
        title: "Correspondence accuracy".into(),
        x_label: "geodesic error / sqrt(area)".into(),
        y_label: "fraction of correspondences".into(),
        x_range: None,
        y_range: Some((0.0, 1.0)),
        series: vec![viz::plot::Series {
            name: label.into(),
            points: points.iter().map(|p| (p[0], p[1])).collect(),
            markers: false,
        }],
    };
    let is_png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if is_png {
        plot.to_image(640, 480)
            .save_png(path)
            .with_context(|| format!("{}: cannot write", path.display()))?;
    } else {
        write_bytes(path, plot.to_svg(640, 480).as_bytes())?;
    }
    Ok(())
}

/// Writes the reverse map `T' : TGT → SRC` as `map_tgt_to_src.map` (adjmap-map v1).
pub fn write_vertex_map_reverse(dir: &Path, t: &PointMap) -> Result<()> {
    let mf = mesh_io::MapFile {
        n_from: t.n_source(),
        n_to: t.n_target,
        target: t.target.clone(),
    };
    mesh_io::write_map_file(dir.join("map_tgt_to_src.map"), &mf)?;
    Ok(())
}

/// Correspondence pictures for `T : SRC → TGT` (`t[y]` = TGT vertex of SRC
/// vertex `y`): TGT coloured by an intrinsic geodesic segmentation
/// ([`crate::segment_colors`], independent of the pose) and SRC coloured
/// through the map (`colour ∘ T`), so a good map shows the same colours on
/// the same parts and a left–right flip swaps the hands' and feet's colours.
/// Writes `correspondence.png` (TGT left, SRC right, front views, 512 px
/// each) and `tgt_colored.ply`, `src_colored.ply` (vertex colours). Returns
/// the written file names.
pub fn write_correspondence_pictures(
    dir: &Path,
    src: &mesh_io::TriMesh,
    tgt: &mesh_io::TriMesh,
    t: &[u32],
    up: viz::render::UpAxis,
) -> Result<Vec<&'static str>> {
    // Colours intrinsic to TGT (a geodesic segmentation), pulled back to SRC
    // through the map: the same colours on the same parts in any pose.
    let colors = crate::segment_colors::segment_colors(tgt)
        .context("segmenting TGT for the correspondence picture")?;
    let pulled: Vec<[u8; 3]> = t.iter().map(|&x| colors[x as usize]).collect();
    let mut o = viz::render::RenderOptions::default();
    o.up = up;
    let it = viz::render::render_mesh_rgb(tgt, &colors, &o)?;
    let is = viz::render::render_mesh_rgb(src, &pulled, &o)?;
    let sheet = viz::sheet::contact_sheet(&[it, is], 2, 8, [255, 255, 255]);
    sheet.save_png(&dir.join("correspondence.png"))?;
    for (name, mesh, c) in [
        ("tgt_colored.ply", tgt, &colors),
        ("src_colored.ply", src, &pulled),
    ] {
        let mut m = mesh.clone();
        m.colors = Some(c.clone());
        mesh_io::write_mesh(dir.join(name), &m)
            .with_context(|| format!("{}: cannot write", dir.join(name).display()))?;
    }
    Ok(vec![
        "correspondence.png",
        "tgt_colored.ply",
        "src_colored.ply",
    ])
}
