//! `cargo xtask docs-check`: the numbers in the docs come from reports.
//!
//! A generated block in any `docs/*.md` file is
//!
//! ```text
//! <!-- generated:methods docs/reports/fast/bench-faust-fixtures.json -->
//! … (rendered from that report: provenance line + methods table)
//! <!-- generated:end -->
//!
//! <!-- generated:claims docs/reports/fast -->
//! … (the claims of `cargo xtask reproduce` judged on every report there)
//! <!-- generated:end -->
//! ```
//!
//! The reports under `docs/reports/` are committed (per-pair curves
//! stripped; see [`save_report`]). The check fails
//! 1. when a block's text differs from what its report renders to (a hand
//!    edit, or a report replaced without re-rendering), and
//! 2. with `--fresh DIR` (the folder of a `cargo xtask reproduce --fast`
//!    run), when a committed fast-fixture report differs from the fresh run of
//!    the same protocol beyond [`TOLERANCE`] in any error, AUC, coverage,
//!    failure count or protocol number (timings and memory are not
//!    compared): the code changed the fixture numbers and the docs were not
//!    updated.
//!
//! `--write` re-renders the blocks (and with `--fresh` first imports the
//! fresh reports). Every file is replaced atomically.

use crate::protocol::report::Report;
use crate::reproduce::{self, Found};
use anyhow::{bail, Context, Result};
use clap::Parser;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(about = "Check (or re-render) the generated blocks of the docs against their reports")]
struct Args {
    /// Folder of a `cargo xtask reproduce --fast` run to compare the
    /// committed fast-fixture reports with.
    #[arg(long)]
    fresh: Option<PathBuf>,
    /// Re-render the blocks (and with `--fresh`, import the fresh reports
    /// first) instead of failing.
    #[arg(long)]
    write: bool,
    /// Save the report SRC (a `report.json` or its folder) as DEST under
    /// `docs/reports/` (curves stripped), then re-render the blocks.
    #[arg(long, num_args = 2, value_names = ["SRC", "DEST"])]
    save: Vec<PathBuf>,
}

/// Where the committed reports of `reproduce --fast` live.
pub const FAST_DIR: &str = "docs/reports/fast";

/// Largest difference allowed between a committed fast-fixture report and
/// a fresh run in any compared number (errors and coverages are in [0, 1];
/// the runs are deterministic, so on one machine they agree exactly; the
/// margin absorbs floating-point differences between CPUs).
pub const TOLERANCE: f64 = 2e-3;

const OPEN: &str = "<!-- generated:";
const CLOSE: &str = "<!-- generated:end -->";

/// Copies the report at `src` to `dest` as compact JSON without the
/// per-pair accuracy curves (the method curves and every per-pair number
/// stay), creating the folder; atomic.
pub fn save_report(src: &Path, dest: &Path) -> Result<()> {
    let text =
        std::fs::read_to_string(src).with_context(|| format!("reading {}", src.display()))?;
    let mut r: Report =
        serde_json::from_str(&text).with_context(|| format!("parsing {}", src.display()))?;
    for m in &mut r.methods {
        for p in &mut m.pairs {
            p.curve.clear();
        }
    }
    if let Some(d) = dest.parent() {
        std::fs::create_dir_all(d).with_context(|| format!("creating {}", d.display()))?;
    }
    // compact: the files are for machines (and the renderer); one line
    let mut bytes = serde_json::to_string(&r)?;
    bytes.push('\n');
    mesh_io::write_bytes_atomic(dest, bytes.as_bytes())
        .with_context(|| format!("writing {}", dest.display()))
}

/// The `*.json` files of `dir`, sorted.
fn json_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    Ok(files)
}

fn load(path: &Path) -> Result<Report> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

