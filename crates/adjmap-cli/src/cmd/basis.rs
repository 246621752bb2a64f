//! `adjmap basis MESH -k K`: compute (or load from the cache) the first `k`
//! Laplace–Beltrami eigenpairs and print the spectrum report.

use anyhow::Result;
use serde_json::json;
use std::process::ExitCode;

use crate::args::{BasisArgs, Cli};
use crate::common;

/// Runs `adjmap basis`.
pub fn run(cli: &Cli, a: &BasisArgs) -> Result<ExitCode> {
    let clock = std::time::Instant::now();
    if a.k == 0 || a.k > crate::limits::MAX_K {
        crate::limits::usage!("-k {}: must be in 1..={}", a.k, crate::limits::MAX_K);
    }
    let shape = common::load_shape(&a.mesh, a.laplacian, a.cloud_smoothing, cli.quiet)?;
    let mesh = &shape.mesh;
    let pb = common::spinner(
        cli,
        format!("eigenbasis of {} (k = {})", a.mesh.display(), a.k),
    );
    let (b, rep) = common::basis(cli, &shape, &a.mesh, a.k)?;
    pb.finish_and_clear();
    let seconds = clock.elapsed().as_secs_f64();
    if cli.json {
        outln!(
            "{}",
            json!({ "mesh": a.mesh.display().to_string(), "n_vertices": mesh.n_vertices(), "k": b.k(),
                "laplacian": shape.laplacian_name(),
                "eigenvalues": b.eigenvalues, "report": rep, "seconds": seconds,
                "cache_dir": (!cli.no_cache).then(|| common::cache_dir(cli).display().to_string()) })
        );
    } else {
        outln!(
            "{}: {} vertices, k = {} ({} Laplacian, {}{})",
            a.mesh.display(),
            mesh.n_vertices(),
            b.k(),
            shape.laplacian_name(),
            rep.method,
            if rep.from_cache { ", from cache" } else { "" }
        );
        outln!(
            "max residual {:.2e} (relative {:.2e}, tolerance {:.0e}{}), near-zero eigenvalues {}",
            rep.max_residual,
            rep.max_relative_residual,
            rep.tol,
            if rep.tolerance_met {
                " met"
            } else {
                " not met: see warnings"
            },
            rep.near_zero_eigenvalues
        );
        for (i, l) in b.eigenvalues.iter().enumerate() {
            outln!("lambda_{i:<3} {l:.6e}");
        }
        outln!("{seconds:.2} s");
    }
    Ok(ExitCode::SUCCESS)
}
