//! `cargo xtask bench-scale`: fmap-core's default pipeline (basis k = 100 →
//! WKS → fit → ZoomOut 20 → 100 → full-resolution pointwise map) on one pair
//! refined to a given size, printing one JSON object on stdout.
//!
//! ```text
//! cargo xtask bench-scale [--data DIR] [--src NAME --tgt NAME] [--subdivide M]
//!     [--threads N] [--eval-samples S] [--save DIR]
//! ```
//! The pair (default `tr_reg_000 → tr_reg_001` of `--data`, or the built-in
//! `fixtures/full/faust` pair 003 → 017) shares its connectivity, and both
//! meshes are split into `M²` triangles per face ([`mesh_gen::subdivide()`]),
//! which keeps the connectivity shared: the ground truth is the identity at
//! every size. Map direction: `T : source → target` (the pipeline's
//! `X = target`, `Y = source`). Reported per stage: the two bases, the
//! pipeline stages (`fmap_core::pipeline::PipelineTimings`), the total, the
//! peak resident memory of the process (`VmHWM`; run one size per process to
//! read the memory curve), and the exact mean geodesic error at
//! `--eval-samples` Euclidean farthest-point samples of the source (cheap for a
//! good map: each row stops at its farthest target).

use crate::protocol::report::peak_memory_bytes;
use anyhow::{Context, Result};
use clap::Parser;
use faer::Par;
use fmap_core::eval::{evaluate, EvalInput, EvalParams, EvalSampling, GroundTruth};
use fmap_core::geodesic::Metric;
use fmap_core::pipeline::{match_shapes, PipelineOptions};
use serde_json::json;
use spectral_basis::{compute_basis, BasisOptions};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(about = "default pipeline on a subdivided pair, print JSON")]
struct Args {
    /// Folder holding the two meshes (default: fixtures/full/faust).
    #[arg(long)]
    data: Option<PathBuf>,
    /// Source shape file stem (default tr_reg_000, or tr_reg_003 on fixtures).
    #[arg(long)]
    src: Option<String>,
    /// Target shape file stem (default tr_reg_001, or tr_reg_017 on fixtures).
    #[arg(long)]
    tgt: Option<String>,
    /// Split every triangle into M² (FAUST: M = 5 gives 172 202 vertices).
    #[arg(long, default_value_t = 1)]
    subdivide: usize,
    /// Basis size and ZoomOut target.
    #[arg(long, default_value_t = 100)]
    k: usize,
    /// Threads (faer and rayon).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Exact-geodesic evaluation samples (0 = skip the evaluation).
    #[arg(long, default_value_t = 200)]
    eval_samples: usize,
    /// Write the subdivided pair to DIR (`SRC.ply`, `TGT.ply`, binary PLY,
    /// shared connectivity, so the identity is their ground truth) and stop
    /// before the pipeline: inputs for `adjmap match` at scale.
    #[arg(long, value_name = "DIR")]
    save: Option<PathBuf>,
}

/// Largest subdivided mesh accepted (faces per mesh): ~2.4M vertices, ~17 GB.
const MAX_FACES: u128 = 5_000_000;

fn find_mesh(dir: &std::path::Path, stem: &str) -> Result<PathBuf> {
    for ext in ["off", "ply", "obj"] {
        let p = dir.join(format!("{stem}.{ext}"));
        if p.is_file() {
            return Ok(p);
        }
    }
    anyhow::bail!("{}: no {stem}.off/.ply/.obj", dir.display())
}

