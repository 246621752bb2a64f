//! CLI probe (issue #18, deliverable 5): a few hundred generated hostile
//! inputs of the issue's families — malformed, truncated, mutated and
//! huge-count mesh files of every format, NaN coordinates, bad maps, `.vts`,
//! fields, landmarks and manifests, out-of-range options, non-regular files,
//! unwritable output paths — each run through the `adjmap` binary under an
//! address-space limit (`ulimit -v`) and a timeout. Every case asserts the
//! exit-code contract of docs/CLI.md for its class (0 ok, 1 bad input
//! naming the file, 2 usage error naming the option; never a signal, a
//! panic or a hang) and that a failing command leaves no new file behind.
//! Prints the number of cases and of contract failures (which must be 0).

mod common;

use assert_cmd::Command;
use common::{check, icosahedron, icosahedron_mesh, tree, write};
use fuzz_targets::Mutator;
use mesh_io::{GltfContainer, PlyEncoding};
use std::ffi::OsString;
use std::path::Path;
use std::time::{Duration, Instant};
use tempfile::TempDir;

/// Address space each `adjmap` run may map (KiB, `ulimit -v`): 2 GiB.
const MEMORY_LIMIT_KIB: u64 = 2 << 20;
/// Wall time of one case (debug build) before it counts as a hang.
const CASE_TIMEOUT: Duration = Duration::from_secs(30);
/// Mutated files per seed file.
const MUTATIONS: usize = 24;

/// What the contract requires of a case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    /// Exit 0.
    Ok,
    /// Exit 1, the output naming the input.
    Input,
    /// Exit 2, the output naming the option.
    Usage,
    /// Mutated input: 0 or 1 (then naming the input).
    OkOrInput,
}

impl Class {
    fn codes(self) -> &'static [i32] {
        match self {
            Class::Ok => &[0],
            Class::Input => &[1],
            Class::Usage => &[2],
            Class::OkOrInput => &[0, 1],
        }
    }
}

struct Case {
    family: &'static str,
    args: Vec<OsString>,
    class: Class,
    needle: String,
    env: Option<(&'static str, String)>,
}

#[derive(Default)]
struct Probe {
    cases: Vec<Case>,
}

impl Probe {
    /// A case `adjmap ARGS` of `class`; a failure must mention `needle`.
    fn add<S: AsRef<std::ffi::OsStr>>(
        &mut self,
        family: &'static str,
        class: Class,
        needle: &str,
        args: &[S],
    ) {
        self.cases.push(Case {
            family,
            args: args.iter().map(|a| a.as_ref().to_owned()).collect(),
            class,
            needle: needle.to_string(),
            env: None,
        });
    }

    /// The last case, run with `key=value` in its environment.
    fn with_env(&mut self, key: &'static str, value: impl Into<String>) {
        self.cases.last_mut().unwrap().env = Some((key, value.into()));
    }
}

/// `adjmap --no-cache -q` under `ulimit -v` and [`CASE_TIMEOUT`].
fn capped(dir: &Path) -> Command {
    let mut c = Command::new("sh");
    c.current_dir(dir)
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_LIMIT_KIB} && exec \"$0\" \"$@\""
        ))
        .arg(assert_cmd::cargo::cargo_bin("adjmap"))
        .args(["--no-cache", "--quiet"])
        .timeout(CASE_TIMEOUT);
    c
}

/// Removes what a successful case wrote, so every case starts from the same tree.
fn restore(dir: &Path, before: &std::collections::BTreeSet<std::path::PathBuf>) {
    let after = tree(dir);
    for p in after.difference(before) {
        let p = dir.join(p);
        let _ = if p.is_dir() && !p.is_symlink() {
            std::fs::remove_dir_all(&p)
        } else {
            std::fs::remove_file(&p)
        };
    }
}

fn lines(v: impl IntoIterator<Item = impl std::fmt::Display>) -> String {
    v.into_iter().map(|x| format!("{x}\n")).collect()
}

