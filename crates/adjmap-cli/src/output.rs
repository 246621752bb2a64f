//! Output writers: pointwise maps in three formats, dense matrices as text,
//! JSON and accuracy-curve plots, and [`OutputSet`], through which every
//! command writes all of its outputs atomically as a set.

use anyhow::{bail, Context, Result};
use faer::Mat;
use fmap_core::PointMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Test hook: `ADJMAP_FAIL_WRITE=N` makes the `N`-th staged write of the
/// process (1-based, counted over [`OutputSet::write`]) fail after its
/// temporary file was created, as a full disk would. Used by the CLI tests
/// to check that a failed command leaves nothing behind.
const FAIL_WRITE_ENV: &str = "ADJMAP_FAIL_WRITE";

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);
static WRITE_COUNTER: AtomicU64 = AtomicU64::new(0);

/// All outputs of one command, written atomically as a set.
///
/// Each output is first written under a hidden temporary name in its final
/// directory (`.NAME.adjmap-tmp-PID-N.EXT`, same extension so writers that
/// pick the format from it still work); directories that did not exist are
/// created and remembered. [`OutputSet::commit`] renames every temporary
/// file to its final name only after all writes succeeded. If anything fails
/// before that — a write error, an error of the command, a panic — dropping
/// the set removes the temporary files and the directories it created, so
/// nothing new is left behind. Renames happen within one directory each and
/// cannot run out of space; if one fails anyway, the files already renamed
/// that did not exist before are removed again.
#[derive(Debug, Default)]
pub struct OutputSet {
    /// `(temporary, final)` per staged file, in write order.
    files: Vec<(PathBuf, PathBuf)>,
    /// Directories created by [`OutputSet::dir`], outermost first.
    created_dirs: Vec<PathBuf>,
    committed: bool,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes sure `dir` exists, remembering every directory level created
    /// (removed again if the set is not committed).
    pub fn dir(&mut self, dir: &Path) -> Result<()> {
        if dir.as_os_str().is_empty() || dir.is_dir() {
            return Ok(());
        }
        let mut missing = Vec::new();
        let mut d = Some(dir);
        while let Some(p) = d.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
            missing.push(p.to_path_buf());
            d = p.parent();
        }
        for p in missing.into_iter().rev() {
            std::fs::create_dir(&p)
                .with_context(|| format!("{}: cannot create output directory", p.display()))?;
            self.created_dirs.push(p);
        }
        Ok(())
    }

    /// Stages `path`: `body` must write the complete file at the temporary
    /// path it is given (same directory and extension as `path`).
    pub fn write(&mut self, path: &Path, body: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        if self.files.iter().any(|(_, f)| f == path) {
            bail!(
                "{}: the same output file would be written twice by this command",
                path.display()
            );
        }
        if let Some(parent) = path.parent() {
            self.dir(parent)?;
        }
        let tmp = temp_name(path);
        self.files.push((tmp.clone(), path.to_path_buf()));
        let n = WRITE_COUNTER.fetch_add(1, Ordering::Relaxed) + 1;
        body(&tmp).with_context(|| format!("{}: cannot write", path.display()))?;
        if std::env::var(FAIL_WRITE_ENV)
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
            == Some(n)
        {
            bail!(
                "{}: cannot write: injected failure ({FAIL_WRITE_ENV}={n})",
                path.display()
            );
        }
        if !tmp.is_file() {
            bail!("{}: cannot write (nothing was written)", path.display());
        }
        Ok(())
    }

    /// Stages `bytes` as `path`.
    pub fn write_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.write(path, |tmp| Ok(std::fs::write(tmp, bytes)?))
    }

    /// Renames every staged file to its final name.
    pub fn commit(mut self) -> Result<()> {
        let mut done: Vec<(PathBuf, bool)> = Vec::new();
        let files = std::mem::take(&mut self.files);
        for (i, (tmp, fin)) in files.iter().enumerate() {
            let existed = fin.exists();
            if let Err(e) = std::fs::rename(tmp, fin) {
                for (p, existed) in &done {
                    if !existed {
                        let _ = std::fs::remove_file(p);
                    }
                }
                for (t, _) in &files[i..] {
                    let _ = std::fs::remove_file(t);
                }
                self.files.clear();
                return Err(e).with_context(|| format!("{}: cannot write", fin.display()));
            }
            done.push((fin.clone(), existed));
        }
        self.committed = true;
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for (tmp, _) in &self.files {
            let _ = std::fs::remove_file(tmp);
        }
        for d in self.created_dirs.iter().rev() {
            // Only empty directories: never delete what someone else put there.
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// `.NAME.adjmap-tmp-PID-N.EXT` next to `path`.
fn temp_name(path: &Path) -> PathBuf {
    let dir = path.parent().unwrap_or(Path::new(""));
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let k = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let base = format!(".{stem}.adjmap-tmp-{}-{k}", std::process::id());
    dir.join(match path.extension() {
        Some(e) => format!("{base}.{}", e.to_string_lossy()),
        None => base,
    })
}

/// Extensions an output option accepts, checked before any work starts:
/// a usage error naming the option and the accepted extensions otherwise.
pub fn check_extension(option: &str, path: &Path, allowed: &[&str]) -> Result<()> {
    let ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| allowed.iter().any(|a| a.eq_ignore_ascii_case(e)));
    if !ok {
        crate::limits::usage!(
            "{option} {}: unsupported output extension; use {}",
            path.display(),
            allowed
                .iter()
                .map(|a| format!(".{a}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}

/// Stages `T: SRC → TGT` as `map.map` (adjmap-map v1, 0-based), `map.vts`
/// (1-based, one line per SRC vertex) and `map.txt` (0-based plain) in `dir`.
pub fn write_maps(set: &mut OutputSet, dir: &Path, t: &PointMap) -> Result<()> {
    let mf = mesh_io::MapFile {
        n_from: t.n_source(),
        n_to: t.n_target,
        target: t.target.clone(),
    };
    set.write(&dir.join("map.map"), |p| {
        Ok(mesh_io::write_map_file(p, &mf)?)
    })?;
    set.write(&dir.join("map.vts"), |p| {
        Ok(mesh_io::write_vts(p, &t.target)?)
    })?;
    set.write(&dir.join("map.txt"), |p| {
        Ok(mesh_io::write_vertex_map(p, &t.target)?)
    })?;
    Ok(())
}

/// Stages a dense matrix as text: a `# rows cols` header line, then one row
/// per line, entries separated by single spaces, in `{:e}` (round-trip) form.
pub fn write_matrix(set: &mut OutputSet, path: &Path, m: &Mat<f64>, comment: &str) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "# {} {} {comment}", m.nrows(), m.ncols());
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    set.write_bytes(path, s.as_bytes())
}

/// Stages pretty JSON.
pub fn write_json(set: &mut OutputSet, path: &Path, v: &serde_json::Value) -> Result<()> {
    let s = serde_json::to_string_pretty(v)?;
    set.write_bytes(path, s.as_bytes())
}

/// Extensions of accuracy-curve plots.
pub const CURVE_EXTENSIONS: &[&str] = &["svg", "png"];

/// Stages the accuracy curve (`points`: `(threshold, fraction)`) as SVG or
/// PNG by extension (anything else was refused up front, see
/// [`CURVE_EXTENSIONS`]).
pub fn write_curve(
    set: &mut OutputSet,
    path: &Path,
    points: &[[f64; 2]],
    label: &str,
) -> Result<()> {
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
        set.write(path, |p| Ok(plot.to_image(640, 480).save_png(p)?))
    } else {
        set.write_bytes(path, plot.to_svg(640, 480).as_bytes())
    }
}

/// Stages the reverse map `T' : TGT → SRC` as `map_tgt_to_src.map` (adjmap-map v1).
pub fn write_vertex_map_reverse(set: &mut OutputSet, dir: &Path, t: &PointMap) -> Result<()> {
    let mf = mesh_io::MapFile {
        n_from: t.n_source(),
        n_to: t.n_target,
        target: t.target.clone(),
    };
    set.write(&dir.join("map_tgt_to_src.map"), |p| {
        Ok(mesh_io::write_map_file(p, &mf)?)
    })
}

/// Correspondence pictures for `T : SRC → TGT` (`t[y]` = TGT vertex of SRC
/// vertex `y`): TGT coloured by an intrinsic geodesic segmentation
/// ([`crate::segment_colors`], independent of the pose) and SRC coloured
/// through the map (`colour ∘ T`), so a good map shows the same colours on
/// the same parts and a left–right flip swaps the hands' and feet's colours.
/// Stages `correspondence.png` (TGT left, SRC right, front views, 512 px
/// each) and `tgt_colored.ply`, `src_colored.ply` (vertex colours) in `set`.
/// Returns the file names.
pub fn write_correspondence_pictures(
    set: &mut OutputSet,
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
    let png = dir.join("correspondence.png");
    set.write(&png, |p| Ok(sheet.save_png(p)?))?;
    for (name, mesh, c) in [
        ("tgt_colored.ply", tgt, &colors),
        ("src_colored.ply", src, &pulled),
    ] {
        let mut m = mesh.clone();
        m.colors = Some(c.clone());
        let path = dir.join(name);
        set.write(&path, |p| Ok(mesh_io::write_mesh(p, &m)?))?;
    }
    Ok(vec![
        "correspondence.png",
        "tgt_colored.ply",
        "src_colored.ply",
    ])
}
