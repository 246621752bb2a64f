//! `cargo xtask variants`: unseen variants of a benchmark dataset —
//! re-tessellations, rigid motions, scales, noise, vertex orders and
//! non-manifold defects of its shapes — written in the dataset's own public
//! layout with transported ground truth and a provenance manifest, so that
//! every `bench-*` command and `adjmap match --gt-vts` run on it unchanged.
//!
//! ```text
//! cargo xtask variants --data DIR --out target/variants/NAME
//!     [--remesh N] [--anisotropic RATIO] [--decimate N] [--noise F]
//!     [--nonmanifold K] [--permute] [--rotate] [--scale S] [--cloud] [--seed S]
//!     [--shapes a,b,…] [--threads T]
//! ```
//!
//! Operations are applied per shape in this order (each optional):
//! 1. re-tessellation: `--remesh N` isotropic remesh to N vertices,
//!    `--anisotropic RATIO` anisotropic remesh (to `--remesh N` vertices,
//!    else the input's count) elongated across the shape's principal axis,
//!    or `--decimate N` quadric decimation (a subset of the input vertices);
//! 2. `--noise F`: Gaussian displacement along the normals, σ = F × mean edge;
//! 3. `--nonmanifold K`: K fin triangles glued onto edges;
//! 4. `--permute`: random vertex order;
//! 5. `--rotate`: a random rotation (uniform on SO(3)) about the origin;
//! 6. `--scale S`: uniform scale;
//! 7. `--cloud`: the result's vertices are also written as a point cloud,
//!    `clouds/<name>.xyz` (point `i` = vertex `i`, so the ground truth and
//!    transport maps hold for it too; the meshes stay, for exact
//!    evaluation of maps between the clouds).
//!
//! Randomness is seeded per shape by `--seed` and the shape's name
//! (FNV-1a), so every shape gets its own rotation and the output is
//! identical on every run. Ground truth: a source `A.vts[k]` becomes the
//! variant vertex that vertex `A.vts[k]` maps to (re-tessellation: the
//! corner nearest to it of the closest variant triangle,
//! `mesh_gen::remesh::transport::closest_vertex_map`; other operations keep
//! vertex identity or permute it exactly); `.sym.vts` likewise; identity
//! ground truth (FAUST registrations) becomes explicit `corres/<name>.vts`
//! with one line per source vertex. `MANIFEST.json` records the source
//! files with their sha256, the operations and parameters, the seeds, the
//! git commit, and per shape the transport distances (in units of the
//! source's √area) and mesh quality; `transport/<name>.to_variant.txt` and
//! `.to_source.txt` hold the vertex maps (0-based, one line per vertex).
//! See docs/VARIANTS.md.

use crate::protocol::dataset::{detect, Dataset, Layout};
use anyhow::{bail, ensure, Context, Result};
use clap::Parser;
use mesh_gen::remesh::{self, quality, transport, AnisotropicParams, IsotropicParams, Resolution};
use mesh_io::TriMesh;
use rayon::prelude::*;
use serde_json::{json, Value};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Folder of a variants dataset that holds the point clouds of a `cloud`
/// variant (`<name>.xyz`, point `i` = vertex `i` of the variant mesh).
pub const CLOUD_DIR: &str = "clouds";

/// What to do to every shape (see the module docs for the order).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct VariantSpec {
    /// Isotropic remesh to this many vertices (with `anisotropic`: the
    /// anisotropic remesh's vertex count).
    pub remesh: Option<usize>,
    /// Anisotropic remesh with this elongation.
    pub anisotropic: Option<f64>,
    /// Quadric decimation to this many vertices.
    pub decimate: Option<usize>,
    /// Normal noise, σ as a fraction of the mean edge length.
    pub noise: Option<f64>,
    /// Number of non-manifold fin triangles.
    pub nonmanifold: Option<usize>,
    /// Random vertex order.
    pub permute: bool,
    /// Random rotation.
    pub rotate: bool,
    /// Uniform scale factor.
    pub scale: Option<f64>,
    /// Also write the variant's vertices as a point cloud
    /// (`clouds/<name>.xyz`, no faces, vertex order).
    pub cloud: bool,
    /// Base seed.
    pub seed: u64,
}

