//! `adjmap transfer MAP --src SRC --tgt TGT [--function F | --uv] -o OUT`:
//! carries a per-vertex function, SRC's vertex colours or SRC's texture
//! coordinates to TGT.
//!
//! With a map `T: TGT → SRC` the transfer is the pull-back `g = f ∘ T`.
//! With `T: SRC → TGT` (what `adjmap match SRC TGT` writes) it is the
//! push-forward: `g(x)` is the mean of `f(y)` over `T(y) = x`; target
//! vertices hit by no `y` take the value of the nearest hit vertex along mesh
//! edges (breadth-first, in hops). Cost O(n_SRC + n_TGT + edges).
//! Texture coordinates are carried the same way (averaging UVs is only
//! meaningful away from seams; SRC meshes with UV seams have no per-vertex
//! UVs and are rejected by mesh-io's reader, see `mesh_io::parse_obj`).

use anyhow::{bail, Context, Result};
use mesh_io::TriMesh;
use std::collections::VecDeque;
use std::process::ExitCode;

use crate::args::{Cli, TransferArgs};
use crate::common;

/// Push-forward of per-vertex values `f` (length `n_src`, `dim` values each)
/// through `t: SRC → TGT`, filling unhit TGT vertices by BFS over `tgt`'s edges.
fn push_forward(f: &[Vec<f64>], t: &[u32], tgt: &TriMesh) -> Vec<Vec<f64>> {
    let n = tgt.n_vertices();
    let dim = f.first().map_or(0, Vec::len);
    let mut sum = vec![vec![0.0; dim]; n];
    let mut cnt = vec![0usize; n];
    for (y, &x) in t.iter().enumerate() {
        for (s, v) in sum[x as usize].iter_mut().zip(&f[y]) {
            *s += v;
        }
        cnt[x as usize] += 1;
    }
    let mut adj = vec![Vec::new(); n];
    for fc in &tgt.faces {
        for (a, b) in [(fc[0], fc[1]), (fc[1], fc[2]), (fc[2], fc[0])] {
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        }
    }
    let mut val: Vec<Option<Vec<f64>>> = (0..n)
        .map(|x| (cnt[x] > 0).then(|| sum[x].iter().map(|s| s / cnt[x] as f64).collect()))
        .collect();
    let mut q: VecDeque<usize> = (0..n).filter(|&x| val[x].is_some()).collect();
    while let Some(x) = q.pop_front() {
        for &nb in &adj[x] {
            if val[nb as usize].is_none() {
                val[nb as usize] = val[x].clone();
                q.push_back(nb as usize);
            }
        }
    }
    val.into_iter()
        .map(|v| v.unwrap_or_else(|| vec![0.0; dim]))
        .collect()
}

/// Writes `out` (OBJ with `vt`) and `out.mtl` whose material `adjmap`
/// references `texture` (`map_Kd`, path relative to the OBJ when possible),
/// both atomically.
fn write_textured_obj(
    set: &mut crate::output::OutputSet,
    out: &std::path::Path,
    mesh: &TriMesh,
    texture: &std::path::Path,
) -> Result<()> {
    let mtl = out.with_extension("mtl");
    let dir = out.parent().unwrap_or(std::path::Path::new("."));
    let tex = texture
        .canonicalize()
        .ok()
        .and_then(|t| {
            let d = dir.canonicalize().ok()?;
            t.strip_prefix(&d).ok().map(|r| r.to_path_buf())
        })
        .unwrap_or_else(|| texture.to_path_buf());
    let text = format!(
        "# written by adjmap transfer\nnewmtl adjmap\nKa 1 1 1\nKd 1 1 1\nmap_Kd {}\n",
        tex.display()
    );
    set.write_bytes(&mtl, text.as_bytes())?;
    let mtl_name = mtl
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut buf = Vec::new();
    mesh_io::write_obj_with_material(&mut buf, mesh, out, Some((&mtl_name, "adjmap")))
        .with_context(|| format!("{}: cannot write", out.display()))?;
    set.write_bytes(out, &buf)
}

/// Output formats of `transfer`: checked before any work (usage error).
fn check_output(a: &TransferArgs) -> Result<()> {
    let allowed: &[&str] = if a.uv {
        &["ply", "gltf", "glb", "obj"]
    } else {
        &["ply", "gltf", "glb"]
    };
    let is_obj = a
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
    if is_obj && !a.uv {
        crate::limits::usage!(
            "-o {}: OBJ keeps no per-vertex colours readable by most tools; write .ply, .gltf or .glb (.obj only with --uv)",
            a.out.display()
        );
    }
    crate::output::check_extension("-o", &a.out, allowed)?;
    if a.texture.is_some() && !is_obj {
        crate::limits::usage!(
            "-o {}: --texture needs an .obj output (the image is referenced from <out>.mtl)",
            a.out.display()
        );
    }
    Ok(())
}

