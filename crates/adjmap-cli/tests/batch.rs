//! `adjmap batch`: sharded runs merged equal one run byte for byte, a
//! killed run resumes to the same results without redoing finished pairs,
//! the scheduler variables pick the shard, and a failing pair is reported
//! without stopping the others. Tiny FAUST fixtures (1380 vertices,
//! identity ground truth), small k.

mod common;
use assert_cmd::Command;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

const SHAPES: [&str; 4] = ["tr_reg_000", "tr_reg_001", "tr_reg_003", "tr_reg_017"];

/// A folder with the four meshes and `pairs.txt` listing `extra` plus three
/// pairs, by relative paths.
fn setup(extra: &str) -> TempDir {
    let tmp = TempDir::new().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/tiny/faust");
    std::fs::create_dir(tmp.path().join("meshes")).unwrap();
    for s in SHAPES {
        std::fs::copy(
            src.join(format!("{s}.off")),
            tmp.path().join(format!("meshes/{s}.off")),
        )
        .unwrap();
    }
    let pairs = format!(
        "# source target\nmeshes/tr_reg_003.off meshes/tr_reg_017.off\n\n\
         meshes/tr_reg_000.off   meshes/tr_reg_001.off\n{extra}meshes/tr_reg_017.off meshes/tr_reg_000.off\n"
    );
    std::fs::write(tmp.path().join("pairs.txt"), pairs).unwrap();
    tmp
}

fn batch(tmp: &Path, out: &str, extra: &[&str]) -> Command {
    let mut c = Command::cargo_bin("adjmap").expect("binary");
    c.arg("--cache").arg(tmp.join("cache")).arg("--quiet");
    c.arg("batch")
        .arg(tmp.join("pairs.txt"))
        .arg("-o")
        .arg(tmp.join(out));
    c.args(["--gt-identity", "--no-pictures"]);
    c.args(common::SMALL_MATCH_ARGS);
    c.args(extra);
    c.env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX");
    c
}