impl VariantSpec {
    /// Parses a short spec: `+`-joined items `rot`, `permute`,
    /// `scale:S`, `remesh:N`, `aniso:R` (or `aniso:R@N`), `decimate:N`,
    /// `noise:F`, `nonmanifold:K`, `cloud` — e.g. `aniso:3+nonmanifold:3`.
    ///
    /// # Errors
    /// Unknown items or unparsable numbers, naming the item.
    pub fn parse_short(s: &str, seed: u64) -> Result<Self> {
        let mut v = VariantSpec {
            seed,
            ..Default::default()
        };
        for item in s.split('+').map(str::trim).filter(|x| !x.is_empty()) {
            let (key, val) = item.split_once(':').unwrap_or((item, ""));
            let num = |what: &str| -> Result<f64> {
                val.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .with_context(|| format!("variant `{s}`: `{item}` needs a number ({what})"))
            };
            let count = |what: &str| -> Result<usize> {
                val.parse::<usize>().with_context(|| {
                    format!("variant `{s}`: `{item}` needs a whole number ({what})")
                })
            };
            match key {
                "rot" | "rotate" => v.rotate = true,
                "permute" | "perm" => v.permute = true,
                "scale" => v.scale = Some(num("factor")?),
                "remesh" => v.remesh = Some(count("vertices")?),
                "decimate" => v.decimate = Some(count("vertices")?),
                "noise" => v.noise = Some(num("fraction of the mean edge")?),
                "nonmanifold" | "nm" => v.nonmanifold = Some(count("fins")?),
                "cloud" => v.cloud = true,
                "aniso" | "anisotropic" => {
                    let (r, n) = val.split_once('@').unwrap_or((val, ""));
                    v.anisotropic = Some(r.parse::<f64>().with_context(|| {
                        format!("variant `{s}`: `{item}` needs a ratio, e.g. aniso:3 or aniso:3@8000")
                    })?);
                    if !n.is_empty() {
                        v.remesh = Some(n.parse().with_context(|| {
                            format!("variant `{s}`: `{item}`: bad vertex count `{n}`")
                        })?);
                    }
                }
                _ => bail!(
                    "variant `{s}`: unknown item `{item}` (known: rot, permute, scale:S, remesh:N, aniso:R[@N], decimate:N, noise:F, nonmanifold:K, cloud)"
                ),
            }
        }
        v.check()?;
        Ok(v)
    }

    /// Rejects meaningless combinations and values.
    ///
    /// # Errors
    /// Naming the option.
    pub fn check(&self) -> Result<()> {
        ensure!(
            !(self.decimate.is_some() && (self.remesh.is_some() || self.anisotropic.is_some())),
            "--decimate cannot be combined with --remesh / --anisotropic (one re-tessellation per variant)"
        );
        if let Some(s) = self.scale {
            ensure!(
                s.is_finite() && s > 0.0,
                "--scale {s}: must be a positive number"
            );
        }
        if let Some(r) = self.anisotropic {
            ensure!(
                r.is_finite() && r >= 1.0,
                "--anisotropic {r}: the ratio must be at least 1"
            );
        }
        if let Some(f) = self.noise {
            ensure!(f.is_finite() && f >= 0.0, "--noise {f}: must be ≥ 0");
        }
        for (n, what) in [(self.remesh, "--remesh"), (self.decimate, "--decimate")] {
            if let Some(n) = n {
                ensure!(n >= 4, "{what} {n}: need at least 4 vertices");
            }
        }
        Ok(())
    }

    /// `true` when the variant changes the tessellation.
    pub fn retessellates(&self) -> bool {
        self.remesh.is_some() || self.anisotropic.is_some() || self.decimate.is_some()
    }

    /// A file-name-safe label (`remesh-8000+rot`).
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        match (self.anisotropic, self.remesh) {
            (Some(r), Some(n)) => parts.push(format!("aniso-{r}@{n}")),
            (Some(r), None) => parts.push(format!("aniso-{r}")),
            (None, Some(n)) => parts.push(format!("remesh-{n}")),
            (None, None) => {}
        }
        if let Some(n) = self.decimate {
            parts.push(format!("decimate-{n}"));
        }
        if let Some(f) = self.noise {
            parts.push(format!("noise-{f}"));
        }
        if let Some(k) = self.nonmanifold {
            parts.push(format!("nonmanifold-{k}"));
        }
        if self.permute {
            parts.push("permute".into());
        }
        if self.rotate {
            parts.push("rot".into());
        }
        if let Some(s) = self.scale {
            parts.push(format!("scale-{s}"));
        }
        if self.cloud {
            parts.push("cloud".into());
        }
        if parts.is_empty() {
            parts.push("identity".into());
        }
        let mut l = parts.join("+");
        if self.seed != 0 {
            l.push_str(&format!("+seed-{}", self.seed));
        }
        l
    }
}

