//! `cargo xtask bench-faust | bench-scape | bench-tosca`: the paper's map
//! estimation protocol (§5, Figures 1, 3, 10, 11, 12).
//!
//! For every pair `(source, target)`: 20 WKS descriptors (100 energies, every
//! 5th), maps of size `k × k` (default 60), then
//! - `standard` — the one-directional least squares of \[OBCS*12\],
//! - `ergb16` — Coupled Functional Maps (Eynard et al. 2016),
//! - `adjoint` — the paper's adjoint-regularised bidirectional problem,
//!
//! each converted to a pointwise map by nearest neighbours, with and without
//! spectral ICP; plus `zoomout`, fmap-core's default pipeline (WKS +
//! orientation term + ZoomOut 20 → 100), as the modern reference, and
//! `adjoint-zoomout` (reported as `adjoint` / `zoomout`), the same pipeline
//! with the adjoint-coupled multi-start fit of `coupled_solve::joint`, and
//! `paper-adjoint`, the paper's configuration as published: the same
//! descriptors, no orientation term, and the paper's weights
//! `(α, β, γ) = (0.01, 5000, 1.13)` used literally (`Params::paper()`)
//! whatever `--weights` says, so every report shows what the paper's method
//! does next to what the project's defaults add. Only the
//! map `source → target` is evaluated (`C_{X,Y}`, the paper's `C_{M,N}`), with exact
//! geodesics on the target at farthest-point samples of the ground truth
//! (the paper's code evaluates on samples too; `--samples 0` evaluates every
//! ground-truth vertex). The samples are chosen among the ground-truth
//! images on the target, so one set of distance rows per target shape serves
//! every pair and method landing there; the rows are computed once (phase 2,
//! after all maps) and kept in `--cache DIR/geodesic-rows`, keyed by the mesh
//! content, so a rerun computes none.
//!
//! Direction: X = target, Y = source, so that `C_{X,Y}` (`k × k`) is
//! induced by the pointwise map `T : source → target` that is evaluated.

use crate::protocol::dataset::{self, Dataset, Layout};
use crate::protocol::geodesic_cache::{Geodesics, RowTable};
use crate::protocol::pairs::select_pairs;
use crate::protocol::provenance::Provenance;
use crate::protocol::report::{
    aggregate, peak_memory_bytes, write_report, PairResult, Report, SolverInfo,
};
use crate::protocol::{ground_truth, load_shape, CommonArgs, LoadedShape};
use anyhow::{Context, Result};
use clap::Parser;
use coupled_solve::{Method, Params};
use faer::Par;
use fmap_core::convert::{fmap_to_pointwise, Recovery};
use fmap_core::eval::{evaluate_with, EvalInput, EvalParams, GroundTruth};
use fmap_core::pipeline::{match_shapes, DescriptorKind, DescriptorOptions, PipelineOptions};
use fmap_core::refine::{icp_refine_from, IcpOptions};
use fmap_core::PointMap;
use mesh_io::TriMesh;
use rayon::prelude::*;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

#[derive(Parser, Debug)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Functional map size k × k.
    #[arg(long, default_value_t = 60)]
    k: usize,
    /// WKS energies (every 5th is kept: 100 → 20 descriptors, the paper's setting).
    #[arg(long, default_value_t = 100)]
    wks: usize,
    /// Keep every n-th descriptor.
    #[arg(long, default_value_t = 5)]
    subsample: usize,
    /// Landmark vertex ids added as wave-kernel maps on both shapes
    /// (identity layout only; the authors' code uses 500,1500,2500).
    #[arg(long, value_delimiter = ',')]
    landmarks: Vec<u32>,
    /// Ground-truth vertices evaluated per pair (farthest-point samples);
    /// 0 = all.
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Geodesics for the errors. Default: exact with `--data`; heat method
    /// on the built-in fixtures (so the default run stays quick).
    #[arg(long, value_enum)]
    geodesics: Option<Geodesics>,
    /// Methods to run (standard, ergb16, adjoint, zoomout = fmap-core's
    /// pipeline, adjoint-zoomout = that pipeline with the adjoint-coupled fit).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "standard,ergb16,adjoint,paper-adjoint,zoomout,adjoint-zoomout"
    )]
    methods: Vec<String>,
    /// Weight preset of the coupled methods: scale-free (default), paper
    /// (α, β, γ) = (0.01, 5000, 1.13) or authors (the MATLAB code's).
    #[arg(long, default_value = "scale-free")]
    weights: String,
    /// The paper's Figure 10: drop the terms that favour diagonal maps (the
    /// Laplacian commutativity α of the standard and adjoint energies, the
    /// off-diagonal penalty of ERGB16); the adjoint coupling β, γ stays.
    #[arg(long)]
    no_diagonality: bool,
    /// Override the preset's α (Laplacian commutativity) of the coupled
    /// methods (not `paper-adjoint`); for tuning on a training split.
    #[arg(long)]
    alpha: Option<f64>,
    /// Override the preset's β (area-adjoint coupling).
    #[arg(long)]
    beta: Option<f64>,
    /// Override the preset's γ (conformal-adjoint coupling).
    #[arg(long)]
    gamma: Option<f64>,
}

