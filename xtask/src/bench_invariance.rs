//! `cargo xtask bench-invariance`: does the default matcher give the same
//! map on unseen variants of a pair? For `N` listed pairs of a dataset it
//! runs the `adjmap` release binary with its default settings on the
//! original pair and on every variant pair (the variant applied to the
//! source, to the target, and to both), each evaluated against its own
//! (transported) ground truth by `adjmap match --gt-vts` (exact geodesics
//! at `--samples` farthest-point samples of the source), and reports the
//! error change.
//!
//! ```text
//! cargo xtask bench-invariance --data DIR [--pairs N] [--variant SPEC]…
//!     [--sides src,tgt,both] [--threads T] [--samples S] [--seed S]
//!     [--out DIR] [--work DIR] [--adjmap PATH] [--cache DIR]
//! ```
//!
//! Variant specs (`+` joins items): `rot`, `permute`, `scale:S`,
//! `remesh:N`, `aniso:R[@N]`, `decimate:N`, `noise:F`, `nonmanifold:K`,
//! `cloud` (see [`VariantSpec::parse_short`]). A `cloud` variant is matched
//! as point clouds (`clouds/<name>.xyz`: `adjmap match` picks the
//! point-cloud Laplacian and evaluates on the k-NN graph, reported as
//! `variant_graph_error`), and its map is then evaluated exactly on the
//! variant's meshes by `adjmap eval` (`variant_error`). The variants are written by the same
//! code as `cargo xtask variants` into `WORK/<dataset>/<label>/`, in the
//! dataset's layout, and re-detected from there. The binary is
//! `target/release/adjmap` (built with cargo if missing; `--adjmap` to
//! choose another), so what is measured is exactly the CLI default.
//!
//! Output: a table on stderr and `OUT/report.json` (default
//! `target/reports/bench-invariance/`): per pair, variant and side the
//! original error, the variant error and the change, the command's
//! warnings and seconds; per variant and overall the largest |change|,
//! the number of changes above 0.002 and of failures (error above 0.1 or
//! the command failing), the mean original and variant errors and their
//! ratio, and the ground-truth transport distance (the error floor a
//! re-tessellation adds; docs/VARIANTS.md).

use crate::protocol::dataset::{detect, Dataset, Layout};
use crate::protocol::pairs::select_pairs;
use crate::variants::{write_variant_dataset, VariantSpec};
use anyhow::{bail, Context, Result};
use clap::Parser;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// The issue's invariance bound on the error change.
pub const CHANGE_BOUND: f64 = 0.002;
/// Errors above this count as failures.
pub const FAILURE_ERROR: f64 = 0.1;

#[derive(Parser, Debug)]
#[command(about = "default matcher on original vs unseen variant pairs, error changes as JSON")]
struct Args {
    /// Dataset folder in its public layout.
    #[arg(long)]
    data: PathBuf,
    /// Number of pairs: the first N listed test pairs (all pairs if none are listed).
    #[arg(long, default_value_t = 3)]
    pairs: usize,
    /// Variant specs (repeat the option); default: rot, scale:0.01, scale:100, permute.
    #[arg(long = "variant", value_name = "SPEC")]
    variants: Vec<String>,
    /// Which shapes of a pair get the variant.
    #[arg(long, value_delimiter = ',', default_value = "src,tgt,both")]
    sides: Vec<String>,
    /// Concurrent `adjmap` processes (each single-threaded).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Farthest-point samples of the source evaluated (`adjmap match --samples`).
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Seed of the variants.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Report folder.
    #[arg(long, default_value = "target/reports/bench-invariance")]
    out: PathBuf,
    /// Work folder for variant datasets and runs.
    #[arg(long, default_value = "target/bench-invariance")]
    work: PathBuf,
    /// The `adjmap` binary (default: target/release/adjmap, built if missing).
    #[arg(long)]
    adjmap: Option<PathBuf>,
    /// Basis cache passed to `adjmap --cache`.
    #[arg(long, default_value = "target/adjmap-cache")]
    cache: PathBuf,
}

/// Which shapes of a pair are replaced by their variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
enum Side {
    Src,
    Tgt,
    Both,
}

