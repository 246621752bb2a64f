//! `cargo xtask bench-recovery`: pointwise map recovery from a functional
//! map (paper §7–8.2, Figures 5, 8, 9): nearest neighbours \[OBCS*12\], RMC15
//! and the adjoint-driven change of basis, from ground-truth-induced `C`.
//!
//! - Always: the paper's deformed-sphere set (`mesh_gen::deformed_spheres`,
//!   64 spheres of 1922 vertices), `--sphere-pairs` random pairs (25), maps
//!   `60 × 60`, 20 columns in the search; a pair counts as exact when every
//!   vertex is recovered.
//! - With `--data DIR`: the dataset's pairs (or `--pairs N` random ones),
//!   `60 × 60` maps and 40 columns.
//!
//! Direction: for a pair `(source, target)` the recovered map goes
//! `source → target`; in `pointwise`'s grammar `X = target`, `Y = source`
//! (the paper's M and N), and `C_{X,Y} = Φ_Yᵀ A_Y Π Φ_X` is built from the
//! ground truth.

use crate::protocol::dataset;
use crate::protocol::geodesic_cache::CachedGeodesic;
use crate::protocol::pairs::select_pairs;
use crate::protocol::report::{aggregate, peak_memory_bytes, write_report, PairResult, Report};
use crate::protocol::{ground_truth, load_shape, CommonArgs};
use anyhow::{Context, Result};
use clap::Parser;
use faer::Par;
use fmap_core::convert::{pointwise_to_fmap, pointwise_to_fmap_lstsq};
use fmap_core::eval::{evaluate_with, EvalInput, EvalParams, GroundTruth};
use fmap_core::geodesic::ExactGeodesic;
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;
use pointwise::{
    nn_recovery, recover_from_fmap, rmc15, ChangeOfBasisParams, Embedding, Rmc15Params,
};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rayon::prelude::*;
use serde_json::json;
use spectral_basis::{BasisOptions, LbBasis};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(about = "Pointwise recovery: NN vs RMC15 vs change of basis (Figures 5, 8, 9)")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Functional map size.
    #[arg(long, default_value_t = 60)]
    k: usize,
    /// Number of random deformed-sphere pairs.
    #[arg(long, default_value_t = 25)]
    sphere_pairs: usize,
    /// Search columns on the spheres (paper: 20).
    #[arg(long, default_value_t = 20)]
    sphere_columns: usize,
    /// Search columns on real pairs (paper: 40).
    #[arg(long, default_value_t = 40)]
    columns: usize,
    /// RMC15 EM iterations (paper: 10).
    #[arg(long, default_value_t = 10)]
    rmc15_iterations: usize,
    /// Skip RMC15 (the slowest method).
    #[arg(long)]
    no_rmc15: bool,
    /// Ground-truth vertices whose geodesic errors are evaluated per pair
    /// (farthest-point samples among the target images); 0 = all. A pair's
    /// "exact" count always checks every vertex.
    #[arg(long, default_value_t = 0)]
    samples: usize,
}

struct Shape<'a> {
    name: String,
    mesh: &'a TriMesh,
    basis: &'a LbBasis,
}

/// One pair: `C_{X,Y}` from the ground truth, then the three recoveries, each
/// evaluated. Returns `(name, result, exact)` per method.
#[allow(clippy::too_many_arguments)]
fn recover_pair(
    args: &Args,
    src: &Shape,
    tgt: &Shape,
    gt_pairs: &[(u32, u32)],
    dense_gt: Option<&PointMap>,
    columns: usize,
    solver: &CachedGeodesic,
) -> Result<Vec<(String, PairResult, bool)>> {
    let k = args.k;
    // C_{X,Y} with X = target, Y = source: k × k.
    let c: FunctionalMap = match dense_gt {
        Some(t) => pointwise_to_fmap(t, tgt.basis, k, src.basis, k, Par::Seq)?,
        None => {
            let (ys, xs): (Vec<u32>, Vec<u32>) = gt_pairs.iter().copied().unzip();
            pointwise_to_fmap_lstsq(&ys, &xs, tgt.basis, k, src.basis, k)?
        }
    };
    let gt = GroundTruth::Pairs(crate::bench_match::sample_pairs(
        tgt.mesh,
        gt_pairs,
        args.samples,
    ));
    let mut out = Vec::new();
    let mut run = |name: &str, f: &mut dyn FnMut() -> Result<PointMap>| -> Result<()> {
        let t = Instant::now();
        let map = f()?;
        let secs = t.elapsed().as_secs_f64();
        let exact = gt_pairs.iter().all(|&(y, x)| map.target[y as usize] == x);
        let input = EvalInput {
            mesh_x: tgt.mesh,
            mesh_y: src.mesh,
            map: &map,
            gt: &gt,
            sym_gt: None,
            back_map: None,
        };
        let r = evaluate_with(&input, solver, &EvalParams::default())?;
        out.push((
            name.to_string(),
            PairResult {
                source: src.name.clone(),
                target: tgt.name.clone(),
                mean_geodesic_error: r.mean_geodesic_error,
                auc: r.auc,
                coverage: r.coverage,
                seconds: secs,
                curve: r.curve,
                symmetric_error: None,
                flipped: None,
                solver: None,
            },
            exact,
        ));
        Ok(())
    };
    run("nn", &mut || {
        Ok(nn_recovery(
            &c,
            tgt.basis,
            src.basis,
            Embedding::Spectral,
            Par::Seq,
        )?)
    })?;
    if !args.no_rmc15 {
        let p = Rmc15Params {
            iterations: args.rmc15_iterations,
            ..Default::default()
        };
        run(
            "rmc15",
            &mut || Ok(rmc15(&c, tgt.basis, src.basis, &p)?.map),
        )?;
    }
    let cp = ChangeOfBasisParams {
        search_columns: Some(columns.min(k)),
        ..Default::default()
    };
    run("basis-change", &mut || {
        Ok(recover_from_fmap(&c, tgt.basis, src.basis, &cp)?.map)
    })?;
    Ok(out)
}

