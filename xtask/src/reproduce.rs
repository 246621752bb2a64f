//! `cargo xtask reproduce`: every protocol on the fixtures (and on real
//! dataset folders when given), then the paper's claims checked against the
//! reports; exits 1 when a claim does not hold, a protocol fails or a report
//! does not match the run.
//!
//! `--fast` runs the protocols on the tiny fixtures with smaller settings
//! (under 5 minutes on 2 cores in the test profile; CI runs it). `--save`
//! copies the reports into `docs/reports/{fast,full}/` and re-renders the
//! generated blocks of the docs from them (`cargo xtask docs-check --write`);
//! the docs are never edited from a run that was not saved.
//!
//! Claims are checked by fixed rules on the reports (table in
//! [`CLAIMS`]); a claim whose methods are missing from a report is reported
//! as "not decided", never as holding; a claim against a baseline whose
//! solver missed its tolerance on some pairs says so.

use crate::protocol::report::Report;
use anyhow::Result;
use clap::Parser;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(about = "Run every protocol on the fixtures (and real data), check the paper's claims")]
struct Args {
    /// Real FAUST folder (originals or FAUST_r) to run bench-faust on as well.
    #[arg(long)]
    faust: Option<PathBuf>,
    /// Real SCAPE folder (SCAPE_r / SCAPE_a) for bench-scape.
    #[arg(long)]
    scape: Option<PathBuf>,
    /// Real TOSCA folder (TOSCA_r) for bench-tosca.
    #[arg(long)]
    tosca: Option<PathBuf>,
    /// Pairs per real-data run (default: the dataset's test pairs).
    #[arg(long)]
    pairs: Option<usize>,
    /// Pairs of the FAUST-style fixture run (default 10; 4 with `--fast`).
    #[arg(long)]
    fixture_pairs: Option<usize>,
    /// Every protocol on the tiny fixtures with small settings (CI).
    #[arg(long)]
    fast: bool,
    /// Folder for the protocol reports (default
    /// `target/reports/reproduce`, `target/reports/reproduce-fast` with
    /// `--fast`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Copy the reports into `docs/reports/{fast,full}/` and re-render the
    /// generated blocks of the docs.
    #[arg(long)]
    save: bool,
    /// Worker threads.
    #[arg(long)]
    threads: Option<usize>,
    /// Check the claims on existing reports under --out without running.
    #[arg(long)]
    no_run: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
}

