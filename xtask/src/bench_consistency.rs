//! `cargo xtask bench-consistency`: Algorithm 1 (paper §6, Figures 4, 6, 7)
//! on the synthetic Figure 4 sphere pair and on a real or fixture collection,
//! with pictures, the shape-difference comparison and cycle-consistency
//! numbers.

use crate::protocol::dataset::{self, Layout};
use crate::protocol::report::{peak_memory_bytes, write_report, Report};
use crate::protocol::CommonArgs;
use anyhow::{Context, Result};
use clap::Parser;
use consistency::{
    cycle_report, highlight_deformations, shape_difference_modes, CollectionShape, EpsilonRule,
    HighlightOptions, Highlights, InnerProduct, ShapeCollection,
};
use serde_json::json;
use spectral_basis::{BasisCache, BasisOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use viz::highlight::{spectrum_plot, FigureIndex, FigureOptions, HighlightFigures};

#[derive(Parser, Debug)]
#[command(about = "Algorithm 1: jointly deformed regions across a collection (Figures 4, 6, 7)")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Shapes of the collection (names in the dataset); default: the first `--n-shapes`.
    #[arg(long, value_delimiter = ',')]
    shapes: Vec<String>,
    /// Collection size when `--shapes` is not given.
    #[arg(long, default_value_t = 5)]
    n_shapes: usize,
    /// Reduced basis size m.
    #[arg(long, default_value_t = 60)]
    m: usize,
    /// Use the conformal adjoint instead of the area one.
    #[arg(long)]
    conformal: bool,
    /// Number of highlight functions to draw.
    #[arg(long, default_value_t = 5)]
    n_functions: usize,
    /// Up axis of the collection's meshes (y or z).
    #[arg(long, default_value = "y")]
    up: String,
    /// Views drawn for every shape: front, back, side, other-side.
    #[arg(long, value_delimiter = ',', default_value = "front,back")]
    views: Vec<String>,
    /// Tile size in pixels of one rendered view.
    #[arg(long, default_value_t = 256)]
    tile: u32,
    /// ε rule of Algorithm 1: `relative` (keep functions whose RMS relative
    /// map inconsistency is ≤ `--tol`) or `gap` (largest spectral gap, the
    /// old default).
    #[arg(long, default_value = "relative")]
    epsilon: String,
    /// Tolerance of the `relative` ε rule.
    #[arg(long, default_value_t = 0.1)]
    tol: f64,
    /// With `.vts` ground truth: build C_ij by a dense nearest-neighbour
    /// filled pointwise map (`dense`) instead of least squares on the listed
    /// pairs (`lsq`, default).
    #[arg(long, default_value = "lsq")]
    fit: String,
}

/// Angular supports of the two deformations of `mesh_gen::figure4_spheres`
/// (radians): the bump reaches 0.65 rad around `BUMP_AXIS`, the squeeze
/// 0.8 rad around `CAP_AXIS`.
const BUMP_SUPPORT: f64 = 0.65;
const CAP_SUPPORT: f64 = 0.8;

fn angle(p: [f64; 3], axis: [f64; 3]) -> f64 {
    let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    ((p[0] * axis[0] + p[1] * axis[1] + p[2] * axis[2]) / n)
        .clamp(-1.0, 1.0)
        .acos()
}

fn l2_fraction(f: &[f64], mass: &[f64], inside: impl Fn(usize) -> bool) -> f64 {
    let tot: f64 = f.iter().zip(mass).map(|(v, a)| v * v * a).sum();
    let ins: f64 = (0..f.len())
        .filter(|&i| inside(i))
        .map(|i| f[i] * f[i] * mass[i])
        .sum();
    if tot > 0.0 {
        ins / tot
    } else {
        0.0
    }
}

fn epsilon_rule(args: &Args) -> Result<EpsilonRule> {
    match args.epsilon.as_str() {
        "relative" if args.tol > 0.0 && args.tol.is_finite() => Ok(EpsilonRule::RelativeResidual {
            tol: args.tol,
            min_k: 10,
        }),
        "relative" => anyhow::bail!("--tol must be positive, got {}", args.tol),
        "gap" => Ok(EpsilonRule::LargestGap { min_k: 10 }),
        other => anyhow::bail!("unknown --epsilon `{other}` (relative, gap)"),
    }
}