impl Side {
    fn parse(s: &str) -> Result<Self> {
        Ok(match s {
            "src" => Side::Src,
            "tgt" => Side::Tgt,
            "both" => Side::Both,
            _ => bail!("--sides: `{s}` (expected src, tgt or both)"),
        })
    }
}

/// A mesh, the file `adjmap match` reads for it (the mesh, or its point
/// cloud for a `cloud` variant) and its `.vts` ground-truth file.
#[derive(Clone, Debug)]
struct Shape {
    mesh: PathBuf,
    input: PathBuf,
    vts: PathBuf,
}

struct Job {
    pair: usize,
    variant: Option<usize>,
    side: Option<Side>,
    src: Shape,
    tgt: Shape,
    out: PathBuf,
    /// Variant source: its `transport/<name>.to_source.txt`.
    src_to_source: Option<PathBuf>,
    /// Variant target: its `transport/<name>.to_variant.txt`.
    tgt_to_variant: Option<PathBuf>,
}

/// Result of one `adjmap match` run.
#[derive(Clone, Debug, serde::Serialize)]
struct Run {
    /// Mean geodesic error, exact (for a map between point clouds: of the
    /// map evaluated on the clouds' meshes by `adjmap eval`).
    error: Option<f64>,
    /// For a map onto a point cloud: the error `adjmap match` reported
    /// itself, with k-NN graph geodesics on the target cloud (approximate).
    graph_error: Option<f64>,
    seconds: f64,
    failure: Option<String>,
    warnings: Vec<String>,
}

/// The `adjmap` release binary of this workspace, built if missing.
pub fn adjmap_binary() -> Result<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .context("workspace root")?
        .to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let bin = target.join("release").join("adjmap");
    if !bin.is_file() {
        eprintln!(
            "bench-invariance: {} missing, building it (cargo build --release -p adjmap-cli)",
            bin.display()
        );
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let st = Command::new(cargo)
            .args(["build", "--release", "-p", "adjmap-cli"])
            .current_dir(&root)
            .status()
            .context("running cargo build")?;
        if !st.success() || !bin.is_file() {
            bail!("could not build {}", bin.display());
        }
    }
    Ok(bin)
}

/// Runs `bin args…` (an `adjmap … --json` command) and reads
/// `mean_geodesic_error` from its JSON line.
fn run_json(bin: &Path, args: &[std::ffi::OsString]) -> Run {
    let t = Instant::now();
    let out = Command::new(bin).args(args).output();
    let seconds = t.elapsed().as_secs_f64();
    let out = match out {
        Ok(o) => o,
        Err(e) => {
            return Run {
                error: None,
                graph_error: None,
                seconds,
                failure: Some(format!("cannot run {}: {e}", bin.display())),
                warnings: Vec::new(),
            }
        }
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    let warnings: Vec<String> = stderr
        .lines()
        .filter(|l| l.starts_with("warning"))
        .map(str::to_string)
        .collect();
    if !out.status.success() {
        let last = stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("");
        return Run {
            error: None,
            graph_error: None,
            seconds,
            failure: Some(format!("exit {:?}: {last}", out.status.code())),
            warnings,
        };
    }
    let err = serde_json::from_slice::<Value>(&out.stdout)
        .ok()
        .and_then(|v| v["mean_geodesic_error"].as_f64());
    Run {
        error: err,
        graph_error: None,
        seconds,
        failure: err
            .is_none()
            .then(|| "no mean_geodesic_error in the JSON output".to_string()),
        warnings,
    }
}

/// `adjmap match` with default settings on a job.
fn match_args(cache: &Path, samples: usize, job: &Job) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> = vec!["--quiet".into(), "--json".into(), "--cache".into()];
    a.push(cache.into());
    a.push("match".into());
    a.push(job.src.input.clone().into());
    a.push(job.tgt.input.clone().into());
    a.push("-o".into());
    a.push(job.out.clone().into());
    a.push("--gt-vts".into());
    a.push(job.src.vts.clone().into());
    a.push(job.tgt.vts.clone().into());
    a.extend([
        "--samples".into(),
        samples.to_string().into(),
        "--no-pictures".into(),
    ]);
    a
}

