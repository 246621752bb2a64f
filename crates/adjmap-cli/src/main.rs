//! `adjmap`: shape correspondence from the command line with functional maps
//! and their adjoints (Huang & Ovsjanikov, SGP 2017).
//!
//! Scope: the user-facing binary — loading and validating meshes, cached
//! Laplace–Beltrami bases, map estimation (`standard`, `ergb16`, the paper's
//! `adjoint`), refinement (ZoomOut, ICP), pointwise recovery, evaluation,
//! transfer, rendering and Algorithm 1 (highlighting deformations).
//! Non-scope: numerics (all in the library crates).
//!
//! Exit codes: `0` success, `1` bad input (unreadable/invalid files, size
//! mismatches, numerical failure), `2` usage error (clap, or an option
//! outside its limit: [`limits::UsageError`]). A closed stdout (`adjmap eval
//! --json | head`) ends the command quietly with `0`: every output file is
//! committed before anything is printed. See `docs/CLI.md`.

/// `println!` that returns an error instead of panicking when stdout is
/// closed (broken pipe) or fails; use inside functions returning
/// `anyhow::Result`.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($t)*).map_err(crate::common::stdout_error)?
    }};
}

mod args;
mod cmd;
mod common;
mod limits;
mod output;
mod progress;
mod segment_colors;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut cli = args::Cli::parse();
    let requested = cli
        .threads_arg
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let threads = limits::clamp_threads(requested, cli.quiet)
        .and_then(|n| common::init_threads(n).map(|()| n));
    match threads {
        Ok(n) => cli.threads = n,
        Err(e) => return report(&e),
    }
    // faer's high-level decompositions (`.qr()`, `.svd()`, `.llt()` on
    // k × k matrices) default to the whole rayon pool, which makes their
    // rounding depend on the thread count; the explicit `Par` of the heavy
    // kernels is what `--threads` controls. Sequential here keeps every
    // output byte identical for every `--threads` (tests/threads.rs).
    faer::set_global_parallelism(faer::Par::Seq);
    let result = match &cli.command {
        args::Command::Match(a) => cmd::matching::run(&cli, a),
        args::Command::Batch(a) => cmd::batch::run(&cli, a),
        args::Command::Eval(a) => cmd::eval::run(&cli, a),
        args::Command::Transfer(a) => cmd::transfer::run(&cli, a),
        args::Command::Render(a) => cmd::render::run(&cli, a),
        args::Command::Highlight(a) => cmd::highlight::run(&cli, a),
        args::Command::Basis(a) => cmd::basis::run(&cli, a),
        args::Command::Validate(a) => cmd::validate::run(&cli, a),
    };
    match result {
        Ok(code) => code,
        Err(e) => report(&e),
    }
}

/// Prints `e` on stderr and picks the exit code: 2 for a usage error, 0 for
/// a closed stdout (the reader went away; the outputs are complete), 1 for
/// everything else.
fn report(e: &anyhow::Error) -> ExitCode {
    if common::is_broken_pipe(e) {
        return ExitCode::SUCCESS;
    }
    eprintln!("error: {}", mesh_io::error_report(e.as_ref()));
    if e.downcast_ref::<limits::UsageError>().is_some() {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}