/// The first `n` characters of `s` (char-safe: a hand-edited report may
/// hold anything in these fields).
fn prefix(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

/// The provenance line of a report saved at `path`.
fn provenance_line(path: &str, r: &Report) -> String {
    match &r.provenance {
        None => format!("Report `{path}` (no provenance: written by an older xtask)."),
        Some(p) => format!(
            "Report `{path}`: `cargo xtask {} {}`, commit {}{}, {}, {} pairs, {:.0} s wall, \
             input sha256 {}… ({} files).",
            p.protocol,
            crate::protocol::provenance::significant_args(&p.args).join(" "),
            p.git_commit
                .as_deref()
                .map_or("?".to_string(), |c| prefix(c, 10)),
            if p.git_dirty {
                " with uncommitted changes"
            } else {
                ""
            },
            crate::protocol::provenance::utc(p.unix_time),
            r.n_pairs,
            p.wall_seconds,
            prefix(&p.content_hash, 12),
            p.files_hashed
        ),
    }
}

/// The methods block of the report at `path`: provenance line and table.
fn render_methods(root: &Path, path: &str) -> Result<String> {
    let r = load(&root.join(path))?;
    let mut s = provenance_line(path, &r);
    s.push_str("\n\n");
    let sym = r.methods.iter().any(|m| m.flips.is_some());
    let solved = r.methods.iter().any(|m| m.unconverged.is_some());
    s.push_str("| method | refine | mean error | AUC | coverage | pairs > 0.1 |");
    let mut rule = String::from("|---|---|---|---|---|---|");
    if sym {
        s.push_str(" flips |");
        rule.push_str("---|");
    }
    if solved {
        s.push_str(" solver not converged |");
        rule.push_str("---|");
    }
    s.push_str(" s/pair |\n");
    rule.push_str("---|\n");
    s.push_str(&rule);
    for m in &r.methods {
        let n = m.pairs.len();
        let _ = write!(
            s,
            "| {} | {} | {:.4} | {:.3} | {:.1} % | {} / {n} |",
            m.name,
            m.refine,
            m.mean_geodesic_error,
            m.auc,
            100.0 * m.coverage,
            m.failures
        );
        if sym {
            let _ = write!(
                s,
                " {} |",
                m.flips.map_or("–".into(), |f| format!("{f} / {n}"))
            );
        }
        if solved {
            let _ = write!(
                s,
                " {} |",
                m.unconverged.map_or("–".into(), |u| format!("{u} / {n}"))
            );
        }
        let _ = writeln!(s, " {:.3} |", m.seconds_per_pair);
    }
    let extra: Vec<_> = r
        .extra
        .iter()
        .filter(|(_, v)| v.is_number() || v.is_boolean())
        .collect();
    if !extra.is_empty() {
        s.push_str("\n| protocol number | value |\n|---|---|\n");
        for (k, v) in extra {
            let v = v
                .as_f64()
                .filter(|x| x.fract() != 0.0)
                .map_or_else(|| v.to_string(), |x| format!("{x:.4}"));
            let _ = writeln!(s, "| {k} | {v} |");
        }
    }
    Ok(s)
}

/// Every saved report of the folder `dir` as `(protocol, label, report)`,
/// in file-name order; a report whose provenance does not match the run
/// that `reproduce` plans under that name is an `Err` naming the field.
fn saved_reports(root: &Path, dir: &str) -> Result<Vec<(String, String, Found)>> {
    let files = json_files(&root.join(dir))?;
    let fast = Path::new(dir) == Path::new(FAST_DIR);
    let mut out = Vec::new();
    for f in files {
        let r = load(&f)?;
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned());
        let label = stem
            .as_deref()
            .and_then(|s| s.strip_prefix(&format!("{}-", r.protocol)))
            .with_context(|| {
                format!(
                    "{}: file name is not <protocol>-<label>.json for protocol {}",
                    f.display(),
                    r.protocol
                )
            })?
            .to_string();
        let found = match (
            reproduce::planned_args(fast, &r.protocol, &label),
            &r.provenance,
        ) {
            (_, None) => Err(format!("{}: no provenance", f.display())),
            (Some(want), Some(p)) => {
                // committed reports are from an earlier commit by nature:
                // compare protocol and arguments, not the code state
                let code = (p.git_commit.clone(), p.git_dirty, p.git_diff_hash.clone());
                match p.mismatch(&r.protocol, &want, &code) {
                    Some(why) => Err(format!("{}: {why}", f.display())),
                    None => Ok(r.clone()),
                }
            }
            // real data: any data and sampling, the claims' method settings
            (None, Some(p)) => match crate::protocol::provenance::method_option(&p.args) {
                Some(o) => Err(format!(
                    "{}: made with `{o}`, the claims are about the default method settings",
                    f.display()
                )),
                None => Ok(r.clone()),
            },
        };
        out.push((r.protocol.clone(), label, found));
    }
    Ok(out)
}

