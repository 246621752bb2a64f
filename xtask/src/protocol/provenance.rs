//! Where a `report.json` came from: the command, the data it read (a
//! content hash), the pairs, and the code state. `cargo xtask reproduce`
//! judges a claim only on a report whose provenance matches the claim's
//! declared inputs ([`Provenance::mismatch`]); schema in
//! docs/REPORT_SCHEMA.md.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Provenance of one protocol report.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Provenance {
    /// Protocol (`bench-faust`, …).
    pub protocol: String,
    /// The protocol's arguments as given (after the subcommand name).
    pub args: Vec<String>,
    /// Data folder read (`None`: generated in code only).
    pub data_dir: Option<String>,
    /// SHA-256 (hex) over the names and bytes of every mesh and
    /// ground-truth file read, in sorted path order.
    pub content_hash: String,
    /// Number of files in [`Provenance::content_hash`].
    pub files_hashed: usize,
    /// Evaluated pairs `(source, target)` by shape name.
    pub pairs: Vec<[String; 2]>,
    /// `git rev-parse HEAD` of the workspace (`None` outside a checkout).
    pub git_commit: Option<String>,
    /// Whether tracked files differed from `git_commit`.
    pub git_dirty: bool,
    /// SHA-256 of `git diff HEAD` when dirty (same commit + same diff
    /// hash = same code).
    pub git_diff_hash: Option<String>,
    /// Seconds since the Unix epoch when the report was written.
    pub unix_time: u64,
    /// Wall time of the protocol run, seconds.
    pub wall_seconds: f64,
}

