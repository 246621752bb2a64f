//! `cargo xtask fixtures` (not implemented yet).

use std::process::ExitCode;

/// Entry point; `args[0]` is the command name.
pub fn run(_args: Vec<String>) -> anyhow::Result<ExitCode> {
    anyhow::bail!("not implemented yet")
}