/// `s` with the first occurrence of `from` replaced by `to` (which must exist).
fn replace_once(s: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    let i = s
        .windows(from.len())
        .position(|w| w == from)
        .unwrap_or_else(|| panic!("{:?} not in seed", String::from_utf8_lossy(from)));
    [&s[..i], to, &s[i + from.len()..]].concat()
}

/// `text` with the first coordinate of its first vertex line replaced by
/// `v`: the line after `end_header` (PLY), the first `v ` line (OBJ), the
/// third line (OFF).
fn set_first_coordinate(text: &[u8], ext: &str, v: &str) -> Vec<u8> {
    let s = String::from_utf8(text.to_vec()).unwrap();
    let start = match ext {
        "ply" => s.find("end_header\n").unwrap() + "end_header\n".len(),
        "obj" => s.find("\nv ").unwrap() + 3,
        _ => s.match_indices('\n').nth(1).unwrap().0 + 1,
    };
    let end = start + s[start..].find(' ').unwrap();
    format!("{}{v}{}", &s[..start], &s[end..]).into_bytes()
}

/// The icosahedron in every format: (file name, bytes, header counts
/// guard truncation, coordinates in text).
fn mesh_files() -> Vec<(&'static str, Vec<u8>, bool, bool)> {
    let m = icosahedron_mesh();
    let ply = |e| {
        let mut b = Vec::new();
        mesh_io::write_ply_to(&mut b, &m, e, "x").unwrap();
        b
    };
    let gltf = |c| {
        let mut b = Vec::new();
        mesh_io::write_gltf_to(&mut b, &m, c, "x").unwrap();
        b
    };
    let mut obj = Vec::new();
    mesh_io::write_obj_to(&mut obj, &m, "x").unwrap();
    vec![
        ("ico.off", icosahedron().into_bytes(), true, true),
        ("ico_ascii.ply", ply(PlyEncoding::Ascii), true, true),
        (
            "ico_le.ply",
            ply(PlyEncoding::BinaryLittleEndian),
            true,
            false,
        ),
        ("ico_be.ply", ply(PlyEncoding::BinaryBigEndian), true, false),
        ("ico.obj", obj, false, true),
        ("ico.gltf", gltf(GltfContainer::Json), true, false),
        ("ico.glb", gltf(GltfContainer::Binary), true, false),
    ]
}

/// Mesh files of every format: valid, truncated, empty, garbage, huge
/// counts, NaN coordinates, another format's content, mutated.
fn mesh_family(d: &Path, p: &mut Probe, mu: &mut Mutator) {
    let off = icosahedron().into_bytes();
    for (name, bytes, counted, text) in mesh_files() {
        write(d, name, &bytes);
        p.add("mesh", Class::Ok, name, &["validate", name]);
        p.add("mesh", Class::Ok, name, &["basis", name, "-k", "5"]);
        let ext = name.rsplit('.').next().unwrap();
        let stem = name.trim_end_matches(&format!(".{ext}")).to_string();
        let bad = |tag: &str, content: &[u8], class: Class, p: &mut Probe| {
            let f = format!("{stem}_{tag}.{ext}");
            write(d, &f, content);
            p.add("mesh", class, &f, &["validate", &f]);
        };
        for pct in [10, 30, 50, 70, 90] {
            let class = if counted {
                Class::Input
            } else {
                Class::OkOrInput
            };
            bad(
                &format!("trunc{pct}"),
                &bytes[..bytes.len() * pct / 100],
                class,
                p,
            );
        }
        bad("empty", b"", Class::Input, p);
        let garbage: Vec<u8> = (0..200).map(|_| mu.rng.next_u64() as u8).collect();
        bad("garbage", &garbage, Class::Input, p);
        let huge: Vec<Vec<u8>> = match ext {
            "off" => vec![
                replace_once(&bytes, b"12 20 0", b"4000000000 20 0"),
                replace_once(&bytes, b"12 20 0", b"12 18446744073709551615 0"),
            ],
            "ply" => vec![
                replace_once(&bytes, b"element vertex 12", b"element vertex 4000000000"),
                replace_once(&bytes, b"element face 20", b"element face 4294967295"),
            ],
            "obj" => vec![[&bytes[..], b"f 1 2 4000000000\n"].concat()],
            _ => vec![
                replace_once(&bytes, b"\"count\":12", b"\"count\":4294967295"),
                replace_once(&bytes, b"\"count\":60", b"\"count\":99999999"),
            ],
        };
        for (k, h) in huge.iter().enumerate() {
            bad(&format!("huge{k}"), h, Class::Input, p);
        }
        if text {
            for (k, v) in ["nan", "inf", "-1e999"].iter().enumerate() {
                let t = set_first_coordinate(&bytes, ext, v);
                bad(&format!("nan{k}"), &t, Class::Input, p);
            }
        }
        if ext != "off" {
            bad("offtext", &off, Class::Input, p);
        }
        for k in 0..MUTATIONS {
            let m = mu.next_input(std::slice::from_ref(&bytes));
            bad(&format!("mut{k}"), &m, Class::OkOrInput, p);
        }
    }
    p.add(
        "mesh",
        Class::Ok,
        "",
        &["render", "ico.off", "-o", "x.png", "--size", "32"],
    );
}