fn options(args: &Args) -> HighlightOptions {
    let mut o = HighlightOptions::default();
    o.epsilon = epsilon_rule(args).unwrap_or_default();
    o.inner_product = if args.conformal {
        InnerProduct::Conformal
    } else {
        InnerProduct::Area
    };
    o.n_functions = args.n_functions;
    o
}

/// Draws Algorithm 1's highlight functions on `col` into `dir`
/// (`viz::highlight`).
fn write_highlight_figures(
    col: &ShapeCollection,
    h: &Highlights,
    dir: &Path,
    opts: &FigureOptions,
) -> Result<FigureIndex> {
    let figs = HighlightFigures {
        shapes: col.named_meshes()?,
        functions: h.vertex_fields(col),
        compact: h.compact_views(col),
        spectrum: spectrum_plot(&h.wc_spectrum, &h.scores, h.epsilon, h.k, col.m),
    };
    Ok(viz::highlight::write_highlight_figures(&figs, dir, opts)?)
}

/// The synthetic Figure 4 experiment; returns its JSON summary.
fn figure4(args: &Args, cache: &BasisCache, out: &Path) -> Result<serde_json::Value> {
    let (m_mesh, n_mesh, core_a, core_b) = mesh_gen::figure4_spheres();
    let opts = BasisOptions::default();
    let mut shapes = Vec::new();
    for (name, mesh) in [("M", &m_mesh), ("N", &n_mesh)] {
        let (basis, _) = cache.get_or_compute(mesh, args.m, &opts)?;
        shapes.push(CollectionShape {
            name: name.into(),
            basis,
            mesh: Some(mesh.clone()),
        });
    }
    let n = m_mesh.n_vertices() as u32;
    let col = ShapeCollection::from_pointwise(shapes, args.m, |_, _| (0..n).collect())?;
    let t0 = Instant::now();
    let h = highlight_deformations(&col, &options(args))?;
    let seconds = t0.elapsed().as_secs_f64();
    let in_a: Vec<bool> = m_mesh
        .positions
        .iter()
        .map(|&p| angle(p, mesh_gen::figure4::BUMP_AXIS) < BUMP_SUPPORT)
        .collect();
    let in_b: Vec<bool> = m_mesh
        .positions
        .iter()
        .map(|&p| angle(p, mesh_gen::figure4::CAP_AXIS) < CAP_SUPPORT)
        .collect();
    let mut per_shape = Vec::new();
    let mut total = 0.0;
    for i in 0..2 {
        let f = h.vertex_values(&col, 0, i);
        let mass = &col.shapes[i].basis.mass;
        let fa = l2_fraction(&f, mass, |v| in_a[v]);
        let fb = l2_fraction(&f, mass, |v| in_b[v]);
        let core = l2_fraction(&f, mass, |v| core_a[v] > 0.5 || core_b[v] > 0.5);
        total += fa + fb;
        per_shape.push(json!({"shape": col.shapes[i].name, "bump_fraction": fa, "cap_fraction": fb, "core_fraction": core}));
    }
    // Where each highlight function lives (shape M): bump vs cap fractions.
    let function_fractions: Vec<serde_json::Value> = (0..h.coefficients.len())
        .map(|t| {
            let f = h.vertex_values(&col, t, 0);
            let mass = &col.shapes[0].basis.mass;
            json!({"bump": l2_fraction(&f, mass, |v| in_a[v]), "cap": l2_fraction(&f, mass, |v| in_b[v])})
        })
        .collect();
    write_highlight_figures(&col, &h, &out.join("figure4"), &FigureOptions::default())?;
    // Pairwise baseline: top modes of D^A_{M,N} on M and D^A_{N,M} on N.
    let mut baseline = Vec::new();
    for (i, j) in [(0usize, 1usize), (1, 0)] {
        let d = shape_difference_modes(&col, i, j, options(args).inner_product)?;
        let coeffs = faer::Mat::<f64>::from_fn(args.m, 1, |r, _| d.coefficients[0][r]);
        let v = col.shapes[i].basis.reconstruct(coeffs.as_ref());
        let f: Vec<f64> = (0..v.nrows()).map(|r| v[(r, 0)]).collect();
        let mass = &col.shapes[i].basis.mass;
        baseline.push(json!({
            "operator": format!("D_{}{}", col.shapes[i].name, col.shapes[j].name),
            "top_eigenvalue": d.eigenvalues[0],
            "bottom_eigenvalue": d.eigenvalues[args.m - 1],
            "top_mode_bump_fraction": l2_fraction(&f, mass, |v| in_a[v]),
            "top_mode_cap_fraction": l2_fraction(&f, mass, |v| in_b[v]),
        }));
        let sq: Vec<f64> = f.iter().map(|x| x * x).collect();
        let img = viz::render::render_mesh(
            col.shapes[i].mesh.as_ref().expect("mesh"),
            Some(&sq),
            &Default::default(),
        )?;
        img.save_png(&out.join("figure4").join(format!(
            "shape_difference_top_{}{}.png",
            col.shapes[i].name, col.shapes[j].name
        )))?;
    }
    Ok(json!({
        "mass_fraction": total / 2.0,
        "per_shape": per_shape,
        "k": h.k,
        "epsilon": h.epsilon,
        "scores": h.scores,
        "highlight_map_inconsistency": h.map_inconsistency,
        "wc_low_spectrum": &h.wc_spectrum[..(2 * args.m).min(h.wc_spectrum.len())],
        "function_region_fractions": function_fractions,
        "seconds_algorithm1": seconds,
        "shape_difference_baseline": baseline,
        "figures": out.join("figure4").display().to_string(),
    }))
}

