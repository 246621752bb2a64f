//! Shared helpers: threads, the basis cache, mesh loading with validation,
//! map/function/ground-truth readers and progress spinners.

use anyhow::{bail, Context, Result};
use dec_operators::PointCloudLaplacianOptions;
use faer::Par;
use fmap_core::eval::GroundTruth;
use fmap_core::PointMap;
use indicatif::{ProgressBar, ProgressStyle};
use mesh_io::TriMesh;
use spectral_basis::{BasisCache, BasisOptions, ConvergenceReport, Laplacian, LbBasis};
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::args::{Cli, GtArgs};
use adjmap_pipeline::{
    check_cloud, check_input, CloudSmoothing, InputProblem, LaplacianOption, Notice,
};

/// Error of a failed write to stdout (see `outln!`).
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl std::fmt::Display for StdoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write to standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

/// Wraps a stdout write error.
pub fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(StdoutError(e))
}

/// Whether `e` is a write to a closed stdout (EPIPE).
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.downcast_ref::<StdoutError>()
        .is_some_and(|s| s.0.kind() == std::io::ErrorKind::BrokenPipe)
}

/// Sets up the global rayon pool with `n` threads (`n ≥ 1`, already clamped
/// by [`crate::limits::clamp_threads`]).
pub fn init_threads(n: usize) -> Result<()> {
    if n == 0 {
        crate::limits::usage!("--threads must be at least 1");
    }
    // Ignore "already initialised" (only happens in tests calling twice).
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global();
    Ok(())
}

/// The parallelism passed to the kernels: sequential for one thread.
pub fn par(cli: &Cli) -> Par {
    if cli.threads <= 1 {
        Par::Seq
    } else {
        Par::rayon(cli.threads)
    }
}

/// The cache directory: `--cache`, else `$ADJMAP_CACHE`, else `~/.cache/adjmap`.
pub fn cache_dir(cli: &Cli) -> PathBuf {
    if let Some(c) = &cli.cache {
        return c.clone();
    }
    if let Some(c) = std::env::var_os("ADJMAP_CACHE") {
        return PathBuf::from(c);
    }
    match std::env::var_os("HOME") {
        Some(h) => PathBuf::from(h).join(".cache").join("adjmap"),
        None => PathBuf::from(".adjmap-cache"),
    }
}

/// A spinner on stderr (hidden with `--quiet`, `--json`, or when stderr is not a terminal).
pub fn spinner(cli: &Cli, msg: impl Into<String>) -> ProgressBar {
    let pb = if cli.quiet || cli.json {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::new_spinner();
        pb.set_style(
            ProgressStyle::with_template("{spinner} {msg} [{elapsed}]").expect("static template"),
        );
        pb.enable_steady_tick(Duration::from_millis(100));
        pb
    };
    pb.set_message(msg.into());
    pb
}

/// What an input file holds: a triangle mesh or points without faces.
pub use adjmap_pipeline::ShapeKind;

/// An input of `match`, `eval` and `basis`, loaded and checked.
#[derive(Clone, Debug)]
pub struct LoadedShape {
    /// The mesh; for a point cloud its oriented proxy triangulation on the
    /// points (vertex `i` = point `i` in file order,
    /// `dec_operators::point_cloud_surface`), for the stages that need
    /// faces (orientation term, orientation check, pictures).
    pub mesh: TriMesh,
    /// Mesh or point cloud.
    pub kind: ShapeKind,
    /// The Laplacian of its eigenbasis (`Robust` for a point cloud means
    /// the point-cloud Laplacian).
    pub laplacian: Laplacian,
}

impl LoadedShape {
    /// `"cotan"`, `"robust"` or `"point-cloud"`, for reports.
    pub fn laplacian_name(&self) -> &'static str {
        match (self.kind, self.laplacian) {
            (ShapeKind::PointCloud, _) => "point-cloud",
            (_, Laplacian::Robust) => "robust",
            _ => "cotan",
        }
    }
}

/// Reads a mesh for the commands that need a manifold-enough triangle mesh
/// (`eval` on meshes, `transfer`): [`load_shape`] with `--laplacian cotan`
/// rules, a point cloud refused.
pub fn load_mesh(path: &Path) -> Result<TriMesh> {
    Ok(load_shape(path, LaplacianOption::Cotan, CloudSmoothing::None, false)?.mesh)
}

