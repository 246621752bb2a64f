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
//! mismatches, numerical failure), `2` usage error (clap). See `docs/CLI.md`.

mod args;
mod cmd;
mod common;
mod output;
mod segment_colors;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    if let Err(e) = common::init_threads(cli.threads) {
        eprintln!("error: {}", mesh_io::error_report(e.as_ref()));
        return ExitCode::from(2);
    }
    let result = match &cli.command {
        args::Command::Match(a) => cmd::matching::run(&cli, a),
        args::Command::Eval(a) => cmd::eval::run(&cli, a),
        args::Command::Transfer(a) => cmd::transfer::run(&cli, a),
        args::Command::Render(a) => cmd::render::run(&cli, a),
        args::Command::Highlight(a) => cmd::highlight::run(&cli, a),
        args::Command::Basis(a) => cmd::basis::run(&cli, a),
        args::Command::Validate(a) => cmd::validate::run(&cli, a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", mesh_io::error_report(e.as_ref()));
            ExitCode::from(1)
        }
    }
}
