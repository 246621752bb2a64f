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
///
/// Every file is reported, also after an unreadable one (which counts as a
/// problem: exit 1, and an `"error"` entry with `--json`). With `--fix` the
/// cleaned meshes and re-indexings of all inputs are written as one set
/// after the last file was checked; two inputs whose outputs would have the
/// same name are a usage error (exit 2) before anything is read, and a mesh
/// that has no faces left after cleaning is not written.
pub fn run(cli: &Cli, a: &ValidateArgs) -> Result<ExitCode> {
    if a.fix {
        let mut seen = std::collections::HashMap::new();
        for path in &a.meshes {
            let (mp, _) = clean_paths(path, a.out.as_ref());
            if let Some(first) = seen.insert(mp.clone(), path) {
                crate::limits::usage!(
                    "--fix: {} and {} would both be cleaned into {}; fix them in separate runs or with different -o",
                    first.display(),
                    path.display(),
                    mp.display()
                );
            }
        }
    }
    let mut all_ok = true;
    let mut reports = Vec::new();
    let mut set = crate::output::OutputSet::new();
    for path in &a.meshes {
        let mesh = match mesh_io::read_mesh(path).context("cannot read mesh") {
            Ok(m) => m,
            Err(e) => {
                let msg = mesh_io::error_report(e.as_ref());
                if cli.json {
                    reports.push(json!({ "mesh": path.display().to_string(), "error": msg }));
                } else {
                    outln!("{}: unreadable", path.display());
                    outln!("  problem: {msg}");
                }
                all_ok = false;
                continue;
            }
        };
        let r = mesh_io::validate(&mesh);
        let problems = r.problems();
        let mut entry =
            json!({ "mesh": path.display().to_string(), "report": r, "problems": problems });
        if !cli.json {
            outln!(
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
                outln!("  ok");
            }
            for p in &problems {
                outln!("  problem: {p}");
            }
        }
        let mut ok = problems.is_empty();
        if a.fix && !ok && mesh.n_faces() > 0 {
            let (m, re) = fix(&mesh);
            let (mp, rp) = clean_paths(path, a.out.as_ref());
            if m.n_faces() == 0 {
                // Nothing usable is left (every face degenerate: all
                // vertices equal, collinear, or coordinates that underflow):
                // a 0-face "clean" mesh would only fail later.
                if !cli.json {
                    outln!(
                        "  not fixable: all {} faces are degenerate (zero area or repeated index); {} not written",
                        mesh.n_faces(),
                        mp.display()
                    );
                }
                entry["fixed"] = json!({ "mesh": null, "reason": "every face is degenerate; nothing left after cleaning" });
                all_ok = false;
                reports.push(entry);
                continue;
            }
            set.write(&mp, |p| Ok(mesh_io::write_mesh(p, &m)?))?;
            let text: String = re
                .new_index
                .iter()
                .map(|o| o.map(|i| i as i64).unwrap_or(-1).to_string() + "\n")
                .collect();
            set.write_bytes(&rp, text.as_bytes())?;
            let after = mesh_io::validate(&m).problems();
            ok = after.is_empty();
            if !cli.json {
                outln!("  cleaned into {} and {}", mp.display(), rp.display());
                for p in &after {
                    outln!("  still: {p} (not fixable automatically)");
                }
            }
            entry["fixed"] = json!({ "mesh": mp.display().to_string(), "reindex": rp.display().to_string(), "remaining_problems": after });
        } else if !ok && !cli.json {
            if mesh.n_faces() == 0 {
                // cleaning would drop every point: say what takes it instead
                outln!("  a point cloud: `adjmap match`, `basis` and `eval` take it as it is (point-cloud Laplacian)");
            } else {
                outln!(
                    "  run `adjmap validate --fix {}` to write a cleaned copy",
                    path.display()
                );
            }
        }
        all_ok &= ok;
        reports.push(entry);
    }
    set.commit()?;
    if cli.json {
        outln!("{}", json!({ "meshes": reports, "ok": all_ok }));
    }
    Ok(if all_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