/// Map files for `eval` and `transfer`, `.vts` ground truth, fields.
fn map_family(d: &Path, p: &mut Probe, mu: &mut Mutator) {
    let id = lines(0..12);
    let id_map = format!("# adjmap-map v1 from=12 to=12 base=0\n{id}");
    write(d, "id.txt", &id);
    write(d, "id.map", &id_map);
    write(d, "id.vts", lines(1..=12));
    write(d, "f.txt", lines((0..12).map(|i| i as f64 * 0.5)));
    let eval = |map: &str| -> Vec<String> {
        [
            "eval",
            map,
            "--src",
            "ico.off",
            "--tgt",
            "ico.off",
            "--gt-identity",
            "--samples",
            "0",
        ]
        .map(String::from)
        .to_vec()
    };
    let add = |p: &mut Probe, family, class, needle: &str, args: &[String]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        p.add(family, class, needle, &a);
    };
    for ok in ["id.txt", "id.map", "id.vts"] {
        add(p, "map", Class::Ok, ok, &eval(ok));
    }
    let mut bad_maps: Vec<(&str, String)> = vec![
        ("short.txt", lines(0..11)),
        ("long.txt", lines(0..13)),
        (
            "oor.txt",
            lines((0..12).map(|i| if i == 7 { 12 } else { i })),
        ),
        ("neg.txt", id.replacen("3\n", "-1\n", 1)),
        ("nan.txt", id.replacen("3\n", "nan\n", 1)),
        ("big.txt", id.replacen("3\n", "4294967296\n", 1)),
        ("float.txt", id.replacen("3\n", "1.5\n", 1)),
        ("hex.txt", id.replacen("3\n", "0x3\n", 1)),
        ("empty.txt", String::new()),
        ("blank_mid.txt", id.replacen("3\n", "3\n\n", 1)),
        ("words.txt", "this is not a map\n".into()),
        ("hdr_from.map", id_map.replacen("from=12", "from=13", 1)),
        ("hdr_to.map", id_map.replacen("to=12", "to=5", 1)),
        ("hdr_base.map", id_map.replacen("base=0", "base=2", 1)),
        ("hdr_v2.map", id_map.replacen("v1", "v2", 1)),
        ("hdr_missing.map", id_map.replacen(" to=12 base=0", "", 1)),
        (
            "hdr_huge.map",
            id_map.replacen("from=12", "from=4294967295", 1),
        ),
        (
            "hdr_huge_to.map",
            id_map.replacen("to=12", "to=99999999999", 1),
        ),
        ("zero.vts", lines(0..12)),
        ("big.vts", lines(2..=13)),
    ];
    for name in mutated(d, mu, id_map.clone().into_bytes(), "mut", "map", MUTATIONS) {
        add(p, "map", Class::OkOrInput, &name, &eval(&name));
    }
    let garbage: Vec<u8> = (0..100).map(|_| mu.rng.next_u64() as u8).collect();
    write(d, "garbage.txt", &garbage);
    add(p, "map", Class::Input, "garbage.txt", &eval("garbage.txt"));
    for (name, content) in bad_maps.drain(..) {
        write(d, name, &content);
        add(p, "map", Class::Input, name, &eval(name));
    }
    for m in ["short.txt", "oor.txt", "hdr_to.map", "id.txt"] {
        let class = if m == "id.txt" {
            Class::Ok
        } else {
            Class::Input
        };
        p.add("map", class, m, &transfer(m, "t.ply"));
    }
    // Ground truth `.vts` pairs.
    let gt = |a: &str, b: &str| {
        [
            "eval",
            "id.txt",
            "--src",
            "ico.off",
            "--tgt",
            "ico.off",
            "--samples",
            "0",
            "--gt-vts",
            a,
            b,
        ]
        .map(String::from)
        .to_vec()
    };
    add(p, "vts", Class::Ok, "", &gt("id.vts", "id.vts"));
    for bad in [
        "zero.vts",
        "big.vts",
        "empty.txt",
        "neg.txt",
        "words.txt",
        "nan.txt",
    ] {
        add(p, "vts", Class::Input, bad, &gt(bad, "id.vts"));
        add(p, "vts", Class::Input, bad, &gt("id.vts", bad));
    }
    let mut sym = gt("id.vts", "id.vts");
    sym.extend(["--sym-vts".into(), "big.vts".into()]);
    add(p, "vts", Class::Input, "big.vts", &sym);
    // Per-vertex fields.
    for (name, content) in [
        ("fshort.txt", lines(0..11)),
        (
            "fnan.txt",
            lines((0..12).map(|i| if i == 4 { f64::NAN } else { 1.0 })),
        ),
        (
            "finf.txt",
            lines((0..12).map(|i| if i == 4 { f64::INFINITY } else { 1.0 })),
        ),
        ("fwords.txt", "one\ntwo\n".into()),
    ] {
        write(d, name, content);
        p.add(
            "field",
            Class::Input,
            name,
            &[
                "render", "ico.off", "--field", name, "-o", "x.png", "--size", "32",
            ],
        );
    }
    p.add(
        "field",
        Class::Ok,
        "",
        &[
            "render", "ico.off", "--field", "f.txt", "-o", "x.png", "--size", "32",
        ],
    );
}