/// The claims block of the saved reports in `dir`.
fn render_claims(root: &Path, dir: &str) -> Result<String> {
    let reports = saved_reports(root, dir)?;
    if reports.is_empty() {
        bail!("{dir}: no saved reports");
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Judged by `cargo xtask reproduce` rules (`xtask/src/reproduce.rs`) on the reports in `{dir}/`:"
    );
    for (protocol, label, f) in &reports {
        let name = format!("{dir}/{}.json", reproduce::run_name(protocol, label));
        match f {
            Ok(r) => {
                let _ = writeln!(s, "- {}", provenance_line(&name, r));
            }
            Err(why) => {
                let _ = writeln!(s, "- `{name}`: not judged ({why})");
            }
        }
    }
    s.push('\n');
    s.push_str(&reproduce::claims_table(&reports).0);
    Ok(s)
}

/// The weight-sweep block of the saved reports in `dir`: one row per
/// report with its `(α, β, γ)` overrides and every method's mean error,
/// AUC and coverage (the tuning runs of `bench-faust --alpha/--beta/--gamma`).
fn render_sweep(root: &Path, dir: &str) -> Result<String> {
    let files = json_files(&root.join(dir))?;
    let reports: Vec<(PathBuf, Report)> = files
        .into_iter()
        .map(|f| load(&f).map(|r| (f, r)))
        .collect::<Result<_>>()?;
    let first = reports
        .first()
        .with_context(|| format!("{dir}: no saved reports"))?;
    let keys: Vec<(String, String)> = first
        .1
        .methods
        .iter()
        .map(|m| (m.name.clone(), m.refine.clone()))
        .collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} reports in `{dir}/`; the first: {}\n",
        reports.len(),
        provenance_line(
            &format!(
                "{dir}/{}",
                first.0.file_name().unwrap_or_default().to_string_lossy()
            ),
            &first.1
        )
    );
    s.push_str("| α | β | γ |");
    for (n, r) in &keys {
        let _ = write!(s, " {n}/{r} mean error | AUC | coverage | pairs > 0.1 |");
    }
    s.push_str("\n|---|---|---|");
    s.push_str(&"---|---|---|---|".repeat(keys.len()));
    s.push('\n');
    for (_, r) in &reports {
        let w = &r.settings["weight_overrides"];
        let cell = |k: &str| {
            w[k].as_f64()
                .map_or("preset".to_string(), |x| format!("{x}"))
        };
        let _ = write!(
            s,
            "| {} | {} | {} |",
            cell("alpha"),
            cell("beta"),
            cell("gamma")
        );
        for (n, rf) in &keys {
            match r.methods.iter().find(|m| &m.name == n && &m.refine == rf) {
                Some(m) => {
                    let _ = write!(
                        s,
                        " {:.4} | {:.3} | {:.1} % | {} / {} |",
                        m.mean_geodesic_error,
                        m.auc,
                        100.0 * m.coverage,
                        m.failures,
                        m.pairs.len()
                    );
                }
                None => s.push_str(" – | – | – | – |"),
            }
        }
        s.push('\n');
    }
    Ok(s)
}

/// One generated block found in a document.
struct Block {
    /// Byte range of the body (between the opening and closing markers).
    body: std::ops::Range<usize>,
    kind: String,
    arg: String,
}

