//! Hostile and careless input to the `adjmap` binary (issue #18): one test
//! (or one table row) per case of the issue's table, named after it. Every
//! case checks the exit-code contract (0 ok, 1 bad input naming the file or
//! option and the problem, 2 usage error; never a signal or a hang) and that
//! a failing command leaves nothing new behind in its working directory.

mod common;

use assert_cmd::Command;
use common::{adjmap, expect, fixture, icosahedron, run, write};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::TempDir;

fn src() -> PathBuf {
    fixture("faust/tr_reg_010.off")
}

fn tgt() -> PathBuf {
    fixture("faust/tr_reg_017.off")
}

const N_TINY: usize = 1380;

fn small_match(c: &mut Command) -> &mut Command {
    c.args([
        "--k-init",
        "10",
        "--k-final",
        "20",
        "--zoomout-samples",
        "200",
        "--no-pictures",
    ])
}

// Row 1.
#[test]
fn highlight_empty_manifest_is_an_error_not_a_panic() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(d, "M.json", r#"{"shapes":[],"correspondence":"identity"}"#);
    expect(
        d,
        adjmap(d).args(["highlight", "M.json", "-o", "out"]),
        1,
        &["M.json", "at least 2"],
    );
    write(
        d,
        "one.json",
        r#"{"shapes":["a.off"],"correspondence":"identity"}"#,
    );
    expect(
        d,
        adjmap(d).args(["highlight", "one.json", "-o", "out"]),
        1,
        &["one.json", "at least 2"],
    );
}

// Rows 2, 3, 17 (render --size 0).
#[test]
fn render_size_out_of_range_is_a_usage_error() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    for size in ["4294967295", "65536", "20000", "16385", "0"] {
        expect(
            d,
            adjmap(d)
                .arg("render")
                .arg(src())
                .args(["-o", "x.png", "--size", size]),
            2,
            &["--size", "1..=16384"],
        );
    }
    // Within the range but above the memory estimate's budget.
    expect(
        d,
        adjmap(d)
            .env("ADJMAP_MEMORY_BUDGET", "100000000")
            .arg("render")
            .arg(src())
            .args(["-o", "x.png", "--size", "4096"]),
        2,
        &["--size 4096", "needs about", "available"],
    );
    let r = expect(
        d,
        adjmap(d)
            .arg("render")
            .arg(src())
            .args(["-o", "x.png", "--size", "64"]),
        0,
        &[],
    );
    assert!(r.stdout.contains("x.png"));
    assert_eq!(&std::fs::read(d.join("x.png")).unwrap()[..4], b"\x89PNG");
}

// Rows 4, 5, 6, 17 (k ranges).
#[test]
fn match_k_outside_limits_is_a_usage_error_naming_the_option() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let cases: &[(&[&str], &str)] = &[
        (&["--k-final", "5000"], "--k-final 5000"),
        (
            &[
                "--method",
                "standard",
                "--k-init",
                "300",
                "--k-final",
                "300",
            ],
            "--k-init 300",
        ),
        (&["--k-init", "2000", "--k-final", "3000"], "--k-init 2000"),
        (&["--k-init", "100"], "--k-init 100"),
        (&["--k-init", "0"], "--k-init 0"),
        (
            &["--method", "standard", "--k-init", "50", "--k-final", "10"],
            "--k-final 10",
        ),
        (&["--k-init", "4294967295"], "--k-init 4294967295"),
        (
            &["--method", "adjoint", "--k-init", "41", "--k-final", "100"],
            "--k-init 41",
        ),
    ];
    for (extra, needle) in cases {
        expect(
            d,
            adjmap(d)
                .arg("match")
                .arg(src())
                .arg(tgt())
                .args(["-o", "o"])
                .args(*extra),
            2,
            &[needle, "must be in"],
        );
    }
    expect(
        d,
        adjmap(d).arg("basis").arg(src()).args(["-k", "100000"]),
        2,
        &["-k 100000", "1..=500"],
    );
}

// Row 4 and the borderline item: k above a tiny mesh's vertex count is
// refused (exit 1, naming the file and the option), not silently cut.
#[test]
fn match_k_above_vertex_count_names_the_mesh_and_option() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(d, "ico.off", icosahedron());
    expect(
        d,
        adjmap(d).args(["match", "ico.off", "ico.off", "-o", "o"]),
        1,
        &["ico.off", "--k-final 100", "12 vertices"],
    );
    expect(
        d,
        adjmap(d).args(["basis", "ico.off", "-k", "13"]),
        1,
        &["ico.off", "12 vertices"],
    );
}