/// `adjmap eval MAP` of a job's pair against its ground truth.
fn eval_args(samples: usize, job: &Job, map: &Path) -> Vec<std::ffi::OsString> {
    let mut a: Vec<std::ffi::OsString> = vec!["--quiet".into(), "--json".into(), "eval".into()];
    a.push(map.into());
    a.push("--src".into());
    a.push(job.src.mesh.clone().into());
    a.push("--tgt".into());
    a.push(job.tgt.mesh.clone().into());
    a.push("--gt-vts".into());
    a.push(job.src.vts.clone().into());
    a.push(job.tgt.vts.clone().into());
    a.extend(["--samples".into(), samples.to_string().into()]);
    a
}

/// Runs every command (`threads` at a time), results in input order.
fn run_all(
    bin: &Path,
    commands: &[(String, Vec<std::ffi::OsString>)],
    threads: usize,
) -> Result<Vec<Run>> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Run>>> = Mutex::new(vec![None; commands.len()]);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some((what, args)) = commands.get(k) else {
                    break;
                };
                let r = run_json(bin, args);
                eprintln!(
                    "  [{}/{}] {what}: {} ({:.1} s)",
                    k + 1,
                    commands.len(),
                    r.error.map_or_else(
                        || r.failure.clone().unwrap_or_default(),
                        |e| format!("{e:.4}")
                    ),
                    r.seconds
                );
                if let Ok(mut v) = results.lock() {
                    v[k] = Some(r);
                }
            });
        }
    });
    let results = results
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a worker panicked"))?;
    Ok(results
        .into_iter()
        .map(|r| {
            r.unwrap_or(Run {
                error: None,
                graph_error: None,
                seconds: 0.0,
                failure: Some("not run".into()),
                warnings: Vec::new(),
            })
        })
        .collect())
}

/// The original pair's map carried to a variant pair through the
/// transport maps (`T'(a') = to_variant_B[T(to_source_A[a'])]`, each
/// factor only on the varied side), written as a plain 0-based map.
fn transported_map(
    original_map: &Path,
    src_to_source: Option<&Path>,
    tgt_to_variant: Option<&Path>,
    out: &Path,
) -> Result<()> {
    let t = mesh_io::read_vertex_map(original_map, None)?;
    let t = match src_to_source {
        Some(p) => checked_compose(&mesh_io::read_vertex_map(p, Some(t.len()))?, &t)?,
        None => t,
    };
    let t = match tgt_to_variant {
        Some(p) => checked_compose(&t, &mesh_io::read_vertex_map(p, None)?)?,
        None => t,
    };
    mesh_io::write_vertex_map(out, &t)?;
    Ok(())
}

/// `second ∘ first`, checking the sizes.
fn checked_compose(first: &[u32], second: &[u32]) -> Result<Vec<u32>> {
    anyhow::ensure!(
        first.iter().all(|&v| (v as usize) < second.len()),
        "vertex map sizes do not match ({} entries into {})",
        first.len(),
        second.len()
    );
    Ok(mesh_gen::remesh::transport::compose(first, second))
}

/// The shapes `names` of `ds` with their ground-truth files (identity
/// ground truth: identity `.vts` written into `gt_dir`); with `clouds`,
/// `adjmap match` reads `clouds/<name>.xyz` instead of the mesh.
fn shapes_of(
    ds: &Dataset,
    names: &[String],
    gt_dir: &Path,
    clouds: Option<&Path>,
) -> Result<Vec<Shape>> {
    names
        .iter()
        .map(|n| {
            let i = ds
                .index_of(n)
                .with_context(|| format!("{}: shape {n} missing", ds.name))?;
            let s = &ds.shapes[i];
            let vts = match (ds.layout, &s.vts) {
                (Layout::Corres, Some(v)) => v.clone(),
                _ => {
                    let mesh = mesh_io::read_mesh(&s.mesh)
                        .with_context(|| format!("loading {}", s.mesh.display()))?;
                    std::fs::create_dir_all(gt_dir)?;
                    let p = gt_dir.join(format!("{n}.vts"));
                    let id: Vec<u32> = (0..mesh.n_vertices() as u32).collect();
                    mesh_io::write_vts(&p, &id)?;
                    p
                }
            };
            Ok(Shape {
                mesh: s.mesh.clone(),
                input: match clouds {
                    Some(c) => c.join(format!("{n}.xyz")),
                    None => s.mesh.clone(),
                },
                vts,
            })
        })
        .collect()
}