fn blocks(doc: &str, name: &str) -> Result<Vec<Block>> {
    let mut out = Vec::new();
    let mut at = 0;
    // markers count only at the start of a line (prose may quote them)
    while let Some(i) = doc[at..]
        .match_indices(OPEN)
        .map(|(i, _)| i)
        .find(|&i| at + i == 0 || doc.as_bytes()[at + i - 1] == b'\n')
    {
        let start = at + i;
        if doc[start..].starts_with(CLOSE) {
            bail!("{name}: `{CLOSE}` without an opening marker");
        }
        let line_end = doc[start..]
            .find('\n')
            .map(|j| start + j)
            .with_context(|| format!("{name}: unterminated marker"))?;
        let head = doc[start + OPEN.len()..line_end]
            .trim()
            .strip_suffix("-->")
            .with_context(|| format!("{name}: malformed marker"))?
            .trim();
        let (kind, arg) = head
            .split_once(' ')
            .with_context(|| format!("{name}: marker `{head}` needs KIND ARG"))?;
        let close = doc[line_end..]
            .find(CLOSE)
            .map(|j| line_end + j)
            .with_context(|| format!("{name}: block `{head}` is not closed"))?;
        out.push(Block {
            body: line_end + 1..close,
            kind: kind.to_string(),
            arg: arg.trim().to_string(),
        });
        at = close + CLOSE.len();
    }
    Ok(out)
}

fn render(root: &Path, b: &Block) -> Result<String> {
    let body = match b.kind.as_str() {
        "methods" => render_methods(root, &b.arg)?,
        "claims" => render_claims(root, &b.arg)?,
        "sweep" => render_sweep(root, &b.arg)?,
        other => bail!("unknown generated block kind `{other}` (methods, claims, sweep)"),
    };
    Ok(format!("{}\n", body.trim_end()))
}

/// Re-renders every generated block of `docs/*.md`; returns the stale
/// ones as `file: block` (and rewrites them when `write`).
pub fn render_all(write: bool) -> Result<Vec<String>> {
    render_all_in(Path::new("."), write)
}

/// [`render_all`] for the workspace at `root` (block paths are relative to
/// it).
fn render_all_in(root: &Path, write: bool) -> Result<Vec<String>> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .context("reading docs/ (run from the workspace root)")?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    let mut stale = Vec::new();
    for d in docs {
        let text = std::fs::read_to_string(&d)?;
        let name = d.display().to_string();
        let bl = blocks(&text, &name)?;
        if bl.is_empty() {
            continue;
        }
        let mut out = String::with_capacity(text.len());
        let mut last = 0;
        for b in &bl {
            let want =
                render(root, b).with_context(|| format!("{name}: block {} {}", b.kind, b.arg))?;
            if text[b.body.clone()] != want {
                stale.push(format!("{name}: {} {}", b.kind, b.arg));
            }
            out.push_str(&text[last..b.body.start]);
            out.push_str(&want);
            last = b.body.end;
        }
        out.push_str(&text[last..]);
        if write && out != text {
            mesh_io::write_bytes_atomic(&d, out.as_bytes())
                .with_context(|| format!("writing {name}"))?;
        }
    }
    Ok(stale)
}

/// The numbers of `a` and `b` that differ by more than [`TOLERANCE`]
/// (errors, AUCs, coverages, failure counts, protocol numbers; not times).
fn differences(a: &Report, b: &Report) -> Vec<String> {
    let mut d = Vec::new();
    let num = |d: &mut Vec<String>, what: String, x: f64, y: f64| {
        if !((x - y).abs() <= TOLERANCE || (x.is_nan() && y.is_nan())) {
            d.push(format!("{what}: saved {x} vs fresh {y}"));
        }
    };
    num(&mut d, "pairs".into(), a.n_pairs as f64, b.n_pairs as f64);
    for m in &a.methods {
        let key = format!("{}/{}", m.name, m.refine);
        let Some(f) = b
            .methods
            .iter()
            .find(|f| f.name == m.name && f.refine == m.refine)
        else {
            d.push(format!("{key}: missing from the fresh run"));
            continue;
        };
        num(
            &mut d,
            format!("{key} mean error"),
            m.mean_geodesic_error,
            f.mean_geodesic_error,
        );
        num(&mut d, format!("{key} AUC"), m.auc, f.auc);
        num(&mut d, format!("{key} coverage"), m.coverage, f.coverage);
        num(
            &mut d,
            format!("{key} pairs > 0.1"),
            m.failures as f64,
            f.failures as f64,
        );
        num(
            &mut d,
            format!("{key} unconverged"),
            m.unconverged.unwrap_or(0) as f64,
            f.unconverged.unwrap_or(0) as f64,
        );
    }
    for f in &b.methods {
        if !a
            .methods
            .iter()
            .any(|m| m.name == f.name && m.refine == f.refine)
        {
            d.push(format!("{}/{}: new in the fresh run", f.name, f.refine));
        }
    }
    for (k, v) in &a.extra {
        leaf_differences(&mut d, k, v, b.extra.get(k));
    }
    d
}