// Row 7.
#[test]
fn threads_huge_is_clamped_with_a_warning() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    for n in ["100", "100000"] {
        let mut c = Command::cargo_bin("adjmap").unwrap();
        c.current_dir(d)
            .timeout(Duration::from_secs(120))
            .args(["--no-cache", "--threads", n, "match"])
            .arg(src())
            .arg(tgt())
            .args(["-o", "o"]);
        let r = expect(d, small_match(&mut c), 0, &["warning: --threads", "using"]);
        assert!(r.text.contains(&format!("--threads {n}")), "{}", r.text);
        let s: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join("o/summary.json")).unwrap()).unwrap();
        let used = s["settings"]["threads"].as_u64().unwrap() as usize;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(used, cores.min(n.parse().unwrap()));
    }
    expect(
        d,
        adjmap(d).args(["--threads", "0", "basis"]).arg(src()),
        2,
        &["--threads"],
    );
}

// Row 8.
#[test]
fn landmarks_above_the_limit_are_refused_and_the_limit_runs_fast() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let all: String = (0..N_TINY).map(|i| format!("{i} {i}\n")).collect();
    write(d, "all.txt", all);
    expect(
        d,
        small_match(adjmap(d).arg("match").arg(src()).arg(tgt()).args([
            "-o",
            "o",
            "--landmarks",
            "all.txt",
        ])),
        1,
        &["all.txt", "more than 100 landmark pairs"],
    );
    // 100 pairs (the limit): bounded descriptors, finishes quickly.
    let some: String = (0..100)
        .map(|i| format!("{} {}\n", i * 13, i * 13))
        .collect();
    write(d, "some.txt", some);
    let t = std::time::Instant::now();
    expect(
        d,
        small_match(adjmap(d).arg("match").arg(src()).arg(tgt()).args([
            "-o",
            "o",
            "--landmarks",
            "some.txt",
        ])),
        0,
        &[],
    );
    assert!(t.elapsed() < Duration::from_secs(60), "{:?}", t.elapsed());
}

/// Files `adjmap match … --no-pictures` without ground truth writes.
const MATCH_OUTPUTS: usize = 7;

