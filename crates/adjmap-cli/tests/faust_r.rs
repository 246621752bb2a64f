//! Real-data check on FAUST_r (needs /work/shared/data; skipped otherwise):
//! `adjmap match` with default settings on tr_reg_000 → tr_reg_001.
//! The default is the adjoint multi-start pipeline
//! (`coupled_solve::match_shapes_adjoint`, docs/CLI.md). Measured 0.0152
//! mean geodesic error (√area units, 1000 FPS samples; release build of
//! 2026-12-23, `adjmap --json match … --gt-vts …`).

use assert_cmd::Command;
use std::path::Path;

#[test]
#[ignore = "needs ../shared data"]
fn faust_r_default_match_is_accurate() {
    let d = Path::new("/work/shared/data/FAUST_r/vtx_5k");
    if !d.exists() {
        eprintln!("skipping: {} not found", d.display());
        return;
    }
    let tmp = tempfile::TempDir::new().unwrap();
    let o = Command::cargo_bin("adjmap")
        .unwrap()
        .arg("--quiet")
        .arg("--cache")
        .arg(tmp.path().join("cache"))
        .arg("match")
        .arg(d.join("tr_reg_000.off"))
        .arg(d.join("tr_reg_001.off"))
        .arg("-o")
        .arg(tmp.path().join("out"))
        .arg("--gt-vts")
        .arg(d.join("corres/tr_reg_000.vts"))
        .arg(d.join("corres/tr_reg_001.vts"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let err = v["mean_geodesic_error"].as_f64().unwrap();
    assert!(err < 0.02, "mean geodesic error {err}");
}