/// `count` mutations of `seed` written as `PREFIX<k>.EXT`; their names.
fn mutated(
    d: &Path,
    mu: &mut Mutator,
    seed: impl Into<Vec<u8>>,
    prefix: &str,
    ext: &str,
    count: usize,
) -> Vec<String> {
    let seed = [seed.into()];
    (0..count)
        .map(|k| {
            let name = format!("{prefix}{k}.{ext}");
            write(d, &name, mu.next_input(&seed));
            name
        })
        .collect()
}

/// `adjmap transfer MAP --src ico.off --tgt ico.off --function f.txt -o OUT`.
fn transfer(map: &str, out: &str) -> Vec<String> {
    let a = [
        "transfer",
        map,
        "--src",
        "ico.off",
        "--tgt",
        "ico.off",
        "--function",
        "f.txt",
    ];
    a.iter()
        .chain(&["-o", out])
        .map(|s| s.to_string())
        .collect()
}

/// `adjmap match ico.off ico.off -o OUT` with small bases.
fn match_to<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "match",
        "ico.off",
        "ico.off",
        "-o",
        out,
        "--method",
        "standard",
        "--k-init",
        "6",
        "--k-final",
        "10",
        "--zoomout-samples",
        "0",
        "--samples",
        "0",
        "--no-pictures",
    ];
    v.extend_from_slice(extra);
    v
}

