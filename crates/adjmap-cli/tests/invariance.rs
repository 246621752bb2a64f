//! Invariance of the default matcher (issue #17, item 3) on the tiny
//! fixtures: `adjmap match` with its default settings on an original pair
//! and on unseen variants of one of its shapes — a random rotation, uniform
//! scales 0.01 and 100, a remesh to another resolution, a permuted vertex
//! order, an anisotropic remesh with a non-manifold edge — each evaluated
//! against its own transported ground truth at every ground-truth vertex
//! (`--samples 0`, exact geodesics).
//!
//! "The same map" is measured against the original map carried to the
//! variant pair through the vertex transport (`T'(a') = T(to_source(a'))`
//! for a varied source, `T'(a) = to_variant(T(a))` for a varied target),
//! evaluated the same way: the variant's error may differ from that one by
//! at most [`BOUND`] (0.002, the bound). For rotations, scales and
//! permutations the transport is exact, so this is the plain error change;
//! for re-tessellations it removes the floor the vertex-snapped ground truth
//! adds (about 0.3 edge lengths per vertex, docs/VARIANTS.md). Both numbers
//! are printed.
//!
//! Pair: `fixtures/tiny/faust` tr_reg_003 → tr_reg_017 (two subjects, two
//! poses, 1380 vertices, identity ground truth; the README's demo pair).
//! The variants are made by `mesh_gen::remesh`, the code behind
//! `cargo xtask variants`; ground truth is transported as there
//! (`transport::closest_vertex_map`). Tests failing on today's matcher are
//! `#[ignore = "pending #17: …"]` with the measured numbers; the bound is
//! not loosened.

use assert_cmd::Command;
use mesh_gen::remesh::{self, transport, AnisotropicParams, IsotropicParams, Resolution};
use mesh_io::TriMesh;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Largest allowed change of the mean geodesic error.
const BOUND: f64 = 0.002;
const SRC: &str = "tr_reg_003";
const TGT: &str = "tr_reg_017";

fn fixture(stem: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fixtures/tiny/faust/{stem}.off"))
}

fn load(stem: &str) -> TriMesh {
    mesh_io::read_mesh(fixture(stem)).expect("fixture")
}

/// A folder shared by the tests of this binary (one basis cache), emptied
/// once per run, under cargo's per-target temporary folder.
fn work() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("invariance");
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("work folder");
        d
    })
}

/// Writes `mesh` and its ground truth (`vts[k]` ↔ template vertex `k`).
fn write_shape(name: &str, mesh: &TriMesh, vts: &[u32]) -> (PathBuf, PathBuf) {
    let m = work().join(format!("{name}.off"));
    let v = work().join(format!("{name}.vts"));
    mesh_io::write_mesh(&m, mesh).expect("write mesh");
    mesh_io::write_vts(&v, vts).expect("write vts");
    (m, v)
}

/// The original fixture shape with identity ground truth.
fn original(stem: &str) -> (PathBuf, PathBuf) {
    let m = load(stem);
    let id: Vec<u32> = (0..m.n_vertices() as u32).collect();
    let v = work().join(format!("{stem}.identity.vts"));
    mesh_io::write_vts(&v, &id).expect("write vts");
    (fixture(stem), v)
}

/// Runs `adjmap --quiet --json ARGS…`; the mean geodesic error and stderr.
fn adjmap_error(tag: &str, args: &[&std::ffi::OsStr]) -> (f64, String) {
    let o = Command::cargo_bin("adjmap")
        .expect("binary")
        .args(["--quiet", "--json", "--cache"])
        .arg(work().join("cache"))
        .args(args)
        .output()
        .expect("run adjmap");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{tag}: adjmap failed: {stderr}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    (v["mean_geodesic_error"].as_f64().expect("error"), stderr)
}

/// `adjmap match` with default settings; the mean geodesic error and stderr.
fn match_error(tag: &str, src: &(PathBuf, PathBuf), tgt: &(PathBuf, PathBuf)) -> (f64, String) {
    let out = work().join(format!("out-{tag}"));
    adjmap_error(
        tag,
        &[
            "match".as_ref(),
            src.0.as_os_str(),
            tgt.0.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
            "--gt-vts".as_ref(),
            src.1.as_os_str(),
            tgt.1.as_os_str(),
            "--samples".as_ref(),
            "0".as_ref(),
            "--no-pictures".as_ref(),
        ],
    )
}

/// The original pair's error and map `T : SRC → TGT` (computed once).
fn original_run() -> &'static (f64, Vec<u32>) {
    static R: OnceLock<(f64, Vec<u32>)> = OnceLock::new();
    R.get_or_init(|| {
        let e = match_error("original", &original(SRC), &original(TGT)).0;
        let map = mesh_io::read_vertex_map(work().join("out-original/map.txt"), None).expect("map");
        (e, map)
    })
}

/// A variant shape: files, source → variant and variant → source maps.
struct Variant {
    files: (PathBuf, PathBuf),
    to_source: Vec<u32>,
    to_variant: Vec<u32>,
}

/// Variant `name` of `stem` made by `f` (mesh → (variant, original →
/// variant map, variant → original map)).
fn variant(
    stem: &str,
    name: &str,
    f: impl FnOnce(&TriMesh) -> (TriMesh, Vec<u32>, Vec<u32>),
) -> Variant {
    let (v, to_variant, to_source) = f(&load(stem));
    Variant {
        files: write_shape(&format!("{stem}-{name}"), &v, &to_variant),
        to_source,
        to_variant,
    }
}