/// Why `t` (read from `map`) is neither a map SRC → TGT nor TGT → SRC.
fn misfit(
    map: &std::path::Path,
    t: &[u32],
    n_to: Option<usize>,
    n_src: usize,
    n_tgt: usize,
) -> String {
    let m = map.display();
    let direction = |len: usize, n_into: usize, from: &str, into: &str| -> Option<String> {
        if t.len() != len {
            return None;
        }
        if let Some(n) = n_to.filter(|&n| n != n_into) {
            return Some(format!(
                "{m}: as a map {from} → {into}: its header says to={n} but {into} has {n_into} vertices"
            ));
        }
        t.iter().position(|&x| x as usize >= n_into).map(|i| {
            format!(
                "{m}: as a map {from} → {into}: entry {i} (line {}) is {} but {into} has only {n_into} vertices (0-based indices 0..{n_into})",
                i + 1,
                t[i]
            )
        })
    };
    direction(n_src, n_tgt, "SRC", "TGT")
        .or_else(|| direction(n_tgt, n_src, "TGT", "SRC"))
        .unwrap_or_else(|| {
            format!(
                "{m}: {} entries, but SRC has {n_src} and TGT {n_tgt} vertices (a map has one entry per vertex of its source); pass the meshes the map was computed for",
                t.len()
            )
        })
}

/// Runs `adjmap transfer`.
pub fn run(cli: &Cli, a: &TransferArgs) -> Result<ExitCode> {
    check_output(a)?;
    let src = common::load_mesh(&a.src)?;
    let mut tgt = common::load_mesh(&a.tgt)?;
    let (n_src, n_tgt) = (src.n_vertices(), tgt.n_vertices());
    let (t, n_to) = common::read_any_map(&a.map, None)?;
    // Direction: explicit flag, else by sizes (SRC → TGT when ambiguous).
    let tgt_to_src = if a.map_is_tgt_to_src {
        true
    } else if t.len() == n_src
        && n_to.is_none_or(|n| n == n_tgt)
        && t.iter().all(|&x| (x as usize) < n_tgt)
    {
        false
    } else if t.len() == n_tgt
        && n_to.is_none_or(|n| n == n_src)
        && t.iter().all(|&x| (x as usize) < n_src)
    {
        true
    } else {
        bail!("{}", misfit(&a.map, &t, n_to, n_src, n_tgt));
    };
    let (values, dim): (Vec<Vec<f64>>, usize) = match &a.function {
        Some(p) => (common::read_field(p, n_src)?.into_iter().map(|v| vec![v]).collect(), 1),
        None if a.uv => match &src.uvs {
            Some(t) => (t.iter().map(|t| t.to_vec()).collect(), 2),
            None => bail!(
                "{}: has no per-vertex texture coordinates (OBJ `vt` with UV seams cannot be stored per vertex; split seam vertices first), or pass --function / use vertex colours",
                a.src.display()
            ),
        },
        None => match &src.colors {
            Some(c) => (c.iter().map(|c| c.iter().map(|&u| u as f64).collect()).collect(), 3),
            None => bail!(
                "{}: has no vertex colours; pass --function FILE (one value per SRC vertex) or a coloured PLY/glTF source",
                a.src.display()
            ),
        },
    };
    // All outputs (mesh, values, material) are written as one set.
    let mut set = crate::output::OutputSet::new();
    let out: Vec<Vec<f64>> = if tgt_to_src {
        if t.len() != n_tgt || t.iter().any(|&y| y as usize >= n_src) {
            bail!(
                "{}: not a map TGT ({n_tgt} vertices) → SRC ({n_src} vertices)",
                a.map.display()
            );
        }
        t.iter().map(|&y| values[y as usize].clone()).collect()
    } else {
        push_forward(&values, &t, &tgt)
    };
    if dim == 2 {
        tgt.uvs = Some(out.iter().map(|v| [v[0], v[1]]).collect());
    } else if dim == 1 {
        let f: Vec<f64> = out.iter().map(|v| v[0]).collect();
        tgt.colors = Some(viz::colorize(
            &f,
            viz::Colormap::Viridis,
            Some(viz::colormap::field_range(
                &values.iter().map(|v| v[0]).collect::<Vec<_>>(),
            )),
        ));
        let vp = a.out.with_extension("values.txt");
        let text: String = f.iter().map(|v| format!("{v:e}\n")).collect();
        set.write_bytes(&vp, text.as_bytes())?;
    } else {
        tgt.colors = Some(
            out.iter()
                .map(|v| [v[0], v[1], v[2]].map(|c| c.round().clamp(0.0, 255.0) as u8))
                .collect(),
        );
    }
    match &a.texture {
        Some(tex) => write_textured_obj(&mut set, &a.out, &tgt, tex)?,
        None => set.write(&a.out, |p| Ok(mesh_io::write_mesh(p, &tgt)?))?,
    }
    set.commit()?;
    if cli.json {
        outln!(
            "{}",
            serde_json::json!({ "out": a.out.display().to_string(), "direction": if tgt_to_src { "pull-back (map TGT -> SRC)" } else { "push-forward (map SRC -> TGT)" } })
        );
    } else {
        outln!("wrote {}", a.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
