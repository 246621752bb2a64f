//! `adjmap batch PAIRS -o DIR`: `adjmap match` on many pairs, sharded for
//! cluster job arrays, resumable, and `adjmap batch merge` of the shards.
//!
//! Layout of `DIR`: one folder per pair, `NNN-SRCSTEM-TGTSTEM/` (`NNN` the
//! 0-based pair index, zero-padded), holding that pair's `adjmap match`
//! outputs and `result.json`, its line of the results table; plus
//! `results.jsonl` (unsharded run) or `results.shard-I-of-N.jsonl` (one
//! shard), one JSON line per pair of the run in pair order. The lines hold
//! no times and no absolute paths, so a sharded run merged with `adjmap
//! batch merge` has the same bytes as one unsharded run. A pair is done
//! when its `result.json` exists (written atomically after its outputs):
//! a killed run started again skips the finished pairs and redoes the rest;
//! failed pairs are reported (`"status": "error"`) and retried next time.
//!
//! Shards: `--shard I/N` (0-based), else `SLURM_ARRAY_TASK_ID` −
//! `SLURM_ARRAY_TASK_MIN` of `SLURM_ARRAY_TASK_COUNT` (Slurm job arrays),
//! else `JOB_COMPLETION_INDEX` of `JOB_COMPLETIONS` (a Kubernetes Indexed
//! Job; set `JOB_COMPLETIONS` in the manifest). Shard `I` takes the pairs
//! `⌊I·P/N⌋ … ⌊(I+1)·P/N⌋ − 1` of `P`. docs/CLUSTER.md has job scripts.

use anyhow::{bail, Context, Result};
use serde_json::json;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::args::{BatchArgs, BatchCommand, Cli, MatchArgs, MergeArgs};
use crate::cmd::matching;
use crate::limits::usage;

/// One pair of the pairs file, paths resolved.
#[derive(Debug, Clone)]
struct Pair {
    src: PathBuf,
    tgt: PathBuf,
    /// `(SRC.vts, TGT.vts)` ground truth, when the line has them.
    vts: Option<(PathBuf, PathBuf)>,
    /// The paths as written in the pairs file (for the results lines).
    written: (String, String),
}