/// Reads a mesh or a point cloud (a file without faces) and rejects what
/// the numerics cannot handle, naming the file and the fix: non-finite
/// coordinates, degenerate faces, unreferenced vertices; with
/// `LaplacianOption::Cotan` also point clouds and meshes with more than 1 %
/// non-manifold edges. `Auto` picks the robust Laplacian for those meshes
/// and the point-cloud Laplacian (plus an oriented proxy triangulation)
/// for point clouds, with a note on stderr unless `quiet`. A point cloud's
/// points are first denoised as `smoothing` says
/// (`dec_operators::mls_project`); its `mesh` then has the denoised
/// positions.
pub fn load_shape(
    path: &Path,
    laplacian: LaplacianOption,
    smoothing: CloudSmoothing,
    quiet: bool,
) -> Result<LoadedShape> {
    let shape = mesh_io::read_shape(path).context("cannot read mesh")?;
    let mesh = match shape {
        mesh_io::Shape::Mesh(m) => m,
        mesh_io::Shape::Cloud(pc) => {
            return load_cloud(path, pc.positions, laplacian, smoothing, quiet)
        }
    };
    let d = check_input(&mesh, laplacian).map_err(|e| input_problem(path, e))?;
    match d.notice().filter(|_| !quiet) {
        Some(Notice::Warning(w)) => eprintln!("warning: {}: {w}", path.display()),
        Some(Notice::Note(n)) => eprintln!("note: {}: {n}", path.display()),
        None => {}
    }
    Ok(LoadedShape {
        mesh,
        kind: d.kind,
        laplacian: d.laplacian,
    })
}

/// The message of a refused input: the file, the problem
/// (`adjmap_pipeline::check_input`) and the command line's fix.
fn input_problem(path: &Path, e: InputProblem) -> anyhow::Error {
    let p = path.display();
    let fix = match e {
        InputProblem::NonFinite { .. } => "fix the file".to_string(),
        InputProblem::TooNonManifoldForCotan { .. } => format!(
            "use --laplacian robust (or auto), or run `adjmap validate {p}` for the full report and repair the mesh"
        ),
        InputProblem::CloudWithCotan { .. } => "`adjmap match`, `basis` and `eval` take point clouds with --laplacian auto or robust".to_string(),
        InputProblem::DegenerateFaces { .. } | InputProblem::UnreferencedVertices { .. } => {
            "run `adjmap validate --fix` to write a cleaned copy".to_string()
        }
    };
    anyhow::anyhow!("{p}: {e}; {fix}")
}

use adjmap_pipeline::cloud_orientation_warning;

