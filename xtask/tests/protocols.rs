//! Each protocol runs on a tiny fixture and writes a report whose schema
//! (docs/REPORT_SCHEMA.md) holds and whose numbers are all finite.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// The xtask binary, run from the workspace root.
fn xtask(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_xtask"));
    c.current_dir(workspace_root()).args(args);
    c
}

fn run(args: &[&str], out: &Path) -> Value {
    let status = xtask(args)
        .arg("--out")
        .arg(out)
        .arg("--cache")
        .arg(out.join("cache"))
        .arg("--quiet")
        .arg("--threads")
        .arg("1")
        .status()
        .expect("xtask runs");
    assert!(status.success(), "xtask {args:?} failed");
    for f in ["report.json", "report.md", "curves.svg", "curves.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

fn all_finite(v: &Value) -> bool {
    match v {
        Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        Value::Array(a) => a.iter().all(all_finite),
        Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

fn check_methods(r: &Value) {
    assert!(r["dataset"].is_string());
    assert!(r["n_pairs"].as_u64().unwrap() >= 1);
    let methods = r["methods"].as_array().expect("methods");
    assert!(!methods.is_empty());
    for m in methods {
        for key in ["name", "refine"] {
            assert!(m[key].is_string(), "{key}");
        }
        for key in ["mean_geodesic_error", "auc", "coverage", "seconds_per_pair"] {
            assert!(m[key].as_f64().is_some(), "{key}");
        }
        let auc = m["auc"].as_f64().unwrap();
        let cov = m["coverage"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&auc) && (0.0..=1.0).contains(&cov));
        let curve = m["curve"].as_array().unwrap();
        assert!(curve.len() > 10);
        assert!(
            curve
                .windows(2)
                .all(|w| w[0][1].as_f64() <= w[1][1].as_f64()),
            "curve monotone"
        );
    }
    assert!(all_finite(r), "a number in the report is not finite");
}

#[test]
fn bench_faust_and_merge_on_tiny_fixture() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("faust");
    let r = run(
        &[
            "bench-faust",
            "--data",
            "fixtures/tiny/faust",
            "--pairs",
            "1",
            "--k",
            "20",
            "--samples",
            "100",
            "--methods",
            "standard,adjoint",
        ],
        &out,
    );
    check_methods(&r);
    let names: Vec<_> = r["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"standard") && names.contains(&"adjoint"));
    // merging a report with itself doubles the pairs and keeps the means
    let merged = dir.path().join("merged");
    let status = xtask(&["merge-reports"])
        .arg(&merged)
        .arg(&out)
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(
        m["n_pairs"].as_u64(),
        Some(2 * r["n_pairs"].as_u64().unwrap())
    );
    let a = r["methods"][0]["mean_geodesic_error"].as_f64().unwrap();
    let b = m["methods"][0]["mean_geodesic_error"].as_f64().unwrap();
    assert!((a - b).abs() < 1e-12);
}

#[test]
fn bench_tosca_on_tiny_fixture() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(
        &[
            "bench-tosca",
            "--pairs",
            "1",
            "--k",
            "20",
            "--samples",
            "100",
            "--methods",
            "standard",
        ],
        &dir.path().join("tosca"),
    );
    check_methods(&r);
}

#[test]
fn bench_recovery_reports_sphere_counts() {
    let dir = tempfile::tempdir().unwrap();
    let r = run(
        &[
            "bench-recovery",
            "--sphere-pairs",
            "1",
            "--k",
            "60",
            "--no-rmc15",
        ],
        &dir.path().join("rec"),
    );
    check_methods(&r);
    assert_eq!(r["spheres_total_pairs"].as_u64(), Some(1));
    // The change of basis recovers the deformed-sphere map exactly at the
    // paper's k = 60 (Figure 8: 24 of 25 pairs); one pair at the fixed seed
    // must (at k = 20 it does not: 0 of 1).
    assert_eq!(
        r["spheres_exact_pairs"].as_u64(),
        Some(1),
        "{}",
        r["spheres_exact_pairs"]
    );
    let p = &r["provenance"];
    assert_eq!(p["protocol"], "bench-recovery");
    assert!(p["args"]
        .as_array()
        .unwrap()
        .iter()
        .any(|a| a == "--sphere-pairs"));
    assert_eq!(
        p["git_commit"].is_string(),
        workspace_root().join(".git").exists()
    );
}

#[test]
fn bench_consistency_reports_mass_fraction() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cons");
    let r = run(
        &[
            "bench-consistency",
            "--data",
            "fixtures/tiny/faust",
            "--n-shapes",
            "2",
            "--m",
            "20",
            "--tile",
            "64",
        ],
        &out,
    );
    // Figure 4: the top highlight function concentrates on the two deformed
    // regions (claim C14's 80 %; a structureless field scores about 25 %).
    let f = r["synthetic_mass_fraction"].as_f64().unwrap();
    assert!((0.8..=1.0).contains(&f), "mass fraction {f}");
    assert!(r["provenance"]["files_hashed"].as_u64().unwrap() >= 2);
    assert!(out.join("collection/contact_sheet.png").is_file());
    assert!(out.join("figure4/spectrum.svg").is_file());
    assert!(all_finite(&r));
}
