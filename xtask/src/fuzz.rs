//! `cargo xtask fuzz --seconds N [--seed S] [--target NAME|all]`: the
//! stable-toolchain, in-process fuzzer of every input parser.
//!
//! For each target of `fuzz_targets::TARGETS` (the mesh formats, the
//! correspondence files and the highlight manifest) it mutates the target's
//! seed corpus with `fuzz_targets::Mutator` for an equal share of the time
//! budget and parses each input under `catch_unwind`. An input that gives a
//! new error kind (or parses) joins the corpus (at most `CORPUS_MAX`
//! entries), a cheap substitute for coverage feedback. Memory: every
//! `MEMORY_BATCH` inputs the peak RSS (`VmHWM` of `/proc/self/status`, reset
//! through `/proc/self/clear_refs`) is compared with the RSS before the
//! batch; a batch that grew by more than `--max-rss-mib` is replayed input
//! by input to find the culprit. An input that panics, grows the RSS beyond
//! the bound or takes more than `SLOW_SECONDS` is a contract failure: it is
//! written to `fixtures/fuzz-crashers/<target>/<hash>` (replayed by
//! `cargo test -p fuzz-targets --test fuzz_crashers`) and the command exits 1.
//!
//! The input sequence depends only on `--seed` (and the corpus growth it
//! causes): the same seed replays the same inputs; `--execs N` runs exactly
//! N inputs per target instead of a time budget. Prints one JSON object:
//! per target the executions, accepted / rejected counts, distinct error
//! kinds, panics, peak RSS growth, slowest input; and the command, seed,
//! date and machine load.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use clap::Parser;
use fuzz_targets::{Mutator, Outcome, Target, TARGETS};
use serde_json::json;

/// Corpus entries kept per target (seeds plus inputs that found something new).
const CORPUS_MAX: usize = 512;
/// Inputs between two peak-RSS checks.
const MEMORY_BATCH: usize = 32;
/// An input parsed slower than this is a contract failure (a near-hang).
const SLOW_SECONDS: f64 = 2.0;

#[derive(Parser, Debug)]
#[command(about = "fuzz every input parser for a fixed time, print a JSON summary")]
struct Args {
    /// Total time budget in seconds, split evenly between the targets.
    #[arg(long, default_value_t = 60.0)]
    seconds: f64,
    /// Exactly this many inputs per target instead of a time budget.
    #[arg(long)]
    execs: Option<u64>,
    /// Seed of the mutation stream.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A target name (`off`, `ply`, `obj`, `gltf`, `map`, `vts`, `landmarks`,
    /// `pairs`, `manifest`) or `all`.
    #[arg(long, default_value = "all")]
    target: String,
    /// Longest mutated input, bytes.
    #[arg(long, default_value_t = 1 << 16)]
    max_len: usize,
    /// Peak RSS growth (MiB) while parsing one input that counts as a failure.
    #[arg(long, default_value_t = 1024)]
    max_rss_mib: u64,
    /// Where crashers are written (default: the workspace's fixtures/fuzz-crashers).
    #[arg(long)]
    crash_dir: Option<PathBuf>,
}

/// Peak-RSS probe over `/proc/self`.
struct Memory {
    /// `clear_refs` accepts `5` (reset of the peak).
    resettable: bool,
}

impl Memory {
    fn new() -> Self {
        Self {
            resettable: Self::reset_raw(),
        }
    }

    fn reset_raw() -> bool {
        std::fs::write("/proc/self/clear_refs", "5").is_ok()
    }

    /// Resets the peak to the current RSS; returns the current RSS (bytes).
    fn reset(&self) -> Option<u64> {
        if self.resettable {
            Self::reset_raw();
        }
        crate::protocol::report::proc_status_bytes("VmRSS:")
    }

    fn peak() -> Option<u64> {
        crate::protocol::report::peak_memory_bytes()
    }

    fn label(&self) -> &'static str {
        match (self.resettable, Self::peak().is_some()) {
            (true, true) => "VmHWM reset per batch via /proc/self/clear_refs",
            (false, true) => "VmHWM (not resettable: only growth above the run's peak is seen)",
            _ => "unavailable",
        }
    }
}

