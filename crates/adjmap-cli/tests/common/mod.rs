//! Helpers shared by the `adjmap` integration tests (`hostile.rs`,
//! `probe.rs`, `cli.rs`, `batch.rs`): running the binary with a timeout, snapshots of a working
//! directory, the exit-code contract check, tiny inputs.
#![allow(dead_code)]

use assert_cmd::Command;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// `adjmap match` options that keep a tiny-fixture match to about a second
/// (small k, few ZoomOut and evaluation samples).
pub const SMALL_MATCH_ARGS: &[&str] = &[
    "--k-init",
    "10",
    "--k-final",
    "30",
    "--zoomout-samples",
    "300",
    "--samples",
    "200",
];

pub fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny")
        .join(rel)
}

/// `adjmap --no-cache -q` with a generous timeout: a hang fails the test.
pub fn adjmap(dir: &Path) -> Command {
    let mut c = Command::cargo_bin("adjmap").expect("binary");
    c.current_dir(dir)
        .arg("--no-cache")
        .arg("--quiet")
        .timeout(Duration::from_secs(120));
    c
}

/// Every path below `dir` (relative), hidden files included.
pub fn tree(dir: &Path) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.insert(p.strip_prefix(dir).unwrap().to_path_buf());
            if p.is_dir() && !p.is_symlink() {
                stack.push(p);
            }
        }
    }
    out
}

/// Output of one run: exit code (None = killed by a signal), stdout+stderr.
pub struct Run {
    pub code: Option<i32>,
    pub text: String,
    pub stdout: String,
}

pub fn run(c: &mut Command) -> Run {
    let o = c.output().expect("run adjmap");
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    Run {
        code: o.status.code(),
        text: format!("{stdout}{}", String::from_utf8_lossy(&o.stderr)),
        stdout,
    }
}

/// Runs `c` in `dir` and checks the contract: the exit code is one of
/// `codes`, there is no panic message, the output names every needle when
/// the command failed, and a failure leaves `dir` holding exactly what it
/// held before. `Err` says what was broken.
pub fn check(dir: &Path, c: &mut Command, codes: &[i32], needles: &[&str]) -> Result<Run, String> {
    let before = tree(dir);
    let r = run(c);
    let fail = |what: String| Err(format!("{what}\n--- output:\n{}", r.text));
    match r.code {
        None => return fail("killed by a signal (crash, memory limit or timeout)".into()),
        Some(code) if !codes.contains(&code) => {
            return fail(format!("exit code {code}, expected one of {codes:?}"))
        }
        _ => {}
    }
    if r.text.contains("panicked") {
        return fail("panic message in the output".into());
    }
    if r.code != Some(0) {
        if let Some(n) = needles.iter().find(|n| !r.text.contains(**n)) {
            return fail(format!("`{n}` not in the output"));
        }
        let after = tree(dir);
        let new: Vec<_> = after.difference(&before).collect();
        if !new.is_empty() {
            return fail(format!("left behind: {new:?}"));
        }
    }
    Ok(r)
}

/// [`check`] with one expected exit code (needles are checked for success
/// too); panics on a broken contract.
pub fn expect(dir: &Path, c: &mut Command, code: i32, needles: &[&str]) -> Run {
    let r = check(dir, c, &[code], needles).unwrap_or_else(|e| panic!("{e}"));
    for n in needles {
        assert!(r.text.contains(n), "`{n}` not in: {}", r.text);
    }
    r
}

pub fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A regular icosahedron (12 vertices, 20 faces), closed and clean.
pub fn icosahedron_mesh() -> mesh_io::TriMesh {
    let mut m = fuzz_targets::seed_mesh();
    (m.normals, m.colors, m.uvs) = (None, None, None);
    m
}

/// [`icosahedron_mesh`] as OFF text.
pub fn icosahedron() -> String {
    let mut b = Vec::new();
    mesh_io::write_off_to(&mut b, &icosahedron_mesh(), "ico.off").unwrap();
    String::from_utf8(b).unwrap()
}