/// One shape's variant and its vertex maps.
pub struct ShapeVariant {
    /// The variant mesh.
    pub mesh: TriMesh,
    /// Source vertex → variant vertex.
    pub to_variant: Vec<u32>,
    /// Variant vertex → source vertex.
    pub to_source: Vec<u32>,
    /// Per-shape provenance: operations, parameters and statistics.
    pub record: Value,
}

/// Per-shape seed: the base seed mixed with the FNV-1a hash of the name.
pub fn shape_seed(seed: u64, name: &str) -> u64 {
    let mut h = spectral_basis::cache::Fnv1a64::default();
    h.write(name.as_bytes());
    h.finish() ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Distinct stream for operation `op` of a shape.
fn op_seed(shape_seed: u64, op: u64) -> u64 {
    shape_seed.wrapping_add(op.wrapping_mul(0xD1B5_4A32_D192_ED03))
}

/// Statistics of transport distances in units of `unit` (√area).
fn distance_stats(d: &[f64], unit: f64) -> Value {
    if d.is_empty() {
        return Value::Null;
    }
    let mut s: Vec<f64> = d.iter().map(|x| x / unit).collect();
    s.sort_by(f64::total_cmp);
    let q = |p: f64| s[((s.len() - 1) as f64 * p).round() as usize];
    json!({
        "mean": s.iter().sum::<f64>() / s.len() as f64,
        "median": q(0.5), "p99": q(0.99), "max": s[s.len() - 1],
    })
}

fn quality_json(m: &TriMesh) -> Value {
    let q = quality::quality(m);
    let v = mesh_io::validate(m);
    json!({
        "vertices": q.n_vertices, "faces": q.n_faces,
        "min_angle_deg": q.min_angle_deg, "mean_min_angle_deg": q.mean_min_angle_deg,
        "frac_min_angle_below_30": q.frac_min_angle_below_30,
        "edge_mean": q.edge_mean, "edge_cv": q.edge_cv,
        "mean_aspect": q.mean_aspect, "max_aspect": q.max_aspect,
        "non_manifold_edges": v.non_manifold_edges, "boundary_loops": v.boundary_loops.len(),
        "components": v.components.len(), "euler": v.euler_characteristic,
        "surface_area": v.surface_area,
    })
}

/// Applies `spec` to `mesh` (see the module docs for the order).
///
/// # Errors
/// Remeshing errors (e.g. non-manifold input such as SCAPE_a's two
/// non-manifold edges per shape: re-tessellation needs a manifold).
pub fn make_variant(mesh: &TriMesh, spec: &VariantSpec, seed: u64) -> Result<ShapeVariant> {
    spec.check()?;
    let n = mesh.n_vertices();
    let unit = mesh.surface_area().sqrt();
    let mut ops = Vec::new();
    let mut cur = mesh.clone();
    let mut to_variant: Vec<u32> = (0..n as u32).collect();
    let mut to_source: Vec<u32> = (0..n as u32).collect();
    if spec.retessellates() {
        let retess = if let Some(r) = spec.anisotropic {
            let target = spec.remesh.unwrap_or(n);
            let p = AnisotropicParams::new(r, Resolution::Vertices(target));
            let axis = remesh::principal_axis(&mesh.positions);
            ops.push(
                json!({"op": "anisotropic_remesh", "ratio": r, "target_vertices": target,
                "direction": axis, "iterations": p.isotropic.iterations}),
            );
            remesh::remesh_anisotropic(mesh, &p)?
        } else if let Some(t) = spec.remesh {
            let p = IsotropicParams::new(Resolution::Vertices(t));
            ops.push(json!({"op": "isotropic_remesh", "target_vertices": t,
                "iterations": p.iterations, "angle_floor_deg": p.angle_floor_deg}));
            remesh::remesh_isotropic(mesh, &p)?
        } else {
            let t = spec.decimate.unwrap_or(n);
            ops.push(json!({"op": "decimate", "target_vertices": t}));
            remesh::decimate(mesh, t)?
        };
        let fwd = transport::closest_vertex_map(mesh, &retess);
        let back = transport::closest_vertex_map(&retess, mesh);
        ops.push(json!({
            "op": "transport",
            "source_to_variant_distance": distance_stats(&fwd.distance, unit),
            "variant_to_source_distance": distance_stats(&back.distance, unit),
            "units": "sqrt(source area)",
        }));
        to_variant = fwd.map;
        to_source = back.map;
        cur = retess;
    }
    if let Some(f) = spec.noise {
        let s = op_seed(seed, 1);
        cur = remesh::normal_noise(&cur, f, s);
        ops.push(json!({"op": "normal_noise", "sigma_over_mean_edge": f, "seed": s}));
    }
    if let Some(k) = spec.nonmanifold {
        let s = op_seed(seed, 2);
        let before = cur.n_vertices();
        let before_faces = cur.n_faces();
        // one call keeps its fins apart (at most ~4.4 % of the edges of a
        // FAUST-style mesh); further calls, each seeded anew, add the rest
        let mut round = 0;
        while cur.n_faces() - before_faces < k {
            let had = cur.n_faces();
            cur = remesh::add_fins(&cur, k - (had - before_faces), op_seed(s, round));
            round += 1;
            if cur.n_faces() == had {
                break;
            }
        }
        // fin apex → the source vertex of the edge's first endpoint
        for f in &cur.faces[before_faces..] {
            to_source.push(to_source[f[0] as usize]);
        }
        ops.push(json!({"op": "nonmanifold_fins", "requested": k,
            "added": cur.n_vertices() - before, "seed": s}));
    }
    if spec.permute {
        let s = op_seed(seed, 3);
        let (p, old_to_new) = remesh::permute_vertices(&cur, s);
        to_variant = transport::compose(&to_variant, &old_to_new);
        let mut new_to_old = vec![0u32; old_to_new.len()];
        for (old, &new) in old_to_new.iter().enumerate() {
            new_to_old[new as usize] = old as u32;
        }
        to_source = transport::compose(&new_to_old, &to_source);
        cur = p;
        ops.push(json!({"op": "permute_vertices", "seed": s}));
    }
    if spec.rotate {
        let s = op_seed(seed, 4);
        let r = remesh::random_rotation(s);
        cur = remesh::rotate(&cur, &r);
        ops.push(json!({"op": "rotate", "matrix_row_major": r, "about": "origin", "seed": s}));
    }
    if let Some(f) = spec.scale {
        cur = remesh::scale(&cur, f);
        ops.push(json!({"op": "scale", "factor": f}));
    }
    debug_assert_eq!(to_source.len(), cur.n_vertices());
    Ok(ShapeVariant {
        record: json!({"shape_seed": seed, "operations": ops,
            "source_quality": quality_json(mesh), "variant_quality": quality_json(&cur)}),
        mesh: cur,
        to_variant,
        to_source,
    })
}

/// sha256 and size of a file.
fn file_digest(p: &Path) -> Result<Value> {
    let bytes = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
    let h = Sha256::digest(&bytes);
    let hex: String = h.iter().map(|b| format!("{b:02x}")).collect();
    Ok(json!({"path": p.display().to_string(), "bytes": bytes.len(), "sha256": hex}))
}

/// `git rev-parse HEAD` of the workspace and whether the tree is dirty.
fn git_state() -> Value {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    json!({
        "commit": run(&["rev-parse", "HEAD"]),
        "dirty": run(&["status", "--porcelain", "--untracked-files=no"]).map(|s| !s.is_empty()),
    })
}

fn relative_to(p: &Path, root: &Path) -> Result<PathBuf> {
    let (p, r) = (p.canonicalize()?, root.canonicalize()?);
    Ok(p.strip_prefix(&r)
        .with_context(|| format!("{} is not inside {}", p.display(), r.display()))?
        .to_path_buf())
}

/// Refuses output folders inside the repository but outside `target/`
/// (derived data must never be committed).
fn check_out_dir(out: &Path) -> Result<()> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .context("workspace root")?
        .canonicalize()?;
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
    let abs = parent
        .canonicalize()?
        .join(out.file_name().context("--out needs a folder name")?);
    if abs.starts_with(&repo) && !abs.starts_with(repo.join("target")) {
        bail!(
            "--out {}: inside the repository but not under target/ (derived data must never be committed); use target/variants/…",
            out.display()
        );
    }
    Ok(())
}

