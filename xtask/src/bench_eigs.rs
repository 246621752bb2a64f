//! `cargo xtask bench-eigs`: time the Laplace–Beltrami eigensolver and print
//! one JSON object on stdout.
//!
//! ```text
//! cargo xtask bench-eigs --mesh FILE|sphere:N --k K [--mass lumped|voronoi|fem]
//!     [--threads N] [--export-npy DIR] [--scipy]
//! ```
//! `seconds` is the wall time of `spectral_basis::eigsh` (factorisation,
//! iteration and the final residual/orthonormality checks), excluding mesh
//! loading and the assembly of `W` and `A` (reported as `assembly_seconds`),
//! which matches what `scripts/scipy_eigs.py` times for scipy's `eigsh`.
//! `--export-npy DIR` writes `W` (COO triplets) and `A` for the scipy
//! script; `--scipy` additionally runs that script (python from
//! `$SCIPY_PYTHON`, default `target/scipy-venv/bin/python`) and embeds its
//! JSON under `"scipy"`.

use anyhow::{bail, Context};
use clap::Parser;
use faer::sparse::SparseColMat;
use faer::Par;
use mesh_io::TriMesh;
use serde_json::json;
use spectral_basis::{eigsh, BasisOptions, MassRef};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser, Debug)]
#[command(about = "time the Laplace-Beltrami eigensolver, print JSON")]
struct Args {
    /// Mesh file (any format `mesh_io::read_mesh` reads) or `sphere:N` for
    /// an icosphere with about N vertices.
    #[arg(long)]
    mesh: String,
    /// Number of eigenpairs.
    #[arg(long)]
    k: usize,
    /// Mass matrix: lumped (default), voronoi or fem.
    #[arg(long, default_value = "lumped")]
    mass: String,
    /// Threads for faer (1 = sequential).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Relative residual tolerance.
    #[arg(long, default_value_t = 1e-10)]
    tol: f64,
    /// Block size (default: automatic, see `BasisOptions::block_size`).
    #[arg(long)]
    block: Option<usize>,
    /// Krylov basis size (default 2k+32).
    #[arg(long)]
    ncv: Option<usize>,
    /// Absolute shift sigma (default: -0.01/area).
    #[arg(long, allow_hyphen_values = true)]
    sigma: Option<f64>,
    /// Write W and A as .npy files into this directory.
    #[arg(long)]
    export_npy: Option<PathBuf>,
    /// Also run scripts/scipy_eigs.py on the exported matrices.
    #[arg(long)]
    scipy: bool,
    /// Shift passed to scipy's eigsh (pyFM's default).
    #[arg(long, default_value_t = -0.01, allow_hyphen_values = true)]
    scipy_sigma: f64,
    /// Skip the final polishing step.
    #[arg(long)]
    no_polish: bool,
    /// Omit the eigenvalue list from the JSON.
    #[arg(long)]
    no_eigenvalues: bool,
}

fn load_mesh(spec: &str) -> anyhow::Result<TriMesh> {
    if let Some(n) = spec.strip_prefix("sphere:") {
        let n: usize = n.parse().context("sphere:N needs an integer N")?;
        // icosphere level L has 10·4^L + 2 vertices; pick the closest.
        let level = (0..=9u32)
            .min_by_key(|&l| (10usize * 4usize.pow(l) + 2).abs_diff(n))
            .unwrap_or(0);
        return Ok(mesh_gen::icosphere(level));
    }
    // mesh-io errors name the file.
    mesh_io::read_mesh(spec).context("reading the mesh")
}

/// Writes a 1-D little-endian `.npy` array (`descr` e.g. `<f8`, `<i8`).
fn write_npy(path: &Path, descr: &str, len: usize, bytes: &[u8]) -> anyhow::Result<()> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({len},), }}");
    let total = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - total % 64) % 64));
    header.push('\n');
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    f.write_all(b"\x93NUMPY\x01\x00")?;
    f.write_all(&(header.len() as u16).to_le_bytes())?;
    f.write_all(header.as_bytes())?;
    f.write_all(bytes)?;
    Ok(())
}

