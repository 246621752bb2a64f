//! `adjmap validate MESH... [--fix [-o DIR]]`: the mesh-io validation report;
//! `--fix` removes degenerate and duplicate faces, merges duplicate vertices,
//! drops unreferenced vertices, writes `<stem>.clean.<ext>` and the vertex
//! re-indexing `<stem>.reindex.txt` (line `i`: new index of old vertex `i`,
//! or `-1` if removed).
//!
//! Exit code 0 when every mesh is clean (after `--fix`), 1 otherwise.

use anyhow::{Context, Result};
use mesh_io::clean;
use mesh_io::{Reindex, TriMesh};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::args::{Cli, ValidateArgs};

/// One cleaning step of mesh-io.
type CleanStep = fn(&TriMesh) -> (TriMesh, Reindex);

fn fix(mesh: &TriMesh) -> (TriMesh, Reindex) {
    let steps: [CleanStep; 4] = [
        clean::drop_degenerate_faces,
        clean::remove_duplicate_faces,
        clean::merge_duplicate_vertices,
        clean::drop_unreferenced_vertices,
    ];
    let mut m = mesh.clone();
    let mut r = Reindex::identity(mesh.n_vertices());
    for s in steps {
        let (m2, r2) = s(&m);
        r = r.then(&r2);
        m = m2;
    }
    (m, r)
}

fn clean_paths(path: &Path, out: Option<&PathBuf>) -> (PathBuf, PathBuf) {
    let dir = out
        .cloned()
        .unwrap_or_else(|| path.parent().map(Path::to_path_buf).unwrap_or_default());
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "mesh".into());
    let ext = path
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "off".into());
    (
        dir.join(format!("{stem}.clean.{ext}")),
        dir.join(format!("{stem}.reindex.txt")),
    )
}

/// Runs `adjmap validate`.
pub fn run(cli: &Cli, a: &ValidateArgs) -> Result<ExitCode> {
    let mut all_ok = true;
    let mut reports = Vec::new();
    for path in &a.meshes {
        let mesh = mesh_io::read_mesh(path).context("cannot read mesh")?;
        let r = mesh_io::validate(&mesh);
        let problems = r.problems();
        let mut entry =
            json!({ "mesh": path.display().to_string(), "report": r, "problems": problems });
        if !cli.json {
            println!(
                "{}: {} vertices, {} faces, {} components, {} boundary loops, genus {}",
                path.display(),
                r.n_vertices,
                r.n_faces,
                r.components.len(),
                r.boundary_loops.len(),
                r.genus
                    .map(|g| g.to_string())
                    .unwrap_or_else(|| "n/a".into())
            );
            if problems.is_empty() {
                println!("  ok");
            }
            for p in &problems {
                println!("  problem: {p}");
            }
        }
        let mut ok = problems.is_empty();
        if a.fix && !ok {
            let (m, re) = fix(&mesh);
            let (mp, rp) = clean_paths(path, a.out.as_ref());
            if let Some(d) = mp.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(d)
                    .with_context(|| format!("{}: cannot create directory", d.display()))?;
            }
            mesh_io::write_mesh(&mp, &m)
                .with_context(|| format!("{}: cannot write cleaned mesh", mp.display()))?;
            let text: String = re
                .new_index
                .iter()
                .map(|o| o.map(|i| i as i64).unwrap_or(-1).to_string() + "\n")
                .collect();
            std::fs::write(&rp, text)
                .with_context(|| format!("{}: cannot write re-indexing", rp.display()))?;
            let after = mesh_io::validate(&m).problems();
            ok = after.is_empty();
            if !cli.json {
                println!("  wrote {} and {}", mp.display(), rp.display());
                for p in &after {
                    println!("  still: {p} (not fixable automatically)");
                }
            }
            entry["fixed"] = json!({ "mesh": mp.display().to_string(), "reindex": rp.display().to_string(), "remaining_problems": after });
        } else if !ok && !cli.json {
            println!(
                "  run `adjmap validate --fix {}` to write a cleaned copy",
                path.display()
            );
        }
        all_ok &= ok;
        reports.push(entry);
    }
    if cli.json {
        println!("{}", json!({ "meshes": reports, "ok": all_ok }));
    }
    Ok(if all_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