/// [`match_to`] `out`.
fn match_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    match_to("out", extra)
}

fn landmark_family(d: &Path, p: &mut Probe, mu: &mut Mutator) {
    let good = "# src tgt\n0 0\n5 5\n11 11\n";
    write(d, "lm.txt", good);
    p.add(
        "landmarks",
        Class::Ok,
        "",
        &match_args(&["--landmarks", "lm.txt"]),
    );
    let many = lines((0..101).map(|i| format!("{} {}", i % 12, i % 12)));
    let bad: Vec<(&str, Vec<u8>)> = vec![
        ("lm_three.txt", b"0 1 2\n".to_vec()),
        ("lm_one.txt", b"5\n".to_vec()),
        ("lm_oor.txt", b"12 0\n".to_vec()),
        ("lm_oor2.txt", b"0 4294967295\n".to_vec()),
        ("lm_neg.txt", b"-1 0\n".to_vec()),
        ("lm_words.txt", b"head tail\n".to_vec()),
        ("lm_float.txt", b"1.5 2\n".to_vec()),
        ("lm_many.txt", many.into_bytes()),
        ("lm_binary.txt", b"\xff\xfe\x00\x01 2\n".to_vec()),
    ];
    for (name, content) in bad {
        write(d, name, content);
        p.add(
            "landmarks",
            Class::Input,
            name,
            &match_args(&["--landmarks", name]),
        );
    }
    for name in mutated(
        d,
        mu,
        good.as_bytes().to_vec(),
        "lm_mut",
        "txt",
        MUTATIONS / 2,
    ) {
        p.add(
            "landmarks",
            Class::OkOrInput,
            &name,
            &match_args(&["--landmarks", &name]),
        );
    }
}

