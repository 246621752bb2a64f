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
    /// Leading block held by the orientation twins (0 = no twins).
    #[arg(long, default_value_t = PipelineOptions::default().twin_block)]
    twin_block: usize,
    /// Instead of running: read the JSON lines of an earlier run from this
    /// file and print, per selection rule, the mean error of the candidate
    /// it picks, the pairs above 0.1 and the worst pair (JSON on stdout).
    #[arg(long)]
    summarize: Option<PathBuf>,
}

/// Rules compared by `--summarize` (the error of the candidate each picks).
const RULES: &[&str] = &[
    "conformality",
    "orientation_score",
    "distortion",
    "check_distortion",
    "oracle",
];

/// The candidate of one pair that `rule` picks (an index into `c`), or
/// `None` if the rule has nothing to pick from. Mirrors the pipeline:
/// `conformality` is the default [`fmap_core::pipeline::Selection`]
/// (highest mean signed conformality of the refined map),
/// `orientation_score` is `Selection::OrientationScore`,
/// `distortion` is `Selection::Distortion`; `check_distortion` the same
/// on the check-size maps among candidates with orientation score below ½;
/// `oracle` the least true error.
fn pick(rule: &str, c: &[serde_json::Value]) -> Option<usize> {
    let f = |r: &serde_json::Value, k: &str| r.get(k).and_then(|v| v.as_f64());
    let refined: Vec<usize> = (0..c.len())
        .filter(|&i| f(&c[i], "error").is_some())
        .collect();
    let argmin = |ids: &[usize], key: &dyn Fn(usize) -> f64| {
        ids.iter()
            .copied()
            .min_by(|&a, &b| key(a).total_cmp(&key(b)))
    };
    let all: Vec<usize> = (0..c.len()).collect();
    let os = |i: usize| f(&c[i], "orientation_score").unwrap_or(f64::INFINITY);
    match rule {
        "orientation_score" => argmin(&all, &os),
        "conformality" => argmin(&refined, &|i| {
            -f(&c[i], "mean_conformality").unwrap_or(f64::NEG_INFINITY)
        }),
        "oracle" => argmin(&refined, &|i| f(&c[i], "error").unwrap_or(f64::INFINITY)),
        "distortion" => {
            let ok: Vec<usize> = refined
                .iter()
                .copied()
                .filter(|&i| {
                    f(&c[i], "distortion").is_some() && f(&c[i], "reversed") < f(&c[i], "preserved")
                })
                .collect();
            if ok.is_empty() {
                argmin(&refined, &|i| f(&c[i], "reversed").unwrap_or(f64::INFINITY))
            } else {
                argmin(&ok, &|i| f(&c[i], "distortion").unwrap_or(f64::INFINITY))
            }
        }
        "check_distortion" => {
            let ok: Vec<usize> = refined
                .iter()
                .copied()
                .filter(|&i| f(&c[i], "check_distortion").is_some() && os(i) < 0.5)
                .collect();
            if ok.is_empty() {
                argmin(&all, &os)
            } else {
                argmin(&ok, &|i| {
                    f(&c[i], "check_distortion").unwrap_or(f64::INFINITY)
                })
            }
        }
        _ => None,
    }
}

/// `--summarize`: per rule, mean / pairs above 0.1 / worst over the pairs.
fn summarize(path: &std::path::Path) -> Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut by_pair: std::collections::BTreeMap<(String, String), Vec<serde_json::Value>> =
        Default::default();
    for (n, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let v: serde_json::Value = serde_json::from_str(line)
            .with_context(|| format!("{}: line {}: not JSON", path.display(), n + 1))?;
        let key = |k: &str| {
            v.get(k)
                .and_then(|s| s.as_str())
                .unwrap_or_default()
                .to_string()
        };
        by_pair
            .entry((key("source"), key("target")))
            .or_default()
            .push(v);
    }
    let mut rules = serde_json::Map::new();
    for &rule in RULES {
        let errors: Vec<f64> = by_pair
            .values()
            .filter_map(|c| pick(rule, c).and_then(|i| c[i].get("error")?.as_f64()))
            .collect();
        let n = errors.len().max(1) as f64;
        rules.insert(
            rule.into(),
            json!({
                "pairs": errors.len(),
                "mean_error": errors.iter().sum::<f64>() / n,
                "pairs_above_0.1": errors.iter().filter(|&&e| e > 0.1).count(),
                "max_error": errors.iter().copied().fold(0.0, f64::max),
            }),
        );
    }
    Ok(json!({ "file": path.display().to_string(), "pairs": by_pair.len(), "rules": rules }))
}

/// Runs the command.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let args = Args::parse_from(args);
    if let Some(p) = &args.summarize {
        println!("{}", serde_json::to_string_pretty(&summarize(p)?)?);
        return Ok(ExitCode::SUCCESS);
    }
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
            o.twin_block = args.twin_block;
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
                    "chosen": i == 0, "reversing": c.reversing, "fit_index": c.fit_index, "twin": c.twin,
                    "orientation_score": c.orientation_score,
                    "check_distortion": c.check_distortion,
                });
                if let Some(f) = &c.refined {
                    let e = evaluate_map(
                        &src,
                        &tgt,
                        &table,
                        &f.point_map,
                        &gtp,
                        symp.as_ref(),
                        0.0,
                        None,
                    )?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_pick_the_candidates_they_describe() {
        // Candidate 0: best orientation score but wrong; 1: least distortion
        // among the orientation-preserving ones (and the truth); 2: a mirror
        // with the least distortion overall; 3: a near-duplicate, not
        // refined (no error).
        let c: Vec<serde_json::Value> = vec![
            json!({"orientation_score": 0.1, "check_distortion": 0.05, "error": 0.4, "distortion": 0.05, "reversed": 0.1, "preserved": 0.9, "mean_conformality": 0.5}),
            json!({"orientation_score": 0.2, "check_distortion": 0.02, "error": 0.03, "distortion": 0.02, "reversed": 0.2, "preserved": 0.8, "mean_conformality": 0.6}),
            json!({"orientation_score": 0.9, "check_distortion": 0.01, "error": 0.45, "distortion": 0.01, "reversed": 0.9, "preserved": 0.1, "mean_conformality": -0.7}),
            json!({"orientation_score": 0.3, "check_distortion": 0.04}),
        ];
        assert_eq!(pick("orientation_score", &c), Some(0));
        assert_eq!(pick("conformality", &c), Some(1));
        assert_eq!(pick("distortion", &c), Some(1));
        assert_eq!(pick("check_distortion", &c), Some(1));
        assert_eq!(pick("oracle", &c), Some(1));
        assert_eq!(pick("nonsense", &c), None);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.jsonl");
        let lines: Vec<String> = c
            .iter()
            .map(|v| {
                let mut v = v.clone();
                v["source"] = json!("a");
                v["target"] = json!("b");
                v.to_string()
            })
            .collect();
        std::fs::write(&p, lines.join("\n")).unwrap();
        let s = summarize(&p).unwrap();
        assert_eq!(s["pairs"], 1);
        assert_eq!(s["rules"]["orientation_score"]["mean_error"], 0.4);
        assert_eq!(s["rules"]["orientation_score"]["pairs_above_0.1"], 1);
        assert_eq!(s["rules"]["distortion"]["mean_error"], 0.03);
    }
}