// Row 9 (and deliverable 3): the N-th write failing leaves nothing behind,
// for every N, into a new and into an existing output directory.
#[test]
fn match_failing_write_leaves_nothing_behind() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    for n in 1..=MATCH_OUTPUTS {
        expect(
            d,
            small_match(
                adjmap(d)
                    .env("ADJMAP_FAIL_WRITE", n.to_string())
                    .arg("match")
                    .arg(src())
                    .arg(tgt())
                    .args(["-o", "new/deeper"]),
            ),
            1,
            &["injected failure"],
        );
        assert!(!d.join("new").exists());
    }
    // An existing directory keeps exactly its old content.
    std::fs::create_dir(d.join("old")).unwrap();
    write(d, "old/map.map", "old content");
    write(d, "old/notes.txt", "mine");
    expect(
        d,
        small_match(
            adjmap(d)
                .env("ADJMAP_FAIL_WRITE", "4")
                .arg("match")
                .arg(src())
                .arg(tgt())
                .args(["-o", "old"]),
        ),
        1,
        &["injected failure"],
    );
    assert_eq!(
        std::fs::read_to_string(d.join("old/map.map")).unwrap(),
        "old content"
    );
    // Without a failure, exactly the documented files.
    expect(
        d,
        small_match(
            adjmap(d)
                .arg("match")
                .arg(src())
                .arg(tgt())
                .args(["-o", "ok"]),
        ),
        0,
        &[],
    );
    let names: BTreeSet<String> = std::fs::read_dir(d.join("ok"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let want: BTreeSet<String> = [
        "map.map",
        "map.vts",
        "map.txt",
        "map_tgt_to_src.map",
        "C_tgt_to_src.txt",
        "C_src_to_tgt.txt",
        "summary.json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    assert_eq!(names, want);
    assert_eq!(want.len(), MATCH_OUTPUTS);
}

// Row 9 with a real OS error: a read-only output directory.
#[cfg(unix)]
#[test]
fn match_into_read_only_directory_fails_cleanly() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let ro = d.join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    if std::fs::write(ro.join("probe"), b"x").is_ok() {
        // Running as root: permissions are not enforced; nothing to test.
        std::fs::remove_file(ro.join("probe")).unwrap();
        return;
    }
    expect(
        d,
        small_match(
            adjmap(d)
                .arg("match")
                .arg(src())
                .arg(tgt())
                .args(["-o", "ro/out"]),
        ),
        1,
        &["ro/out"],
    );
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
}

fn identity(d: &Path) -> PathBuf {
    write(
        d,
        "id.txt",
        (0..N_TINY).map(|i| format!("{i}\n")).collect::<String>(),
    )
}

fn field(d: &Path) -> PathBuf {
    write(
        d,
        "f.txt",
        (0..N_TINY)
            .map(|i| format!("{}\n", i as f64 * 0.5))
            .collect::<String>(),
    )
}

// Rows 10, 15.
#[test]
fn output_extension_mismatch_is_a_usage_error_before_any_write() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    identity(d);
    field(d);
    let transfer = |out: &str| {
        let mut c = adjmap(d);
        c.args(["transfer", "id.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .args(["--function", "f.txt", "-o", out]);
        c
    };
    for out in ["x.png", "x.obj", "x.off", "noext"] {
        expect(d, &mut transfer(out), 2, &["-o", out]);
    }
    expect(
        d,
        adjmap(d).arg("render").arg(src()).args(["-o", "x.jpg"]),
        2,
        &["x.jpg", ".png"],
    );
    expect(
        d,
        adjmap(d)
            .args(["eval", "id.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .args(["--gt", "id.txt", "--plot", "p.pdf"]),
        2,
        &["--plot", "p.pdf", ".svg, .png"],
    );
    // A failing mesh write leaves no `x.values.txt` behind.
    for n in 1..=2 {
        expect(
            d,
            transfer("x.ply").env("ADJMAP_FAIL_WRITE", n.to_string()),
            1,
            &["injected failure"],
        );
    }
    expect(d, &mut transfer("x.ply"), 0, &[]);
    assert!(d.join("x.ply").is_file() && d.join("x.values.txt").is_file());
}

// Row 11.
#[cfg(unix)]
#[test]
fn device_and_fifo_inputs_are_refused_up_front() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    for (name, target) in [
        ("z.off", "/dev/zero"),
        ("z.ply", "/dev/zero"),
        ("z.glb", "/dev/zero"),
        ("z.obj", "/dev/zero"),
        ("u.off", "/dev/urandom"),
    ] {
        std::os::unix::fs::symlink(target, d.join(name)).unwrap();
        expect(
            d,
            adjmap(d).args(["validate", name]),
            1,
            &[name, "character device", "not a regular file"],
        );
    }
    // Map, field and landmark files too.
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.txt")).unwrap();
    expect(
        d,
        adjmap(d)
            .args(["eval", "zero.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .arg("--gt-identity"),
        1,
        &["zero.txt", "character device"],
    );
    expect(
        d,
        adjmap(d)
            .arg("render")
            .arg(src())
            .args(["--field", "zero.txt", "-o", "x.png"]),
        1,
        &["zero.txt", "character device"],
    );
    // A FIFO nobody writes to would block forever.
    if std::process::Command::new("mkfifo")
        .arg(d.join("p.off"))
        .status()
        .is_ok_and(|s| s.success())
    {
        expect(
            d,
            adjmap(d).args(["validate", "p.off"]),
            1,
            &["p.off", "FIFO"],
        );
    }
}

// Row 12.
#[test]
fn validate_empty_or_faceless_meshes_is_an_error() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(d, "empty.obj", "");
    write(d, "text.obj", "this is not a mesh\njust words\n");
    write(d, "blob.obj", [0u8, 159, 146, 150, 7, 8, 255, 1]);
    write(d, "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    write(
        d,
        "nomesh.gltf",
        r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[]}]}"#,
    );
    for name in [
        "empty.obj",
        "text.obj",
        "blob.obj",
        "points.obj",
        "nomesh.gltf",
    ] {
        let r = expect(d, adjmap(d).args(["validate", name]), 1, &[name]);
        assert!(!r.stdout.contains("  ok"), "{}", r.text);
    }
    expect(
        d,
        adjmap(d).args(["validate", "empty.obj"]),
        1,
        &["empty mesh (0 vertices, 0 faces)"],
    );
    expect(
        d,
        adjmap(d).args(["validate", "points.obj"]),
        1,
        &["no faces"],
    );
}

// Row 13.
#[test]
fn validate_fix_refuses_to_write_a_mesh_without_faces() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(
        d,
        "all_same.off",
        "OFF\n4 2 0\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n3 0 1 2\n3 0 2 3\n",
    );
    write(
        d,
        "collinear.off",
        "OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 2 3\n",
    );
    write(
        d,
        "tiny.off",
        "OFF\n3 1 0\n0 0 0\n1e-150 0 0\n0 1e-150 0\n3 0 1 2\n",
    );
    for name in ["all_same.off", "collinear.off", "tiny.off"] {
        expect(
            d,
            adjmap(d).args(["validate", name, "--fix", "-o", "out"]),
            1,
            &[name],
        );
        assert!(!d.join("out").exists(), "{name}");
    }
}

