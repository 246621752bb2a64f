//! Replays every input kept in `fixtures/fuzz-crashers/<target>/`: each once
//! crashed (or broke an invariant of) its target under `cargo xtask fuzz`
//! and must now give a result or a typed error, never a panic.

use std::path::PathBuf;

#[test]
fn every_kept_crasher_is_handled_without_a_panic() {
    let dir = fuzz_targets::crashers_dir();
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for e in std::fs::read_dir(&dir).expect("fixtures/fuzz-crashers exists") {
        let p = e.unwrap().path();
        if !p.is_dir() {
            continue; // README.md
        }
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            fuzz_targets::target(&name).is_some(),
            "{}: no fuzz target `{name}`",
            p.display()
        );
        for f in std::fs::read_dir(&p).unwrap() {
            files.push((name.clone(), f.unwrap().path()));
        }
    }
    files.sort();
    let mut failures = Vec::new();
    for (name, path) in &files {
        let data = std::fs::read(path).unwrap();
        if let Err(msg) = fuzz_targets::exec(fuzz_targets::target(name).unwrap(), &data) {
            failures.push(format!("{}: {msg}", path.display()));
        }
    }
    println!(
        "{} crashers replayed, {} panicked",
        files.len(),
        failures.len()
    );
    assert!(failures.is_empty(), "{failures:#?}");
}