fn write_coo(dir: &Path, name: &str, m: &SparseColMat<usize, f64>) -> anyhow::Result<()> {
    let (mut r, mut c, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..m.ncols() {
        for (i, x) in m
            .symbolic()
            .row_idx_of_col_raw(j)
            .iter()
            .zip(m.val_of_col(j))
        {
            r.extend_from_slice(&(*i as i64).to_le_bytes());
            c.extend_from_slice(&(j as i64).to_le_bytes());
            v.extend_from_slice(&x.to_le_bytes());
        }
    }
    let nnz = v.len() / 8;
    write_npy(&dir.join(format!("{name}_rows.npy")), "<i8", nnz, &r)?;
    write_npy(&dir.join(format!("{name}_cols.npy")), "<i8", nnz, &c)?;
    write_npy(&dir.join(format!("{name}_vals.npy")), "<f8", nnz, &v)?;
    Ok(())
}

/// Peak resident set size of this process so far (Linux `VmHWM`), in MiB.
fn peak_rss_mb() -> Option<f64> {
    crate::protocol::report::peak_memory_bytes().map(|b| b as f64 / (1024.0 * 1024.0))
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> anyhow::Result<ExitCode> {
    let args = Args::parse_from(args);
    let mesh = load_mesh(&args.mesh)?;
    let par = if args.threads > 1 {
        Par::rayon(args.threads)
    } else {
        Par::Seq
    };
    let t_asm = Instant::now();
    let w = dec_operators::cotan_laplacian(&mesh);
    let lumped;
    let a = match args.mass.as_str() {
        "lumped" => {
            lumped = dec_operators::lumped_mass(&mesh);
            MassRef::Diagonal(&lumped)
        }
        "voronoi" | "fem" => bail!(
            "--mass {}: dec_operators does not provide this mass matrix yet",
            args.mass
        ),
        other => bail!("unknown --mass {other} (lumped|voronoi|fem)"),
    };
    let assembly_seconds = t_asm.elapsed().as_secs_f64();
    let mut opts = BasisOptions::default();
    opts.tol = args.tol;
    opts.block_size = args.block;
    opts.ncv = args.ncv;
    opts.par = par;
    opts.polish = !args.no_polish;
    if let Some(s) = args.sigma {
        opts.shift = spectral_basis::ShiftRule::Absolute(s);
    }
    let t0 = Instant::now();
    let res = eigsh(&w, a, args.k, &opts)?;
    let seconds = t0.elapsed().as_secs_f64();
    let peak_rss_mb = peak_rss_mb();

    let export_dir = match (&args.export_npy, args.scipy) {
        (Some(d), _) => Some(d.clone()),
        (None, true) => {
            Some(std::env::temp_dir().join(format!("bench-eigs-{}", std::process::id())))
        }
        (None, false) => None,
    };
    if let Some(dir) = &export_dir {
        std::fs::create_dir_all(dir)?;
        write_coo(dir, "W", &w)?;
        let MassRef::Diagonal(d) = a else {
            unreachable!("only lumped mass is wired")
        };
        let bytes: Vec<u8> = d.iter().flat_map(|x| x.to_le_bytes()).collect();
        write_npy(&dir.join("A_diag.npy"), "<f8", d.len(), &bytes)?;
        // Our eigenvectors for subspace comparison (column-major n×k, f8).
        let mut vb = Vec::with_capacity(8 * res.vectors.nrows() * res.vectors.ncols());
        for j in 0..res.vectors.ncols() {
            for x in res.vectors.col_as_slice(j) {
                vb.extend_from_slice(&x.to_le_bytes());
            }
        }
        write_npy(&dir.join("ours_vectors.npy"), "<f8", vb.len() / 8, &vb)?;
        let eb: Vec<u8> = res
            .eigenvalues
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        write_npy(
            &dir.join("ours_eigenvalues.npy"),
            "<f8",
            res.eigenvalues.len(),
            &eb,
        )?;
    }
    let scipy = if args.scipy {
        let py =
            std::env::var("SCIPY_PYTHON").unwrap_or_else(|_| "target/scipy-venv/bin/python".into());
        let dir = export_dir.as_ref().expect("set above");
        let out = std::process::Command::new(&py)
            .arg("scripts/scipy_eigs.py")
            .arg(dir)
            .arg(args.k.to_string())
            .arg(args.scipy_sigma.to_string())
            .output()
            .with_context(|| format!("running {py} scripts/scipy_eigs.py"))?;
        if !out.status.success() {
            bail!(
                "scipy_eigs.py failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).context("scipy JSON")?;
        if args.export_npy.is_none() {
            let _ = std::fs::remove_dir_all(dir);
        }
        Some(v)
    } else {
        None
    };
    let r = &res.report;
    let mut obj = json!({
        "mesh": args.mesh,
        "n_vertices": mesh.n_vertices(),
        "k": args.k,
        "mass": args.mass,
        "threads": args.threads,
        "seconds": seconds,
        "peak_rss_mb": peak_rss_mb,
        "assembly_seconds": assembly_seconds,
        "factorization_seconds": r.factorization_seconds,
        "iteration_seconds": r.iteration_seconds,
        "polish_seconds": r.polish_seconds,
        "solve_seconds": r.solve_seconds,
        "orthogonalization_seconds": r.orthogonalization_seconds,
        "rayleigh_ritz_seconds": r.rayleigh_ritz_seconds,
        "restart_seconds": r.restart_seconds,
        "max_residual": r.max_residual,
        "max_relative_residual": r.max_relative_residual,
        "orthonormality_error": r.orthonormality_error,
        "sigma": r.sigma,
        "method": r.method,
        "restarts": r.restarts,
        "iterations": r.iterations,
        "n_solves": r.n_solves,
        "block_size": r.block_size,
        "ncv": r.ncv,
        "near_zero_eigenvalues": r.near_zero_eigenvalues,
        "warnings": r.warnings,
    });
    if !args.no_eigenvalues {
        obj["eigenvalues"] = json!(res.eigenvalues);
    }
    if let Some(s) = scipy {
        obj["scipy"] = s;
    }
    crate::print_stdout_line(&serde_json::to_string(&obj)?)?;
    Ok(ExitCode::SUCCESS)
}