/// Runs `c`, expects failure (exit `code` if given) with `needle` on stderr.
fn fails_with(c: &mut Command, code: Option<i32>, needle: &str) {
    let out = c.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded: {err}");
    if let Some(code) = code {
        assert_eq!(out.status.code(), Some(code), "{err}");
    }
    assert!(err.contains(needle), "`{needle}` not in: {err}");
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn three_shards_merged_equal_one_run() {
    let tmp = setup("");
    let t = tmp.path();
    batch(t, "one", &[]).assert().success();
    let one = read(t.join("one/results.jsonl"));
    let lines: Vec<serde_json::Value> = one
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    for (i, v) in lines.iter().enumerate() {
        assert_eq!(v["index"], i);
        assert_eq!(v["status"], "ok", "{v}");
        // identity ground truth on shapes of one template: good maps
        assert!(v["mean_geodesic_error"].as_f64().unwrap() < 0.1, "{v}");
        assert_eq!(v["map_sha256"].as_str().unwrap().len(), 64);
    }
    assert_eq!(lines[1]["src"], "meshes/tr_reg_000.off");
    assert_eq!(lines[1]["out"], "001-tr_reg_000-tr_reg_001");
    for i in 0..3 {
        batch(t, "sharded", &["--shard", &format!("{i}/3")])
            .assert()
            .success();
    }
    assert!(t.join("sharded/results.shard-2-of-3.jsonl").is_file());
    let mut m = Command::cargo_bin("adjmap").unwrap();
    m.args(["--quiet", "batch", "merge"])
        .arg(t.join("sharded"))
        .arg("-o")
        .arg(t.join("merged"));
    m.assert().success();
    assert_eq!(read(t.join("merged/results.jsonl")), one);
    // and the maps themselves are identical
    assert_eq!(
        read(t.join("one/002-tr_reg_017-tr_reg_000/map.txt")),
        read(t.join("sharded/002-tr_reg_017-tr_reg_000/map.txt"))
    );
    // merging an incomplete set is refused, naming what is missing
    std::fs::remove_file(t.join("sharded/results.shard-1-of-3.jsonl")).unwrap();
    let mut m = Command::cargo_bin("adjmap").unwrap();
    m.args(["--quiet", "batch", "merge"])
        .arg(t.join("sharded"))
        .arg("-o")
        .arg(t.join("merged2"));
    fails_with(&mut m, Some(1), "first missing index 1");
}

#[test]
fn a_killed_run_resumes_to_the_same_results_without_redoing_finished_pairs() {
    let tmp = setup("");
    let t = tmp.path();
    batch(t, "run", &[]).assert().success();
    let full = read(t.join("run/results.jsonl"));
    // "killed" after the first pair: the later pairs' folders and the
    // results table never got written
    let stamp = |p: &str| {
        std::fs::metadata(t.join("run").join(p).join("summary.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let first = stamp("000-tr_reg_003-tr_reg_017");
    std::fs::remove_dir_all(t.join("run/001-tr_reg_000-tr_reg_001")).unwrap();
    std::fs::remove_dir_all(t.join("run/002-tr_reg_017-tr_reg_000")).unwrap();
    std::fs::remove_file(t.join("run/results.jsonl")).unwrap();
    let out = batch(t, "run", &[]).arg("--json").output().unwrap();
    assert!(out.status.success());
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(s["skipped_done"], 1, "{s}");
    assert_eq!(read(t.join("run/results.jsonl")), full);
    assert_eq!(
        stamp("000-tr_reg_003-tr_reg_017"),
        first,
        "a finished pair was redone"
    );
}

#[test]
fn scheduler_variables_pick_the_shard() {
    let tmp = setup("");
    let t = tmp.path();
    batch(t, "slurm", &[])
        .env("SLURM_ARRAY_TASK_ID", "5")
        .env("SLURM_ARRAY_TASK_MIN", "4")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .assert()
        .success();
    let text = read(t.join("slurm/results.shard-1-of-3.jsonl"));
    assert_eq!(text.lines().count(), 1);
    assert!(text.contains("\"index\":1"), "{text}");
    fails_with(
        batch(t, "k8s", &[]).env("JOB_COMPLETION_INDEX", "0"),
        Some(2),
        "JOB_COMPLETIONS",
    );
    batch(t, "k8s", &[])
        .env("JOB_COMPLETION_INDEX", "2")
        .env("JOB_COMPLETIONS", "3")
        .assert()
        .success();
    assert!(read(t.join("k8s/results.shard-2-of-3.jsonl")).contains("\"index\":2"));
    batch(t, "bad", &["--shard", "3/3"]).assert().code(2);
    // a match option out of its limits is a usage error before any pair
    let mut badk = Command::cargo_bin("adjmap").unwrap();
    badk.args(["--quiet", "batch"])
        .arg(t.join("pairs.txt"))
        .arg("-o")
        .arg(t.join("badk"))
        .args(["--k-final", "9999"]);
    fails_with(&mut badk, Some(2), "--k-final 9999: must be in");
    assert!(
        !t.join("badk").exists(),
        "work started before the usage error"
    );
}

#[test]
fn a_failing_pair_is_reported_and_the_others_finish() {
    let tmp = setup("meshes/missing.off meshes/tr_reg_001.off\n");
    let t = tmp.path();
    let out = batch(t, "run", &[]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = read(t.join("run/results.jsonl"));
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[2]["status"], "error");
    assert!(
        lines[2]["error"].as_str().unwrap().contains("missing.off"),
        "{}",
        lines[2]
    );
    assert!(!t.join("run/002-missing-tr_reg_001").exists());
    for i in [0, 1, 3] {
        assert_eq!(lines[i]["status"], "ok");
    }
    // a malformed pairs line is refused up front, naming the line
    std::fs::write(t.join("pairs.txt"), "a.off b.off c.off\n").unwrap();
    fails_with(&mut batch(t, "run2", &[]), Some(1), "line 1");
}
