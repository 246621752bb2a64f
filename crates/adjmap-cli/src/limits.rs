//! Resource limits of the `adjmap` CLI, checked before any work starts
//! (documented in docs/CLI.md, "Limits").
//!
//! A request outside a limit that does not depend on the input files is a
//! usage error ([`UsageError`], exit 2, naming the option and the allowed
//! range); one that depends on an input (k above a mesh's vertex count) is
//! bad input (exit 1, naming the file and the option).

use std::fmt;

/// A usage error: a bad option value or combination. `main` prints it and
/// exits with code 2 (like clap's own errors).
#[derive(Debug)]
pub struct UsageError(pub String);

impl fmt::Display for UsageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Returns a [`UsageError`] as `anyhow::Error`.
macro_rules! usage {
    ($($t:tt)*) => {
        return Err(anyhow::Error::new($crate::limits::UsageError(format!($($t)*))))
    };
}
pub(crate) use usage;

/// Largest `render --size` (pixels per side).
pub const MAX_RENDER_SIZE: u32 = 16_384;

/// Largest `--k-init` of `--method standard`, `ergb16`, `paper-adjoint`
/// (measured on the 1380-vertex fixtures, 2 shared cores: 2.3 s, 5.4 s and
/// 0.4 s at 80; the cost of the fits grows like k⁴ and does not depend on
/// the vertex count).
pub const MAX_K_INIT: usize = 80;

/// Largest `--k-init` of `--method adjoint` (the default): its six coupled
/// fits solve `2·k_init²` unknowns with a dense Cholesky factorisation
/// (cost `(2k²)³/3`, memory `(2k²)²` doubles): 5 s and 270 MB at 40, 16 s
/// and 600 MB at 50, 170 s and 3.8 GB at 80 (the library's own limit,
/// `coupled_solve::MAX_DENSE_UNKNOWNS` = 12 800 unknowns).
pub const MAX_K_INIT_ADJOINT: usize = 40;
const _: () = assert!(2 * MAX_K_INIT * MAX_K_INIT <= coupled_solve::MAX_DENSE_UNKNOWNS);

/// Largest `--k-final` and `basis -k`: eigenpairs of the Laplace–Beltrami
/// basis (dense ZoomOut steps and the eigensolver grow like k²–k³).
pub const MAX_K: usize = 500;

/// Largest number of landmark pairs (`match --landmarks`). Each pair adds
/// wave-kernel-map descriptors; fmap-core caps their total column count
/// (`fmap_core::pipeline::MAX_LANDMARK_DESCRIPTOR_COLUMNS`), so memory stays
/// linear in the vertex count.
pub const MAX_LANDMARKS: usize = 100;

/// Memory the process may plan to use for one large buffer: `MemAvailable`
/// from `/proc/meminfo` (Linux), else 4 GiB; `ADJMAP_MEMORY_BUDGET` (bytes)
/// overrides it.
pub fn memory_budget() -> u64 {
    if let Some(b) = std::env::var("ADJMAP_MEMORY_BUDGET")
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
    {
        return b;
    }
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map(|kb| kb * 1024)
        .unwrap_or(4 << 30)
}

/// Checks `--size` of a rendering against [`MAX_RENDER_SIZE`] and the
/// memory estimate of the renderer (`viz::render::render_memory_estimate`).
pub fn check_render_size(size: u32, supersample: u32) -> anyhow::Result<()> {
    if size == 0 || size > MAX_RENDER_SIZE {
        usage!("--size {size}: must be in 1..={MAX_RENDER_SIZE} pixels");
    }
    let need = viz::render::render_memory_estimate(size, size, supersample);
    let budget = memory_budget();
    if need > budget {
        usage!(
            "--size {size}: rendering needs about {} of memory but only {} is available; use a smaller --size",
            human_bytes(need),
            human_bytes(budget)
        );
    }
    Ok(())
}

/// `1.5 GiB`-style size.
pub fn human_bytes(b: u64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = b as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < units.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{b} B")
    } else {
        format!("{v:.1} {}", units[u])
    }
}

/// The number of worker threads actually used: `requested` clamped to the
/// machine's available parallelism, with a warning on stderr when clamped
/// (more rayon threads than cores only add contention: `--threads 8` on 2
/// cores was 10–30× slower than 1). `requested = 0` is a usage error.
pub fn clamp_threads(requested: usize, quiet: bool) -> anyhow::Result<usize> {
    if requested == 0 {
        usage!("--threads 0: must be at least 1");
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if requested > cores {
        if !quiet {
            eprintln!(
                "warning: --threads {requested}: this machine has {cores} cores available; using {cores}"
            );
        }
        return Ok(cores);
    }
    Ok(requested)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_size_limits_are_usage_errors() {
        for s in [0, MAX_RENDER_SIZE + 1, u32::MAX] {
            let e = check_render_size(s, 2).unwrap_err();
            assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
            assert!(e.to_string().contains("--size"), "{e}");
        }
        assert!(check_render_size(512, 2).is_ok());
    }

    #[test]
    fn threads_are_clamped_to_the_machine() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(clamp_threads(1, true).unwrap(), 1);
        assert_eq!(clamp_threads(100_000, true).unwrap(), cores);
        assert!(clamp_threads(0, true).is_err());
    }

    #[test]
    fn human_bytes_units() {
        assert_eq!(human_bytes(12), "12 B");
        assert_eq!(human_bytes(3 << 30), "3.0 GiB");
    }
}