/// Runs `adjmap batch` (or `adjmap batch merge`).
pub fn run(cli: &Cli, a: &BatchArgs) -> Result<ExitCode> {
    if let Some(BatchCommand::Merge(m)) = &a.merge {
        return merge(cli, m);
    }
    let (Some(pairs_file), Some(out)) = (&a.pairs, &a.out) else {
        usage!("adjmap batch PAIRS -o DIR (or adjmap batch merge DIR… -o OUT)");
    };
    if a.opts.gt.gt.is_some() || a.opts.gt.gt_vts.is_some() {
        usage!(
            "--gt / --gt-vts: give the ground truth per pair in the pairs file \
             (`SRC TGT SRC_VTS TGT_VTS`), or --gt-identity for all pairs"
        );
    }
    let pairs = read_pairs(
        pairs_file,
        a.to_template.as_deref(),
        a.template_vts.as_deref(),
    )?;
    let (shard, n_shards) = shard(a.shard.as_deref())?;
    let (lo, hi) = (
        shard * pairs.len() / n_shards,
        (shard + 1) * pairs.len() / n_shards,
    );
    // usage errors of the match options: before any work, not once per pair
    matching::check_k_options(&a.opts)?;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let width = pairs.len().max(1).to_string().len().max(3);
    let clock = Instant::now();
    let (mut lines, mut failed, mut skipped) = (String::new(), 0usize, 0usize);
    for (i, p) in pairs.iter().enumerate().take(hi).skip(lo) {
        let t = Instant::now();
        let (line, state) = one_pair(cli, a, out, (i, pairs.len(), width), p)?;
        skipped += usize::from(state == PairState::AlreadyDone);
        failed += usize::from(state == PairState::Failed);
        if !cli.quiet {
            eprintln!(
                "[{}/{}] {} → {}: {} ({:.1} s)",
                i + 1,
                pairs.len(),
                p.written.0,
                p.written.1,
                if state == PairState::Failed {
                    "FAILED"
                } else {
                    "ok"
                },
                t.elapsed().as_secs_f64()
            );
        }
        lines.push_str(&line);
        lines.push('\n');
    }
    let results = out.join(if n_shards == 1 {
        "results.jsonl".to_string()
    } else {
        format!("results.shard-{shard}-of-{n_shards}.jsonl")
    });
    mesh_io::write_bytes_atomic(&results, lines.as_bytes())
        .with_context(|| format!("{}: cannot write", results.display()))?;
    let summary = json!({
        "results": results.display().to_string(), "shard": shard, "shards": n_shards,
        "pairs": hi - lo, "of": pairs.len(), "skipped_done": skipped, "failed": failed,
        "seconds": clock.elapsed().as_secs_f64(),
    });
    if cli.json {
        outln!("{summary}");
    } else {
        outln!(
            "wrote {} ({} pairs of {}, shard {shard}/{n_shards}; {skipped} already done, {failed} failed) in {:.1} s",
            results.display(),
            hi - lo,
            pairs.len(),
            clock.elapsed().as_secs_f64()
        );
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// How a pair of the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PairState {
    /// Matched now.
    Done,
    /// Its `result.json` was there: skipped (resumed run).
    AlreadyDone,
    /// `adjmap match` failed on it (retried by the next run).
    Failed,
}

/// Pair `i` of `n` (folder-name `width`): its results line, from its
/// `result.json` when a previous run finished it, else by `adjmap match`
/// into its folder (then `result.json` is written, atomically, only on
/// success).
fn one_pair(
    cli: &Cli,
    a: &BatchArgs,
    out: &Path,
    (i, n, width): (usize, usize, usize),
    p: &Pair,
) -> Result<(String, PairState)> {
    let name = pair_folder(i, width, p);
    let dir = out.join(&name);
    let result_path = dir.join("result.json");
    if result_path.is_file() {
        let text = mesh_io::read_input_to_string(&result_path)
            .context("cannot read a finished pair's result")?;
        return Ok((text.trim_end().to_string(), PairState::AlreadyDone));
    }
    let mut opts = a.opts.clone();
    if let Some((s, t)) = &p.vts {
        opts.gt.gt_vts = Some(vec![s.clone(), t.clone()]);
    }
    let m = MatchArgs {
        src: p.src.clone(),
        tgt: p.tgt.clone(),
        out: dir.clone(),
        opts,
    };
    match matching::match_pair(cli, &m) {
        Ok(r) => {
            let line = result_line(i, n, p, &name, Ok((&dir, &r)))?;
            mesh_io::write_bytes_atomic(&result_path, format!("{line}\n").as_bytes())
                .with_context(|| format!("{}: cannot write", result_path.display()))?;
            Ok((line, PairState::Done))
        }
        Err(e) => {
            let msg = mesh_io::error_report(e.as_ref());
            Ok((result_line(i, n, p, &name, Err(&msg))?, PairState::Failed))
        }
    }
}

/// The pairs of `file` (`SRC TGT [SRC_VTS TGT_VTS]`, or with a template
/// `SRC [SRC_VTS]`), paths relative to the file's folder.
fn read_pairs(
    file: &Path,
    template: Option<&Path>,
    template_vts: Option<&Path>,
) -> Result<Vec<Pair>> {
    let data = mesh_io::read_input(file).context("cannot read the pairs file")?;
    let base = file.parent().unwrap_or(Path::new(""));
    let resolve = |s: &str| {
        let p = Path::new(s);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        }
    };
    let rows = match template {
        None => mesh_io::parse_columns(
            &data,
            file,
            &[2, 4],
            "`SRC TGT` or `SRC TGT SRC_VTS TGT_VTS`",
        )?,
        Some(_) => mesh_io::parse_columns(
            &data,
            file,
            &[1, 2],
            "`SRC` or `SRC SRC_VTS` (with --to-template)",
        )?,
    };
    if rows.is_empty() {
        bail!("{}: no pairs (one `SRC TGT` per line)", file.display());
    }
    rows.into_iter()
        .map(|r| {
            Ok(match template {
                None => Pair {
                    src: resolve(&r[0]),
                    tgt: resolve(&r[1]),
                    vts: (r.len() == 4).then(|| (resolve(&r[2]), resolve(&r[3]))),
                    written: (r[0].clone(), r[1].clone()),
                },
                Some(t) => {
                    let vts = match (r.get(1), template_vts) {
                        (Some(s), Some(tv)) => Some((resolve(s), tv.to_path_buf())),
                        (None, _) => None,
                        (Some(_), None) => usage!(
                            "{}: a line gives SRC_VTS but --template-vts is missing",
                            file.display()
                        ),
                    };
                    Pair {
                        src: resolve(&r[0]),
                        tgt: t.to_path_buf(),
                        vts,
                        written: (r[0].clone(), t.display().to_string()),
                    }
                }
            })
        })
        .collect()
}