/// Runs `cargo xtask bench-invariance`.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let a = Args::parse_from(args);
    let ds = detect(&a.data)?;
    let mut pairs = select_pairs(&ds, None, 0, None)?;
    pairs.truncate(a.pairs);
    let sides: Vec<Side> = a
        .sides
        .iter()
        .map(|s| Side::parse(s))
        .collect::<Result<_>>()?;
    let specs_text: Vec<String> = if a.variants.is_empty() {
        ["rot", "scale:0.01", "scale:100", "permute"]
            .map(String::from)
            .to_vec()
    } else {
        a.variants.clone()
    };
    let specs: Vec<VariantSpec> = specs_text
        .iter()
        .map(|s| VariantSpec::parse_short(s, a.seed))
        .collect::<Result<_>>()?;
    let mut which: Vec<usize> = pairs.iter().flat_map(|&(i, j)| [i, j]).collect();
    which.sort_unstable();
    which.dedup();
    let names: Vec<String> = which.iter().map(|&i| ds.shapes[i].name.clone()).collect();
    let work = a.work.join(&ds.name);
    let originals = shapes_of(&ds, &names, &work.join("identity-gt"), None)?;
    let shape = |list: &[Shape], i: usize| -> Shape {
        let k = which.iter().position(|&w| w == i).unwrap_or(0);
        list[k].clone()
    };

    // variant datasets (same code as `cargo xtask variants`)
    let mut variant_shapes = Vec::new();
    let mut variant_info = Vec::new();
    for (spec, text) in specs.iter().zip(&specs_text) {
        let dir = work.join(spec.label());
        let t = Instant::now();
        eprintln!(
            "bench-invariance: writing variant `{text}` of {} shapes → {}",
            which.len(),
            dir.display()
        );
        let manifest = write_variant_dataset(&ds, &a.data, spec, &which, &dir)?;
        let vds = detect(&dir).with_context(|| format!("re-reading {}", dir.display()))?;
        let clouds = spec.cloud.then(|| dir.join(crate::variants::CLOUD_DIR));
        variant_shapes.push(shapes_of(
            &vds,
            &names,
            &dir.join("identity-gt"),
            clouds.as_deref(),
        )?);
        let transport: Vec<f64> = manifest["shapes"]
            .as_array()
            .map(|v| {
                v.iter()
                    .filter_map(|s| {
                        s["operations"].as_array()?.iter().find_map(|o| {
                            (o["op"] == "transport")
                                .then(|| o["source_to_variant_distance"]["mean"].as_f64())
                                .flatten()
                        })
                    })
                    .collect()
            })
            .unwrap_or_default();
        variant_info.push(json!({
            "spec": text, "label": spec.label(), "dir": dir.display().to_string(),
            "seconds_to_generate": t.elapsed().as_secs_f64(),
            "gt_transport_mean_distance_sqrt_area": if transport.is_empty() { Value::Null }
                else { json!(transport.iter().sum::<f64>() / transport.len() as f64) },
        }));
    }

    let bin = match &a.adjmap {
        Some(p) => p.clone(),
        None => adjmap_binary()?,
    };
    let runs_dir = work.join("runs");
    let mut jobs = Vec::new();
    for (pi, &(i, j)) in pairs.iter().enumerate() {
        let tag = format!("{}__{}", ds.shapes[i].name, ds.shapes[j].name);
        jobs.push(Job {
            pair: pi,
            variant: None,
            side: None,
            src: shape(&originals, i),
            tgt: shape(&originals, j),
            out: runs_dir.join(&tag).join("original"),
            src_to_source: None,
            tgt_to_variant: None,
        });
        for (vi, vs) in variant_shapes.iter().enumerate() {
            for &side in &sides {
                let (src, tgt) = match side {
                    Side::Src => (shape(vs, i), shape(&originals, j)),
                    Side::Tgt => (shape(&originals, i), shape(vs, j)),
                    Side::Both => (shape(vs, i), shape(vs, j)),
                };
                let tdir = work.join(specs[vi].label()).join("transport");
                let (ni, nj) = (&ds.shapes[i].name, &ds.shapes[j].name);
                jobs.push(Job {
                    pair: pi,
                    variant: Some(vi),
                    side: Some(side),
                    src,
                    tgt,
                    out: runs_dir
                        .join(&tag)
                        .join(format!("{}__{side:?}", specs[vi].label())),
                    src_to_source: (side != Side::Tgt)
                        .then(|| tdir.join(format!("{ni}.to_source.txt"))),
                    tgt_to_variant: (side != Side::Src)
                        .then(|| tdir.join(format!("{nj}.to_variant.txt"))),
                });
            }
        }
    }
    eprintln!(
        "bench-invariance: {} runs of {} ({} pairs × (1 + {} variants × {} sides)), {} at a time",
        jobs.len(),
        bin.display(),
        pairs.len(),
        specs.len(),
        sides.len(),
        a.threads.max(1)
    );
    let t0 = Instant::now();
    let matches: Vec<(String, Vec<std::ffi::OsString>)> = jobs
        .iter()
        .map(|j| {
            (
                format!(
                    "match {} → {}",
                    j.src.input.display(),
                    j.tgt.input.display()
                ),
                match_args(&a.cache, a.samples, j),
            )
        })
        .collect();
    let mut results = run_all(&bin, &matches, a.threads)?;
    // maps between point clouds: the exact error of the map on the
    // clouds' meshes (point i = vertex i); match's own is on the k-NN graph
    let clouds: Vec<usize> = (0..jobs.len())
        .filter(|&k| {
            let j = &jobs[k];
            (j.src.input != j.src.mesh || j.tgt.input != j.tgt.mesh) && results[k].error.is_some()
        })
        .collect();
    let exact_evals: Vec<(String, Vec<std::ffi::OsString>)> = clouds
        .iter()
        .map(|&k| {
            let j = &jobs[k];
            (
                format!("eval cloud map on the meshes, {}", j.out.display()),
                eval_args(a.samples, j, &j.out.join("map.txt")),
            )
        })
        .collect();
    for (&k, exact) in clouds.iter().zip(run_all(&bin, &exact_evals, a.threads)?) {
        let r = &mut results[k];
        r.graph_error = r.error;
        r.error = exact.error;
        if let Some(f) = exact.failure {
            r.failure = Some(format!("exact evaluation: {f}"));
        }
    }
    // the original map carried to each variant pair: the error floor of
    // the ground-truth transport (0 for rigid, scale and order variants)
    let mut evals = Vec::new();
    let mut eval_of = vec![None; jobs.len()];
    for (k, job) in jobs.iter().enumerate() {
        if job.variant.is_none() {
            continue;
        }
        let orig = jobs
            .iter()
            .position(|o| o.pair == job.pair && o.variant.is_none())
            .context("original job")?;
        if results[orig].error.is_none() {
            continue;
        }
        std::fs::create_dir_all(&job.out)?;
        let map = job.out.join("transported_original_map.txt");
        transported_map(
            &jobs[orig].out.join("map.txt"),
            job.src_to_source.as_deref(),
            job.tgt_to_variant.as_deref(),
            &map,
        )?;
        eval_of[k] = Some(evals.len());
        evals.push((
            format!("eval transported original map on {}", job.out.display()),
            eval_args(a.samples, job, &map),
        ));
    }
    let floors = run_all(&bin, &evals, a.threads)?;
    let floor_of: Vec<Option<f64>> = eval_of
        .iter()
        .map(|e| e.and_then(|i| floors[i].error))
        .collect();
    let report = build_report(
        &ds,
        &pairs,
        &specs_text,
        &variant_info,
        &sides,
        &jobs,
        &results,
        &floor_of,
        &a,
        &bin,
        t0,
    );
    std::fs::create_dir_all(&a.out)?;
    let path = a.out.join("report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report)?)?;
    print_table(&report);
    eprintln!("bench-invariance: wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}

#[allow(clippy::too_many_arguments)]
fn build_report(
    ds: &Dataset,
    pairs: &[(usize, usize)],
    specs: &[String],
    variant_info: &[Value],
    sides: &[Side],
    jobs: &[Job],
    results: &[Run],
    floors: &[Option<f64>],
    a: &Args,
    bin: &Path,
    t0: Instant,
) -> Value {
    let index_of = |pair: usize, variant: Option<usize>, side: Option<Side>| -> Option<usize> {
        jobs.iter()
            .position(|j| j.pair == pair && j.variant == variant && j.side == side)
    };
    let run_of = |pair: usize, variant: Option<usize>, side: Option<Side>| -> Option<&Run> {
        index_of(pair, variant, side).map(|k| &results[k])
    };
    let mut rows = Vec::new();
    // (max |change|, over bound, failures, runs, max |matcher change|, matcher over bound)
    let mut per_variant: Vec<(f64, usize, usize, usize, f64, usize)> =
        vec![(0.0, 0, 0, 0, 0.0, 0); specs.len()];
    for (pi, &(i, j)) in pairs.iter().enumerate() {
        let orig = run_of(pi, None, None);
        let e0 = orig.and_then(|r| r.error);
        for (vi, spec) in specs.iter().enumerate() {
            for &side in sides {
                let r = run_of(pi, Some(vi), Some(side));
                let e1 = r.and_then(|r| r.error);
                let change = e0.zip(e1).map(|(a, b)| b - a);
                let floor = index_of(pi, Some(vi), Some(side)).and_then(|k| floors[k]);
                let matcher_change = floor.zip(e1).map(|(f, e)| e - f);
                let failed = e1.is_none_or(|e| e > FAILURE_ERROR);
                let acc = &mut per_variant[vi];
                acc.3 += 1;
                if let Some(c) = change {
                    acc.0 = acc.0.max(c.abs());
                    if c.abs() > CHANGE_BOUND {
                        acc.1 += 1;
                    }
                }
                if failed {
                    acc.2 += 1;
                }
                if let Some(c) = matcher_change {
                    acc.4 = acc.4.max(c.abs());
                    if c.abs() > CHANGE_BOUND {
                        acc.5 += 1;
                    }
                }
                rows.push(json!({
                    "src": ds.shapes[i].name, "tgt": ds.shapes[j].name,
                    "variant": spec, "side": side,
                    "original_error": e0, "variant_error": e1, "change": change,
                    "variant_graph_error": r.and_then(|r| r.graph_error),
                    "transported_original_error": floor,
                    "matcher_change": matcher_change,
                    "failed": failed,
                    "failure": r.and_then(|r| r.failure.clone()),
                    "warnings": r.map(|r| r.warnings.clone()).unwrap_or_default(),
                    "seconds": r.map(|r| r.seconds),
                }));
            }
        }
    }
    let originals: Vec<Value> = pairs
        .iter()
        .enumerate()
        .map(|(pi, &(i, j))| {
            let r = run_of(pi, None, None);
            json!({"src": ds.shapes[i].name, "tgt": ds.shapes[j].name,
                "error": r.and_then(|r| r.error), "failure": r.and_then(|r| r.failure.clone()),
                "seconds": r.map(|r| r.seconds)})
        })
        .collect();
    let variants: Vec<Value> = specs
        .iter()
        .enumerate()
        .map(|(vi, spec)| {
            let (m, over, fail, n, mm, mover) = per_variant[vi];
            let mut v = variant_info[vi].clone();
            // mean errors over the runs where both the original and the
            // variant have one, and their ratio (the point-cloud criterion)
            let both: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r["variant"].as_str() == Some(spec.as_str()))
                .filter_map(|r| Some((r["original_error"].as_f64()?, r["variant_error"].as_f64()?)))
                .collect();
            let mean = |f: fn(&(f64, f64)) -> f64| {
                (!both.is_empty()).then(|| both.iter().map(f).sum::<f64>() / both.len() as f64)
            };
            let (mo, mv) = (mean(|p| p.0), mean(|p| p.1));
            v["mean_original_error"] = json!(mo);
            v["mean_variant_error"] = json!(mv);
            v["error_ratio"] = json!(mo.zip(mv).map(|(o, e)| e / o));
            v["runs"] = json!(n);
            v["max_abs_change"] = json!(m);
            v["changes_over_bound"] = json!(over);
            v["max_abs_matcher_change"] = json!(mm);
            v["matcher_changes_over_bound"] = json!(mover);
            v["failures"] = json!(fail);
            v
        })
        .collect();
    let max_abs = per_variant.iter().map(|v| v.0).fold(0.0, f64::max);
    let over: usize = per_variant.iter().map(|v| v.1).sum();
    let fail: usize = per_variant.iter().map(|v| v.2).sum();
    let max_matcher = per_variant.iter().map(|v| v.4).fold(0.0, f64::max);
    let matcher_over: usize = per_variant.iter().map(|v| v.5).sum();
    let orig_fail = originals
        .iter()
        .filter(|o| o["error"].as_f64().is_none_or(|e| e > FAILURE_ERROR))
        .count();
    let bin_meta = std::fs::metadata(bin)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
        .map(|d| d.as_secs());
    json!({
        "protocol": "bench-invariance",
        "dataset": {"name": ds.name, "dir": a.data.display().to_string(), "description": ds.description},
        "adjmap": {"binary": bin.display().to_string(), "modified_unix_seconds": bin_meta,
            "settings": "defaults of `adjmap match`", "samples": a.samples},
        "seed": a.seed,
        "finished_unix_seconds": std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0),
        "load_average": std::fs::read_to_string("/proc/loadavg").ok()
            .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" ")),
        "bound": CHANGE_BOUND, "failure_error": FAILURE_ERROR,
        "summary": {"max_abs_change": max_abs, "changes_over_bound": over,
            "max_abs_matcher_change": max_matcher, "matcher_changes_over_bound": matcher_over,
            "variant_failures": fail, "original_failures": orig_fail, "runs": rows.len(),
            "seconds": t0.elapsed().as_secs_f64()},
        "variants": variants,
        "originals": originals,
        "rows": rows,
    })
}

