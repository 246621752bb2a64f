//! `cargo xtask merge-reports OUT SHARD...`: combine the reports of
//! `--shard i/n` runs into one report (re-aggregated from per-pair results).

use crate::protocol::report::{merge, write_report, Report};
use anyhow::{Context, Result};
use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(about = "Merge shard reports (folders or report.json files) into one report")]
struct Args {
    /// Output folder for the merged report.
    out: PathBuf,
    /// Shard report folders or report.json files.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let args = Args::parse_from(args);
    let mut reports = Vec::new();
    for s in &args.shards {
        let path = if s.is_dir() {
            s.join("report.json")
        } else {
            s.clone()
        };
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let r: Report =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        reports.push(r);
    }
    let merged = merge(reports)?;
    write_report(&merged, &args.out)?;
    eprintln!(
        "merged {} shards, {} pairs → {}",
        args.shards.len(),
        merged.n_pairs,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
