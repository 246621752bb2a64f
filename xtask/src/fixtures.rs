//! `cargo xtask fixtures [--out fixtures] [--size tiny|full] [--check]`:
//! (re)generate the procedural benchmark fixtures of `mesh-gen` in the public
//! dataset layouts, or verify that the files on disk are byte-identical to a
//! fresh generation.
//!
//! Each dataset has one fixed parameterisation per size (so a file never
//! depends on which command wrote it). Without `--size`, the COMMITTED
//! selection is produced: every `tiny` dataset plus `full/faust`. `--size
//! tiny` produces the tiny datasets, `--size full` every full-size dataset
//! (only `full/faust` is committed; the rest is git-ignored, ≈ 25 MB).
//! Layout under `<out>/<size>/` (mirrors `/work/shared/data`):
//!
//! - `faust/tr_reg_XXX.off` — FAUST original layout, identity ground truth
//!   (`XXX = 10·subject + pose`);
//! - `scape/shapes_test/meshNNN.off`, `scape/corres/meshNNN.vts` (SCAPE_a
//!   layout: line `i` = 1-based vertex of `meshNNN.off` matching template
//!   vertex `i`), `scape/corres/meshNNN.sym.vts` (left–right symmetric
//!   ground truth) and `scape/template.off` (the template, like SCAPE_orig);
//! - `tosca/vtx_5k/<class><i>.off`, `tosca/vtx_5k/corres/<class><i>.vts`,
//!   `tosca/vtx_5k/corres/<class><i>.sym.vts`, `tosca/test_pairs.txt`
//!   (TOSCA_r layout; within-class pairs);
//! - `tosca_noniso/vtx_5k/<name>.off`, `tosca_noniso/vtx_5k/corres/<name>.vts`,
//!   `tosca_noniso/test_pairs.txt` (TOSCA_nonIso_r layout; sparse ground
//!   truth between two body proportions);
//! - `spheres/figure4_M.off`, `spheres/figure4_N.off`, `spheres/region_a.txt`
//!   (expansion, left), `spheres/region_b.txt` (contraction, top): one 0/1
//!   value per vertex and line.
//!
//! Coordinates are rounded to 1e-5 (10 µm for metre-scale shapes) before
//! writing, so files are compact and read back exactly.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use clap::{Parser, ValueEnum};
use mesh_gen::Size;
use mesh_io::TriMesh;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SizeArg {
    Tiny,
    Full,
}

#[derive(Parser, Debug)]
#[command(about = "regenerate (or --check) the procedural fixtures in fixtures/")]
struct Args {
    /// Output root.
    #[arg(long, default_value = "fixtures")]
    out: PathBuf,
    /// Only this size (default: the committed set = all tiny datasets + full/faust).
    #[arg(long, value_enum)]
    size: Option<SizeArg>,
    /// Do not write; exit 1 unless every file on disk equals a fresh generation.
    #[arg(long)]
    check: bool,
}

/// Relative path → file bytes, in sorted order.
type Files = BTreeMap<PathBuf, Vec<u8>>;

fn quantize(mesh: &TriMesh) -> TriMesh {
    let q = |x: f64| {
        let r = (x * 1e5).round() / 1e5;
        if r == 0.0 {
            0.0 // no "-0"
        } else {
            r
        }
    };
    TriMesh::new(
        mesh.positions.iter().map(|p| p.map(q)).collect(),
        mesh.faces.clone(),
    )
}

fn off_bytes(mesh: &TriMesh, name: &Path) -> anyhow::Result<Vec<u8>> {
    let mut buf = Vec::new();
    mesh_io::write_off_to(&mut buf, &quantize(mesh), name)
        .with_context(|| format!("encoding {}", name.display()))?;
    Ok(buf)
}

/// 0-based indices → `.vts` text (1-based, one per line), as `mesh_io::write_vts`.
fn vts_bytes(indices: &[u32]) -> Vec<u8> {
    let mut s = String::with_capacity(indices.len() * 6);
    for &i in indices {
        s.push_str(&(i as u64 + 1).to_string());
        s.push('\n');
    }
    s.into_bytes()
}

fn lines_bytes(values: &[f64]) -> Vec<u8> {
    let mut s = String::new();
    for v in values {
        s.push_str(&v.to_string());
        s.push('\n');
    }
    s.into_bytes()
}