fn print_table(report: &Value) {
    let f = |v: &Value| {
        v.as_f64()
            .map_or_else(|| "   —  ".to_string(), |x| format!("{x:.4}"))
    };
    eprintln!(
        "{:<28} {:<26} {:<5} {:>7} {:>7} {:>8} {:>7} {:>8}",
        "pair", "variant", "side", "orig", "variant", "change", "floor", "matcher"
    );
    for r in report["rows"].as_array().into_iter().flatten() {
        let pair = format!(
            "{}→{}",
            r["src"].as_str().unwrap_or(""),
            r["tgt"].as_str().unwrap_or("")
        );
        let ch = r["change"].as_f64();
        let mark = match (ch, r["failed"].as_bool()) {
            (_, Some(true)) => " FAIL",
            (Some(c), _) if c.abs() > CHANGE_BOUND => " >bound",
            _ => "",
        };
        let signed = |v: &Value| {
            v.as_f64()
                .map_or_else(|| "—".to_string(), |c| format!("{c:+.4}"))
        };
        eprintln!(
            "{:<28} {:<26} {:<5} {:>7} {:>7} {:>8} {:>7} {:>8}{mark}",
            pair,
            r["variant"].as_str().unwrap_or(""),
            r["side"].as_str().unwrap_or(""),
            f(&r["original_error"]),
            f(&r["variant_error"]),
            signed(&r["change"]),
            f(&r["transported_original_error"]),
            signed(&r["matcher_change"]),
        );
    }
    for v in report["variants"].as_array().into_iter().flatten() {
        eprintln!(
            "variant {}: mean error {} (originals {}), ratio {}",
            v["spec"].as_str().unwrap_or(""),
            f(&v["mean_variant_error"]),
            f(&v["mean_original_error"]),
            f(&v["error_ratio"]),
        );
    }
    let s = &report["summary"];
    eprintln!(
        "max |change| {} ({} over {CHANGE_BOUND}); against the transported original map max {} ({} over); {} variant failures (> {FAILURE_ERROR} or error), {} original failures",
        f(&s["max_abs_change"]),
        s["changes_over_bound"],
        f(&s["max_abs_matcher_change"]),
        s["matcher_changes_over_bound"],
        s["variant_failures"],
        s["original_failures"]
    );
}