/// Writes the variant of shapes `which` (indices into `ds.shapes`; all
/// when empty) of dataset `ds` (found at `root`) into `out`, in the same
/// layout, with `MANIFEST.json`; returns the manifest. The folder is
/// built as `OUT.partial` and renamed at the end; an existing `out` is
/// replaced only if it holds a `MANIFEST.json` written by this command.
///
/// # Errors
/// Unreadable inputs, remeshing failures (naming the shape), an output
/// folder that is not ours.
pub fn write_variant_dataset(
    ds: &Dataset,
    root: &Path,
    spec: &VariantSpec,
    which: &[usize],
    out: &Path,
) -> Result<Value> {
    spec.check()?;
    check_out_dir(out)?;
    if out.exists() && !out.join("MANIFEST.json").is_file() {
        bail!(
            "{}: exists and is not a variants folder (no MANIFEST.json); choose another --out",
            out.display()
        );
    }
    let which: Vec<usize> = if which.is_empty() {
        (0..ds.shapes.len()).collect()
    } else {
        which.to_vec()
    };
    let partial = PathBuf::from(format!("{}.partial", out.display()));
    if partial.exists() {
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("removing stale {}", partial.display()))?;
    }
    let first = &ds.shapes[which[0]];
    let mesh_rel = relative_to(first.mesh.parent().context("mesh folder")?, root)?;
    let corres_rel = match (&ds.layout, &first.vts) {
        (Layout::Corres, Some(v)) => relative_to(v.parent().context("corres folder")?, root)?,
        _ => mesh_rel.join("corres"),
    };
    std::fs::create_dir_all(partial.join(&mesh_rel))?;
    std::fs::create_dir_all(partial.join(&corres_rel))?;

    let results: Vec<Result<Value>> = which
        .par_iter()
        .map(|&i| -> Result<Value> {
            let s = &ds.shapes[i];
            let mesh = mesh_io::read_mesh(&s.mesh)
                .with_context(|| format!("loading {}", s.mesh.display()))?;
            let seed = shape_seed(spec.seed, &s.name);
            let v = make_variant(&mesh, spec, seed)
                .with_context(|| format!("{}: making the variant", s.mesh.display()))?;
            let file = s.mesh.file_name().context("mesh file name")?;
            let out_mesh = partial.join(&mesh_rel).join(file);
            mesh_io::write_mesh(&out_mesh, &v.mesh)
                .with_context(|| format!("writing {}", out_mesh.display()))?;
            let n = mesh.n_vertices();
            let mut record = v.record;
            record["name"] = json!(s.name);
            record["source_mesh"] = file_digest(&s.mesh)?;
            let mut gt = |src: Option<&PathBuf>, suffix: &str, key: &str| -> Result<()> {
                let idx = match src {
                    Some(p) => {
                        record[format!("source_{key}")] = file_digest(p)?;
                        mesh_io::read_vts(p, Some(n)).context("reading ground truth")?
                    }
                    None => (0..n as u32).collect(),
                };
                let moved = transport::transport_indices(&idx, &v.to_variant).map_err(|k| {
                    anyhow::anyhow!("{}: ground-truth entry {k} out of range", s.name)
                })?;
                let p = partial
                    .join(&corres_rel)
                    .join(format!("{}{suffix}", s.name));
                mesh_io::write_vts(&p, &moved)
                    .with_context(|| format!("writing {}", p.display()))?;
                Ok(())
            };
            match ds.layout {
                Layout::Corres => {
                    gt(s.vts.as_ref(), ".vts", "vts")?;
                    if let Some(sym) = &s.sym_vts {
                        gt(Some(sym), ".sym.vts", "sym_vts")?;
                    }
                }
                Layout::Identity => gt(None, ".vts", "vts")?,
            }
            record["output_mesh"] = file_digest(&out_mesh)?;
            if spec.cloud {
                let cdir = partial.join(CLOUD_DIR);
                std::fs::create_dir_all(&cdir)?;
                let out_cloud = cdir.join(format!("{}.xyz", s.name));
                let points = TriMesh::new(v.mesh.positions.clone(), Vec::new());
                mesh_io::write_mesh(&out_cloud, &points)
                    .with_context(|| format!("writing {}", out_cloud.display()))?;
                record["output_cloud"] = file_digest(&out_cloud)?;
            }
            // the vertex maps themselves (0-based, one line per vertex)
            let tdir = partial.join("transport");
            std::fs::create_dir_all(&tdir)?;
            mesh_io::write_vertex_map(
                tdir.join(format!("{}.to_variant.txt", s.name)),
                &v.to_variant,
            )?;
            mesh_io::write_vertex_map(
                tdir.join(format!("{}.to_source.txt", s.name)),
                &v.to_source,
            )?;
            Ok(record)
        })
        .collect();
    let mut shapes = Vec::new();
    for r in results {
        shapes.push(r?);
    }
    if ds.layout == Layout::Identity {
        let counts: Vec<u64> = shapes
            .iter()
            .map(|r| r["source_quality"]["vertices"].as_u64().unwrap_or(0))
            .collect();
        ensure!(
            counts.windows(2).all(|w| w[0] == w[1]),
            "{}: identity ground truth needs equal vertex counts, found {counts:?}",
            ds.name
        );
    }
    // pair lists, restricted to the written shapes
    let names: Vec<&str> = which.iter().map(|&i| ds.shapes[i].name.as_str()).collect();
    let mut pair_files = Vec::new();
    for f in ["test_pairs_in_this_split.txt", "test_pairs.txt"] {
        let p = root.join(f);
        if p.is_file() {
            let pairs = mesh_io::read_pair_list(&p)?;
            let kept: String = pairs
                .iter()
                .filter(|(a, b)| names.contains(&a.as_str()) && names.contains(&b.as_str()))
                .map(|(a, b)| format!("{a}\t{b}\n"))
                .collect();
            // (inside OUT.partial: the whole folder appears at once)
            std::fs::write(partial.join(f), &kept)
                .with_context(|| format!("writing {}", partial.join(f).display()))?;
            pair_files
                .push(json!({"source": file_digest(&p)?, "pairs_kept": kept.lines().count()}));
        }
    }
    let manifest = json!({
        "tool": "cargo xtask variants",
        "created_unix_seconds": std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0),
        "git": git_state(),
        "source": {"dataset": ds.name, "dir": root.canonicalize()?.display().to_string(),
            "layout": ds.layout, "description": ds.description},
        "spec": spec, "label": spec.label(), "seed": spec.seed,
        "order_of_operations": ["retessellation (remesh / anisotropic / decimate)", "noise",
            "nonmanifold fins", "permute", "rotate", "scale"],
        "layout": {"meshes": mesh_rel, "corres": corres_rel},
        "ground_truth": "A.vts[k] <-> B.vts[k] as in the source; each entry is the variant vertex of the source vertex (re-tessellation: corner nearest to it of the closest variant triangle with an agreeing normal; other operations keep or permute vertex identity exactly); identity ground truth is written as explicit .vts (line k = source vertex k)",
        "pair_lists": pair_files,
        "transport_files": "transport/<name>.to_variant.txt (line v = variant vertex of source vertex v) and transport/<name>.to_source.txt (line w = source vertex of variant vertex w), 0-based",
        "shapes": shapes,
    });
    std::fs::write(
        partial.join("MANIFEST.json"),
        serde_json::to_string_pretty(&manifest)?,
    )?;
    if out.exists() {
        std::fs::remove_dir_all(out).with_context(|| format!("replacing {}", out.display()))?;
    }
    std::fs::rename(&partial, out)
        .with_context(|| format!("renaming {} to {}", partial.display(), out.display()))?;
    Ok(manifest)
}