fn add_off(files: &mut Files, path: PathBuf, mesh: &TriMesh) -> anyhow::Result<()> {
    let bytes = off_bytes(mesh, &path)?;
    files.insert(path, bytes);
    Ok(())
}

fn pairs_bytes(pairs: &[(String, String)]) -> Vec<u8> {
    let mut s = String::new();
    for (a, b) in pairs {
        s.push_str(&format!("{a}\t{b}\n"));
    }
    s.into_bytes()
}

fn faust(
    files: &mut Files,
    root: &Path,
    size: Size,
    poses: usize,
    subjects: usize,
) -> anyhow::Result<()> {
    for (name, mesh) in mesh_gen::faust_style(poses, subjects, size)? {
        add_off(files, root.join("faust").join(format!("{name}.off")), &mesh)?;
    }
    Ok(())
}

fn scape(files: &mut Files, root: &Path, size: Size, poses: usize) -> anyhow::Result<()> {
    let set = mesh_gen::scape_style(poses, size)?;
    let dir = root.join("scape");
    add_off(files, dir.join("template.off"), &set.template)?;
    for s in &set.shapes {
        add_off(
            files,
            dir.join("shapes_test").join(format!("{}.off", s.name)),
            &s.mesh,
        )?;
        files.insert(
            dir.join("corres").join(format!("{}.vts", s.name)),
            vts_bytes(&s.corres),
        );
        files.insert(
            dir.join("corres").join(format!("{}.sym.vts", s.name)),
            vts_bytes(&s.sym_corres),
        );
    }
    Ok(())
}

fn corresponded(
    files: &mut Files,
    dir: &Path,
    shapes: &[mesh_gen::Corresponded],
) -> anyhow::Result<()> {
    for s in shapes {
        add_off(
            files,
            dir.join("vtx_5k").join(format!("{}.off", s.name)),
            &s.mesh,
        )?;
        files.insert(
            dir.join("vtx_5k")
                .join("corres")
                .join(format!("{}.vts", s.name)),
            vts_bytes(&s.corres),
        );
        files.insert(
            dir.join("vtx_5k")
                .join("corres")
                .join(format!("{}.sym.vts", s.name)),
            vts_bytes(&s.sym_corres),
        );
    }
    Ok(())
}

fn class_of(name: &str) -> &str {
    name.trim_end_matches(|c: char| c.is_ascii_digit() || c == '_')
}

fn tosca(files: &mut Files, root: &Path, size: Size, poses: usize) -> anyhow::Result<()> {
    let set = mesh_gen::tosca_style(poses, size)?;
    let dir = root.join("tosca");
    corresponded(files, &dir, &set.isometric)?;
    let mut pairs = Vec::new();
    for (i, a) in set.isometric.iter().enumerate() {
        for b in &set.isometric[i + 1..] {
            if class_of(&a.name) == class_of(&b.name) {
                pairs.push((a.name.clone(), b.name.clone()));
            }
        }
    }
    files.insert(dir.join("test_pairs.txt"), pairs_bytes(&pairs));
    let dir = root.join("tosca_noniso");
    corresponded(files, &dir, &set.non_isometric)?;
    let mut pairs = Vec::new();
    for a in set
        .non_isometric
        .iter()
        .filter(|s| s.name.starts_with("slim"))
    {
        for b in set
            .non_isometric
            .iter()
            .filter(|s| s.name.starts_with("stocky"))
        {
            pairs.push((a.name.clone(), b.name.clone()));
        }
    }
    files.insert(dir.join("test_pairs.txt"), pairs_bytes(&pairs));
    Ok(())
}

fn spheres(files: &mut Files, root: &Path) -> anyhow::Result<()> {
    let (m, n, a, b) = mesh_gen::figure4_spheres();
    let dir = root.join("spheres");
    add_off(files, dir.join("figure4_M.off"), &m)?;
    add_off(files, dir.join("figure4_N.off"), &n)?;
    files.insert(dir.join("region_a.txt"), lines_bytes(&a));
    files.insert(dir.join("region_b.txt"), lines_bytes(&b));
    Ok(())
}