/// The point-cloud branch of [`load_shape`].
fn load_cloud(
    path: &Path,
    points: Vec<[f64; 3]>,
    laplacian: LaplacianOption,
    smoothing: CloudSmoothing,
    quiet: bool,
) -> Result<LoadedShape> {
    let n = points.len();
    check_cloud(&points, laplacian).map_err(|e| input_problem(path, e))?;
    let points = match smoothing {
        CloudSmoothing::None => points,
        s => s
            .apply(&points)
            .with_context(|| format!("{}: point cloud smoothing", path.display()))?,
    };
    let (mesh, rep) =
        dec_operators::point_cloud_surface(&points, &PointCloudLaplacianOptions::default())
            .with_context(|| format!("{}: point cloud", path.display()))?;
    if !quiet {
        eprintln!(
            "note: {}: point cloud ({n} points): point-cloud Laplacian (k-NN local triangulations); an oriented proxy triangulation ({} triangles, {} components{}) for the orientation stages",
            path.display(),
            rep.n_faces,
            rep.n_components,
            if rep.n_points_without_triangles > 0 {
                format!(", {} points without a triangle", rep.n_points_without_triangles)
            } else {
                String::new()
            }
        );
    }
    if let Some(w) = cloud_orientation_warning(&rep).filter(|_| !quiet) {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(LoadedShape {
        mesh,
        kind: ShapeKind::PointCloud,
        laplacian: Laplacian::Robust,
    })
}

/// The first `k` LB eigenpairs of `shape` with its Laplacian (cached
/// unless `--no-cache`); a point cloud's come from the point-cloud
/// Laplacian of its points, not from the proxy triangulation.
pub fn basis(
    cli: &Cli,
    shape: &LoadedShape,
    path: &Path,
    k: usize,
) -> Result<(LbBasis, ConvergenceReport)> {
    let cloud;
    let mesh = match shape.kind {
        ShapeKind::Mesh => &shape.mesh,
        ShapeKind::PointCloud => {
            cloud = TriMesh::new(shape.mesh.positions.clone(), Vec::new());
            &cloud
        }
    };
    if k > mesh.n_vertices() {
        bail!(
            "{}: k = {k} eigenpairs requested but the mesh has {} vertices; lower k",
            path.display(),
            mesh.n_vertices()
        );
    }
    // Default options (sequential, bitwise deterministic) so cache keys agree with xtask.
    let mut opts = BasisOptions::default();
    opts.laplacian = shape.laplacian;
    let r = if cli.no_cache {
        spectral_basis::compute_basis(mesh, k, &opts)
    } else {
        BasisCache::new(cache_dir(cli)).get_or_compute(mesh, k, &opts)
    };
    let (b, rep) = r.with_context(|| format!("{}: eigenbasis (k = {k})", path.display()))?;
    // A basis that misses the requested tolerance by a harmless margin is
    // used; say so (the numbers are in `basis_json`, i.e. summary.json).
    if !rep.tolerance_met && !cli.quiet {
        for w in &rep.warnings {
            eprintln!("warning: {}: eigenbasis: {w}", path.display());
        }
    }
    Ok((b, rep))
}

/// The eigensolver's verdict for `summary.json`: how the basis was
/// accepted, the requested tolerance and the achieved scale-free residuals
/// (`ρ_i`, see [`ConvergenceReport`]), the attainable level, warnings.
pub fn basis_json(rep: &ConvergenceReport) -> serde_json::Value {
    let max_att = rep.attainable_residuals.iter().cloned().fold(0.0, f64::max);
    serde_json::json!({
        "from_cache": rep.from_cache,
        "method": rep.method,
        "acceptance": rep.acceptance,
        "tol": rep.tol,
        "tolerance_met": rep.tolerance_met,
        "max_relative_residual": rep.max_relative_residual,
        "max_attainable_residual": max_att,
        "relative_residuals": rep.relative_residuals,
        "warnings": rep.warnings,
    })
}

/// Reads a pointwise map file in any supported format: `adjmap-map` (header),
/// `.vts` (1-based, by extension) or plain 0-based. Returns `(target, n_to
/// if known)`; `n_target` is checked against `n_to_expected` when given.
pub fn read_any_map(
    path: &Path,
    n_to_expected: Option<usize>,
) -> Result<(Vec<u32>, Option<usize>)> {
    let head = mesh_io::read_input(path).context("cannot read map file")?;
    if head.starts_with(b"# adjmap-map") {
        let m = mesh_io::read_map_file(path)?;
        if let Some(n) = n_to_expected {
            if m.n_to != n {
                bail!(
                    "{}: map points into a shape with {} vertices but the target has {n}; pass the matching --tgt (or swap --src/--tgt)",
                    path.display(),
                    m.n_to
                );
            }
        }
        return Ok((m.target, Some(m.n_to)));
    }
    let is_vts = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("vts"));
    let t = if is_vts {
        mesh_io::read_vts(path, n_to_expected)?
    } else {
        mesh_io::read_vertex_map(path, n_to_expected)?
    };
    Ok((t, None))
}

/// Reads a map SRC → TGT as a [`PointMap`] (`target[src] = tgt`), checking sizes.
pub fn read_point_map(path: &Path, n_src: usize, n_tgt: usize) -> Result<PointMap> {
    let (t, _) = read_any_map(path, Some(n_tgt))?;
    if t.len() != n_src {
        bail!(
            "{}: {} entries but the source mesh has {n_src} vertices; the map must have one line per source vertex",
            path.display(),
            t.len()
        );
    }
    Ok(PointMap::new(t, n_tgt))
}

/// A piece of a bad input line for an error message: control characters
/// (NUL, escape sequences) escaped, at most 60 characters.
pub fn shown(l: &str) -> String {
    let mut s: String = l.chars().take(60).flat_map(char::escape_debug).collect();
    if l.chars().count() > 60 {
        s.push('…');
    }
    s
}

