//! `adjmap match` gives the same bytes for every thread count (issue #21:
//! all cores by default, results independent of it).

mod common;

use common::{adjmap, fixture};

#[test]
fn same_map_bytes_at_1_2_and_4_threads_and_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let outputs = [
        "map.map",
        "map_tgt_to_src.map",
        "C_tgt_to_src.txt",
        "C_src_to_tgt.txt",
    ];
    let mut runs = Vec::new();
    for t in [Some("1"), Some("2"), Some("4"), None] {
        let name = format!("t{}", t.unwrap_or("default"));
        let mut c = adjmap(d);
        if let Some(t) = t {
            c.args(["--threads", t]);
        }
        c.arg("match")
            .arg(fixture("faust/tr_reg_003.off"))
            .arg(fixture("faust/tr_reg_017.off"))
            .args(["-o", &name, "--no-pictures"])
            .assert()
            .success();
        let bytes: Vec<Vec<u8>> = outputs
            .iter()
            .map(|f| std::fs::read(d.join(&name).join(f)).unwrap())
            .collect();
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join(&name).join("summary.json")).unwrap())
                .unwrap();
        let used = summary["settings"]["threads"].as_u64().unwrap();
        runs.push((name, used, bytes));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as u64;
    // the default is every available core; 4 is clamped to the cores
    assert_eq!(runs[3].1, cores, "default threads");
    assert_eq!(runs[2].1, cores.min(4));
    assert_eq!((runs[0].1, runs[1].1), (1, 2.min(cores)));
    for (name, _, bytes) in &runs[1..] {
        for (f, (a, b)) in outputs.iter().zip(runs[0].2.iter().zip(bytes)) {
            assert!(a == b, "{name}/{f} differs from the 1-thread run");
        }
    }
}