/// Runs `cargo xtask bench-scale`.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let args = Args::parse_from(args);
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.max(1))
        .build_global();
    let par = if args.threads > 1 {
        Par::rayon(args.threads)
    } else {
        Par::Seq
    };
    let fixtures = args.data.is_none();
    let dir = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from("fixtures/full/faust"));
    let (ds, dt) = if fixtures {
        ("tr_reg_003", "tr_reg_017")
    } else {
        ("tr_reg_000", "tr_reg_001")
    };
    let src_name = args.src.clone().unwrap_or_else(|| ds.into());
    let tgt_name = args.tgt.clone().unwrap_or_else(|| dt.into());
    let t = Instant::now();
    let src0 = mesh_io::read_mesh(find_mesh(&dir, &src_name)?)?;
    let tgt0 = mesh_io::read_mesh(find_mesh(&dir, &tgt_name)?)?;
    anyhow::ensure!(
        src0.faces == tgt0.faces,
        "{src_name} and {tgt_name} must share their connectivity (identity ground truth)"
    );
    let load = t.elapsed().as_secs_f64();
    // m² faces per face: refuse sizes that cannot fit (bases and the
    // full-resolution search need ~7 KB per vertex, about 3.5 KB per face).
    let faces = (args.subdivide.max(1) as u128).pow(2) * src0.n_faces() as u128;
    anyhow::ensure!(
        faces <= MAX_FACES,
        "--subdivide {} would give {faces} faces per mesh (limit {MAX_FACES})",
        args.subdivide
    );
    let t = Instant::now();
    let src = mesh_gen::subdivide(&src0, args.subdivide);
    let tgt = mesh_gen::subdivide(&tgt0, args.subdivide);
    let subdivide = t.elapsed().as_secs_f64();
    let n = src.n_vertices();
    if let Some(dir) = &args.save {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        for (mesh, name) in [(&src, &src_name), (&tgt, &tgt_name)] {
            let path = dir.join(format!("{name}.ply"));
            mesh_io::write_ply(&path, mesh, mesh_io::PlyEncoding::BinaryLittleEndian)
                .with_context(|| format!("writing {}", path.display()))?;
            println!("{}", path.display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    eprintln!(
        "bench-scale: {src_name} → {tgt_name}, M = {}, {n} vertices",
        args.subdivide
    );
    let mut bopts = BasisOptions::default();
    bopts.par = par;
    let t = Instant::now();
    let (basis_x, _) = compute_basis(&tgt, args.k, &bopts).context("target basis")?;
    let basis_x_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (basis_y, _) = compute_basis(&src, args.k, &bopts).context("source basis")?;
    let basis_y_s = t.elapsed().as_secs_f64();
    let mut opts = PipelineOptions::default();
    opts.k_final = args.k;
    opts.par = par;
    let t = Instant::now();
    let res = match_shapes(&tgt, &basis_x, &src, &basis_y, &opts)?;
    let match_s = t.elapsed().as_secs_f64();
    let peak_after_match = peak_memory_bytes();
    let (err, eval_s) = if args.eval_samples > 0 {
        let gt = GroundTruth::Pairs((0..n as u32).map(|v| (v, v)).collect());
        let input = EvalInput {
            mesh_x: &tgt,
            mesh_y: &src,
            map: &res.point_map,
            gt: &gt,
            sym_gt: None,
            back_map: None,
        };
        let p = EvalParams::default()
            .with_sampling(EvalSampling::Fps {
                n_samples: args.eval_samples,
                metric: Metric::Euclidean,
            })
            .with_par(par);
        let t = Instant::now();
        let r = evaluate(&input, &p)?;
        (Some(r.mean_geodesic_error), t.elapsed().as_secs_f64())
    } else {
        (None, 0.0)
    };
    let exact = res
        .point_map
        .target
        .iter()
        .enumerate()
        .filter(|&(y, &x)| y as u32 == x)
        .count() as f64
        / n as f64;
    let tm = &res.timings;
    let out = json!({
        "source": src_name, "target": tgt_name, "subdivide": args.subdivide,
        "n_vertices": n, "n_faces": src.n_faces(), "k": args.k, "threads": args.threads,
        "seconds": {
            "load": load, "subdivide": subdivide, "basis_target": basis_x_s, "basis_source": basis_y_s,
            "descriptors": tm.descriptors, "sampling": tm.sampling, "fit": tm.fit, "check": tm.check,
            "zoomout": tm.zoomout, "match_total": match_s,
            "end_to_end": basis_x_s + basis_y_s + match_s,
            "eval": eval_s,
        },
        "peak_memory_bytes_after_match": peak_after_match,
        "mean_geodesic_error": err,
        "eval_samples": args.eval_samples,
        "fraction_exact_vertices": exact,
        "zoomout_residual": res.zoomout_residual,
    });
    crate::print_stdout_line(&serde_json::to_string_pretty(&out)?)?;
    Ok(ExitCode::SUCCESS)
}