// Row 14.
#[test]
fn gltf_triangle_indices_not_a_multiple_of_3_are_an_error() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let tet = mesh_io::TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    );
    let mut buf = Vec::new();
    mesh_io::write_gltf_to(&mut buf, &tet, mesh_io::GltfContainer::Json, "t.gltf").unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(text.contains(r#""count":12,"type":"SCALAR""#), "{text}");
    write(d, "ok.gltf", &text);
    expect(d, adjmap(d).args(["validate", "ok.gltf"]), 0, &["ok"]);
    write(
        d,
        "bad.gltf",
        text.replace(
            r#""count":12,"type":"SCALAR""#,
            r#""count":11,"type":"SCALAR""#,
        ),
    );
    expect(
        d,
        adjmap(d).args(["validate", "bad.gltf"]),
        1,
        &["bad.gltf", "11 indices", "not a multiple of 3"],
    );
}

/// `mesh` with every coordinate multiplied by `s`.
fn scaled(d: &Path, s: f64) -> PathBuf {
    let mut m = mesh_io::read_mesh(src()).unwrap();
    for p in &mut m.positions {
        for c in p.iter_mut() {
            *c *= s;
        }
    }
    let p = d.join(format!("scaled_{s:e}.off"));
    mesh_io::write_mesh(&p, &m).unwrap();
    p
}

// Row 16: the area-normalised solve works at any scale.
#[test]
fn basis_on_a_mesh_scaled_by_1e_3_and_1e6_succeeds() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let base = run(adjmap(d)
        .arg("--json")
        .arg("basis")
        .arg(src())
        .args(["-k", "30"]));
    assert_eq!(base.code, Some(0), "{}", base.text);
    let base: serde_json::Value = serde_json::from_str(&base.stdout).unwrap();
    for s in [1e-3, 1e6] {
        let p = scaled(d, s);
        let r = run(adjmap(d)
            .arg("--json")
            .arg("basis")
            .arg(&p)
            .args(["-k", "30"]));
        assert_eq!(r.code, Some(0), "scale {s}: {}", r.text);
        let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        // λ scales like 1/s².
        for i in [5, 29] {
            let l0 = base["eigenvalues"][i].as_f64().unwrap();
            let l = v["eigenvalues"][i].as_f64().unwrap() * s * s;
            assert!((l - l0).abs() <= 1e-6 * l0, "scale {s}, λ_{i}: {l} vs {l0}");
        }
    }
}