/// One shape pair's results per `(method, refine)`.
type PairOut = Vec<((String, String), PairResult)>;

/// Ground-truth pairs `(source vertex, target vertex)`.
pub(crate) type GtPairs = Vec<(u32, u32)>;

/// `((method, refine), T : source → target, seconds, solver diagnostics)`.
type MethodMap = ((String, String), PointMap, f64, Option<SolverInfo>);

/// One shape pair's maps, before evaluation.
struct PairMaps {
    /// Source and target shape indices in the dataset.
    src: usize,
    tgt: usize,
    /// Sampled ground-truth pairs.
    gt: GtPairs,
    /// The same sources' symmetric ground truth, if the dataset has one.
    sym: Option<GtPairs>,
    /// One entry per `(method, refine)`.
    maps: Vec<MethodMap>,
}

impl PairMaps {
    /// Every ground-truth target vertex the evaluation queries.
    fn sources(&self) -> impl Iterator<Item = u32> + '_ {
        self.gt
            .iter()
            .chain(self.sym.iter().flatten())
            .map(|&(_, x)| x)
    }
}

/// The parameters of one estimator row: `name` (`standard`, `ergb16`,
/// `adjoint`, `paper-adjoint`), the `--weights` preset and overrides, and
/// `--no-diagonality`.
fn params_for(name: &str, args: &Args) -> Result<Params> {
    let (method, preset) = match name {
        "standard" => (Method::Standard, args.weights.as_str()),
        "ergb16" => (Method::Ergb16, args.weights.as_str()),
        "adjoint" => (Method::Adjoint, args.weights.as_str()),
        // the paper's configuration as published, whatever --weights says
        "paper-adjoint" => (Method::Adjoint, "paper"),
        other => anyhow::bail!("unknown method `{other}`"),
    };
    let mut p = match preset {
        "scale-free" => Params::default(),
        "paper" => Params::paper(),
        "authors" => Params::authors_code(),
        other => anyhow::bail!("unknown weight preset `{other}` (scale-free, paper, authors)"),
    };
    p.method = method;
    if name != "paper-adjoint" {
        if let Some(a) = args.alpha {
            p.weights.alpha = a;
        }
        if let Some(b) = args.beta {
            p.weights.beta = b;
        }
        if let Some(g) = args.gamma {
            p.weights.gamma = g;
        }
    }
    if args.no_diagonality {
        p.weights.alpha = 0.0;
        p.ergb16_diagonality = false;
    }
    Ok(p)
}

/// Refuses an empty, repeated or unknown `--methods` entry (and an unknown
/// `--weights` preset) before any mesh or basis is loaded.
fn validate_methods(args: &Args) -> Result<()> {
    anyhow::ensure!(!args.methods.is_empty(), "--methods: no method given");
    for (i, name) in args.methods.iter().enumerate() {
        anyhow::ensure!(
            !args.methods[..i].contains(name),
            "--methods: `{name}` is listed twice"
        );
        if !matches!(name.as_str(), "zoomout" | "adjoint-zoomout") {
            params_for(name, args).with_context(|| {
                format!(
                    "--methods: `{name}` (known: standard, ergb16, adjoint, paper-adjoint, \
                     zoomout, adjoint-zoomout)"
                )
            })?;
        }
    }
    Ok(())
}