/// How a claim is decided from one report.
#[derive(Clone, Copy, Debug)]
enum Rule {
    /// `metric(a) < metric(b)` (lower is better: mean geodesic error).
    LowerError(&'static str, &'static str),
    /// `auc(a) > auc(b)`.
    HigherAuc(&'static str, &'static str),
    /// `coverage(a) ≥ factor · coverage(b)`.
    CoverageRatio(&'static str, &'static str, f64),
    /// The extra field `name` is at least `min`.
    ExtraAtLeast(&'static str, f64),
    /// Extra field `a` is at least `fraction` of extra field `b` (e.g. exact
    /// pairs out of all pairs).
    ExtraFraction(&'static str, &'static str, f64),
    /// `|coverage(a) − paper| ≤ tol` (a reconstructed baseline reproduces
    /// the paper's magnitude).
    CoverageWithin(&'static str, f64, f64),
    /// `coverage(a) ≥ min` (ours reaches the paper's magnitude).
    CoverageAtLeast(&'static str, f64),
    /// `seconds(slow) ≥ factor · seconds(fast)` per pair.
    FasterBy(&'static str, &'static str, f64),
}

/// One claim of the paper: where it is, what it says, which protocol checks
/// it, and the rule. Method keys are `name/refine`.
struct Claim {
    id: &'static str,
    source: &'static str,
    text: &'static str,
    protocol: &'static str,
    rule: Rule,
    /// A magnitude of the paper's own runs on this data set (the report's
    /// `dataset`, e.g. `FAUST` for Figure 3): decided only on a real-data
    /// report of it ("not decided" on the fixtures and on other data sets,
    /// whose numbers are not comparable with the paper's).
    paper_dataset: Option<&'static str>,
}

const CLAIMS: &[Claim] = &[
    Claim {
        id: "C1",
        source: "§5, Fig. 1",
        text: "adjoint regularisation has a lower mean error than the standard pipeline (no ICP)",
        protocol: "bench-faust",
        rule: Rule::LowerError("adjoint/none", "standard/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C2",
        source: "§5, Fig. 1",
        text: "… and after ICP",
        protocol: "bench-faust",
        rule: Rule::LowerError("adjoint/icp", "standard/icp"),
        paper_dataset: None,
    },
    Claim {
        id: "C3",
        source: "§5, Fig. 1",
        text: "adjoint's accuracy curve lies above the standard pipeline's (AUC, no ICP)",
        protocol: "bench-faust",
        rule: Rule::HigherAuc("adjoint/none", "standard/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C4",
        source: "§5, Fig. 3",
        text: "coverage before ICP far above the standard pipeline's (5 % vs 49.8 %; rule: ≥ 2×)",
        protocol: "bench-faust",
        rule: Rule::CoverageRatio("adjoint/none", "standard/none", 2.0),
        paper_dataset: None,
    },
    Claim {
        id: "C5",
        source: "§5, Fig. 3",
        text: "coverage before ICP above Coupled Functional Maps' (38.3 % vs 49.8 %)",
        protocol: "bench-faust",
        rule: Rule::CoverageRatio("adjoint/none", "ergb16/none", 1.0),
        paper_dataset: None,
    },
    Claim {
        id: "C4a",
        source: "§5, Fig. 3",
        text: "magnitude: the standard pipeline's coverage before ICP is the paper's 5 % (rule: within ±10 points)",
        protocol: "bench-faust",
        rule: Rule::CoverageWithin("standard/none", 0.05, 0.10),
        paper_dataset: Some("FAUST"),
    },
    Claim {
        id: "C4b",
        source: "§5, Fig. 3",
        text: "magnitude: the adjoint estimate's coverage before ICP reaches the paper's 49.8 % (rule: ≥ 39.8 %)",
        protocol: "bench-faust",
        rule: Rule::CoverageAtLeast("adjoint/none", 0.398),
        paper_dataset: Some("FAUST"),
    },
    Claim {
        id: "C5a",
        source: "§5, Fig. 3",
        text: "magnitude: Coupled Functional Maps' coverage before ICP is the paper's 38.3 % (rule: within ±10 points)",
        protocol: "bench-faust",
        rule: Rule::CoverageWithin("ergb16/none", 0.383, 0.10),
        paper_dataset: Some("FAUST"),
    },
    Claim {
        id: "C6",
        source: "§5, Fig. 1",
        text: "adjoint regularisation has a lower mean error than Coupled Functional Maps (no ICP)",
        protocol: "bench-faust",
        rule: Rule::LowerError("adjoint/none", "ergb16/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C7",
        source: "§5, Fig. 11",
        text: "SCAPE: adjoint beats the standard pipeline (no ICP)",
        protocol: "bench-scape",
        rule: Rule::LowerError("adjoint/none", "standard/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C8",
        source: "§5, Fig. 11",
        text: "SCAPE: … and after ICP",
        protocol: "bench-scape",
        rule: Rule::LowerError("adjoint/icp", "standard/icp"),
        paper_dataset: None,
    },
    Claim {
        id: "C9",
        source: "§5, Fig. 12",
        text: "TOSCA: adjoint beats the standard pipeline (no ICP)",
        protocol: "bench-tosca",
        rule: Rule::LowerError("adjoint/none", "standard/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C10",
        source: "§5, Fig. 12",
        text: "TOSCA: … and after ICP",
        protocol: "bench-tosca",
        rule: Rule::LowerError("adjoint/icp", "standard/icp"),
        paper_dataset: None,
    },
    Claim {
        id: "C11",
        source: "§8.2, Fig. 8",
        text: "the adjoint change of basis recovers the deformed-sphere maps exactly on 24 of 25 pairs (rule: ≥ 96 %)",
        protocol: "bench-recovery",
        rule: Rule::ExtraFraction("spheres_exact_pairs", "spheres_total_pairs", 0.96),
        paper_dataset: None,
    },
    Claim {
        id: "C12",
        source: "§8.2, Fig. 8",
        text: "change of basis recovers the deformed-sphere maps more accurately than nearest neighbours",
        protocol: "bench-recovery",
        rule: Rule::LowerError("basis-change@spheres/none", "nn@spheres/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C13",
        source: "§8.2, Fig. 8",
        text: "change of basis is more accurate than RMC15 on the deformed spheres",
        protocol: "bench-recovery",
        rule: Rule::LowerError("basis-change@spheres/none", "rmc15@spheres/none"),
        paper_dataset: None,
    },
    Claim {
        id: "C13a",
        source: "§8.2, Fig. 9",
        text: "magnitude: the change of basis is much faster than RMC15 with 10 iterations (3 s vs 63 s; rule: ≥ 5×)",
        protocol: "bench-recovery",
        rule: Rule::FasterBy("basis-change@spheres/none", "rmc15@spheres/none", 5.0),
        paper_dataset: None,
    },
    Claim {
        id: "C14",
        source: "§6, Fig. 4",
        text: "the top highlight function concentrates on the two deformed regions (≥ 80 % of its L² mass; a structureless field scores about 25 %)",
        protocol: "bench-consistency",
        rule: Rule::ExtraAtLeast("synthetic_mass_fraction", 0.8),
        paper_dataset: None,
    },
];

/// The verdict of one claim on one report.
#[derive(Debug, PartialEq)]
enum Verdict {
    Holds(String),
    DoesNotHold(String),
    /// The report lacks what the rule needs ("not decided": neither holding
    /// nor a failure).
    NotRun(String),
    /// No report, or one whose provenance does not match the run.
    Invalid(String),
}

fn method<'a>(r: &'a Report, key: &str) -> Option<&'a crate::protocol::report::MethodReport> {
    let (name, refine) = key.split_once('/').unwrap_or((key, "none"));
    r.methods
        .iter()
        .find(|m| m.name == name && m.refine == refine)
}

fn extra(r: &Report, key: &str) -> Option<f64> {
    r.extra.get(key).and_then(|v| v.as_f64())
}

fn judge(rule: Rule, r: &Report) -> Verdict {
    let verdict = |ok: bool, s: String| {
        if ok {
            Verdict::Holds(s)
        } else {
            Verdict::DoesNotHold(s)
        }
    };
    let pair = |a: &str, b: &str| match (method(r, a), method(r, b)) {
        (Some(x), Some(y)) => Ok((x, y)),
        _ => Err(Verdict::NotRun(format!(
            "{a} or {b} missing from the report"
        ))),
    };
    match rule {
        Rule::LowerError(a, b) => match pair(a, b) {
            Ok((x, y)) => verdict(
                x.mean_geodesic_error < y.mean_geodesic_error,
                format!(
                    "{a} {:.4} vs {b} {:.4}",
                    x.mean_geodesic_error, y.mean_geodesic_error
                ),
            ),
            Err(v) => v,
        },
        Rule::HigherAuc(a, b) => match pair(a, b) {
            Ok((x, y)) => verdict(
                x.auc > y.auc,
                format!("AUC {a} {:.3} vs {b} {:.3}", x.auc, y.auc),
            ),
            Err(v) => v,
        },
        Rule::CoverageRatio(a, b, f) => match pair(a, b) {
            Ok((x, y)) => verdict(
                x.coverage >= f * y.coverage,
                format!(
                    "coverage {a} {:.1} % vs {b} {:.1} %",
                    100.0 * x.coverage,
                    100.0 * y.coverage
                ),
            ),
            Err(v) => v,
        },
        Rule::CoverageWithin(a, paper, tol) => match method(r, a) {
            Some(x) => verdict(
                (x.coverage - paper).abs() <= tol,
                format!(
                    "coverage {a} {:.1} % (paper {:.1} %)",
                    100.0 * x.coverage,
                    100.0 * paper
                ),
            ),
            None => Verdict::NotRun(format!("{a} missing from the report")),
        },
        Rule::CoverageAtLeast(a, min) => match method(r, a) {
            Some(x) => verdict(
                x.coverage >= min,
                format!("coverage {a} {:.1} %", 100.0 * x.coverage),
            ),
            None => Verdict::NotRun(format!("{a} missing from the report")),
        },
        Rule::FasterBy(fast, slow, f) => match pair(fast, slow) {
            Ok((x, y)) => verdict(
                x.seconds_per_pair > 0.0 && y.seconds_per_pair >= f * x.seconds_per_pair,
                format!(
                    "{fast} {:.3} s vs {slow} {:.3} s per pair ({:.1}×)",
                    x.seconds_per_pair,
                    y.seconds_per_pair,
                    y.seconds_per_pair / x.seconds_per_pair.max(f64::MIN_POSITIVE)
                ),
            ),
            Err(v) => v,
        },
        Rule::ExtraAtLeast(k, min) => match extra(r, k) {
            Some(x) => verdict(x >= min, format!("{k} = {x:.3}")),
            None => Verdict::NotRun(format!("{k} missing from the report")),
        },
        Rule::ExtraFraction(a, b, f) => match (extra(r, a), extra(r, b)) {
            (Some(x), Some(y)) => verdict(y > 0.0 && x >= f * y, format!("{x} of {y}")),
            _ => Verdict::NotRun(format!("{a} or {b} missing from the report")),
        },
    }
}

/// The label of the runs on the generated fixtures.
const FIXTURES: &str = "fixtures";

/// One protocol run of the plan.
struct Run {
    protocol: &'static str,
    label: String,
    args: Vec<String>,
}

/// The protocol runs of `reproduce` (`--fast`: the tiny fixtures, 4 pairs
/// per matching protocol).
fn plan(a: &Args) -> Vec<Run> {
    let fixture = |protocol: &'static str, args: Vec<String>| Run {
        protocol,
        label: FIXTURES.into(),
        args,
    };
    let pairs = |n: usize| vec!["--pairs".to_string(), n.to_string()];
    let mut runs = if a.fast {
        let n = a.fixture_pairs.unwrap_or(4);
        let mut faust = vec!["--data".to_string(), "fixtures/tiny/faust".into()];
        faust.extend(pairs(n));
        faust.extend(["--samples".into(), "200".into()]);
        vec![
            fixture("bench-faust", faust),
            fixture("bench-scape", pairs(n)),
            fixture("bench-tosca", pairs(n)),
            fixture("bench-recovery", vec!["--samples".into(), "50".into()]),
            fixture("bench-consistency", vec![]),
        ]
    } else {
        vec![
            fixture("bench-faust", pairs(a.fixture_pairs.unwrap_or(10))),
            fixture("bench-scape", vec![]),
            fixture("bench-tosca", vec![]),
            fixture("bench-recovery", vec![]),
            fixture("bench-consistency", vec![]),
        ]
    };
    for (protocol, dir) in [
        ("bench-faust", &a.faust),
        ("bench-scape", &a.scape),
        ("bench-tosca", &a.tosca),
    ] {
        if let Some(d) = dir {
            let mut args = vec!["--data".into(), d.display().to_string()];
            if let Some(p) = a.pairs {
                args.extend(["--pairs".into(), p.to_string()]);
            }
            let label = d
                .file_name()
                .map_or_else(|| d.display().to_string(), |n| n.to_string_lossy().into());
            runs.push(Run {
                protocol,
                label,
                args,
            });
        }
    }
    runs
}

/// The arguments `reproduce` (`--fast` or not) runs `protocol` with under
/// `label`, if it plans such a run on the fixtures (real-data runs depend
/// on the user's paths and are not planned by name).
pub(crate) fn planned_args(fast: bool, protocol: &str, label: &str) -> Option<Vec<String>> {
    let mut argv = vec!["reproduce".to_string()];
    if fast {
        argv.push("--fast".into());
    }
    plan(&Args::parse_from(argv))
        .into_iter()
        .find(|r| r.protocol == protocol && r.label == label)
        .map(|r| r.args)
}

fn run_dir(out: &Path, r: &Run) -> PathBuf {
    out.join(run_name(r.protocol, &r.label))
}

/// `<protocol>-<label>`: the folder of a run under `--out` and the file
/// stem of its saved report under `docs/reports/`.
pub(crate) fn run_name(protocol: &str, label: &str) -> String {
    format!("{protocol}-{label}")
}

impl Args {
    fn out(&self) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            PathBuf::from(if self.fast {
                "target/reports/reproduce-fast"
            } else {
                "target/reports/reproduce"
            })
        })
    }
}

fn execute(a: &Args, r: &Run) -> Result<()> {
    let mut args = vec![format!("xtask {}", r.protocol)];
    args.extend(r.args.iter().cloned());
    args.extend(["--out".into(), run_dir(&a.out(), r).display().to_string()]);
    if let Some(t) = a.threads {
        args.extend(["--threads".into(), t.to_string()]);
    }
    if a.quiet {
        args.push("--quiet".into());
    }
    let code = match r.protocol {
        "bench-faust" => crate::bench_match::faust(args)?,
        "bench-scape" => crate::bench_match::scape(args)?,
        "bench-tosca" => crate::bench_match::tosca(args)?,
        "bench-recovery" => crate::bench_recovery::run(args)?,
        "bench-consistency" => crate::bench_consistency::run(args)?,
        other => anyhow::bail!("unknown protocol {other}"),
    };
    if code != ExitCode::SUCCESS {
        anyhow::bail!("{} on {} failed", r.protocol, r.label);
    }
    Ok(())
}

/// A protocol's report as `reproduce` found it: usable, or why not.
pub(crate) type Found = std::result::Result<Report, String>;

/// The methods a rule compares, the baseline (second) last.
fn rule_methods(rule: Rule) -> Vec<&'static str> {
    match rule {
        Rule::LowerError(a, b)
        | Rule::HigherAuc(a, b)
        | Rule::CoverageRatio(a, b, _)
        | Rule::FasterBy(a, b, _) => vec![a, b],
        Rule::CoverageWithin(a, ..) | Rule::CoverageAtLeast(a, _) => vec![a],
        Rule::ExtraAtLeast(..) | Rule::ExtraFraction(..) => vec![],
    }
}

/// "`m` did not converge on u of n pairs" for every method of `rule` whose
/// solver missed its tolerance on some pair of `r`.
fn convergence_note(rule: Rule, r: &Report) -> Option<String> {
    let notes: Vec<String> = rule_methods(rule)
        .into_iter()
        .filter_map(|key| {
            let m = method(r, key)?;
            let u = m.unconverged.filter(|&u| u > 0)?;
            Some(format!(
                "{key}: solver not converged on {u} of {} pairs",
                m.pairs.len()
            ))
        })
        .collect();
    (!notes.is_empty()).then(|| notes.join("; "))
}

/// The claims table over `reports` (`(protocol, label, report)`) and
/// whether every claim judged holds on a valid report. Deterministic in
/// the reports (no timing or date): the docs' generated claim blocks are
/// this text.
pub(crate) fn claims_table(reports: &[(String, String, Found)]) -> (String, bool) {
    let mut s = String::new();
    let _ = writeln!(s, "| claim | paper | statement | data | ours | verdict |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let (mut holds, mut total, mut all_hold) = (0, 0, true);
    for c in CLAIMS {
        for (protocol, label, rep) in reports {
            if protocol != c.protocol {
                continue;
            }
            let v = match rep {
                Ok(r)
                    if c.paper_dataset
                        .is_some_and(|d| label == FIXTURES || r.dataset != d) =>
                {
                    Verdict::NotRun(format!(
                        "a magnitude of the paper's {} runs: {} cannot decide it",
                        c.paper_dataset.unwrap_or_default(),
                        if label == FIXTURES {
                            "the fixtures"
                        } else {
                            r.dataset.as_str()
                        }
                    ))
                }
                Ok(r) => judge(c.rule, r),
                Err(why) => Verdict::Invalid(why.clone()),
            };
            let note = match rep {
                Ok(r) if !matches!(v, Verdict::NotRun(_)) => convergence_note(c.rule, r),
                _ => None,
            };
            let (ours, word) = match &v {
                Verdict::Holds(x) => (x.clone(), "**holds**"),
                Verdict::DoesNotHold(x) => (x.clone(), "**does not hold**"),
                Verdict::NotRun(x) => (x.clone(), "not decided"),
                Verdict::Invalid(x) => (x.clone(), "**no valid report**"),
            };
            let (ours, word) = match note {
                Some(n) => (format!("{ours} ({n})"), format!("{word} (unconverged)")),
                None => (ours, word.to_string()),
            };
            all_hold &= matches!(v, Verdict::Holds(_) | Verdict::NotRun(_));
            if !matches!(v, Verdict::NotRun(_)) {
                total += 1;
                holds += usize::from(matches!(v, Verdict::Holds(_)));
            }
            let _ = writeln!(
                s,
                "| {} | {} | {} | {label} | {ours} | {word} |",
                c.id, c.source, c.text
            );
        }
    }
    let _ = writeln!(s, "\n{holds} of {total} checked claims hold.");
    (s, all_hold)
}

/// `cargo xtask reproduce`.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let a = Args::parse_from(args);
    let t0 = Instant::now();
    let runs = plan(&a);
    let out = a.out();
    let mut reports = Vec::new();
    let mut failed_runs = Vec::new();
    let code = crate::protocol::provenance::code_state();
    for r in &runs {
        let path = run_dir(&out, r).join("report.json");
        if !a.no_run {
            if !a.quiet {
                eprintln!("== reproduce: {} on {}", r.protocol, r.label);
            }
            // Never judge a report left by an earlier run.
            let _ = std::fs::remove_file(&path);
            if let Err(e) = execute(&a, r) {
                eprintln!("error: {}", mesh_io::error_report(e.as_ref()));
                failed_runs.push(format!("{} on {}", r.protocol, r.label));
            }
        }
        reports.push((
            r.protocol.to_string(),
            r.label.clone(),
            find_report(&path, r, &code),
        ));
    }
    let (table, all_hold) = claims_table(&reports);
    eprint!("{table}");
    eprintln!(
        "reproduce: {} protocol {} in {:.0} s; reports in {}",
        runs.len(),
        if a.no_run {
            "reports re-checked"
        } else {
            "runs"
        },
        t0.elapsed().as_secs_f64(),
        out.display()
    );
    for f in &failed_runs {
        eprintln!("reproduce: protocol {f} failed");
    }
    if a.save {
        let dest = Path::new("docs/reports").join(if a.fast { "fast" } else { "full" });
        for (r, (_, _, found)) in runs.iter().zip(&reports) {
            if found.is_ok() {
                crate::docs_check::save_report(
                    &run_dir(&out, r).join("report.json"),
                    &dest.join(format!("{}.json", run_name(r.protocol, &r.label))),
                )?;
            }
        }
        crate::docs_check::render_all(true)?;
        eprintln!(
            "reproduce: reports saved to {} and docs re-rendered",
            dest.display()
        );
    }
    if !all_hold || !failed_runs.is_empty() {
        eprintln!(
            "reproduce: FAILED (a claim does not hold, a report is missing or stale, or a protocol failed; see the table)"
        );
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}

/// The report at `path` if it was made by exactly run `r` on the current
/// code (provenance checked), else why not.
fn find_report(path: &Path, r: &Run, code: &(Option<String>, bool, Option<String>)) -> Found {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("no report ({}: {e})", path.display()))?;
    let rep: Report = serde_json::from_str(&text)
        .map_err(|e| format!("unreadable report {}: {e}", path.display()))?;
    let p = rep.provenance.as_ref().ok_or_else(|| {
        format!(
            "{}: no provenance (written by an older xtask)",
            path.display()
        )
    })?;
    if let Some(why) = p.mismatch(r.protocol, &r.args, code) {
        return Err(format!(
            "stale or mismatched report {}: {why}",
            path.display()
        ));
    }
    Ok(rep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::report::MethodReport;

    fn m(name: &str, refine: &str, err: f64, auc: f64, cov: f64) -> MethodReport {
        serde_json::from_value(serde_json::json!({
            "name": name, "refine": refine, "mean_geodesic_error": err, "auc": auc,
            "coverage": cov, "seconds_per_pair": 0.0, "curve": [], "pairs": []
        }))
        .unwrap()
    }

    fn report(methods: Vec<MethodReport>, extra: serde_json::Value) -> Report {
        let mut r: Report = serde_json::from_value(serde_json::json!({
            "protocol": "bench-faust", "dataset": "d", "dataset_description": "",
            "n_pairs": 1, "settings": {}, "methods": [], "stage_seconds": {},
            "peak_memory_bytes": null
        }))
        .unwrap();
        r.methods = methods;
        if let serde_json::Value::Object(o) = extra {
            r.extra = o;
        }
        r
    }

    #[test]
    fn rules_decide_from_the_numbers() {
        let r = report(
            vec![
                m("adjoint", "none", 0.1, 0.8, 0.5),
                m("standard", "none", 0.2, 0.6, 0.1),
            ],
            serde_json::json!({"a": 3.0, "b": 3.0, "f": 0.4}),
        );
        assert!(matches!(
            judge(Rule::LowerError("adjoint/none", "standard/none"), &r),
            Verdict::Holds(_)
        ));
        assert!(matches!(
            judge(Rule::LowerError("standard/none", "adjoint/none"), &r),
            Verdict::DoesNotHold(_)
        ));
        assert!(matches!(
            judge(
                Rule::CoverageRatio("adjoint/none", "standard/none", 2.0),
                &r
            ),
            Verdict::Holds(_)
        ));
        assert!(matches!(
            judge(
                Rule::CoverageRatio("adjoint/none", "standard/none", 6.0),
                &r
            ),
            Verdict::DoesNotHold(_)
        ));
        assert!(matches!(
            judge(Rule::HigherAuc("standard/none", "adjoint/none"), &r),
            Verdict::DoesNotHold(_)
        ));
        assert!(matches!(
            judge(Rule::ExtraFraction("a", "b", 1.0), &r),
            Verdict::Holds(_)
        ));
        assert!(matches!(
            judge(Rule::ExtraFraction("f", "a", 0.5), &r),
            Verdict::DoesNotHold(_)
        ));
        assert!(matches!(
            judge(Rule::ExtraAtLeast("f", 0.5), &r),
            Verdict::DoesNotHold(_)
        ));
        // Missing methods or fields are "not run", never "holds".
        assert!(matches!(
            judge(Rule::LowerError("adjoint/icp", "standard/icp"), &r),
            Verdict::NotRun(_)
        ));
        assert!(matches!(
            judge(Rule::ExtraAtLeast("missing", 0.0), &r),
            Verdict::NotRun(_)
        ));
    }

    #[test]
    fn only_a_report_of_this_run_on_this_code_is_judged() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("report.json");
        let run = Run {
            protocol: "bench-faust",
            label: FIXTURES.into(),
            args: vec!["--pairs".into(), "3".into()],
        };
        let code = (Some("abc".to_string()), false, None);
        let write = |r: &Report| std::fs::write(&path, serde_json::to_string(r).unwrap()).unwrap();
        let e = find_report(&path, &run, &code).unwrap_err();
        assert!(e.starts_with("no report"), "{e}");
        let mut r = report(vec![], serde_json::json!({}));
        write(&r);
        let e = find_report(&path, &run, &code).unwrap_err();
        assert!(e.contains("no provenance"), "{e}");
        r.provenance = Some(crate::protocol::provenance::Provenance {
            protocol: "bench-faust".into(),
            args: vec!["--pairs".into(), "3".into(), "--out".into(), "x".into()],
            git_commit: Some("abc".into()),
            ..Default::default()
        });
        write(&r);
        assert!(find_report(&path, &run, &code).is_ok());
        let later = (Some("def".to_string()), false, None);
        let e = find_report(&path, &run, &later).unwrap_err();
        assert!(e.contains("git_commit"), "{e}");
        let other = Run {
            args: vec!["--pairs".into(), "10".into()],
            ..run
        };
        let e = find_report(&path, &other, &code).unwrap_err();
        assert!(e.contains("args"), "{e}");
    }

    #[test]
    fn a_claim_against_an_unconverged_baseline_says_so() {
        let mut ergb = m("ergb16", "none", 0.2, 0.6, 0.3);
        ergb.unconverged = Some(0);
        let mut r = report(
            vec![m("adjoint", "none", 0.1, 0.8, 0.5), ergb],
            serde_json::json!({}),
        );
        let c6 = |r: &Report| {
            let (text, _) = claims_table(&[("bench-faust".into(), FIXTURES.into(), Ok(r.clone()))]);
            text.lines()
                .find(|l| l.starts_with("| C6 |"))
                .unwrap()
                .to_string()
        };
        assert!(c6(&r).ends_with("| **holds** |"), "{}", c6(&r));
        r.methods[1].unconverged = Some(2);
        let row = c6(&r);
        assert!(row.contains("**holds** (unconverged)"), "{row}");
        assert!(
            row.contains("ergb16/none: solver not converged on 2 of 0 pairs"),
            "{row}"
        );
    }

    #[test]
    fn a_claim_that_does_not_hold_fails_the_section() {
        let good = report(vec![], serde_json::json!({"synthetic_mass_fraction": 0.9}));
        let weak = report(vec![], serde_json::json!({"synthetic_mass_fraction": 0.6}));
        let one = |r: Found| vec![("bench-consistency".to_string(), "fixtures".to_string(), r)];
        assert!(claims_table(&one(Ok(good))).1);
        let (text, ok) = claims_table(&one(Ok(weak)));
        assert!(!ok && text.contains("does not hold"), "{text}");
        let (text, ok) = claims_table(&one(Err("stale".into())));
        assert!(!ok && text.contains("no valid report"), "{text}");
    }

    #[test]
    fn magnitudes_are_checked_on_real_data_and_not_decided_on_fixtures() {
        let mut fast = m("basis-change@spheres", "none", 0.0, 1.0, 1.0);
        fast.seconds_per_pair = 0.1;
        let mut slow = m("rmc15@spheres", "none", 0.0, 1.0, 1.0);
        slow.seconds_per_pair = 0.4;
        let rec = report(vec![fast, slow], serde_json::json!({}));
        let faster = |f| {
            judge(
                Rule::FasterBy("basis-change@spheres/none", "rmc15@spheres/none", f),
                &rec,
            )
        };
        assert!(matches!(faster(4.0), Verdict::Holds(_)));
        assert!(matches!(faster(5.0), Verdict::DoesNotHold(_)));
        // The paper's Fig. 3 magnitudes: standard 5 %, ERGB16 38.3 %, ours 49.8 %.
        let far = report(
            vec![
                m("standard", "none", 0.3, 0.5, 0.30),
                m("adjoint", "none", 0.1, 0.8, 0.35),
                m("ergb16", "none", 0.2, 0.6, 0.40),
            ],
            serde_json::json!({}),
        );
        let near = report(
            vec![
                m("standard", "none", 0.3, 0.5, 0.08),
                m("adjoint", "none", 0.1, 0.8, 0.55),
                m("ergb16", "none", 0.2, 0.6, 0.40),
            ],
            serde_json::json!({}),
        );
        let faust = |r: &Report, label: &str| {
            claims_table(&[("bench-faust".to_string(), label.to_string(), Ok(r.clone()))])
        };
        let row = |text: &str, id: &str| {
            text.lines()
                .find(|l| l.starts_with(&format!("| {id} |")))
                .unwrap_or_default()
                .to_string()
        };
        let (mut far, mut near) = (far, near);
        far.dataset = "FAUST".into();
        near.dataset = "FAUST".into();
        // Orderings hold on both; the magnitudes only on `near`.
        let (text, ok) = faust(&far, "FAUST");
        assert!(!ok, "{text}");
        assert!(row(&text, "C4a").contains("does not hold"), "{text}");
        assert!(row(&text, "C4b").contains("does not hold"), "{text}");
        assert!(row(&text, "C5a").contains("**holds**"), "{text}");
        let (text, ok) = faust(&near, "FAUST");
        assert!(ok, "{text}");
        // Another data set (FAUST_r) does not decide the paper's FAUST magnitudes.
        let mut other = far.clone();
        other.dataset = "FAUST_r".into();
        let (text, _) = faust(&other, "FAUST_r");
        assert!(row(&text, "C4b").contains("not decided"), "{text}");
        assert!(
            row(&text, "C4b").contains("FAUST_r cannot decide"),
            "{text}"
        );
        // On the fixtures the magnitudes are not decided, never "holds".
        let (text, ok) = faust(&far, FIXTURES);
        assert!(row(&text, "C4a").contains("not decided"), "{text}");
        assert!(!row(&text, "C4b").contains("holds"), "{text}");
        assert!(!ok, "C4 (2x ordering) still fails on `far`: {text}");
    }
}
