//! `cargo xtask`: project automation (fixtures, validation, benchmark protocols).
//!
//! Each subcommand lives in its own module and parses its own arguments.
//! Run `cargo xtask help` for the list.

use std::process::ExitCode;

mod bench_consistency;
mod bench_eigs;
mod bench_eval;
mod bench_invariance;
mod bench_match;
mod bench_recovery;
mod bench_scale;
mod docs_check;
mod fixtures;
mod fuzz;
mod merge_reports;
mod protocol;
mod reproduce;
mod tune_matcher;
mod validate;
mod variants;

type Cmd = fn(Vec<String>) -> anyhow::Result<ExitCode>;

const COMMANDS: &[(&str, &str, Cmd)] = &[
    (
        "validate",
        "load and validate every mesh under the given paths",
        validate::run,
    ),
    (
        "bench-eigs",
        "time the Laplace-Beltrami eigensolver, print JSON",
        bench_eigs::run,
    ),
    (
        "fixtures",
        "regenerate the synthetic fixtures in fixtures/",
        fixtures::run,
    ),
    (
        "bench-consistency",
        "Algorithm 1 highlight functions, pictures and cycle errors (Figures 4, 6, 7)",
        bench_consistency::run,
    ),
    (
        "bench-faust",
        "map estimation protocol on FAUST-style data (Figures 1, 3, 10)",
        bench_match::faust,
    ),
    (
        "bench-scape",
        "map estimation protocol on SCAPE-style data (Figure 11)",
        bench_match::scape,
    ),
    (
        "bench-tosca",
        "map estimation protocol on TOSCA-style data (Figure 12)",
        bench_match::tosca,
    ),
    (
        "bench-recovery",
        "pointwise recovery: NN vs RMC15 vs change of basis (Figures 5, 8, 9)",
        bench_recovery::run,
    ),
    (
        "bench-eval",
        "time the exact-geodesic evaluation of good, random and flipped maps, print JSON",
        bench_eval::run,
    ),
    (
        "bench-scale",
        "default pipeline on a pair subdivided to a given size, print JSON",
        bench_scale::run,
    ),
    (
        "reproduce",
        "every protocol on the fixtures (--fast: tiny ones; + --faust/--scape/--tosca DIR), judge the paper's claims",
        reproduce::run,
    ),
    (
        "docs-check",
        "the docs' generated blocks match their reports in docs/reports (--fresh DIR: and a fresh fast run)",
        docs_check::run,
    ),
    (
        "variants",
        "write unseen variants of a dataset (remesh, rotate, scale, noise, ...) with transported ground truth",
        variants::run,
    ),
    (
        "bench-invariance",
        "default matcher on original vs variant pairs: error changes, print/write JSON",
        bench_invariance::run,
    ),
    (
        "tune-matcher",
        "every candidate of the default matcher with its scores and true error (JSON lines)",
        tune_matcher::run,
    ),
    (
        "fuzz",
        "fuzz every input parser for --seconds N (stable, in-process), print JSON",
        fuzz::run,
    ),
    (
        "merge-reports",
        "combine --shard reports into one",
        merge_reports::run,
    ),
];

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let Some(cmd) = (!args.is_empty()).then(|| args.remove(0)) else {
        usage();
        return ExitCode::from(2);
    };
    match COMMANDS.iter().find(|(name, _, _)| *name == cmd) {
        Some((name, _, run)) => {
            // clap-style: argv[0] is the subcommand name.
            args.insert(0, format!("xtask {name}"));
            match run(args) {
                Ok(code) => code,
                Err(e) => {
                    eprintln!("error: {}", mesh_io::error_report(e.as_ref()));
                    ExitCode::FAILURE
                }
            }
        }
        None => {
            if cmd != "help" && cmd != "--help" {
                eprintln!("unknown command `{cmd}`");
            }
            usage();
            ExitCode::from(2)
        }
    }
}

fn usage() {
    eprintln!("usage: cargo xtask <command> [args]\n\ncommands:");
    for (name, help, _) in COMMANDS {
        eprintln!("  {name:<14} {help}");
    }
}

/// Writes one line to stdout. A closed pipe (`xtask bench-eigs … | head`)
/// ends the output quietly instead of panicking like `println!`.
pub(crate) fn print_stdout_line(line: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{line}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}