/// Farthest-point samples of the ground-truth pair list, chosen among the
/// **target** images `x*` (Euclidean, seeded at the first pair). The chosen
/// `x*` therefore depend on the target shape only (for a fixed ground-truth
/// layout), so the exact distance rows from them are shared by every pair and
/// method landing on that target ([`RowTable`]). Deterministic.
pub(crate) fn sample_pairs(tgt: &TriMesh, gt: &[(u32, u32)], n: usize) -> Vec<(u32, u32)> {
    if n == 0 || n >= gt.len() {
        return gt.to_vec();
    }
    let pts: Vec<[f64; 3]> = gt.iter().map(|&(_, x)| tgt.positions[x as usize]).collect();
    let mut chosen = vec![0usize];
    let mut d: Vec<f64> = pts.iter().map(|p| dist2(*p, pts[0])).collect();
    while chosen.len() < n {
        let (far, _) = d
            .iter()
            .enumerate()
            .fold((0, -1.0), |b, (i, &v)| if v > b.1 { (i, v) } else { b });
        chosen.push(far);
        for (i, p) in pts.iter().enumerate() {
            d[i] = d[i].min(dist2(*p, pts[far]));
        }
    }
    chosen.sort_unstable();
    chosen.into_iter().map(|i| gt[i]).collect()
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn evaluate_map(
    src: &LoadedShape,
    tgt: &LoadedShape,
    solver: &RowTable,
    map: &PointMap,
    gt: &GroundTruth,
    sym: Option<&GroundTruth>,
    seconds: f64,
    diagnostics: Option<SolverInfo>,
) -> Result<PairResult> {
    let input = EvalInput {
        mesh_x: &tgt.mesh,
        mesh_y: &src.mesh,
        map,
        gt,
        sym_gt: sym,
        back_map: None,
    };
    let r = evaluate_with(&input, solver, &EvalParams::default())?;
    Ok(PairResult {
        source: src.name.clone(),
        target: tgt.name.clone(),
        mean_geodesic_error: r.mean_geodesic_error,
        auc: r.auc,
        coverage: r.coverage,
        seconds,
        curve: r.curve,
        symmetric_error: r.mean_symmetric_error,
        flipped: r.flipped,
        solver: diagnostics,
    })
}

/// The sampled ground truth of one pair and, if the dataset has symmetric
/// correspondences, the symmetric images of the same source vertices.
pub(crate) fn sampled_ground_truth(
    ds: &Dataset,
    src: &LoadedShape,
    tgt: &LoadedShape,
    samples: usize,
) -> Result<(GtPairs, Option<GtPairs>)> {
    let gt_all = ground_truth(ds.layout, src, tgt)?;
    let sampled = sample_pairs(&tgt.mesh, &gt_all, samples);
    let sym = match (&src.vts, &tgt.sym_vts) {
        (Some(sv), Some(tsym)) => {
            let all: Vec<(u32, u32)> = mesh_io::gt_pairs_from_vts(tsym, sv)?;
            // keep the same sampled source vertices, in the same order
            let keep: std::collections::HashMap<u32, u32> = all.into_iter().collect();
            Some(
                sampled
                    .iter()
                    .map(|&(y, x)| (y, *keep.get(&y).unwrap_or(&x)))
                    .collect(),
            )
        }
        _ => None,
    };
    Ok((sampled, sym))
}

fn run_pair(
    args: &Args,
    ds: &Dataset,
    src: &LoadedShape,
    tgt: &LoadedShape,
    stages: &Mutex<BTreeMap<String, f64>>,
) -> Result<Vec<MethodMap>> {
    let k = args.k;
    let add = |name: &str, s: f64| {
        *stages
            .lock()
            .expect("stages")
            .entry(name.into())
            .or_default() += s
    };
    // Descriptors: X = target, Y = source.
    let t0 = Instant::now();
    let mut dopts = DescriptorOptions::default();
    dopts.kind = DescriptorKind::Wks { n: args.wks };
    dopts.k_descr = k;
    dopts.subsample = args.subsample;
    if ds.layout == Layout::Identity {
        dopts.landmarks = args.landmarks.iter().map(|&l| (l, l)).collect();
    }
    let (f, g) = coupled_solve::pair_descriptors(&tgt.basis, &src.basis, k, &dopts)?;
    add("descriptors", t0.elapsed().as_secs_f64());

    let mut out = Vec::new();
    for name in &args.methods {
        match name.as_str() {
            "zoomout" | "adjoint-zoomout" => {
                // `zoomout`: fmap-core's pipeline (the modern reference);
                // `adjoint-zoomout`: the same pipeline with the adjoint-coupled
                // multi-start fit, reported as method `adjoint`, refine `zoomout`.
                let t = Instant::now();
                let o = PipelineOptions::default();
                let (res, label) = if name == "zoomout" {
                    let r = match_shapes(&tgt.mesh, &tgt.basis, &src.mesh, &src.basis, &o)?;
                    (r, "zoomout")
                } else {
                    let r = coupled_solve::match_shapes_adjoint(
                        &tgt.mesh,
                        &tgt.basis,
                        &src.mesh,
                        &src.basis,
                        &o,
                        &coupled_solve::joint::default_fits(),
                    )?;
                    (r, "adjoint")
                };
                let secs = t.elapsed().as_secs_f64();
                add(&format!("{name}_pipeline"), secs);
                out.push(((label.into(), "zoomout".into()), res.point_map, secs, None));
            }
            _ => {
                let p = params_for(name, args)?;
                let t = Instant::now();
                let (c_xy, _c_yx, rep) = coupled_solve::estimate_pair(
                    f.as_ref(),
                    g.as_ref(),
                    &tgt.basis.eigenvalues[..k],
                    &src.basis.eigenvalues[..k],
                    &p,
                )
                .with_context(|| format!("{name} on {} → {}", src.name, tgt.name))?;
                let fit = t.elapsed().as_secs_f64();
                add("fit", fit);
                let solver = Some(SolverInfo {
                    iterations: rep.iterations,
                    residual: rep.relative_residual,
                    converged: rep.converged,
                });
                let t = Instant::now();
                let pm =
                    fmap_to_pointwise(&c_xy, &tgt.basis, &src.basis, Recovery::Spectral, Par::Seq)?;
                let nn = t.elapsed().as_secs_f64();
                add("pointwise", nn);
                out.push(((name.clone(), "none".into()), pm.clone(), fit + nn, solver));
                let t = Instant::now();
                // ICP starts from the map just recovered (the same search).
                let opts = IcpOptions::default();
                let icp = icp_refine_from(&c_xy, pm, &tgt.basis, &src.basis, &opts)?;
                let ti = t.elapsed().as_secs_f64();
                add("icp", ti);
                out.push((
                    (name.clone(), "icp".into()),
                    icp.point_map,
                    fit + nn + ti,
                    solver,
                ));
            }
        }
    }
    Ok(out)
}

/// Runs the protocol `name` (`bench-faust`, `bench-scape`, `bench-tosca`).
pub fn run_protocol(name: &str, default_fixture: &str, args: Vec<String>) -> Result<ExitCode> {
    let started = std::time::Instant::now();
    let raw_args = args.clone();
    let args = Args::parse_from(args);
    validate_methods(&args)?;
    args.common.init_threads();
    let root: PathBuf = args
        .common
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from(default_fixture));
    let mut ds = dataset::detect(&root).with_context(|| {
        format!(
            "{}: dataset not found (run `cargo xtask fixtures` or pass --data DIR)",
            root.display()
        )
    })?;
    args.common.apply_pair_list(&mut ds)?;
    args.common
        .progress(format!("{name}: {} — {}", ds.name, ds.description));
    // On the built-in fixtures (no --data, no --pairs) run 10 random pairs so
    // the default run stays short; real datasets use their test pairs.
    let n_pairs = match (&args.common.data, args.common.pairs, &args.common.pair_list) {
        (None, None, None) => Some(10),
        (_, p, _) => p,
    };
    let pairs = select_pairs(&ds, n_pairs, args.common.seed, args.common.shard)?;
    let needed: Vec<usize> = {
        let mut v: Vec<usize> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let k_basis = if args
        .methods
        .iter()
        .any(|m| m == "zoomout" || m == "adjoint-zoomout")
    {
        args.k.max(100)
    } else {
        args.k
    };
    let cache = args.common.basis_cache();
    let t_basis = Instant::now();
    args.common.progress(format!(
        "  {} shapes, {} pairs; eigenbases (k = {k_basis}) …",
        needed.len(),
        pairs.len()
    ));
    let loaded: Vec<(usize, LoadedShape)> = needed
        .par_iter()
        .map(|&i| load_shape(&ds, i, k_basis, &cache).map(|s| (i, s)))
        .collect::<Result<_>>()?;
    let basis_seconds = t_basis.elapsed().as_secs_f64();
    let shape = |i: usize| &loaded.iter().find(|(j, _)| *j == i).expect("loaded").1;
    let geodesics = args.geodesics.unwrap_or(if args.common.data.is_some() {
        Geodesics::Exact
    } else {
        Geodesics::Heat
    });
    let stages = Mutex::new(BTreeMap::new());
    stages
        .lock()
        .expect("stages")
        .insert("basis".into(), basis_seconds);
    let bar = if args.common.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(pairs.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "  pairs {bar:30} {pos}/{len} [{elapsed} < {eta}] {msg}",
            )
            .expect("template"),
        );
        b
    };
    // Phase 1: every pair's maps (parallel over pairs).
    let all_maps: Vec<PairMaps> = pairs
        .par_iter()
        .map(|&(s, t)| {
            let (src, tgt) = (shape(s), shape(t));
            let t_gt = Instant::now();
            let (gt, sym) = sampled_ground_truth(&ds, src, tgt, args.samples)?;
            *stages
                .lock()
                .expect("stages")
                .entry("ground_truth".into())
                .or_default() += t_gt.elapsed().as_secs_f64();
            let maps = run_pair(&args, &ds, src, tgt, &stages)?;
            bar.inc(1);
            Ok(PairMaps {
                src: s,
                tgt: t,
                gt,
                sym,
                maps,
            })
        })
        .collect::<Result<_>>()?;
    bar.finish_and_clear();
    // Phase 2: per target shape, the distance rows from its sampled `x*`
    // (cached on disk), then every map landing there (parallel).
    let mut targets: Vec<usize> = all_maps.iter().map(|p| p.tgt).collect();
    targets.sort_unstable();
    targets.dedup();
    let mut results: Vec<Option<PairOut>> = vec![None; all_maps.len()];
    let (mut rows_loaded, mut rows_computed) = (0usize, 0usize);
    let geo_cache = args.common.cache.join("geodesic-rows");
    for (ti, &t) in targets.iter().enumerate() {
        let on_t: Vec<usize> = (0..all_maps.len())
            .filter(|&p| all_maps[p].tgt == t)
            .collect();
        let sources: Vec<u32> = on_t.iter().flat_map(|&p| all_maps[p].sources()).collect();
        let tgt = shape(t);
        args.common.progress(format!(
            "  geodesics on {} ({}/{}) …",
            tgt.name,
            ti + 1,
            targets.len()
        ));
        let t_rows = Instant::now();
        let (table, st) = RowTable::build(&tgt.mesh, geodesics, &sources, Some(&geo_cache))
            .with_context(|| format!("geodesic rows on {}", tgt.name))?;
        rows_loaded += st.loaded;
        rows_computed += st.computed;
        *stages
            .lock()
            .expect("stages")
            .entry("geodesic_rows".into())
            .or_default() += t_rows.elapsed().as_secs_f64();
        let t_eval = Instant::now();
        let jobs: Vec<(usize, usize)> = on_t
            .iter()
            .flat_map(|&p| (0..all_maps[p].maps.len()).map(move |m| (p, m)))
            .collect();
        let evaluated: Vec<(usize, (String, String), PairResult)> = jobs
            .par_iter()
            .map(|&(p, m)| {
                let pm = &all_maps[p];
                let (key, map, secs, solver) = &pm.maps[m];
                let gt = GroundTruth::Pairs(pm.gt.clone());
                let sym = pm.sym.clone().map(GroundTruth::Pairs);
                let r = evaluate_map(
                    shape(pm.src),
                    tgt,
                    &table,
                    map,
                    &gt,
                    sym.as_ref(),
                    *secs,
                    *solver,
                )?;
                Ok((p, key.clone(), r))
            })
            .collect::<Result<_>>()?;
        for (p, key, r) in evaluated {
            results[p].get_or_insert_with(Vec::new).push((key, r));
        }
        *stages
            .lock()
            .expect("stages")
            .entry("eval".into())
            .or_default() += t_eval.elapsed().as_secs_f64();
    }
    let results: Vec<PairOut> = results.into_iter().map(Option::unwrap_or_default).collect();
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in &results {
        for (k, _) in r {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    let methods = keys
        .iter()
        .map(|key| {
            let prs = results
                .iter()
                .flat_map(|r| r.iter().filter(|(k, _)| k == key).map(|(_, p)| p.clone()))
                .collect();
            aggregate(&key.0, &key.1, prs)
        })
        .collect();
    let report = Report {
        protocol: name.into(),
        dataset: ds.name.clone(),
        dataset_description: ds.description.clone(),
        n_pairs: pairs.len(),
        settings: json!({
            "k": args.k, "k_basis": k_basis, "wks_energies": args.wks, "subsample": args.subsample,
            "landmarks": args.landmarks, "samples": args.samples, "weights": args.weights, "geodesics": geodesics,
            "no_diagonality": args.no_diagonality,
            "weight_overrides": {"alpha": args.alpha, "beta": args.beta, "gamma": args.gamma},
            "pairs": n_pairs, "seed": args.common.seed,
            "shard": args.common.shard, "data": root.display().to_string(),
            "pointwise": "nearest neighbours (spectral)", "sampling": "farthest points among the target-side ground-truth images",
            "geodesic_rows": {"loaded": rows_loaded, "computed": rows_computed, "cache": geo_cache.display().to_string()}, "icp_iterations": IcpOptions::default().max_iter,
        }),
        methods,
        stage_seconds: stages.into_inner().expect("stages"),
        peak_memory_bytes: peak_memory_bytes(),
        provenance: Some(Provenance::collect(
            name,
            &raw_args,
            Some(&root),
            &needed
                .iter()
                .flat_map(|&i| {
                    let s = &ds.shapes[i];
                    [Some(s.mesh.clone()), s.vts.clone(), s.sym_vts.clone()]
                })
                .flatten()
                .collect::<Vec<_>>(),
            pairs
                .iter()
                .map(|&(a, b)| [ds.shapes[a].name.clone(), ds.shapes[b].name.clone()])
                .collect(),
            started,
        )),
        extra: Default::default(),
    };
    let out = args.common.out_dir(name);
    write_report(&report, &out)?;
    if !args.common.quiet {
        eprint!("{}", crate::protocol::report::markdown(&report));
        eprintln!("report: {}", out.join("report.json").display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `cargo xtask bench-faust`.
pub fn faust(args: Vec<String>) -> Result<ExitCode> {
    run_protocol("bench-faust", "fixtures/full/faust", args)
}

/// `cargo xtask bench-scape`.
pub fn scape(args: Vec<String>) -> Result<ExitCode> {
    run_protocol("bench-scape", "fixtures/tiny/scape", args)
}

/// `cargo xtask bench-tosca`.
pub fn tosca(args: Vec<String>) -> Result<ExitCode> {
    run_protocol("bench-tosca", "fixtures/tiny/tosca", args)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(extra: &[&str]) -> Args {
        let mut v = vec!["bench-faust"];
        v.extend_from_slice(extra);
        Args::parse_from(v)
    }

    #[test]
    fn methods_are_validated_before_any_work() {
        assert!(validate_methods(&parse(&[])).is_ok());
        assert!(validate_methods(&parse(&["--methods", "adjoint,zoomout"])).is_ok());
        let unknown = validate_methods(&parse(&["--methods", "adjoint,adjiont"])).unwrap_err();
        assert!(format!("{unknown:#}").contains("`adjiont`"), "{unknown:#}");
        let twice = validate_methods(&parse(&["--methods", "adjoint,adjoint"])).unwrap_err();
        assert!(format!("{twice:#}").contains("twice"), "{twice:#}");
        let preset = validate_methods(&parse(&["--weights", "nope"])).unwrap_err();
        assert!(format!("{preset:#}").contains("nope"), "{preset:#}");
    }
}