/// Contract failures of one kind (`panic`, `memory`, `slow`, `seed`) and
/// message: how many inputs, and the first one.
type Failures = BTreeMap<(&'static str, String), (u64, Vec<u8>)>;

#[derive(Default)]
struct Stats {
    execs: u64,
    accepted: u64,
    rejected: u64,
    kinds: BTreeMap<String, u64>,
    failures: Failures,
    max_rss_growth: u64,
    max_input_len: usize,
    slowest: Duration,
}

impl Stats {
    fn fail(&mut self, kind: &'static str, message: String, input: &[u8]) {
        self.failures
            .entry((kind, message))
            .or_insert_with(|| (0, input.to_vec()))
            .0 += 1;
    }

    fn count(&self, kind: Option<&str>) -> u64 {
        self.failures
            .iter()
            .filter(|((k, _), _)| kind.is_none_or(|want| want == *k))
            .map(|(_, (n, _))| n)
            .sum()
    }
}

/// Runs one input; records outcome, time and panics.
fn one(t: &Target, input: &[u8], stats: &mut Stats, last_panic: &Mutex<String>) -> bool {
    let t0 = Instant::now();
    let r = fuzz_targets::exec(t, input);
    let dt = t0.elapsed();
    stats.execs += 1;
    stats.max_input_len = stats.max_input_len.max(input.len());
    stats.slowest = stats.slowest.max(dt);
    let mut new = false;
    match r {
        Ok(Outcome::Accepted) => {
            new = stats.accepted == 0;
            stats.accepted += 1;
        }
        Ok(Outcome::Rejected(kind)) => {
            stats.rejected += 1;
            let c = stats.kinds.entry(kind).or_insert(0);
            new = *c == 0;
            *c += 1;
        }
        Err(msg) => {
            let at = std::mem::take(&mut *last_panic.lock().unwrap());
            stats.fail("panic", format!("{msg} ({at})"), input);
        }
    }
    if dt.as_secs_f64() > SLOW_SECONDS {
        stats.fail("slow", format!("more than {SLOW_SECONDS} s"), input);
    }
    new
}

fn fuzz_target(
    t: &Target,
    a: &Args,
    seed: u64,
    budget: Duration,
    last_panic: &Mutex<String>,
) -> Stats {
    let mem = Memory::new();
    let bound = a.max_rss_mib << 20;
    let mut corpus = (t.seeds)();
    let mut stats = Stats::default();
    for s in corpus.clone() {
        one(t, &s, &mut stats, last_panic);
    }
    if stats.accepted != corpus.len() as u64 {
        let msg = format!("only {} of {} seeds accepted", stats.accepted, corpus.len());
        stats.fail("seed", msg, &[]);
    }
    let mut mu = Mutator::new(seed, a.max_len);
    let t0 = Instant::now();
    let done = |s: &Stats| match a.execs {
        Some(n) => s.execs >= n,
        None => t0.elapsed() >= budget,
    };
    let mut batch: Vec<Vec<u8>> = Vec::with_capacity(MEMORY_BATCH);
    while !done(&stats) {
        batch.clear();
        let base = mem.reset();
        for _ in 0..MEMORY_BATCH {
            let input = mu.next_input(&corpus);
            if one(t, &input, &mut stats, last_panic) && corpus.len() < CORPUS_MAX {
                corpus.push(input.clone());
            }
            batch.push(input);
            if done(&stats) {
                break;
            }
        }
        let (Some(base), Some(peak)) = (base, Memory::peak()) else {
            continue;
        };
        let grew = peak.saturating_sub(base);
        if grew <= bound {
            stats.max_rss_growth = stats.max_rss_growth.max(grew);
            continue;
        }
        // Find the input(s) of the batch that grew the RSS beyond the bound.
        for input in &batch {
            let base = mem.reset().unwrap_or(0);
            let _ = fuzz_targets::exec(t, input);
            let grew = Memory::peak().unwrap_or(0).saturating_sub(base);
            stats.max_rss_growth = stats.max_rss_growth.max(grew);
            if grew > bound {
                let msg = format!("peak RSS grew by more than {} MiB", a.max_rss_mib);
                stats.fail("memory", msg, input);
            }
        }
    }
    stats
}

/// Writes the first input of each distinct failure to `dir/<target>/<hash>`.
fn keep_crashers(dir: &Path, t: &Target, stats: &Stats) -> anyhow::Result<Vec<String>> {
    let mut out = Vec::new();
    for (_, input) in stats.failures.values() {
        if input.is_empty() {
            continue;
        }
        let d = dir.join(t.name);
        std::fs::create_dir_all(&d)?;
        let p = d.join(fuzz_targets::content_hash(input));
        std::fs::write(&p, input)?;
        out.push(p.display().to_string());
    }
    Ok(out)
}

fn load_average() -> Option<String> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> anyhow::Result<ExitCode> {
    let command = format!("cargo {}", args.join(" "));
    let a = Args::parse_from(args);
    let targets: Vec<&Target> = if a.target == "all" {
        TARGETS.iter().collect()
    } else {
        match fuzz_targets::target(&a.target) {
            Some(t) => vec![t],
            None => {
                let names: Vec<&str> = TARGETS.iter().map(|t| t.name).collect();
                eprintln!(
                    "--target {}: unknown (one of {} or all)",
                    a.target,
                    names.join(", ")
                );
                return Ok(ExitCode::from(2));
            }
        }
    };
    if !(a.seconds.is_finite() && a.seconds > 0.0) {
        eprintln!("--seconds {}: must be a positive number", a.seconds);
        return Ok(ExitCode::from(2));
    }
    let crash_dir = a
        .crash_dir
        .clone()
        .unwrap_or_else(fuzz_targets::crashers_dir);
    // Panics are expected findings: record where, print nothing.
    let last_panic = Arc::new(Mutex::new(String::new()));
    let hook_slot = Arc::clone(&last_panic);
    let old_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if let (Some(l), Ok(mut slot)) = (info.location(), hook_slot.lock()) {
            *slot = l.to_string();
        }
    }));
    let load_before = load_average();
    let started = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let budget = Duration::from_secs_f64(a.seconds / targets.len() as f64);
    let t0 = Instant::now();
    let mut rows = Vec::new();
    let (mut total_execs, mut total_panics, mut total_failures) = (0u64, 0u64, 0u64);
    for t in &targets {
        // Per-target stream: the same with `--target NAME` as within `all`.
        let seed = a.seed ^ fuzz_targets::fnv1a(t.name.as_bytes());
        let ts = Instant::now();
        let stats = fuzz_target(t, &a, seed, budget, &last_panic);
        let secs = ts.elapsed().as_secs_f64();
        let crashers = keep_crashers(&crash_dir, t, &stats)?;
        let panics = stats.count(Some("panic"));
        let failures = stats.count(None);
        total_execs += stats.execs;
        total_panics += panics;
        total_failures += failures;
        let mut top: Vec<(&String, &u64)> = stats.kinds.iter().collect();
        top.sort_by(|x, y| y.1.cmp(x.1).then(x.0.cmp(y.0)));
        let top: BTreeMap<&String, &u64> = top.into_iter().take(8).collect();
        let messages: Vec<String> = stats
            .failures
            .iter()
            .take(20)
            .map(|((kind, msg), (n, _))| format!("{kind} ×{n}: {msg}"))
            .collect();
        eprintln!(
            "fuzz {:<9} {:>8} execs ({:.0}/s), {} accepted, {} error kinds, {} failures",
            t.name,
            stats.execs,
            stats.execs as f64 / secs.max(1e-9),
            stats.accepted,
            stats.kinds.len(),
            failures
        );
        rows.push(json!({
            "target": t.name,
            "parser": t.about,
            "seed": seed,
            "execs": stats.execs,
            "seconds": secs,
            "execs_per_second": stats.execs as f64 / secs.max(1e-9),
            "accepted": stats.accepted,
            "rejected": stats.rejected,
            "error_kinds": stats.kinds.len(),
            "top_error_kinds": top,
            "panics": panics,
            "contract_failures": failures,
            "failures": messages,
            "crashers": crashers,
            "max_rss_growth_bytes": stats.max_rss_growth,
            "max_input_len": stats.max_input_len,
            "slowest_exec_seconds": stats.slowest.as_secs_f64(),
        }));
        let _ = std::io::stderr().flush();
    }
    std::panic::set_hook(old_hook);
    let summary = json!({
        "command": command,
        "seed": a.seed,
        "date": crate::protocol::provenance::utc(started),
        "unix_seconds": started,
        "load_average_before": load_before,
        "load_average_after": load_average(),
        "budget_seconds": a.seconds,
        "execs_per_target": a.execs,
        "seconds": t0.elapsed().as_secs_f64(),
        "memory_check": Memory::new().label(),
        "max_rss_growth_bound_bytes": a.max_rss_mib << 20,
        "targets": rows,
        "total_execs": total_execs,
        "total_panics": total_panics,
        "contract_failures": total_failures,
    });
    crate::print_stdout_line(&serde_json::to_string_pretty(&summary)?)?;
    Ok(if total_failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
