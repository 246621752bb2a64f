//! `cargo xtask validate PATH...`: load and validate every mesh file.
//!
//! Files or folders (searched recursively, symlinked folders not followed)
//! are scanned for `off/obj/ply/gltf/glb` files (any case). One line per
//! file: `ok    <path>  <summary>` or `error <path>  <reason>`; the summary is
//! `mesh_io::ValidationReport`'s one-line `Display` (counts, area, topology,
//! problems). Exit status 0 only when every file loaded; findings such as
//! boundaries, several components or degenerate faces are still `ok`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use mesh_io::{MeshFormat, ReadOptions};

#[derive(Parser, Debug)]
#[command(about = "load and validate every mesh under the given paths")]
struct Args {
    /// Mesh files or folders (recursive).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Print one JSON object per file (path, ok, error, report) instead of text.
    #[arg(long)]
    json: bool,
    /// Treat NaN/inf coordinates as load errors.
    #[arg(long)]
    strict: bool,
}

fn collect(path: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let meta = std::fs::symlink_metadata(path)?;
    if meta.is_dir() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(path)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for e in entries {
            collect(&e, out)?;
        }
    } else if MeshFormat::from_path(path).is_ok() {
        out.push(path.to_path_buf());
    }
    Ok(())
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> anyhow::Result<ExitCode> {
    let args = Args::parse_from(args);
    let mut files = Vec::new();
    for p in &args.paths {
        if std::fs::symlink_metadata(p).is_ok_and(|m| m.is_file()) {
            files.push(p.clone()); // explicit files are checked whatever their extension
        } else {
            collect(p, &mut files).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        }
    }
    let opts = if args.strict {
        ReadOptions::strict()
    } else {
        ReadOptions::default()
    };
    let (mut ok, mut bad) = (0usize, 0usize);
    for f in &files {
        let res = MeshFormat::from_path(f).and_then(|fmt| mesh_io::read_mesh_with(f, fmt, opts));
        match res {
            Ok(mesh) => {
                ok += 1;
                let report = mesh_io::validate(&mesh);
                if args.json {
                    let v = serde_json::json!({"path": f, "ok": true, "report": report});
                    println!("{v}");
                } else {
                    println!("ok    {}  {report}", f.display());
                }
            }
            Err(e) => {
                bad += 1;
                if args.json {
                    let v = serde_json::json!({"path": f, "ok": false, "error": e.to_string()});
                    println!("{v}");
                } else {
                    println!("error {}  {e}", f.display());
                }
            }
        }
    }
    eprintln!("{} mesh files: {ok} ok, {bad} errors", files.len());
    Ok(if bad == 0 && !files.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