#[derive(Parser, Debug)]
#[command(
    about = "write unseen variants of a dataset in its own layout, with transported ground truth"
)]
struct Args {
    /// Dataset folder in its public layout (FAUST, FAUST_r, TOSCA_r, SCAPE_a, …, or a fixture set).
    #[arg(long)]
    data: PathBuf,
    /// Output folder (under target/; replaced if it is an earlier variants folder).
    #[arg(long)]
    out: PathBuf,
    /// Isotropic remesh to N vertices (with --anisotropic: its vertex count).
    #[arg(long)]
    remesh: Option<usize>,
    /// Anisotropic remesh with triangles elongated by RATIO.
    #[arg(long, value_name = "RATIO")]
    anisotropic: Option<f64>,
    /// Quadric decimation to N vertices (a subset of the input vertices).
    #[arg(long)]
    decimate: Option<usize>,
    /// Normal noise with σ = F × mean edge length.
    #[arg(long, value_name = "F")]
    noise: Option<f64>,
    /// Glue K fin triangles onto edges (K non-manifold edges).
    #[arg(long, value_name = "K")]
    nonmanifold: Option<usize>,
    /// Random vertex order.
    #[arg(long)]
    permute: bool,
    /// Random rotation (uniform on SO(3)) about the origin.
    #[arg(long)]
    rotate: bool,
    /// Uniform scale factor.
    #[arg(long, value_name = "S")]
    scale: Option<f64>,
    /// Also write each variant as a point cloud: `clouds/<name>.xyz` (its
    /// vertices in order, no faces); the meshes stay for exact evaluation.
    #[arg(long)]
    cloud: bool,
    /// Base seed (mixed with each shape's name).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Only these shapes (comma-separated stems).
    #[arg(long, value_delimiter = ',')]
    shapes: Vec<String>,
    /// Worker threads over the shapes.
    #[arg(long, default_value_t = 1)]
    threads: usize,
}

