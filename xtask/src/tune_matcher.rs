//! `cargo xtask tune-matcher`: every candidate of the default matcher,
//! refined and scored, with its true error — the data for choosing the
//! candidate-selection rule on a training split (`--pair-list`).
//!
//! One JSON line per (pair, candidate) on stdout: the pair, the candidate's
//! orientation / fit index, its check-size orientation score, and — for the
//! candidates the pipeline refined — the selection features (descriptor
//! error, reversed / preserved / torn fractions, mean signed conformality,
//! ZoomOut residual, metric distortion of the refined and of the check-size
//! map) next to the mean geodesic error and the error against
//! the symmetric ground truth. `chosen` marks the pipeline's pick.

use crate::bench_match::{evaluate_map, sampled_ground_truth};
use crate::protocol::dataset;
use crate::protocol::geodesic_cache::{Geodesics, RowTable};
use crate::protocol::pairs::select_pairs;
use crate::protocol::{load_shape, CommonArgs};
use anyhow::{Context, Result};
use clap::Parser;
use fmap_core::pipeline::PipelineOptions;
use rayon::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(name = "xtask tune-matcher")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Ground-truth vertices evaluated per pair (farthest-point samples).
    #[arg(long, default_value_t = 500)]
    samples: usize,
    /// Initial fit size.
    #[arg(long, default_value_t = 20)]
    k_init: usize,
    /// Descriptor eigenpairs.
    #[arg(long, default_value_t = 50)]
    k_descr: usize,
}

/// Runs the command.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let args = Args::parse_from(args);
    args.common.init_threads();
    let root: PathBuf = args
        .common
        .data
        .clone()
        .context("tune-matcher needs --data DIR")?;
    let mut ds = dataset::detect(&root)?;
    args.common.apply_pair_list(&mut ds)?;
    let pairs = select_pairs(&ds, args.common.pairs, args.common.seed, args.common.shard)?;
    let cache = args.common.basis_cache();
    let geo_cache = args.common.cache.join("geodesic-rows");
    let lines: Vec<Vec<String>> = pairs
        .par_iter()
        .map(|&(s, t)| -> Result<Vec<String>> {
            let src = load_shape(&ds, s, 100, &cache)?;
            let tgt = load_shape(&ds, t, 100, &cache)?;
            let mut o = PipelineOptions::default();
            o.k_init = args.k_init;
            o.descriptors.k_descr = args.k_descr;
            // Refine and score every distinct candidate, whatever the
            // default selector: the point is to see the whole pool.
            o.selection = fmap_core::pipeline::Selection::Refined {
                reversed_weight: 0.1,
                orientation: Default::default(),
            };
            let r = coupled_solve::match_shapes_adjoint(
                &tgt.mesh,
                &tgt.basis,
                &src.mesh,
                &src.basis,
                &o,
                &coupled_solve::joint::default_fits(),
            )?;
            let (gt, sym) = sampled_ground_truth(&ds, &src, &tgt, args.samples)?;
            let sources: Vec<u32> = gt
                .iter()
                .chain(sym.iter().flatten())
                .map(|&(_, x)| x)
                .collect();
            let (table, _) =
                RowTable::build(&tgt.mesh, Geodesics::Exact, &sources, Some(&geo_cache))?;
            let gtp = fmap_core::eval::GroundTruth::Pairs(gt.clone());
            let symp = sym.clone().map(fmap_core::eval::GroundTruth::Pairs);
            let mut out = Vec::new();
            for (i, c) in r.candidates.iter().enumerate() {
                let mut line = json!({
                    "source": src.name, "target": tgt.name, "candidate": i,
                    "chosen": i == 0, "reversing": c.reversing, "fit_index": c.fit_index,
                    "orientation_score": c.orientation_score,
                    "check_distortion": c.check_distortion,
                });
                if let Some(f) = &c.refined {
                    let e =
                        evaluate_map(&src, &tgt, &table, &f.point_map, &gtp, symp.as_ref(), 0.0)?;
                    let m = line.as_object_mut().expect("object");
                    m.insert("error".into(), json!(e.mean_geodesic_error));
                    m.insert("sym_error".into(), json!(e.symmetric_error));
                    m.insert("descriptor_error".into(), json!(f.descriptor_error));
                    m.insert("reversed".into(), json!(f.orientation.reversed));
                    m.insert("preserved".into(), json!(f.orientation.preserved));
                    m.insert("torn".into(), json!(f.orientation.torn));
                    m.insert(
                        "mean_conformality".into(),
                        json!(f.orientation.mean_conformality),
                    );
                    m.insert("zoomout_residual".into(), json!(f.zoomout_residual));
                    m.insert(
                        "distortion".into(),
                        json!(f.distortion.as_ref().map(|d| d.mean)),
                    );
                    m.insert(
                        "distortion_max".into(),
                        json!(f.distortion.as_ref().map(|d| d.max)),
                    );
                }
                out.push(line.to_string());
            }
            args.common
                .progress(format!("{} → {} done", src.name, tgt.name));
            Ok(out)
        })
        .collect::<Result<_>>()?;
    for l in lines.into_iter().flatten() {
        println!("{l}");
    }
    Ok(ExitCode::SUCCESS)
}