/// Reads a per-vertex scalar field (one finite value per line) of length `n`.
pub fn read_field(path: &Path, n: usize) -> Result<Vec<f64>> {
    let text = mesh_io::read_input_to_string(path).context("cannot read field")?;
    let mut v = Vec::with_capacity(n);
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let x: f64 = l.parse().with_context(|| {
            format!(
                "{}:{}: expected one number, found `{}`",
                path.display(),
                i + 1,
                shown(l)
            )
        })?;
        if !x.is_finite() {
            bail!(
                "{}:{}: non-finite value `{}`",
                path.display(),
                i + 1,
                shown(l)
            );
        }
        v.push(x);
    }
    if v.len() != n {
        bail!(
            "{}: {} values but the mesh has {n} vertices (one value per vertex expected)",
            path.display(),
            v.len()
        );
    }
    Ok(v)
}

/// Reads a pair of 1-based `.vts` files listing the same template vertices
/// in SRC (`sp`) and in TGT (`tp`), with the file and its role in every
/// error; `tgt_role` names what `tp` is ("target ground truth", "symmetric
/// ground truth").
pub fn read_vts_pair(
    sp: &Path,
    tp: &Path,
    n_src: usize,
    n_tgt: usize,
    tgt_role: &str,
) -> Result<(Vec<u32>, Vec<u32>)> {
    let s = mesh_io::read_vts(sp, Some(n_src)).with_context(|| {
        format!(
            "{}: source ground truth (1-based .vts into SRC)",
            sp.display()
        )
    })?;
    let t = mesh_io::read_vts(tp, Some(n_tgt))
        .with_context(|| format!("{}: {tgt_role} (1-based .vts into TGT)", tp.display()))?;
    if s.len() != t.len() {
        bail!(
            "{} has {} entries but {} has {}; both .vts files must list the same template vertices",
            sp.display(),
            s.len(),
            tp.display(),
            t.len()
        );
    }
    Ok((s, t))
}

/// Ground truth for the map SRC → TGT (pairs `(src, tgt)`), if requested.
pub fn ground_truth(gt: &GtArgs, n_src: usize, n_tgt: usize) -> Result<Option<GroundTruth>> {
    if let Some(p) = &gt.gt {
        let (t, _) = read_any_map(p, Some(n_tgt))?;
        if t.len() != n_src {
            bail!(
                "{}: ground truth has {} entries but the source mesh has {n_src} vertices; use the ground truth of this pair",
                p.display(),
                t.len()
            );
        }
        return Ok(Some(GroundTruth::Dense(t)));
    }
    if gt.gt_identity {
        if n_src != n_tgt {
            bail!(
                "--gt-identity: SRC has {n_src} vertices but TGT has {n_tgt}; identity ground truth needs meshes with the same connectivity (e.g. FAUST originals); pass --gt or --gt-vts instead"
            );
        }
        return Ok(Some(GroundTruth::Dense((0..n_src as u32).collect())));
    }
    if let Some(v) = &gt.gt_vts {
        let (s, t) = read_vts_pair(&v[0], &v[1], n_src, n_tgt, "target ground truth")?;
        return Ok(Some(GroundTruth::from_index_lists(&s, &t)?));
    }
    Ok(None)
}

/// Reads landmark pairs `src tgt` (0-based, whitespace separated, `#`
/// comments), at most `limits::MAX_LANDMARKS`; see `mesh_io::parse_landmarks`.
pub fn read_landmarks(path: &Path, n_src: usize, n_tgt: usize) -> Result<Vec<(u32, u32)>> {
    mesh_io::read_landmarks(path, n_src, n_tgt, crate::limits::MAX_LANDMARKS)
        .context("cannot read landmarks")
}

/// The text line of a mean geodesic error: `mean geodesic error 0.0123
/// (units of sqrt(area) of TGT)`, or, when some errors are only bounded
/// (`fmap_core::eval::EvalReport::n_bounded`), the bracket they give: the
/// report's mean is then its lower end.
pub fn mean_error_text(
    mean: f64,
    upper: f64,
    n_bounded: usize,
    n_evaluated: usize,
    exact_cutoff: f64,
) -> String {
    if n_bounded == 0 {
        format!("mean geodesic error {mean:.4} (units of sqrt(area) of TGT)")
    } else {
        format!(
            "mean geodesic error between {mean:.4} and {upper:.4} (units of sqrt(area) of TGT; \
             {n_bounded} of {n_evaluated} errors are above the exact cutoff {exact_cutoff:.3} \
             and only bounded)"
        )
    }
}