/// `YYYY-MM-DD HH:MM:SS UTC` of a Unix time (civil-from-days, proleptic Gregorian).
pub fn utc(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn hex(d: impl AsRef<[u8]>) -> String {
    d.as_ref().iter().map(|b| format!("{b:02x}")).collect()
}

/// Hash of the names (relative to `root` when below it) and contents of
/// `files`, sorted and deduplicated. Unreadable files hash their error.
pub fn content_hash(root: Option<&Path>, files: &[PathBuf]) -> (String, usize) {
    let mut files: Vec<&PathBuf> = files.iter().collect();
    files.sort();
    files.dedup();
    let mut h = Sha256::new();
    for f in &files {
        let name = root
            .and_then(|r| f.strip_prefix(r).ok())
            .unwrap_or(f.as_path());
        let bytes = std::fs::read(f).unwrap_or_else(|e| e.to_string().into_bytes());
        // length-prefixed fields: no two file sets hash the same stream
        for field in [name.to_string_lossy().as_bytes(), &bytes[..]] {
            h.update((field.len() as u64).to_le_bytes());
            h.update(field);
        }
    }
    (hex(h.finalize()), files.len())
}

/// `(commit, dirty, diff hash)` of the workspace checkout.
pub fn code_state() -> (Option<String>, bool, Option<String>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let git = |args: &[&str]| -> Option<Vec<u8>> {
        let o = std::process::Command::new("git")
            .arg("-C")
            .arg(&root)
            .args(args)
            .output()
            .ok()?;
        o.status.success().then_some(o.stdout)
    };
    let commit =
        git(&["rev-parse", "HEAD"]).map(|b| String::from_utf8_lossy(&b).trim().to_string());
    let diff = git(&["diff", "HEAD"]).unwrap_or_default();
    let dirty = !diff.is_empty();
    let diff_hash = dirty.then(|| hex(Sha256::digest(&diff)));
    (commit, dirty, diff_hash)
}

/// Options that change where or how fast a run happens, not what it
/// computes: ignored when provenance is compared.
const NEUTRAL_OPTIONS: &[&str] = &["--out", "--threads", "--cache"];
const NEUTRAL_FLAGS: &[&str] = &["--quiet", "-q"];

/// `args` without the neutral options ([`NEUTRAL_OPTIONS`], [`NEUTRAL_FLAGS`]).
pub fn significant_args(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip = false;
    for a in args {
        if skip {
            skip = false;
            continue;
        }
        if NEUTRAL_FLAGS.contains(&a.as_str()) {
            continue;
        }
        if NEUTRAL_OPTIONS.contains(&a.as_str()) {
            skip = true;
            continue;
        }
        if NEUTRAL_OPTIONS
            .iter()
            .any(|o| a.starts_with(&format!("{o}=")))
        {
            continue;
        }
        out.push(a.clone());
    }
    out
}

/// Options that only choose the data a matching protocol sees or how its
/// errors are measured (data folder, pairs, seed, shard, samples, geodesic
/// kind): a real-data report made with these and nothing else (besides the
/// neutral ones) runs the methods at the configuration the claims of
/// `cargo xtask reproduce` are about.
const DATA_OPTIONS: &[&str] = &[
    "--data",
    "--pairs",
    "--pair-list",
    "--seed",
    "--shard",
    "--samples",
    "--geodesics",
];

/// The first option of `args` that changes what the methods compute
/// (`--weights`, `--alpha`, `--no-diagonality`, `--methods`, `--k`,
/// `--landmarks`, …), i.e. anything but [`DATA_OPTIONS`] and the neutral
/// ones; `None` when there is none. Real-data reports are not planned by
/// `reproduce` (their paths are the user's), so this is what makes a claim
/// refuse, say, a Figure 10 run without the diagonality terms.
pub fn method_option(args: &[String]) -> Option<String> {
    let sig = significant_args(args);
    let mut it = sig.iter();
    while let Some(a) = it.next() {
        let name = a.split('=').next().unwrap_or(a);
        if !DATA_OPTIONS.contains(&name) {
            return Some(a.clone());
        }
        if !a.contains('=') {
            it.next();
        }
    }
    None
}

impl Provenance {
    /// Provenance of a run of `protocol` with `args` (the argument vector a
    /// protocol's `run` receives: its first entry, the command name, is
    /// dropped) that read `files` below `data_dir` and evaluated `pairs`.
    /// Cost: one read of every file in `files`, two `git` calls.
    pub fn collect(
        protocol: &str,
        args: &[String],
        data_dir: Option<&Path>,
        files: &[PathBuf],
        pairs: Vec<[String; 2]>,
        started: Instant,
    ) -> Self {
        let (content_hash, files_hashed) = content_hash(data_dir, files);
        let (git_commit, git_dirty, git_diff_hash) = code_state();
        Self {
            protocol: protocol.into(),
            args: args.iter().skip(1).cloned().collect(),
            data_dir: data_dir.map(|d| d.display().to_string()),
            content_hash,
            files_hashed,
            pairs,
            git_commit,
            git_dirty,
            git_diff_hash,
            unix_time: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            wall_seconds: started.elapsed().as_secs_f64(),
        }
    }

    /// The first field in which this provenance differs from a run of
    /// `protocol` with `args` on the current code (`code` =
    /// [`code_state`]), as `"field: found … expected …"`; `None` if it
    /// matches. Neutral options are ignored.
    pub fn mismatch(
        &self,
        protocol: &str,
        args: &[String],
        code: &(Option<String>, bool, Option<String>),
    ) -> Option<String> {
        if self.protocol != protocol {
            return Some(format!(
                "protocol: report is from {}, expected {protocol}",
                self.protocol
            ));
        }
        let (have, want) = (significant_args(&self.args), significant_args(args));
        if have != want {
            return Some(format!(
                "args: report was made with {have:?}, expected {want:?}"
            ));
        }
        if self.git_commit != code.0 {
            return Some(format!(
                "git_commit: report is from {}, the tree is at {}",
                self.git_commit.as_deref().unwrap_or("?"),
                code.0.as_deref().unwrap_or("?")
            ));
        }
        if (self.git_dirty, &self.git_diff_hash) != (code.1, &code.2) {
            return Some(format!(
                "git_dirty/git_diff_hash: report made on {} code, the tree now has {}",
                self.git_diff_hash
                    .as_deref()
                    .map_or("committed".to_string(), |h| format!(
                        "uncommitted changes {h}"
                    )),
                code.2
                    .as_deref()
                    .map_or("no uncommitted changes".to_string(), |h| format!(
                        "uncommitted changes {h}"
                    ))
            ));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_options_are_told_from_data_options() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let data = s(&[
            "--data",
            "d",
            "--pairs",
            "30",
            "--seed=1",
            "--geodesics",
            "heat",
        ]);
        assert_eq!(method_option(&data), None);
        assert_eq!(
            method_option(&s(&["--threads", "2", "--quiet", "--samples", "200"])),
            None
        );
        let fig10 = s(&["--data", "d", "--no-diagonality"]);
        assert_eq!(method_option(&fig10).as_deref(), Some("--no-diagonality"));
        let weights = s(&["--weights=paper", "--data", "d"]);
        assert_eq!(method_option(&weights).as_deref(), Some("--weights=paper"));
        // a value that looks like an option name is skipped with its option
        let odd = s(&["--pair-list", "--k", "--methods", "adjoint"]);
        assert_eq!(method_option(&odd).as_deref(), Some("--methods"));
    }

    #[test]
    fn neutral_options_are_ignored_and_others_are_not() {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(
            significant_args(&s(&[
                "--pairs",
                "3",
                "--out",
                "o",
                "--threads=2",
                "--quiet"
            ])),
            s(&["--pairs", "3"])
        );
        let p = Provenance {
            protocol: "bench-faust".into(),
            args: s(&["--pairs", "3", "--out", "x"]),
            git_commit: Some("abc".into()),
            ..Default::default()
        };
        let code = (Some("abc".to_string()), false, None);
        assert_eq!(
            p.mismatch("bench-faust", &s(&["--pairs", "3"]), &code),
            None
        );
        let e = p
            .mismatch("bench-faust", &s(&["--pairs", "4"]), &code)
            .unwrap();
        assert!(e.starts_with("args:"), "{e}");
        let e = p
            .mismatch("bench-scape", &s(&["--pairs", "3"]), &code)
            .unwrap();
        assert!(e.starts_with("protocol:"), "{e}");
        let later = (Some("def".to_string()), false, None);
        let e = p
            .mismatch("bench-faust", &s(&["--pairs", "3"]), &later)
            .unwrap();
        assert!(e.starts_with("git_commit:"), "{e}");
        let dirty = (Some("abc".to_string()), true, Some("1234".to_string()));
        let e = p
            .mismatch("bench-faust", &s(&["--pairs", "3"]), &dirty)
            .unwrap();
        assert!(e.starts_with("git_dirty"), "{e}");
    }

    #[test]
    fn utc_dates() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc(1_700_000_000), "2023-11-14 22:13:20 UTC");
        assert_eq!(utc(1_798_076_700), "2026-12-24 01:45:00 UTC");
    }

    #[test]
    fn content_hash_sees_names_and_bytes() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a.off"), d.path().join("b.off"));
        std::fs::write(&a, "x").unwrap();
        std::fs::write(&b, "y").unwrap();
        let h0 = content_hash(Some(d.path()), &[a.clone(), b.clone()]);
        assert_eq!(h0, content_hash(Some(d.path()), &[b.clone(), a.clone()]));
        assert_eq!(h0.1, 2);
        std::fs::write(&b, "z").unwrap();
        assert_ne!(h0.0, content_hash(Some(d.path()), &[a, b]).0);
    }
}