fn manifest_family(d: &Path, p: &mut Probe, mu: &mut Mutator) {
    for s in ["a.off", "b.off", "c.off"] {
        write(d, s, icosahedron());
    }
    write(d, "a.vts", lines(1..=12));
    let good = r#"{"name":"ico","shapes":["a.off","b.off","c.off"],"correspondence":"identity","m":6,"n_functions":2}"#;
    write(d, "M.json", good);
    p.add(
        "manifest",
        Class::Ok,
        "",
        &["highlight", "M.json", "-o", "hl"],
    );
    let nested = format!("{}{}", "[".repeat(5000), "]".repeat(5000));
    // (file, text replaced in the good manifest, replacement, name in the message)
    let shapes = r#""a.off","b.off","c.off""#;
    let edits: &[(&str, &str, &str, &str)] = &[
        ("m_noshapes.json", shapes, "", ""),
        ("m_oneshape.json", shapes, r#""a.off""#, ""),
        ("m_m0.json", r#""m":6"#, r#""m":0"#, ""),
        ("m_m2.json", r#""m":6"#, r#""m":2"#, ""),
        ("m_mhuge.json", r#""m":6"#, r#""m":100000"#, ""),
        ("m_mneg.json", r#""m":6"#, r#""m":-1"#, ""),
        ("m_mfloat.json", r#""m":6"#, r#""m":1e300"#, ""),
        ("m_mbig.json", r#""m":6"#, r#""m":18446744073709551616"#, ""),
        ("m_nf0.json", r#""n_functions":2"#, r#""n_functions":0"#, ""),
        (
            "m_nfbig.json",
            r#""n_functions":2"#,
            r#""n_functions":7"#,
            "",
        ),
        ("m_corr.json", r#""identity""#, r#""bogus""#, ""),
        (
            "m_vtscount.json",
            r#""identity""#,
            r#"{"vts":["a.vts"]}"#,
            "",
        ),
        (
            "m_up.json",
            r#","n_functions"#,
            r#","up":"x","n_functions"#,
            "",
        ),
        ("m_missing.json", "c.off", "nope.off", "nope.off"),
        ("m_badshape.json", "c.off", "m_text.json", "m_text.json"),
        ("m_shapedir.json", "c.off", "adir.off", "adir.off"),
        (
            "m_vtsmissing.json",
            r#""identity""#,
            r#"{"vts":["a.vts","a.vts","x.vts"]}"#,
            "x.vts",
        ),
    ];
    let mut bad: Vec<(&str, String, &str)> = vec![
        ("m_empty.json", String::new(), "m_empty.json"),
        ("m_text.json", "not json".into(), "m_text.json"),
        ("m_nested.json", nested, "m_nested.json"),
        ("m_array.json", "[1,2,3]".into(), "m_array.json"),
    ];
    for &(name, from, to, needle) in edits {
        let needle = if needle.is_empty() { name } else { needle };
        bad.push((name, good.replacen(from, to, 1), needle));
    }
    for (name, content, needle) in bad {
        write(d, name, content);
        p.add(
            "manifest",
            Class::Input,
            needle,
            &["highlight", name, "-o", "hl"],
        );
    }
    for name in mutated(
        d,
        mu,
        good.as_bytes().to_vec(),
        "m_mut",
        "json",
        MUTATIONS / 2,
    ) {
        p.add(
            "manifest",
            Class::OkOrInput,
            &name,
            &["highlight", &name, "-o", "hl"],
        );
    }
}

fn option_family(p: &mut Probe) {
    let u = Class::Usage;
    for s in ["0", "-1", "abc", "16385", "4294967296"] {
        p.add(
            "options",
            u,
            "--size",
            &["render", "ico.off", "-o", "x.png", "--size", s],
        );
    }
    for k in ["0", "abc", "100000", "-5"] {
        p.add("options", u, "-k", &["basis", "ico.off", "-k", k]);
    }
    for (opt, v) in [
        ("--k-init", "0"),
        ("--k-init", "4294967296"),
        ("--k-final", "999999"),
        ("--method", "bogus"),
        ("--refine", "bogus"),
        ("--recovery", "bogus"),
        ("--up", "x"),
        ("--samples", "-1"),
        ("--zoomout-samples", "nan"),
    ] {
        p.add(
            "options",
            u,
            opt,
            &["match", "ico.off", "ico.off", "-o", "out", opt, v],
        );
    }
    for t in ["0", "abc", "-1"] {
        p.add(
            "options",
            u,
            "--threads",
            &["--threads", t, "basis", "ico.off"],
        );
    }
    p.add(
        "options",
        u,
        "--view",
        &["render", "ico.off", "-o", "x.png", "--view", "top"],
    );
    p.add("options", u, "x.jpg", &["render", "ico.off", "-o", "x.jpg"]);
    p.add("options", u, "-o", &transfer("id.txt", "x.png"));
    p.add(
        "options",
        u,
        "--plot",
        &[
            "eval",
            "id.txt",
            "--src",
            "ico.off",
            "--tgt",
            "ico.off",
            "--gt-identity",
            "--plot",
            "p.pdf",
        ],
    );
    p.add("options", u, "bogus", &["bogus"]);
    p.add("options", u, "--bogus", &["validate", "ico.off", "--bogus"]);
    p.add("options", u, "--out", &["match", "ico.off", "ico.off"]);
    p.add("options", u, "<MESH>", &["basis"]);
    p.add(
        "options",
        u,
        "--gt",
        &["eval", "id.txt", "--src", "ico.off", "--tgt", "ico.off"],
    );
    p.add(
        "options",
        u,
        "--sym-vts",
        &[
            "eval",
            "id.txt",
            "--src",
            "ico.off",
            "--tgt",
            "ico.off",
            "--gt-identity",
            "--sym-vts",
            "id.vts",
        ],
    );
    p.add(
        "options",
        u,
        "--gt-vts",
        &[
            "eval", "id.txt", "--src", "ico.off", "--tgt", "ico.off", "--gt-vts", "id.vts",
        ],
    );
    p.add("options", u, "Usage", &[] as &[&str]);
}

#[cfg(unix)]
fn nonregular_family(d: &Path, p: &mut Probe) {
    use std::os::unix::fs::symlink;
    std::fs::create_dir(d.join("adir.off")).unwrap();
    symlink("/dev/zero", d.join("zero.off")).unwrap();
    symlink("/dev/null", d.join("null.ply")).unwrap();
    symlink("/dev/urandom", d.join("rand.txt")).unwrap();
    symlink("loop.off", d.join("loop.off")).unwrap();
    let fifo = std::process::Command::new("mkfifo")
        .arg(d.join("fifo.obj"))
        .status()
        .is_ok_and(|s| s.success());
    let long = format!("{}.off", "x".repeat(300));
    let mut inputs = vec![
        "adir.off",
        "zero.off",
        "null.ply",
        "loop.off",
        "missing.off",
        &long,
    ];
    if fifo {
        inputs.push("fifo.obj");
    }
    for f in &inputs {
        let needle = if f.len() > 100 { "xxxx" } else { f };
        p.add("nonregular", Class::Input, needle, &["validate", f]);
    }
    for f in ["zero.off", "adir.off", "missing.off"] {
        p.add("nonregular", Class::Input, f, &["basis", f]);
    }
    for f in ["rand.txt", "adir.off", "missing.off"] {
        p.add(
            "nonregular",
            Class::Input,
            f,
            &[
                "eval",
                f,
                "--src",
                "ico.off",
                "--tgt",
                "ico.off",
                "--gt-identity",
            ],
        );
        p.add(
            "nonregular",
            Class::Input,
            f,
            &["render", "ico.off", "--field", f, "-o", "x.png"],
        );
        p.add(
            "nonregular",
            Class::Input,
            f,
            &match_args(&["--landmarks", f]),
        );
        p.add("nonregular", Class::Input, f, &["highlight", f, "-o", "hl"]);
    }
}

/// Output paths that cannot be written, and injected write failures.
fn output_family(d: &Path, p: &mut Probe) {
    write(d, "plain.txt", "a file, not a directory\n");
    let i = Class::Input;
    p.add("output", i, "plain.txt", &match_to("plain.txt/out", &[]));
    p.add(
        "output",
        i,
        "plain.txt",
        &["render", "ico.off", "-o", "plain.txt/x.png", "--size", "32"],
    );
    p.add(
        "output",
        i,
        "/proc/adjmap-probe",
        &match_to("/proc/adjmap-probe", &[]),
    );
    p.add(
        "output",
        i,
        "/proc/adjmap-probe.png",
        &[
            "render",
            "ico.off",
            "-o",
            "/proc/adjmap-probe.png",
            "--size",
            "32",
        ],
    );
    p.add(
        "output",
        i,
        "/proc/adjmap-probe",
        &transfer("id.txt", "/proc/adjmap-probe.ply"),
    );
    write(
        d,
        "dup.off",
        "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 1 0\n3 0 1 2\n3 0 4 3\n",
    );
    p.add(
        "output",
        i,
        "/proc/adjmap-probe",
        &["validate", "dup.off", "--fix", "-o", "/proc/adjmap-probe"],
    );
    p.add(
        "output",
        i,
        "plain.txt",
        &["validate", "dup.off", "--fix", "-o", "plain.txt"],
    );
    p.add(
        "output",
        i,
        "/proc/adjmap-probe",
        &["highlight", "M.json", "-o", "/proc/adjmap-probe"],
    );
    for n in 1..=7 {
        p.add("output", i, "injected failure", &match_args(&[]));
        p.with_env("ADJMAP_FAIL_WRITE", n.to_string());
    }
    for n in 1..=2 {
        p.add(
            "output",
            i,
            "injected failure",
            &transfer("id.txt", "t.ply"),
        );
        p.with_env("ADJMAP_FAIL_WRITE", n.to_string());
    }
    p.add(
        "output",
        i,
        "injected failure",
        &["render", "ico.off", "-o", "x.png", "--size", "32"],
    );
    p.with_env("ADJMAP_FAIL_WRITE", "1");
    // A read-only directory (not enforced for root, so only then a case).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = d.join("ro");
        std::fs::create_dir(&ro).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        if std::fs::write(ro.join("probe"), b"x").is_ok() {
            std::fs::remove_file(ro.join("probe")).unwrap();
        } else {
            p.add("output", i, "ro/out", &match_to("ro/out", &[]));
            p.add(
                "output",
                i,
                "ro/x.png",
                &["render", "ico.off", "-o", "ro/x.png", "--size", "32"],
            );
        }
    }
}

#[test]
fn probe_hostile_inputs_keep_the_exit_code_contract() {
    let tmp = TempDir::new().unwrap();
    let d = tmp.path();
    // The memory limit really applies to the child.
    let limits = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_LIMIT_KIB} && cat /proc/self/limits"
        ))
        .output()
        .unwrap();
    let limits = String::from_utf8_lossy(&limits.stdout);
    let want = (MEMORY_LIMIT_KIB * 1024).to_string();
    assert!(
        limits
            .lines()
            .any(|l| l.starts_with("Max address space") && l.contains(&want)),
        "ulimit -v did not set RLIMIT_AS: {limits}"
    );

    let mut p = Probe::default();
    let mut mu = Mutator::new(0x0000_5EED_0018, 1 << 16);
    mesh_family(d, &mut p, &mut mu);
    map_family(d, &mut p, &mut mu);
    landmark_family(d, &mut p, &mut mu);
    manifest_family(d, &mut p, &mut mu);
    option_family(&mut p);
    #[cfg(unix)]
    nonregular_family(d, &mut p);
    output_family(d, &mut p);

    let t0 = Instant::now();
    let mut failures = Vec::new();
    let mut per_family: std::collections::BTreeMap<&str, (usize, usize)> = Default::default();
    let mut slowest = (Duration::ZERO, String::new());
    for c in &p.cases {
        let before = tree(d);
        let mut cmd = capped(d);
        cmd.args(&c.args);
        if let Some((k, v)) = &c.env {
            cmd.env(k, v);
        }
        let shown = format!(
            "[{}] {}adjmap {}",
            c.family,
            c.env
                .as_ref()
                .map_or(String::new(), |(k, v)| format!("{k}={v} ")),
            c.args
                .iter()
                .map(|a| a.to_string_lossy())
                .collect::<Vec<_>>()
                .join(" ")
        );
        let t = Instant::now();
        let needles: Vec<&str> = Some(c.needle.as_str())
            .filter(|n| !n.is_empty())
            .into_iter()
            .collect();
        let r = check(d, &mut cmd, c.class.codes(), &needles);
        let dt = t.elapsed();
        if dt > slowest.0 {
            slowest = (dt, shown.clone());
        }
        let e = per_family.entry(c.family).or_default();
        e.0 += 1;
        if let Err(why) = r {
            e.1 += 1;
            failures.push(format!("{shown} ({:.1} s): {why}", dt.as_secs_f64()));
        }
        restore(d, &before);
    }
    for (f, (n, bad)) in &per_family {
        println!("probe family {f:<11} {n:>4} cases, {bad} contract failures");
    }
    println!(
        "probe: {} cases, {} contract failures, {:.1} s (slowest {:.2} s: {})",
        p.cases.len(),
        failures.len(),
        t0.elapsed().as_secs_f64(),
        slowest.0.as_secs_f64(),
        slowest.1
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