/// Algorithm 1 on a collection; its JSON summary, the data folder and the
/// files read (for the report's provenance).
fn collection(
    args: &Args,
    cache: &BasisCache,
    out: &Path,
) -> Result<(serde_json::Value, PathBuf, Vec<PathBuf>)> {
    let root: PathBuf = match &args.common.data {
        Some(d) => d.clone(),
        None => PathBuf::from("fixtures/full/faust"),
    };
    let ds = dataset::detect(&root)?;
    args.common
        .progress(format!("collection: {} ({})", ds.name, ds.description));
    let idx: Vec<usize> = if args.shapes.is_empty() {
        (0..ds.shapes.len().min(args.n_shapes)).collect()
    } else {
        args.shapes
            .iter()
            .map(|s| {
                ds.index_of(s)
                    .with_context(|| format!("{}: no shape named {s}", ds.name))
            })
            .collect::<Result<_>>()?
    };
    let opts = BasisOptions::default();
    let files: Vec<PathBuf> = idx
        .iter()
        .flat_map(|&i| [Some(ds.shapes[i].mesh.clone()), ds.shapes[i].vts.clone()])
        .flatten()
        .collect();
    let mut shapes = Vec::new();
    let mut vts = Vec::new();
    for &i in &idx {
        let s = &ds.shapes[i];
        let mesh =
            mesh_io::read_mesh(&s.mesh).with_context(|| format!("loading {}", s.mesh.display()))?;
        let (basis, _) = cache.get_or_compute(&mesh, args.m, &opts)?;
        if ds.layout == Layout::Corres {
            let p = s.vts.as_ref().context("missing .vts")?;
            vts.push(mesh_io::read_vts(p, Some(mesh.n_vertices()))?);
        }
        shapes.push(CollectionShape {
            name: s.name.clone(),
            basis,
            mesh: Some(mesh),
        });
    }
    let meshes: Vec<mesh_io::TriMesh> = shapes
        .iter()
        .map(|s| s.mesh.clone().expect("mesh"))
        .collect();
    let mut fit = serde_json::Value::Null;
    let col = match (ds.layout, args.fit.as_str()) {
        (Layout::Identity, _) => ShapeCollection::from_pointwise(shapes, args.m, |_, j| {
            (0..meshes[j].n_vertices() as u32).collect()
        })?,
        (Layout::Corres, "dense") => ShapeCollection::from_pointwise(shapes, args.m, |i, j| {
            consistency::manifest::dense_map_from_vts(&meshes[j], &vts[j], &vts[i])
        })?,
        (Layout::Corres, "lsq") => {
            let (col, report) = ShapeCollection::from_correspondences(
                shapes,
                args.m,
                consistency::manifest::MAX_FIT_CONDITION,
                |i, j| consistency::manifest::vts_pairs(&vts[i], &vts[j]),
            )?;
            fit = serde_json::to_value(&report)?;
            col
        }
        (_, other) => anyhow::bail!("unknown --fit `{other}` (lsq, dense)"),
    };
    let t0 = Instant::now();
    let h = highlight_deformations(&col, &options(args))?;
    let seconds = t0.elapsed().as_secs_f64();
    args.common.progress(format!(
        "  W^C: k = {} of {} (eps = {:.3e}); top scores {:?}",
        h.k,
        col.m,
        h.epsilon,
        &h.scores[..h.scores.len().min(5)]
    ));
    let cyc = cycle_report(&col, options(args).inner_product, 2000)?;
    let mut fo = FigureOptions::default();
    fo.tile = args.tile;
    fo.views = args
        .views
        .iter()
        .map(|v| match v.as_str() {
            "front" => Ok(viz::render::View::Front),
            "back" => Ok(viz::render::View::Back),
            "side" => Ok(viz::render::View::Side),
            "other-side" => Ok(viz::render::View::OtherSide),
            other => Err(anyhow::anyhow!(
                "unknown view `{other}` (front, back, side, other-side)"
            )),
        })
        .collect::<Result<_>>()?;
    if args.up == "z" {
        fo.up = viz::render::UpAxis::Z;
    }
    let figs = write_highlight_figures(&col, &h, &out.join("collection"), &fo)?;
    let summary = json!({
        "dataset": ds.name,
        "shapes": col.shapes.iter().map(|s| s.name.clone()).collect::<Vec<_>>(),
        "k": h.k,
        "epsilon": h.epsilon,
        "scores": h.scores,
        "highlight_map_inconsistency": h.map_inconsistency,
        "wc_low_spectrum": &h.wc_spectrum[..(2 * args.m).min(h.wc_spectrum.len())],
        "seconds_algorithm1": seconds,
        "cycle": cyc,
        "map_fit": args.fit,
        "fit_report": fit,
        "contact_sheet": figs.contact_sheet.display().to_string(),
    });
    Ok((summary, root, files))
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let raw_args = args.clone();
    let args = Args::parse_from(args);
    let rule = epsilon_rule(&args)?;
    args.common.init_threads();
    let out = args.common.out_dir("bench-consistency");
    let cache = args.common.basis_cache();
    let t0 = Instant::now();
    args.common.progress("figure 4 sphere pair …");
    let fig4 = figure4(&args, &cache, &out)?;
    args.common.progress(format!(
        "  top highlight mass in the deformed regions: {:.3}",
        fig4["mass_fraction"]
    ));
    let (coll, root, files) = collection(&args, &cache, &out)?;
    args.common
        .progress(format!("  contact sheet: {}", coll["contact_sheet"]));
    let n_shapes = coll["shapes"].as_array().map_or(0, |a| a.len());
    let mut extra = serde_json::Map::new();
    extra.insert(
        "synthetic_mass_fraction".into(),
        fig4["mass_fraction"].clone(),
    );
    extra.insert("figure4".into(), fig4);
    extra.insert("collection".into(), coll.clone());
    let mut stages = std::collections::BTreeMap::new();
    stages.insert("total".into(), t0.elapsed().as_secs_f64());
    let report = Report {
        protocol: "bench-consistency".into(),
        dataset: coll["dataset"].as_str().unwrap_or("").to_string(),
        dataset_description: "shape collection for Algorithm 1".into(),
        n_pairs: n_shapes * n_shapes.saturating_sub(1),
        settings: json!({"m": args.m, "conformal": args.conformal, "n_functions": args.n_functions, "epsilon_rule": rule, "map_fit": args.fit}),
        methods: vec![],
        stage_seconds: stages,
        peak_memory_bytes: peak_memory_bytes(),
        provenance: Some(crate::protocol::provenance::Provenance::collect(
            "bench-consistency",
            &raw_args,
            Some(&root),
            &files,
            Vec::new(),
            t0,
        )),
        extra,
    };
    write_report(&report, &out)?;
    args.common
        .progress(format!("report: {}", out.join("report.json").display()));
    Ok(ExitCode::SUCCESS)
}