/// `(shard, shards)` from `--shard I/N`, else the scheduler's variables.
fn shard(arg: Option<&str>) -> Result<(usize, usize)> {
    let env = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
    let parse = |what: &str, v: &str| -> Result<usize> {
        match v.trim().parse::<usize>() {
            Ok(n) => Ok(n),
            Err(_) => usage!("{what} = `{v}`: not a non-negative integer"),
        }
    };
    let (i, n) = if let Some(s) = arg {
        let Some((i, n)) = s.split_once('/') else {
            usage!("--shard {s}: expected I/N (0-based, e.g. 0/4)");
        };
        (parse("--shard I", i)?, parse("--shard N", n)?)
    } else if let Some(id) = env("SLURM_ARRAY_TASK_ID") {
        let Some(count) = env("SLURM_ARRAY_TASK_COUNT") else {
            usage!("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
        };
        let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
        let (id, min) = (
            parse("SLURM_ARRAY_TASK_ID", &id)?,
            parse("SLURM_ARRAY_TASK_MIN", &min)?,
        );
        if id < min {
            usage!("SLURM_ARRAY_TASK_ID {id} < SLURM_ARRAY_TASK_MIN {min}");
        }
        (id - min, parse("SLURM_ARRAY_TASK_COUNT", &count)?)
    } else if let Some(idx) = env("JOB_COMPLETION_INDEX") {
        let Some(count) = env("JOB_COMPLETIONS") else {
            usage!(
                "JOB_COMPLETION_INDEX is set but JOB_COMPLETIONS is not \
                 (set it to the Job's spec.completions, docs/CLUSTER.md)"
            );
        };
        (
            parse("JOB_COMPLETION_INDEX", &idx)?,
            parse("JOB_COMPLETIONS", &count)?,
        )
    } else {
        (0, 1)
    };
    if n == 0 || i >= n {
        usage!("shard {i}/{n}: needs 0 ≤ I < N");
    }
    Ok((i, n))
}

/// `NNN-SRCSTEM-TGTSTEM`, with characters outside `[A-Za-z0-9._-]` as `_`.
fn pair_folder(i: usize, width: usize, p: &Pair) -> String {
    let stem = |q: &Path| -> String {
        q.file_stem()
            .map(|s| s.to_string_lossy())
            .unwrap_or_default()
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._-".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    format!("{i:0width$}-{}-{}", stem(&p.src), stem(&p.tgt))
}

/// The results line of pair `i` of `n`: its paths as written, folder, status,
/// and for a finished pair (`Ok((its folder, the match result line))`) the
/// SHA-256 of `map.txt` and the deterministic quality numbers of `adjmap
/// match --json` (no times); for a failed one the error message.
fn result_line(
    i: usize,
    n: usize,
    p: &Pair,
    name: &str,
    outcome: std::result::Result<(&Path, &serde_json::Value), &str>,
) -> Result<String> {
    let mut v = json!({
        "index": i, "n_pairs": n, "src": p.written.0, "tgt": p.written.1, "out": name,
    });
    match outcome {
        Ok((dir, r)) => {
            let map = dir.join("map.txt");
            let bytes =
                std::fs::read(&map).with_context(|| format!("{}: cannot read", map.display()))?;
            v["status"] = "ok".into();
            v["map_sha256"] = format!("{:x}", Sha256::digest(&bytes)).into();
            for k in [
                "coverage",
                "bijectivity",
                "round_trip",
                "area_preservation_gap",
                "conformality_gap",
                "reversed_fraction",
                "mean_geodesic_error",
                "auc",
            ] {
                if let Some(x) = r.get(k) {
                    v[k] = x.clone();
                }
            }
        }
        Err(e) => {
            v["status"] = "error".into();
            v["error"] = e.into();
        }
    }
    Ok(v.to_string())
}

/// `adjmap batch merge DIR… -o OUT`: every `results*.jsonl` line of the
/// folders, one per pair index, into `OUT/results.jsonl`.
fn merge(cli: &Cli, m: &MergeArgs) -> Result<ExitCode> {
    // per pair index: (line, finished)
    let mut by_index: std::collections::BTreeMap<u64, (String, bool)> = Default::default();
    let mut n_pairs: Option<u64> = None;
    for d in &m.dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(d)
            .with_context(|| format!("{}: cannot list", d.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                    n == "results.jsonl"
                        || (n.starts_with("results.shard-") && n.ends_with(".jsonl"))
                })
            })
            .collect();
        files.sort();
        for f in files {
            let text = mesh_io::read_input_to_string(&f).context("cannot read a results file")?;
            for (k, line) in text
                .lines()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty())
            {
                let v: serde_json::Value = serde_json::from_str(line)
                    .with_context(|| format!("{}:{}: not a results line", f.display(), k + 1))?;
                let (Some(i), Some(n)) = (v["index"].as_u64(), v["n_pairs"].as_u64()) else {
                    bail!("{}:{}: no index / n_pairs", f.display(), k + 1);
                };
                if *n_pairs.get_or_insert(n) != n {
                    bail!(
                        "{}:{}: from a batch of {n} pairs, the others have {}",
                        f.display(),
                        k + 1,
                        n_pairs.unwrap_or(0)
                    );
                }
                // a finished pair wins over a failed attempt of it
                let ok = v["status"] == "ok";
                if !by_index.get(&i).is_some_and(|(_, done)| *done) {
                    by_index.insert(i, (line.to_string(), ok));
                }
            }
        }
    }
    let n = n_pairs.unwrap_or(0);
    let missing: Vec<u64> = (0..n).filter(|i| !by_index.contains_key(i)).collect();
    if n == 0 || !missing.is_empty() {
        bail!(
            "merge: {} of {n} pairs have no results line (first missing index {}); run the missing shards",
            missing.len(),
            missing.first().copied().unwrap_or(0)
        );
    }
    let failed = by_index.values().filter(|(_, ok)| !ok).count();
    let mut out = String::new();
    for (l, _) in by_index.values() {
        out.push_str(l);
        out.push('\n');
    }
    std::fs::create_dir_all(&m.out)
        .with_context(|| format!("{}: cannot create", m.out.display()))?;
    let path = m.out.join("results.jsonl");
    mesh_io::write_bytes_atomic(&path, out.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    if cli.json {
        outln!(
            "{}",
            json!({"results": path.display().to_string(), "pairs": n, "failed": failed})
        );
    } else {
        outln!("wrote {} ({n} pairs, {failed} failed)", path.display());
    }
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