/// The file set for `--size` (or the committed set), relative to `--out`.
fn generate(size: Option<SizeArg>) -> anyhow::Result<Files> {
    let mut files = Files::new();
    let tiny = Path::new("tiny");
    let full = Path::new("full");
    let t = Instant::now();
    if size != Some(SizeArg::Full) {
        faust(&mut files, tiny, Size::Tiny, 10, 2)?;
        scape(&mut files, tiny, Size::Tiny, 10)?;
        tosca(&mut files, tiny, Size::Tiny, 4)?;
        spheres(&mut files, tiny)?;
    }
    if size != Some(SizeArg::Tiny) {
        faust(&mut files, full, Size::Full, 10, 2)?;
    }
    if size == Some(SizeArg::Full) {
        scape(&mut files, full, Size::Full, 10)?;
        tosca(&mut files, full, Size::Full, 6)?;
        spheres(&mut files, full)?;
    }
    eprintln!("generated {} files in {:.2?}", files.len(), t.elapsed());
    Ok(files)
}

/// Every file below `dir`, relative to `base`.
fn list_files(base: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let full = base.join(dir);
    if !full.is_dir() {
        return Ok(());
    }
    for e in std::fs::read_dir(&full)? {
        let e = e?;
        let rel = dir.join(e.file_name());
        if e.file_type()?.is_dir() {
            list_files(base, &rel, out)?;
        } else {
            out.push(rel);
        }
    }
    Ok(())
}

/// Dataset directories (`tiny/faust`, …) the file set writes into.
fn dataset_dirs(files: &Files) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = files
        .keys()
        .filter_map(|p| {
            let mut c = p.components();
            Some(Path::new(c.next()?.as_os_str()).join(c.next()?.as_os_str()))
        })
        .collect();
    dirs.sort();
    dirs.dedup();
    dirs
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> anyhow::Result<ExitCode> {
    let args = Args::parse_from(args);
    let files = generate(args.size)?;
    let total: usize = files.values().map(Vec::len).sum();
    if args.check {
        let mut bad = 0usize;
        for (rel, bytes) in &files {
            let path = args.out.join(rel);
            match std::fs::read(&path) {
                Ok(disk) if &disk == bytes => {}
                Ok(_) => {
                    println!("differs {}", path.display());
                    bad += 1;
                }
                Err(_) => {
                    println!("missing {}", path.display());
                    bad += 1;
                }
            }
        }
        let mut on_disk = Vec::new();
        for d in dataset_dirs(&files) {
            list_files(&args.out, &d, &mut on_disk)?;
        }
        for rel in on_disk {
            if !files.contains_key(&rel) {
                println!("extra   {}", args.out.join(rel).display());
                bad += 1;
            }
        }
        if bad > 0 {
            println!("fixtures check FAILED: {bad} file(s) differ; run `cargo xtask fixtures` and commit");
            return Ok(ExitCode::FAILURE);
        }
        println!(
            "fixtures check ok: {} files, {} bytes identical",
            files.len(),
            total
        );
        return Ok(ExitCode::SUCCESS);
    }
    // Remove stale files of the datasets we regenerate, then write.
    let mut on_disk = Vec::new();
    for d in dataset_dirs(&files) {
        list_files(&args.out, &d, &mut on_disk)?;
    }
    for rel in on_disk {
        if !files.contains_key(&rel) {
            std::fs::remove_file(args.out.join(&rel))?;
        }
    }
    for (rel, bytes) in &files {
        let path = args.out.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        if std::fs::read(&path).ok().as_deref() != Some(bytes.as_slice()) {
            std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
        }
    }
    println!(
        "wrote {} files ({:.1} MB) under {}",
        files.len(),
        total as f64 / 1e6,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vts_is_one_based() {
        assert_eq!(vts_bytes(&[0, 4, 1]), b"1\n5\n2\n".to_vec());
    }

    #[test]
    fn class_names() {
        assert_eq!(class_of("human12"), "human");
        assert_eq!(class_of("slim_01"), "slim");
    }

    #[test]
    fn quantized_off_round_trips() {
        let m = mesh_gen::icosphere(1);
        let bytes = off_bytes(&m, Path::new("x.off")).unwrap();
        let back = mesh_io::parse_off(&bytes, "x.off").unwrap();
        assert_eq!(back.faces, m.faces);
        for (a, b) in back.positions.iter().zip(&m.positions) {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() <= 5e-6);
            }
        }
        assert_eq!(off_bytes(&back, Path::new("x.off")).unwrap(), bytes);
    }
}