/// Runs `cargo xtask variants`.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let a = Args::parse_from(args);
    let spec = VariantSpec {
        remesh: a.remesh,
        anisotropic: a.anisotropic,
        decimate: a.decimate,
        noise: a.noise,
        nonmanifold: a.nonmanifold,
        permute: a.permute,
        rotate: a.rotate,
        scale: a.scale,
        cloud: a.cloud,
        seed: a.seed,
    };
    spec.check()?;
    let ds = detect(&a.data)?;
    let which = shape_indices(&ds, &a.shapes)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.max(1))
        .build()?;
    let t = std::time::Instant::now();
    let manifest = pool.install(|| write_variant_dataset(&ds, &a.data, &spec, &which, &a.out))?;
    let n = manifest["shapes"].as_array().map_or(0, Vec::len);
    eprintln!(
        "variants: {n} shapes of {} ({}) → {} [{}] in {:.1} s",
        ds.name,
        ds.description,
        a.out.display(),
        spec.label(),
        t.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

/// Indices of the named shapes (all when `names` is empty).
///
/// # Errors
/// A name that is not in the dataset.
pub fn shape_indices(ds: &Dataset, names: &[String]) -> Result<Vec<usize>> {
    names
        .iter()
        .map(|n| {
            ds.index_of(n).with_context(|| {
                format!(
                    "--shapes: `{n}` is not a shape of {} ({})",
                    ds.name, ds.description
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_specs_parse_and_label() {
        let v = VariantSpec::parse_short("aniso:3+nonmanifold:3", 0).unwrap();
        assert_eq!((v.anisotropic, v.nonmanifold), (Some(3.0), Some(3)));
        assert_eq!(v.label(), "aniso-3+nonmanifold-3");
        let v = VariantSpec::parse_short("remesh:8000", 2).unwrap();
        assert_eq!(v.label(), "remesh-8000+seed-2");
        assert_eq!(
            VariantSpec::parse_short("aniso:2@900", 0).unwrap().remesh,
            Some(900)
        );
        assert!(VariantSpec::parse_short("scale:0", 0).is_err());
        assert!(VariantSpec::parse_short("twist:3", 0).is_err());
        assert!(VariantSpec::parse_short("remesh:8000+decimate:100", 0).is_err());
    }

    fn fixtures(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../fixtures/tiny")
            .join(rel)
    }

    #[test]
    fn corres_dataset_round_trips_in_its_layout() {
        let root = fixtures("tosca");
        let ds = detect(&root).unwrap();
        let tmp = tempfile::TempDir::new().unwrap();
        let out = tmp.path().join("v");
        let spec = VariantSpec::parse_short("permute+rot+scale:100", 3).unwrap();
        let which = shape_indices(&ds, &["human0".into(), "human2".into()]).unwrap();
        let m = write_variant_dataset(&ds, &root, &spec, &which, &out).unwrap();
        let vds = detect(&out).unwrap();
        assert_eq!(vds.layout, Layout::Corres);
        assert_eq!(vds.shapes.len(), 2);
        assert!(vds.shapes.iter().all(|s| s.sym_vts.is_some()));
        // the listed test pairs among the two shapes survive
        let kept: usize = m["pair_lists"][0]["pairs_kept"].as_u64().unwrap() as usize;
        assert_eq!(vds.test_pairs.as_ref().map_or(0, Vec::len), kept);
        for (k, name) in ["human0", "human2"].iter().enumerate() {
            let src = &ds.shapes[ds.index_of(name).unwrap()];
            let var = &vds.shapes[k];
            let (a, b) = (
                mesh_io::read_mesh(&src.mesh).unwrap(),
                mesh_io::read_mesh(&var.mesh).unwrap(),
            );
            let (va, vb) = (
                mesh_io::read_vts(src.vts.as_ref().unwrap(), None).unwrap(),
                mesh_io::read_vts(var.vts.as_ref().unwrap(), None).unwrap(),
            );
            assert_eq!(va.len(), vb.len());
            // exact transport: each entry is the rotated, scaled source vertex
            let r = remesh::random_rotation(op_seed(shape_seed(3, name), 4));
            for (&x, &y) in va.iter().zip(&vb) {
                let p = a.positions[x as usize];
                let q = b.positions[y as usize];
                for i in 0..3 {
                    let e = 100.0 * (0..3).map(|j| r[i][j] * p[j]).sum::<f64>();
                    assert!((e - q[i]).abs() < 1e-9 * (1.0 + e.abs()));
                }
            }
            let rec = &m["shapes"][k];
            assert_eq!(rec["name"], *name);
            assert_eq!(rec["source_mesh"]["sha256"].as_str().unwrap().len(), 64);
        }
        // rerunning replaces our own folder; a foreign folder is refused
        write_variant_dataset(&ds, &root, &spec, &which, &out).unwrap();
        let foreign = tmp.path().join("foreign");
        std::fs::create_dir_all(&foreign).unwrap();
        assert!(write_variant_dataset(&ds, &root, &spec, &which, &foreign).is_err());
    }

    #[test]
    fn identity_dataset_becomes_explicit_ground_truth() {
        let root = fixtures("faust");
        let ds = detect(&root).unwrap();
        assert_eq!(ds.layout, Layout::Identity);
        let tmp = tempfile::TempDir::new().unwrap();
        let out = tmp.path().join("v");
        let spec = VariantSpec::parse_short("remesh:900", 0).unwrap();
        let which = shape_indices(&ds, &["tr_reg_000".into(), "tr_reg_011".into()]).unwrap();
        let m = write_variant_dataset(&ds, &root, &spec, &which, &out).unwrap();
        let vds = detect(&out).unwrap();
        assert_eq!(vds.layout, Layout::Corres);
        for s in &vds.shapes {
            let mesh = mesh_io::read_mesh(&s.mesh).unwrap();
            let vts = mesh_io::read_vts(s.vts.as_ref().unwrap(), Some(mesh.n_vertices())).unwrap();
            assert_eq!(vts.len(), 1380); // one line per source vertex
            assert!((mesh.n_vertices() as f64 / 900.0 - 1.0).abs() < 0.05);
        }
        let t = &m["shapes"][0]["operations"][1];
        assert_eq!(t["op"], "transport");
        assert!(t["source_to_variant_distance"]["mean"].as_f64().unwrap() < 0.02);
        assert!(shape_indices(&ds, &["nope".into()]).is_err());
    }

    #[test]
    fn variant_maps_are_consistent() {
        let s = mesh_gen::icosphere(3);
        let spec =
            VariantSpec::parse_short("remesh:900+nonmanifold:2+permute+rot+scale:100", 0).unwrap();
        let v = make_variant(&s, &spec, 5).unwrap();
        assert_eq!(v.to_variant.len(), s.n_vertices());
        assert_eq!(v.to_source.len(), v.mesh.n_vertices());
        assert_eq!(mesh_io::validate(&v.mesh).non_manifold_edges, 2);
        // undo scale and rotation: every source vertex is near its image
        let r = mesh_gen::remesh::random_rotation(op_seed(5, 4));
        let e = quality::mean_edge_length(&s).max(quality::mean_edge_length(&v.mesh) / 100.0);
        for (o, &w) in v.to_variant.iter().enumerate() {
            let p = v.mesh.positions[w as usize];
            let p = [p[0] / 100.0, p[1] / 100.0, p[2] / 100.0];
            // rᵀ p
            let q: Vec<f64> = (0..3)
                .map(|j| (0..3).map(|i| r[i][j] * p[i]).sum())
                .collect();
            let d = ((q[0] - s.positions[o][0]).powi(2)
                + (q[1] - s.positions[o][1]).powi(2)
                + (q[2] - s.positions[o][2]).powi(2))
            .sqrt();
            assert!(d < 2.0 * e, "vertex {o}: {d}");
        }
        assert_eq!(shape_seed(0, "a"), shape_seed(0, "a"));
        assert_ne!(shape_seed(0, "a"), shape_seed(0, "b"));
    }
}
