//! End-to-end tests of the `adjmap` binary on the tiny fixtures
//! (fixtures/tiny/faust: 1380-vertex FAUST registrations with identical
//! connectivity, so the ground truth is the identity). Small `k` keeps every
//! test to a few seconds.

mod common;
use assert_cmd::Command;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny")
        .join(rel)
}

fn adjmap(cache: &Path) -> Command {
    let mut c = Command::cargo_bin("adjmap").expect("binary");
    c.arg("--cache").arg(cache).arg("--quiet");
    c
}

fn identity_map(dir: &Path, n: usize) -> PathBuf {
    let p = dir.join("identity.txt");
    let s: String = (0..n).map(|i| format!("{i}\n")).collect();
    std::fs::write(&p, s).unwrap();
    p
}

fn stdout_json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

fn small_match_args(c: &mut Command) {
    c.args(common::SMALL_MATCH_ARGS);
}

const N_TINY: usize = 1380;

#[test]
fn match_writes_parseable_outputs_and_recovers_identity() {
    let tmp = TempDir::new().unwrap();
    let gt = identity_map(tmp.path(), N_TINY);
    let out = tmp.path().join("out");
    let mut c = adjmap(&tmp.path().join("cache"));
    c.arg("match")
        .arg(fixture("faust/tr_reg_000.off"))
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("-o")
        .arg(&out);
    small_match_args(&mut c);
    let o = c.arg("--gt").arg(&gt).arg("--json").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = stdout_json(&o);
    let err = v["mean_geodesic_error"].as_f64().unwrap();
    let cov = v["coverage"].as_f64().unwrap();
    // The tiny humanoid is left-right symmetric; at k = 30 part of it flips
    // (≈ 0.105 measured), random maps give ≈ 0.5.
    assert!(err.is_finite() && err < 0.15, "mean geodesic error {err}");
    assert!(cov > 0.3 && cov <= 1.0, "coverage {cov}");
    assert!(v["seconds"].as_f64().unwrap() > 0.0);

    // Map files agree with each other.
    let mf = mesh_io::read_map_file(out.join("map.map")).unwrap();
    assert_eq!((mf.n_from, mf.n_to), (N_TINY, N_TINY));
    let vts = mesh_io::read_vts(out.join("map.vts"), Some(N_TINY)).unwrap();
    let plain = mesh_io::read_vertex_map(out.join("map.txt"), Some(N_TINY)).unwrap();
    assert_eq!(mf.target, vts);
    assert_eq!(mf.target, plain);
    let back = mesh_io::read_map_file(out.join("map_tgt_to_src.map")).unwrap();
    assert_eq!(back.target.len(), N_TINY);

    // Functional maps: k_final × k_final text matrices, finite, near-orthogonal-ish.
    let mut mats: Vec<Vec<Vec<f64>>> = Vec::new();
    for name in ["C_tgt_to_src.txt", "C_src_to_tgt.txt"] {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        assert_eq!(&head[..3], &["#", "30", "30"], "{name}");
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 30);
        assert!(rows
            .iter()
            .all(|r| r.len() == 30 && r.iter().all(|x| x.is_finite())));
        // First basis function is constant on both shapes: |C_00| ≈ 1.
        assert!(
            (rows[0][0].abs() - 1.0).abs() < 0.1,
            "{name}: C_00 = {}",
            rows[0][0]
        );
        mats.push(rows);
    }

    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["settings"]["method"], "adjoint");
    // Adjoint pipeline: 3 weight settings × 2 orientations, plus the
    // orientation twin of the first fit of each orientation, all scored.
    let cands = s["init"]["orientation_candidates"].as_array().unwrap();
    assert_eq!(cands.len(), 8);
    let twins: Vec<bool> = cands
        .iter()
        .filter(|c| c["twin"].as_bool().unwrap())
        .map(|c| c["reversing"].as_bool().unwrap())
        .collect();
    assert_eq!(twins.len(), 2);
    assert_ne!(twins[0], twins[1], "one twin per orientation");
    // The default selection refines candidates and picks the highest mean
    // signed conformality: the winner (listed first) has the maximum.
    let conf = |c: &serde_json::Value| c["refined"]["mean_conformality"].as_f64();
    let best = cands.iter().filter_map(conf).fold(f64::MIN, f64::max);
    assert_eq!(conf(&cands[0]), Some(best));
    assert!(cands.iter().all(|c| {
        let x = c["orientation_score"].as_f64().unwrap();
        (0.0..=1.0).contains(&x)
    }));
    assert_eq!(s["settings"]["refine"], "zoomout");
    let gap = s["diagnostics"]["adjoint_vs_inverse"]["area_preservation"]
        .as_f64()
        .unwrap();
    // The reported gap is ‖C_{Y,X} − C_{X,Y}ᵀ‖_F / ‖C_{Y,X}‖_F of the written
    // matrices (C_tgt_to_src = C_{X,Y}, C_src_to_tgt = C_{Y,X}) ...
    let (cxy, cyx) = (&mats[0], &mats[1]);
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for i in 0..30 {
        for j in 0..30 {
            num += (cyx[i][j] - cxy[j][i]).powi(2);
            den += cyx[i][j].powi(2);
        }
    }
    let want = (num / den).sqrt();
    assert!(
        (gap - want).abs() <= 1e-6 * want,
        "gap {gap} vs recomputed {want}"
    );
    // ... and on this near-isometric pair far from that of unrelated maps
    // (two independent orthogonal 30 × 30 maps give ≈ √2).
    assert!(gap < 0.8, "gap {gap}");
    assert!((s["evaluation"]["mean_geodesic_error"].as_f64().unwrap() - err).abs() < 1e-12);
    assert!(out.join("accuracy.svg").exists());

    // Evaluating the written map with `adjmap eval` reproduces the error.
    let plot = tmp.path().join("curve.png");
    let o = adjmap(&tmp.path().join("cache"))
        .arg("eval")
        .arg(out.join("map.vts"))
        .arg("--src")
        .arg(fixture("faust/tr_reg_000.off"))
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("--gt")
        .arg(&gt)
        .args(["--samples", "200", "--json", "--plot"])
        .arg(&plot)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let e = stdout_json(&o);
    assert!((e["mean_geodesic_error"].as_f64().unwrap() - err).abs() < 1e-12);
    let png = std::fs::read(&plot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn other_methods_and_refinements_run() {
    let tmp = TempDir::new().unwrap();
    let gt = identity_map(tmp.path(), N_TINY);
    for (method, refine, recovery) in [
        ("standard", "icp", "nn"),
        ("ergb16", "none", "nn"),
        ("adjoint", "none", "basis-change"),
        ("paper-adjoint", "zoomout", "nn"),
    ] {
        let out = tmp.path().join(format!("{method}-{refine}"));
        let mut c = adjmap(&tmp.path().join("cache"));
        c.arg("match")
            .arg(fixture("faust/tr_reg_000.off"))
            .arg(fixture("faust/tr_reg_002.off"))
            .arg("-o")
            .arg(&out);
        small_match_args(&mut c);
        let o = c
            .args([
                "--method",
                method,
                "--refine",
                refine,
                "--recovery",
                recovery,
                "--json",
                "--gt",
            ])
            .arg(&gt)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{method}/{refine}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v = stdout_json(&o);
        let err = v["mean_geodesic_error"].as_f64().unwrap();
        // Without ZoomOut the k = 10 maps are coarse but far better than random (≈ 0.5).
        assert!(err < 0.25, "{method}/{refine}/{recovery}: {err}");
        let mf = mesh_io::read_map_file(out.join("map.map")).unwrap();
        assert_eq!(mf.target.len(), N_TINY);
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["settings"]["method"], method);
        assert_eq!(s["settings"]["refine"], refine);
        assert_eq!(s["settings"]["recovery"], recovery);
        match method {
            "standard" | "adjoint" => {
                // Orientation-aware pipeline: candidates with scores in [0, 1].
                let n = s["init"]["orientation_candidates"]
                    .as_array()
                    .unwrap()
                    .len();
                // Fits × 2 orientations + one twin per orientation.
                assert_eq!(n, if method == "adjoint" { 8 } else { 4 }, "{method}");
            }
            _ => {
                if method == "paper-adjoint" {
                    // Convex solves state a 1e-10 relative optimality residual.
                    assert!(
                        s["init"]["solver"]["relative_residual"].as_f64().unwrap() < 1e-8,
                        "{method}"
                    );
                }
                assert!(s["init"]["adjoint_diagnostics"]["area_preservation"]
                    .as_f64()
                    .unwrap()
                    .is_finite());
            }
        }
    }
}