/// Whether the protocol field `key` is a time or a memory size, which the
/// fresh-run comparison skips: by the naming rule of docs/REPORT_SCHEMA.md
/// ("Timings and memory"), its name ends in `seconds` or `_bytes`, or
/// starts with `seconds`.
fn is_timing(key: &str) -> bool {
    key.ends_with("seconds") || key.ends_with("_bytes") || key.starts_with("seconds")
}

/// Compares the protocol field `path` of the saved report (`a`) with the
/// fresh run's (`b`), recursively through objects and arrays: every number
/// must agree within [`TOLERANCE`], every flag, key and array length
/// exactly, except timings ([`is_timing`]); strings (names, and output
/// paths that follow `--out`) are not compared.
fn leaf_differences(
    d: &mut Vec<String>,
    path: &str,
    a: &serde_json::Value,
    b: Option<&serde_json::Value>,
) {
    use serde_json::Value;
    let leaf = path.rsplit('/').next().unwrap_or(path);
    if is_timing(leaf) {
        return;
    }
    let Some(b) = b else {
        d.push(format!("{path}: missing from the fresh run"));
        return;
    };
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            if !((x - y).abs() <= TOLERANCE || (x.is_nan() && y.is_nan())) {
                d.push(format!("{path}: saved {x} vs fresh {y}"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                leaf_differences(d, &format!("{path}/{k}"), v, y.get(k));
            }
            for k in y.keys().filter(|k| !x.contains_key(*k) && !is_timing(k)) {
                d.push(format!("{path}/{k}: new in the fresh run"));
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                leaf_differences(d, &format!("{path}/{i}"), u, Some(v));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            d.push(format!(
                "{path}: {} entries saved vs {} fresh",
                x.len(),
                y.len()
            ));
        }
        (x, y) if x == y => {}
        // names and output paths (which follow `--out`): not results
        (Value::String(_), Value::String(_)) => {}
        (Value::Null, _) | (_, Value::Null) => {
            d.push(format!("{path}: saved {a} vs fresh {b}"));
        }
        (Value::Bool(_), Value::Bool(_)) => {
            d.push(format!("{path}: saved {a} vs fresh {b}"));
        }
        _ => d.push(format!("{path}: saved {a} vs fresh {b} (different kinds)")),
    }
}

/// `cargo xtask docs-check`.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let a = Args::parse_from(args);
    if let [src, dest] = &a.save[..] {
        let src = if src.is_dir() {
            src.join("report.json")
        } else {
            src.clone()
        };
        anyhow::ensure!(
            dest.starts_with("docs/reports"),
            "{}: saved reports live under docs/reports/",
            dest.display()
        );
        save_report(&src, dest)?;
        eprintln!("docs-check: saved {} as {}", src.display(), dest.display());
        for s in render_all(true)? {
            eprintln!("docs-check: re-rendered {s}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let mut problems = Vec::new();
    if let Some(fresh) = &a.fresh {
        let saved = json_files(Path::new(FAST_DIR))?;
        if saved.is_empty() {
            bail!("{FAST_DIR}: no saved reports (run `cargo xtask reproduce --fast --save`)");
        }
        for s in saved {
            let stem = s
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            let f = fresh.join(&stem).join("report.json");
            let diffs = match load(&f) {
                Ok(fr) => differences(&load(&s)?, &fr),
                Err(e) => vec![format!(
                    "no fresh report: {}",
                    mesh_io::error_report(e.as_ref())
                )],
            };
            if diffs.is_empty() {
                continue;
            }
            if a.write {
                save_report(&f, &s)?;
                eprintln!("docs-check: {} updated from {}", s.display(), f.display());
            } else {
                for d in diffs {
                    problems.push(format!("{}: {d}", s.display()));
                }
            }
        }
    }
    for s in render_all(a.write)? {
        if a.write {
            eprintln!("docs-check: re-rendered {s}");
        } else {
            problems.push(format!("{s}: out of date with its report"));
        }
    }
    if problems.is_empty() {
        eprintln!("docs-check: every generated block matches its report");
        return Ok(ExitCode::SUCCESS);
    }
    for p in &problems {
        eprintln!("docs-check: {p}");
    }
    eprintln!(
        "docs-check: FAILED ({} problems). If the code changed the fixture numbers on purpose: \
         `cargo xtask reproduce --fast --save` (or `cargo xtask docs-check --fresh DIR --write`) \
         and commit docs/.",
        problems.len()
    );
    Ok(ExitCode::FAILURE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn provenance_fields_are_cut_on_char_boundaries() {
        assert_eq!(prefix("€€€€€€€€€€€€€", 12).chars().count(), 12);
        assert_eq!(prefix("abc", 12), "abc");
    }

    #[test]
    fn blocks_are_found_and_malformed_ones_refused() {
        let doc = "a\n<!-- generated:methods x.json -->\nold\n<!-- generated:end -->\nb\n\
                   <!-- generated:claims d -->\n<!-- generated:end -->\n";
        let b = blocks(doc, "t").unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(
            (b[0].kind.as_str(), b[0].arg.as_str()),
            ("methods", "x.json")
        );
        assert_eq!(&doc[b[0].body.clone()], "old\n");
        assert_eq!(&doc[b[1].body.clone()], "");
        assert!(blocks("<!-- generated:methods x -->\nno end\n", "t").is_err());
        assert!(blocks("<!-- generated:end -->\n", "t").is_err());
        assert!(blocks("<!-- generated:methods-->\n<!-- generated:end -->", "t").is_err());
        // quoted in prose (not at a line start): not a marker
        assert!(blocks("see `<!-- generated:… -->` blocks\n", "t")
            .unwrap()
            .is_empty());
    }

    #[test]
    fn real_data_reports_with_other_method_settings_are_not_judged() {
        let d = tempfile::tempdir().unwrap();
        let root = d.path();
        std::fs::create_dir_all(root.join("docs/reports/real")).unwrap();
        let report = |args: &[&str]| {
            serde_json::json!({
                "protocol": "bench-faust", "dataset": "d", "dataset_description": "",
                "n_pairs": 1, "settings": {}, "stage_seconds": {}, "peak_memory_bytes": null,
                "methods": [],
                "provenance": {"protocol": "bench-faust", "args": args, "data_dir": "d",
                    "content_hash": "00", "files_hashed": 0, "pairs": [], "git_commit": null,
                    "git_dirty": false, "git_diff_hash": null, "unix_time": 0,
                    "wall_seconds": 1.0}
            })
            .to_string()
        };
        let dir = root.join("docs/reports/real");
        std::fs::write(
            dir.join("bench-faust-A.json"),
            report(&["--data", "x/A", "--geodesics", "heat", "--threads", "2"]),
        )
        .unwrap();
        std::fs::write(
            dir.join("bench-faust-B.json"),
            report(&["--data", "x/B", "--no-diagonality"]),
        )
        .unwrap();
        let found = saved_reports(root, "docs/reports/real").unwrap();
        assert_eq!(found.len(), 2);
        assert_eq!(found[0].1, "A");
        assert!(found[0].2.is_ok());
        let why = found[1].2.as_ref().unwrap_err();
        assert!(why.contains("--no-diagonality"), "{why}");
    }

    #[test]
    fn a_hand_edited_number_fails_the_check_and_write_repairs_it() {
        let d = tempfile::tempdir().unwrap();
        let root = d.path();
        std::fs::create_dir_all(root.join("docs/reports/x")).unwrap();
        let r: Report = serde_json::from_value(serde_json::json!({
            "protocol": "bench-faust", "dataset": "d", "dataset_description": "",
            "n_pairs": 1, "settings": {}, "stage_seconds": {}, "peak_memory_bytes": null,
            "methods": [{"name": "adjoint", "refine": "none", "mean_geodesic_error": 0.1234,
                "auc": 0.8, "coverage": 0.5, "seconds_per_pair": 1.0, "curve": [], "pairs": []}]
        }))
        .unwrap();
        let rp = root.join("docs/reports/x/r.json");
        std::fs::write(&rp, serde_json::to_string(&r).unwrap()).unwrap();
        let doc = root.join("docs/d.md");
        let open = "intro\n<!-- generated:methods docs/reports/x/r.json -->\n";
        std::fs::write(&doc, format!("{open}<!-- generated:end -->\ntail\n")).unwrap();
        // an empty block is stale; --write renders it, then the check passes
        assert_eq!(render_all_in(root, false).unwrap().len(), 1);
        assert_eq!(render_all_in(root, true).unwrap().len(), 1);
        assert!(render_all_in(root, false).unwrap().is_empty());
        let text = std::fs::read_to_string(&doc).unwrap();
        assert!(text.contains("| adjoint | none | 0.1234 |") && text.ends_with("tail\n"));
        // a hand edit of a number is caught
        std::fs::write(&doc, text.replace("0.1234", "0.1000")).unwrap();
        let stale = render_all_in(root, false).unwrap();
        assert_eq!(
            stale,
            vec![format!("{}: methods docs/reports/x/r.json", doc.display())]
        );
        // so is a changed report
        render_all_in(root, true).unwrap();
        let mut r2 = r.clone();
        r2.methods[0].mean_geodesic_error = 0.2;
        std::fs::write(&rp, serde_json::to_string(&r2).unwrap()).unwrap();
        assert_eq!(render_all_in(root, false).unwrap().len(), 1);
    }

    #[test]
    fn differences_see_errors_but_not_times() {
        let r: Report = serde_json::from_value(serde_json::json!({
            "protocol": "bench-faust", "dataset": "d", "dataset_description": "",
            "n_pairs": 1, "settings": {}, "stage_seconds": {}, "peak_memory_bytes": null,
            "methods": [{"name": "adjoint", "refine": "none", "mean_geodesic_error": 0.1,
                "auc": 0.8, "coverage": 0.5, "seconds_per_pair": 1.0, "curve": [], "pairs": []}],
            "exact_pairs": 3.0, "wall_seconds": 9.0
        }))
        .unwrap();
        assert!(differences(&r, &r).is_empty());
        let mut slower = r.clone();
        slower.methods[0].seconds_per_pair = 5.0;
        slower.extra.insert("wall_seconds".into(), 20.0.into());
        assert!(differences(&r, &slower).is_empty());
        let mut worse = r.clone();
        worse.methods[0].mean_geodesic_error = 0.1 + 2.0 * TOLERANCE;
        let d = differences(&r, &worse);
        assert_eq!(d.len(), 1);
        assert!(d[0].contains("adjoint/none mean error"), "{d:?}");
        let mut fewer = r.clone();
        fewer.extra.insert("exact_pairs".into(), 2.0.into());
        assert!(differences(&r, &fewer)[0].starts_with("exact_pairs"));
        let mut gone = r.clone();
        gone.methods.clear();
        assert!(differences(&r, &gone)[0].contains("missing"));
        // nested protocol numbers are compared, nested timings are not
        let mut nested = r.clone();
        nested.extra.insert(
            "figure4".into(),
            serde_json::json!({"mass_fraction": 0.9, "seconds_algorithm1": 0.1, "file": "out/figure.png",
                               "per_shape": [{"cap": 0.5}], "by_method": {"nn": 3}}),
        );
        let mut changed = nested.clone();
        changed.extra["figure4"]["seconds_algorithm1"] = 7.0.into();
        assert!(differences(&nested, &changed).is_empty());
        changed.extra["figure4"]["file"] = "elsewhere/figure.png".into();
        assert!(
            differences(&nested, &changed).is_empty(),
            "paths are not results"
        );
        changed.extra["figure4"]["per_shape"][0]["cap"] = 0.4.into();
        changed.extra["figure4"]["by_method"]["nn"] = 4.into();
        let d = differences(&nested, &changed);
        assert_eq!(d.len(), 2, "{d:?}");
        assert!(d[0].starts_with("figure4/by_method/nn"), "{d:?}");
        assert!(d[1].starts_with("figure4/per_shape/0/cap"), "{d:?}");
    }
}