// Row 18.
#[test]
fn parser_messages_name_the_actual_problem() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(d, "two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    expect(
        d,
        adjmap(d).args(["validate", "two.off"]),
        1,
        &["two.off", "face 0: 2 vertices (need at least 3)"],
    );
    write(d, "c.off", "COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    expect(
        d,
        adjmap(d).args(["validate", "c.off"]),
        1,
        &[
            "c.off",
            "expected at least 6 numbers (x y z r g b [a]",
            "found 3",
        ],
    );
    // A map entry past TGT's vertex count.
    let mut bad: Vec<String> = (0..N_TINY).map(|i| i.to_string()).collect();
    bad[7] = "1380".into();
    write(d, "bad.txt", bad.join("\n") + "\n");
    field(d);
    expect(
        d,
        adjmap(d)
            .args(["transfer", "bad.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .args(["--function", "f.txt", "-o", "x.ply"]),
        1,
        &["bad.txt", "entry 7 (line 8) is 1380", "only 1380 vertices"],
    );
    // A 0 in a 1-based .vts.
    let mut vts: Vec<String> = (1..=N_TINY).map(|i| i.to_string()).collect();
    vts[3] = "0".into();
    write(d, "a.vts", vts.join("\n") + "\n");
    write(
        d,
        "b.vts",
        (1..=N_TINY).map(|i| format!("{i}\n")).collect::<String>(),
    );
    identity(d);
    expect(
        d,
        adjmap(d)
            .args(["eval", "id.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .args(["--gt-vts", "a.vts", "b.vts"]),
        1,
        &["a.vts", "line 4", "index 0 in a 1-based file"],
    );
    // A map header `to=10` with larger entries.
    let body: String = (0..N_TINY).map(|i| format!("{}\n", i % 20)).collect();
    write(
        d,
        "h.map",
        format!("# adjmap-map v1 from={N_TINY} to=10 base=0\n{body}"),
    );
    expect(
        d,
        adjmap(d)
            .args(["eval", "h.map", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .arg("--gt-identity"),
        1,
        &["h.map", "header declares to=10"],
    );
}

// Borderline: `validate a b c` reports every file; --json still prints.
#[test]
fn validate_continues_after_an_unreadable_file() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    write(d, "bad.off", "OFF\n3 1 0\n0 0 0\n");
    let good = src();
    let r = expect(
        d,
        adjmap(d)
            .arg("--json")
            .args(["validate", "bad.off", "missing.off"])
            .arg(&good),
        1,
        &[],
    );
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let m = v["meshes"].as_array().unwrap();
    assert_eq!(m.len(), 3, "{}", r.text);
    assert!(m[0]["error"].as_str().unwrap().contains("bad.off"));
    assert!(m[1]["error"].as_str().unwrap().contains("missing.off"));
    assert_eq!(m[2]["problems"].as_array().unwrap().len(), 0);
    assert_eq!(v["ok"], false);
}

// Borderline: two inputs cleaned into the same output name.
#[test]
fn validate_fix_same_output_name_is_a_usage_error() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    std::fs::create_dir(d.join("a")).unwrap();
    std::fs::create_dir(d.join("b")).unwrap();
    let dup = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 1 0\n3 0 1 2\n3 0 4 3\n";
    write(d, "a/m.off", dup);
    write(d, "b/m.off", dup);
    expect(
        d,
        adjmap(d).args(["validate", "a/m.off", "b/m.off", "--fix", "-o", "out"]),
        2,
        &["a/m.off", "b/m.off", "m.clean.off"],
    );
}

// Borderline: control bytes of a bad line are escaped in messages.
#[test]
fn control_bytes_are_escaped_in_messages() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    let mut f: Vec<String> = (0..N_TINY).map(|i| i.to_string()).collect();
    f[2] = "1\u{0}\u{1b}[31mred".into();
    write(d, "f.txt", f.join("\n") + "\n");
    let r = expect(
        d,
        adjmap(d)
            .arg("render")
            .arg(src())
            .args(["--field", "f.txt", "-o", "x.png"]),
        1,
        &["f.txt:3", "\\0", "\\u{1b}"],
    );
    assert!(!r.text.contains('\u{0}') && !r.text.contains('\u{1b}'));
}

// Deliverable 4: `adjmap eval --json | head` must not panic on EPIPE. The
// reading end is closed before the command can print anything (it first
// loads two meshes and evaluates), so its write fails with EPIPE.
#[test]
fn eval_json_into_a_closed_pipe_exits_cleanly() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    identity(d);
    for json in [true, false] {
        let mut c = std::process::Command::new(assert_cmd::cargo::cargo_bin("adjmap"));
        c.current_dir(d).args(["--no-cache", "-q"]);
        if json {
            c.arg("--json");
        }
        c.args(["eval", "id.txt", "--src"])
            .arg(src())
            .arg("--tgt")
            .arg(tgt())
            .args(["--gt", "id.txt", "--samples", "50"])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped());
        let mut child = c.spawn().unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