fn basis_of(mesh: &TriMesh, k: usize, cache: &spectral_basis::BasisCache) -> Result<LbBasis> {
    // The solver accepts the attainable residual level itself (with a
    // warning in the report): no fallback tolerance here.
    Ok(cache
        .get_or_compute(mesh, k, &BasisOptions::default())
        .context("eigenbasis")?
        .0)
}

/// Per method: name, per-pair results, number of exactly recovered pairs.
type PerMethod = Vec<(String, Vec<PairResult>, usize)>;

fn push(per_method: &mut PerMethod, rows: Vec<Vec<(String, PairResult, bool)>>) {
    for row in rows {
        for (name, r, exact) in row {
            match per_method.iter_mut().find(|(n, _, _)| *n == name) {
                Some(e) => {
                    e.1.push(r);
                    e.2 += usize::from(exact);
                }
                None => per_method.push((name, vec![r], usize::from(exact))),
            }
        }
    }
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let raw_args = args.clone();
    let args = Args::parse_from(args);
    // Files and pairs read from --data (none for the generated spheres).
    let mut read_files: Vec<std::path::PathBuf> = Vec::new();
    let mut read_pairs: Vec<[String; 2]> = Vec::new();
    args.common.init_threads();
    let cache = args.common.basis_cache();
    let t_all = Instant::now();
    let mut per_method: PerMethod = Vec::new();

    // Deformed spheres.
    args.common.progress(format!(
        "deformed spheres: {} random pairs, k = {}",
        args.sphere_pairs, args.k
    ));
    let spheres = mesh_gen::deformed_spheres::generate();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.common.seed);
    let mut all: Vec<(usize, usize)> = (0..spheres.len())
        .flat_map(|i| {
            (0..spheres.len())
                .filter(move |&j| j != i)
                .map(move |j| (i, j))
        })
        .collect();
    all.shuffle(&mut rng);
    all.truncate(args.sphere_pairs);
    let mut used: Vec<usize> = all.iter().flat_map(|&(a, b)| [a, b]).collect();
    used.sort_unstable();
    used.dedup();
    let bases: Vec<(usize, LbBasis)> = used
        .par_iter()
        .map(|&i| basis_of(&spheres[i], args.k, &cache).map(|b| (i, b)))
        .collect::<Result<_>>()?;
    let basis = |i: usize| &bases.iter().find(|(j, _)| *j == i).expect("basis").1;
    let n = spheres[0].n_vertices();
    let identity = PointMap::identity(n);
    let id_pairs: Vec<(u32, u32)> = (0..n as u32).map(|v| (v, v)).collect();
    let solvers: Vec<(usize, CachedGeodesic)> = used
        .iter()
        .map(|&i| Ok((i, CachedGeodesic::new(ExactGeodesic::new(&spheres[i])?, n))))
        .collect::<Result<_>>()?;
    let solver = |i: usize| &solvers.iter().find(|(j, _)| *j == i).expect("solver").1;
    let rows: Vec<_> = all
        .par_iter()
        .map(|&(s, t)| {
            let src = Shape {
                name: format!("sphere_{s:02}"),
                mesh: &spheres[s],
                basis: basis(s),
            };
            let tgt = Shape {
                name: format!("sphere_{t:02}"),
                mesh: &spheres[t],
                basis: basis(t),
            };
            recover_pair(
                &args,
                &src,
                &tgt,
                &id_pairs,
                Some(&identity),
                args.sphere_columns,
                solver(t),
            )
        })
        .collect::<Result<_>>()?;
    push(&mut per_method, rows);
    let spheres_exact: Vec<(String, usize)> =
        per_method.iter().map(|(n, _, e)| (n.clone(), *e)).collect();
    let sphere_methods: Vec<_> = per_method
        .drain(..)
        .map(|(n, p, _)| aggregate(&format!("{n}@spheres"), "none", p))
        .collect();

    // Real pairs.
    let mut methods = sphere_methods;
    let mut dataset_name = "deformed-spheres".to_string();
    let mut description = format!(
        "{} deformed spheres of {n} vertices, identity ground truth",
        spheres.len()
    );
    if let Some(root) = &args.common.data {
        let ds = dataset::detect(root)?;
        args.common
            .progress(format!("{}: {}", ds.name, ds.description));
        let pairs = select_pairs(&ds, args.common.pairs, args.common.seed, args.common.shard)?;
        let mut idx: Vec<usize> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
        idx.sort_unstable();
        idx.dedup();
        read_files = idx
            .iter()
            .flat_map(|&i| [Some(ds.shapes[i].mesh.clone()), ds.shapes[i].vts.clone()])
            .flatten()
            .collect();
        read_pairs = pairs
            .iter()
            .map(|&(a, b)| [ds.shapes[a].name.clone(), ds.shapes[b].name.clone()])
            .collect();
        let loaded: Vec<(usize, crate::protocol::LoadedShape)> = idx
            .par_iter()
            .map(|&i| load_shape(&ds, i, args.k, &cache).map(|s| (i, s)))
            .collect::<Result<_>>()?;
        let get = |i: usize| &loaded.iter().find(|(j, _)| *j == i).expect("loaded").1;
        let solvers: Vec<(usize, CachedGeodesic)> = idx
            .iter()
            .map(|&i| {
                Ok((
                    i,
                    CachedGeodesic::new(
                        ExactGeodesic::new(&get(i).mesh)?,
                        get(i).mesh.n_vertices(),
                    ),
                ))
            })
            .collect::<Result<_>>()?;
        let solver = |i: usize| &solvers.iter().find(|(j, _)| *j == i).expect("solver").1;
        let rows: Vec<_> = pairs
            .par_iter()
            .map(|&(s, t)| {
                let (a, b) = (get(s), get(t));
                let gt = ground_truth(ds.layout, a, b)?;
                let src = Shape {
                    name: a.name.clone(),
                    mesh: &a.mesh,
                    basis: &a.basis,
                };
                let tgt = Shape {
                    name: b.name.clone(),
                    mesh: &b.mesh,
                    basis: &b.basis,
                };
                recover_pair(&args, &src, &tgt, &gt, None, args.columns, solver(t))
            })
            .collect::<Result<_>>()?;
        push(&mut per_method, rows);
        methods.extend(
            per_method
                .drain(..)
                .map(|(n, p, _)| aggregate(&n, "none", p)),
        );
        dataset_name = format!("deformed-spheres + {}", ds.name);
        description = format!("{description}; {}", ds.description);
    }
    let n_pairs = methods.iter().map(|m| m.pairs.len()).max().unwrap_or(0);
    let mut extra = serde_json::Map::new();
    let bc = spheres_exact
        .iter()
        .find(|(n, _)| n == "basis-change")
        .map_or(0, |e| e.1);
    extra.insert("spheres_exact_pairs".into(), json!(bc));
    extra.insert("spheres_total_pairs".into(), json!(all.len()));
    extra.insert(
        "spheres_exact_pairs_by_method".into(),
        json!(spheres_exact
            .iter()
            .map(|(n, e)| (n.clone(), *e))
            .collect::<std::collections::BTreeMap<_, _>>()),
    );
    let mut stages = std::collections::BTreeMap::new();
    stages.insert("total".into(), t_all.elapsed().as_secs_f64());
    let report = Report {
        protocol: "bench-recovery".into(),
        dataset: dataset_name,
        dataset_description: description,
        n_pairs,
        settings: json!({"k": args.k, "sphere_pairs": args.sphere_pairs, "sphere_columns": args.sphere_columns, "samples": args.samples,
            "columns": args.columns, "rmc15_iterations": args.rmc15_iterations, "seed": args.common.seed,
            "maps": "ground-truth induced C_{M,N} (least squares for sparse ground truth)"}),
        methods,
        stage_seconds: stages,
        peak_memory_bytes: peak_memory_bytes(),
        provenance: Some(crate::protocol::provenance::Provenance::collect(
            "bench-recovery",
            &raw_args,
            args.common.data.as_deref(),
            &read_files,
            read_pairs,
            t_all,
        )),
        extra,
    };
    let out = args.common.out_dir("bench-recovery");
    write_report(&report, &out)?;
    if !args.common.quiet {
        eprint!("{}", crate::protocol::report::markdown(&report));
        eprintln!("report: {}", out.join("report.json").display());
    }
    Ok(ExitCode::SUCCESS)
}