#[test]
fn transfer_render_basis() {
    let tmp = TempDir::new().unwrap();
    let cache = tmp.path().join("cache");
    // Identity map + coordinate function: the push-forward is exact.
    let map = identity_map(tmp.path(), N_TINY);
    let src = mesh_io::read_mesh(fixture("faust/tr_reg_000.off")).unwrap();
    let f: Vec<f64> = src.positions.iter().map(|p| p[1]).collect();
    let fpath = tmp.path().join("f.txt");
    std::fs::write(
        &fpath,
        f.iter().map(|v| format!("{v}\n")).collect::<String>(),
    )
    .unwrap();
    let ply = tmp.path().join("t.ply");
    adjmap(&cache)
        .arg("transfer")
        .arg(&map)
        .arg("--src")
        .arg(fixture("faust/tr_reg_000.off"))
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("--function")
        .arg(&fpath)
        .arg("-o")
        .arg(&ply)
        .assert()
        .success();
    let m = mesh_io::read_mesh(&ply).unwrap();
    assert_eq!(m.colors.as_ref().map(Vec::len), Some(N_TINY));
    let vals: Vec<f64> = std::fs::read_to_string(ply.with_extension("values.txt"))
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(vals, f);

    // Colour transfer from a coloured PLY (the one just written) back again.
    let ply2 = tmp.path().join("t2.ply");
    adjmap(&cache)
        .arg("transfer")
        .arg(&map)
        .arg("--src")
        .arg(&ply)
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_000.off"))
        .arg("-o")
        .arg(&ply2)
        .assert()
        .success();
    assert_eq!(mesh_io::read_mesh(&ply2).unwrap().colors, m.colors);

    let png = tmp.path().join("r.png");
    adjmap(&cache)
        .arg("render")
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("--field")
        .arg(&fpath)
        .args(["--view", "side", "--up", "y", "--size", "64", "-o"])
        .arg(&png)
        .assert()
        .success();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");

    let o = adjmap(&cache)
        .arg("basis")
        .arg(fixture("faust/tr_reg_000.off"))
        .args(["-k", "12", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = stdout_json(&o);
    let ev: Vec<f64> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(ev.len(), 12);
    assert!(ev[0].abs() < 1e-8 && ev.windows(2).all(|w| w[0] <= w[1] + 1e-12));
    // Second call is served from the cache with the same spectrum.
    let v2 = stdout_json(
        &adjmap(&cache)
            .arg("basis")
            .arg(fixture("faust/tr_reg_000.off"))
            .args(["-k", "12", "--json"])
            .output()
            .unwrap(),
    );
    assert_eq!(v2["report"]["from_cache"], true);
    assert_eq!(v2["eigenvalues"], v["eigenvalues"]);
}

#[test]
fn highlight_writes_contact_sheet() {
    let tmp = TempDir::new().unwrap();
    let manifest = tmp.path().join("col.json");
    let shapes: Vec<String> = (0..3)
        .map(|i| {
            fixture(&format!("faust/tr_reg_00{i}.off"))
                .display()
                .to_string()
        })
        .collect();
    std::fs::write(&manifest, serde_json::json!({"name": "tiny", "shapes": shapes, "correspondence": "identity", "m": 12, "n_functions": 2}).to_string()).unwrap();
    let out = tmp.path().join("fig");
    let o = adjmap(&tmp.path().join("cache"))
        .arg("highlight")
        .arg(&manifest)
        .arg("-o")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = stdout_json(&o);
    let sheet = PathBuf::from(v["contact_sheet"].as_str().unwrap());
    assert_eq!(&std::fs::read(sheet).unwrap()[..4], b"\x89PNG");
    assert!(out.join("index.json").exists());
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Two triangles sharing an edge plus one with a repeated (duplicate) vertex position.
const SQUARE_WITH_DUP: &str = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 1 0\n3 0 1 2\n3 0 4 3\n";
/// Three triangles on edge (0, 1).
const NON_MANIFOLD: &str =
    "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";

/// Runs `c`, checks the exit code and that stdout+stderr contain every `needle`.
fn expect(c: &mut Command, code: i32, needles: &[&str]) {
    let o = c.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(o.status.code(), Some(code), "{text}");
    for n in needles {
        assert!(text.contains(n), "`{n}` not in: {text}");
    }
}

#[test]
fn validate_reports_and_fixes() {
    let tmp = TempDir::new().unwrap();
    let cache = tmp.path().join("cache");
    expect(
        adjmap(&cache)
            .arg("validate")
            .arg(fixture("faust/tr_reg_000.off")),
        0,
        &["ok"],
    );
    let nm = write(tmp.path(), "nm.off", NON_MANIFOLD);
    expect(
        adjmap(&cache).arg("validate").arg(&nm),
        1,
        &["1 non-manifold edges", "adjmap validate --fix"],
    );
    let dup = write(tmp.path(), "dup.off", SQUARE_WITH_DUP);
    let o = adjmap(&cache)
        .arg("validate")
        .arg(&dup)
        .arg("--fix")
        .arg("-o")
        .arg(tmp.path().join("clean"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let v = stdout_json(&o);
    assert_eq!(v["ok"], true);
    let fixed = mesh_io::read_mesh(tmp.path().join("clean/dup.clean.off")).unwrap();
    assert_eq!((fixed.n_vertices(), fixed.n_faces()), (4, 2));
    let re: Vec<i64> = std::fs::read_to_string(tmp.path().join("clean/dup.reindex.txt"))
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(re, vec![0, 1, 2, 3, 2]);
}

#[test]
fn bad_input_exit_codes_and_messages() {
    let tmp = TempDir::new().unwrap();
    let cache = tmp.path().join("cache");
    let good = fixture("faust/tr_reg_000.off");
    let out = tmp.path().join("o");
    let run_match = |src: &Path, extra: &[&str], needles: &[&str]| {
        let mut c = adjmap(&cache);
        c.arg("match")
            .arg(src)
            .arg(fixture("faust/tr_reg_001.off"))
            .arg("-o")
            .arg(&out);
        small_match_args(&mut c);
        c.args(extra);
        expect(&mut c, 1, needles);
    };
    run_match(&tmp.path().join("missing.off"), &[], &["missing.off"]);
    let trunc = write(tmp.path(), "trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
    run_match(&trunc, &[], &["trunc.off"]);
    let nan = write(
        tmp.path(),
        "nan.off",
        "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
    );
    run_match(&nan, &[], &["nan.off"]);
    let nm = write(tmp.path(), "nm.off", NON_MANIFOLD);
    run_match(
        &nm,
        &["--laplacian", "cotan"],
        &[
            "nm.off: 1 non-manifold edges (first at vertices 0, 1)",
            "use --laplacian robust",
        ],
    );
    let short_gt = identity_map(tmp.path(), 100).display().to_string();
    run_match(&good, &["--gt", &short_gt], &["identity.txt", "1380"]);
    // Usage errors exit 2.
    expect(adjmap(&cache).arg("match").arg(&good), 2, &["--out"]);
    expect(
        adjmap(&cache).args(["match", "a.off", "b.off", "-o", "x", "--method", "nope"]),
        2,
        &["nope"],
    );
}

#[test]
fn every_subcommand_has_an_example_in_help() {
    for sub in [
        "match",
        "eval",
        "transfer",
        "render",
        "highlight",
        "basis",
        "validate",
    ] {
        let o = Command::cargo_bin("adjmap")
            .unwrap()
            .args([sub, "--help"])
            .output()
            .unwrap();
        assert!(o.status.success());
        let s = String::from_utf8_lossy(&o.stdout);
        assert!(
            s.contains("Example:") && s.contains(&format!("adjmap {sub}")),
            "{sub} --help lacks an example"
        );
    }
}

#[test]
fn transfer_carries_texture_coordinates_with_a_material() {
    let tmp = TempDir::new().unwrap();
    let cache = tmp.path().join("cache");
    let map = identity_map(tmp.path(), N_TINY);
    // SRC as OBJ with UVs from its front-view coordinates.
    let mut src = mesh_io::read_mesh(fixture("faust/tr_reg_000.off")).unwrap();
    src.uvs = Some(src.positions.iter().map(|p| [p[0], p[1]]).collect());
    let src_obj = tmp.path().join("src.obj");
    mesh_io::write_mesh(&src_obj, &src).unwrap();
    std::fs::write(tmp.path().join("skin.png"), b"not really a png").unwrap();
    let out = tmp.path().join("tgt_textured.obj");
    adjmap(&cache)
        .arg("transfer")
        .arg(&map)
        .arg("--src")
        .arg(&src_obj)
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_001.off"))
        .args(["--uv", "--texture"])
        .arg(tmp.path().join("skin.png"))
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    // Identity map: the TGT UVs are SRC's, exactly; the OBJ names the material.
    let back = mesh_io::read_mesh(&out).unwrap();
    assert_eq!(back.uvs, src.uvs);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("mtllib tgt_textured.mtl") && text.contains("usemtl adjmap"));
    let mtl = std::fs::read_to_string(tmp.path().join("tgt_textured.mtl")).unwrap();
    assert!(
        mtl.contains("newmtl adjmap") && mtl.contains("map_Kd skin.png"),
        "{mtl}"
    );

    // glTF output keeps TEXCOORD_0 (f32).
    let glb = tmp.path().join("t.glb");
    adjmap(&cache)
        .arg("transfer")
        .arg(&map)
        .arg("--src")
        .arg(&src_obj)
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("--uv")
        .arg("-o")
        .arg(&glb)
        .assert()
        .success();
    let g = mesh_io::read_mesh(&glb).unwrap();
    let (gu, su) = (g.uvs.unwrap(), src.uvs.clone().unwrap());
    assert!(gu
        .iter()
        .zip(&su)
        .all(|(a, b)| (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6));

    // A source without UVs is a clear error naming the file.
    let o = adjmap(&cache)
        .arg("transfer")
        .arg(&map)
        .arg("--src")
        .arg(fixture("faust/tr_reg_000.off"))
        .arg("--tgt")
        .arg(fixture("faust/tr_reg_001.off"))
        .arg("--uv")
        .arg("-o")
        .arg(tmp.path().join("x.obj"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("tr_reg_000.off") && err.contains("texture coordinates"),
        "{err}"
    );
}

#[test]
fn eval_with_symmetric_ground_truth_reports_flips() {
    // Ground truth through a template: SRC.vts = TGT.vts = 1..n (identity);
    // the "symmetric" ground truth is the reversed vertex order. A map equal
    // to the symmetric ground truth is far from the direct one: flipped.
    let tmp = TempDir::new().unwrap();
    let n = N_TINY;
    let write = |name: &str, v: Vec<usize>| {
        let p = tmp.path().join(name);
        std::fs::write(&p, v.iter().map(|i| format!("{i}\n")).collect::<String>()).unwrap();
        p
    };
    let s_vts = write("s.vts", (1..=n).collect());
    let t_vts = write("t.vts", (1..=n).collect());
    let t_sym = write("t.sym.vts", (1..=n).rev().collect());
    let swapped = write("swapped.txt", (0..n).rev().collect());
    // `adjmap eval MAP` on the tiny FAUST pair 000 → 001.
    let eval = |map: &Path| {
        let mut c = adjmap(&tmp.path().join("cache"));
        c.arg("eval")
            .arg(map)
            .arg("--src")
            .arg(fixture("faust/tr_reg_000.off"))
            .arg("--tgt")
            .arg(fixture("faust/tr_reg_001.off"));
        c
    };
    let run = |map: &Path| {
        let o = eval(map)
            .arg("--gt-vts")
            .arg(&s_vts)
            .arg(&t_vts)
            .arg("--sym-vts")
            .arg(&t_sym)
            .args(["--samples", "100", "--json"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        stdout_json(&o)
    };
    let e = run(&swapped);
    assert!(e["mean_geodesic_error"].as_f64().unwrap() > 0.1);
    assert!(e["mean_symmetric_error"].as_f64().unwrap() < 1e-12);
    assert_eq!(e["flipped"], true);
    let e = run(&identity_map(tmp.path(), n));
    assert!(e["mean_geodesic_error"].as_f64().unwrap() < 1e-12);
    assert_eq!(e["flipped"], false);
    // --sym-vts without --gt-vts is a usage error
    let o = eval(&swapped)
        .arg("--gt-identity")
        .arg("--sym-vts")
        .arg(&t_sym)
        .output()
        .unwrap();
    assert!(!o.status.success());
}

/// The `(index, count, stage)` of every `--progress log` status line.
fn progress_lines(stderr: &[u8]) -> Vec<(usize, usize, String)> {
    String::from_utf8_lossy(stderr)
        .lines()
        .filter_map(|l| l.strip_prefix("adjmap match: ["))
        .map(|l| {
            let (pos, rest) = l.split_once("] ").expect("`[i/n] stage`");
            let (i, n) = pos.split_once('/').expect("i/n");
            let stage = rest.split(" · ").next().unwrap().to_string();
            assert!(
                rest.contains(" elapsed · ~") && rest.ends_with(" left"),
                "{l}"
            );
            (i.parse().unwrap(), n.parse().unwrap(), stage)
        })
        .collect()
}

#[test]
fn progress_log_names_every_stage_in_order_and_changes_no_output() {
    let tmp = TempDir::new().unwrap();
    let gt = identity_map(tmp.path(), N_TINY);
    let run = |method: &str, refine: &str, progress: &str, json: bool| {
        let out = tmp
            .path()
            .join(format!("{method}-{refine}-{progress}-{json}"));
        // Not `adjmap()`: its `--quiet` turns the progress display off.
        let mut c = Command::cargo_bin("adjmap").expect("binary");
        c.arg("--cache").arg(tmp.path().join("cache"));
        c.arg("match")
            .arg(fixture("faust/tr_reg_000.off"))
            .arg(fixture("faust/tr_reg_001.off"))
            .arg("-o")
            .arg(&out);
        small_match_args(&mut c);
        c.args([
            "--method",
            method,
            "--refine",
            refine,
            "--progress",
            progress,
        ]);
        if json {
            c.arg("--json");
        }
        let o = c.arg("--gt").arg(&gt).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (o, std::fs::read(out.join("map.map")).unwrap())
    };
    for (method, refine, stages) in [
        (
            "adjoint",
            "zoomout",
            &[
                "basis",
                "descriptors",
                "sampling",
                "fit",
                "check",
                "zoomout",
                "diagnostics",
                "write",
                "eval",
            ][..],
        ),
        (
            "ergb16",
            "icp",
            &[
                "basis",
                "descriptors",
                "fit",
                "refine",
                "diagnostics",
                "write",
                "eval",
            ][..],
        ),
    ] {
        let (o, map) = run(method, refine, "log", false);
        let lines = progress_lines(&o.stderr);
        let names: Vec<&str> = lines.iter().map(|l| l.2.as_str()).collect();
        assert_eq!(names, stages, "{method}/{refine}");
        // one plan: `load` is stage 1, every later stage is the next one
        for (j, (i, n, _)) in lines.iter().enumerate() {
            assert_eq!((*i, *n), (j + 2, stages.len() + 1), "{method}/{refine}");
        }
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("adjmap match: done in "), "{err}");
        // the display observes only: the same map without it, and
        // `--json` prints no progress
        let (quiet, map_off) = run(method, refine, "log", true);
        assert!(progress_lines(&quiet.stderr).is_empty());
        assert_eq!(map, map_off, "{method}/{refine}");
    }
}