/// Same vertices, same order.
fn same_vertices(m: TriMesh) -> (TriMesh, Vec<u32>, Vec<u32>) {
    let id: Vec<u32> = (0..m.n_vertices() as u32).collect();
    (m, id.clone(), id)
}

/// Re-tessellated variant with geometric ground-truth transport.
fn retessellated(m: &TriMesh, v: TriMesh) -> (TriMesh, Vec<u32>, Vec<u32>) {
    let fwd = transport::closest_vertex_map(m, &v).map;
    let back = transport::closest_vertex_map(&v, m).map;
    (v, fwd, back)
}

/// Which shape of the pair is the variant.
enum Varied {
    Src(Variant),
    Tgt(Variant),
}

/// Matches the variant pair, evaluates the transported original map on
/// it, and asserts the difference is within [`BOUND`].
fn assert_invariant(what: &str, tag: &str, varied: Varied) {
    let (e0, t) = original_run();
    let (src, tgt, carried, warnings);
    match &varied {
        Varied::Src(v) => {
            src = v.files.clone();
            tgt = original(TGT);
            carried = transport::compose(&v.to_source, t);
        }
        Varied::Tgt(v) => {
            src = original(SRC);
            tgt = v.files.clone();
            carried = transport::compose(t, &v.to_variant);
        }
    }
    let (err, stderr) = match_error(tag, &src, &tgt);
    warnings = stderr;
    let carried_path = work().join(format!("{tag}-carried.txt"));
    mesh_io::write_vertex_map(&carried_path, &carried).expect("write map");
    let (floor, _) = adjmap_error(
        tag,
        &[
            "eval".as_ref(),
            carried_path.as_os_str(),
            "--src".as_ref(),
            src.0.as_os_str(),
            "--tgt".as_ref(),
            tgt.0.as_os_str(),
            "--gt-vts".as_ref(),
            src.1.as_os_str(),
            tgt.1.as_os_str(),
            "--samples".as_ref(),
            "0".as_ref(),
        ],
    );
    let change = err - floor;
    eprintln!(
        "{what}: original {e0:.5}, transported original map {floor:.5}, variant {err:.5}; change {change:+.5} (raw {:+.5})",
        err - e0
    );
    if what.contains("non-manifold") {
        assert!(
            warnings.contains("non-manifold"),
            "expected a warning, got: {warnings}"
        );
    }
    assert!(
        change.abs() <= BOUND,
        "{what}: error {err:.5} vs transported original map {floor:.5} (change {change:+.5} > {BOUND}; original {e0:.5})"
    );
}

#[test]
fn original_pair_is_matched_well() {
    // the invariance tests below are only meaningful on a good map
    let (e, _) = original_run();
    assert!(*e < 0.05, "original error {e}");
}

#[test]
fn random_rotation_of_the_source() {
    let v = variant(SRC, "rot", |m| {
        same_vertices(remesh::rotate(m, &remesh::random_rotation(17)))
    });
    assert_invariant("rotation", "rot", Varied::Src(v));
}

#[test]
fn target_scaled_by_0_01() {
    let v = variant(TGT, "scale0.01", |m| same_vertices(remesh::scale(m, 0.01)));
    assert_invariant("scale 0.01", "scale0.01", Varied::Tgt(v));
}

#[test]
fn target_scaled_by_100() {
    let v = variant(TGT, "scale100", |m| same_vertices(remesh::scale(m, 100.0)));
    assert_invariant("scale 100", "scale100", Varied::Tgt(v));
}

#[test]
fn permuted_vertex_order_of_the_source() {
    let v = variant(SRC, "permuted", |m| {
        let (p, old_to_new) = remesh::permute_vertices(m, 5);
        let mut new_to_old = vec![0u32; old_to_new.len()];
        for (old, &new) in old_to_new.iter().enumerate() {
            new_to_old[new as usize] = old as u32;
        }
        (p, old_to_new, new_to_old)
    });
    assert_invariant("permutation", "permuted", Varied::Src(v));
}

#[test]
#[ignore = "pending #17: measured 0.02710 on the target remeshed 1380 -> 2200 vs 0.01720 for the transported original map (change +0.00990; raw +0.01049)"]
fn target_remeshed_to_another_resolution() {
    let v = variant(TGT, "remesh2200", |m| {
        let r = remesh::remesh_isotropic(m, &IsotropicParams::new(Resolution::Vertices(2200)))
            .expect("remesh");
        retessellated(m, r)
    });
    assert_invariant("remesh 1380 → 2200", "remesh", Varied::Tgt(v));
}

#[test]
#[ignore = "pending #17: measured 0.06171 vs 0.02060 for the transported original map (change +0.04111; raw +0.04510) since the conformality selection (0c27c86; +0.00438 before it with the orientation score), the same on b99b59a: the winner beats the orientation-score pick (error 0.024) on mean signed conformality by less than the rule's noise"]
fn anisotropic_source_with_a_non_manifold_edge() {
    let v = variant(SRC, "aniso-nm", |m| {
        let a =
            remesh::remesh_anisotropic(m, &AnisotropicParams::new(3.0, Resolution::Vertices(1380)))
                .expect("anisotropic remesh");
        let (a, fwd, mut back) = retessellated(m, a);
        let finned = remesh::add_fins(&a, 1, 3);
        // the fin apex maps back to the source vertex of its edge's first end
        for f in &finned.faces[a.n_faces()..] {
            back.push(back[f[0] as usize]);
        }
        (finned, fwd, back)
    });
    assert_invariant(
        "anisotropic 3 + 1 non-manifold edge",
        "aniso-nm",
        Varied::Src(v),
    );
}
