//! The OFF streaming reader decodes each buffer in parallel parts when the
//! rayon pool has more than one thread. It must give exactly the mesh (bit
//! for bit) and the error (same variant, same line number) of the
//! sequential reader and of `parse_off`, whatever the pool size.
//! The shared-data check runs with
//! `cargo test -p mesh-io --test off_parallel -- --ignored`.

use std::path::Path;

use mesh_io::{parse_off, read_mesh, TriMesh};

mod common;

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

/// Everything of a mesh, floats as bits (NaN-safe, `-0.0` distinct).
type Key = (
    Vec<u64>,
    Vec<[u32; 3]>,
    Option<Vec<u64>>,
    Option<Vec<[u8; 3]>>,
);

fn key(m: &TriMesh) -> Key {
    let b = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect();
    (
        b(&m.positions),
        m.faces.clone(),
        m.normals.as_deref().map(b),
        m.colors.clone(),
    )
}

/// `read_mesh` in 1-, 2- and 3-thread pools and `parse_off` agree.
fn check(path: &Path) -> Result<Key, String> {
    let data = std::fs::read(path).unwrap();
    let reference = parse_off(&data, path)
        .map(|m| key(&m))
        .map_err(|e| e.to_string());
    for n in [1, 2, 3] {
        let got = pool(n)
            .install(|| read_mesh(path))
            .map(|m| key(&m))
            .map_err(|e| e.to_string());
        assert!(
            got == reference,
            "{}: {n}-thread pool differs from parse_off ({:?} vs {:?})",
            path.display(),
            got.as_ref().err(),
            reference.as_ref().err()
        );
    }
    reference
}

/// A large OFF (several 256 KiB buffers, so many parallel parts) with
/// `kind` = 0 plain, 1 COFF with colors, 2 NOFF; CRLF on some lines,
/// comment and blank lines, polygons (quads, fan-triangulated) mixed with
/// triangles and face colors.
fn big_off(n: u32, kind: u32) -> String {
    let nv = (n + 1) * (n + 1);
    let mut s = String::from(["OFF", "COFF", "NOFF"][kind as usize]);
    s.push_str("\r\n# generated\n");
    s.push_str(&format!("{nv} {} 0\n", n * n + n * n / 2));
    let id = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / 3.0);
            s.push_str(&format!("{x} {y} {}", (x * 7.0).sin() * y));
            match kind {
                1 => s.push_str(&format!(" {} {} 0.5 1", i % 256, j % 256)),
                2 => s.push_str(&format!(" 0 {} 1", x.cos())),
                _ => {}
            }
            s.push_str(if (i + j) % 5 == 0 { "\r\n" } else { "\n" });
            if (i * 31 + j) % 97 == 0 {
                s.push_str("# a comment line 3 0 1 2\n\n");
            }
        }
    }
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if i % 2 == 0 {
                s.push_str(&format!("4 {a} {b} {c} {d} 255 0 0\r\n"));
            } else {
                s.push_str(&format!("3 {a} {b} {c}\n3 {a} {c} {d}\n"));
            }
            if (i + 3 * j) % 89 == 0 {
                s.push_str("  # comment\n\r\n");
            }
        }
    }
    s
}

#[test]
fn parallel_streaming_equals_sequential_on_large_files() {
    let dir = tempfile::tempdir().unwrap();
    for kind in 0..3 {
        let text = big_off(300, kind);
        assert!(text.len() > 8 * 256 * 1024, "{} bytes", text.len());
        let p = dir.path().join(format!("big{kind}.off"));
        std::fs::write(&p, &text).unwrap();
        let k = check(&p).unwrap();
        // 300² cells, half quads (2 triangles) and half triangle pairs.
        assert_eq!(k.1.len(), 2 * 300 * 300);
        assert_eq!(k.3.is_some(), kind == 1);
        assert_eq!(k.2.is_some(), kind == 2);

        // Errors late in the file (inside a parallel part): the same typed
        // error with the same line number from every pool size.
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        for (at, bad) in [
            (lines.len() * 2 / 3, "3 0 1 4000000000\n"),
            (lines.len() - 5, "3 0 1\n"),
            (lines.len() / 5, "0 0 zz\n"),
        ] {
            let mut t: Vec<&str> = lines.clone();
            t[at] = bad;
            std::fs::write(&p, t.concat()).unwrap();
            let e = check(&p).unwrap_err();
            assert!(
                e.contains(&format!("line {}", at + 1)),
                "kind {kind}, line {}: {e}",
                at + 1
            );
        }
        // Truncated in the middle of the faces, at a line end and inside a
        // line.
        std::fs::write(&p, lines[..lines.len() * 9 / 10].concat()).unwrap();
        let e = check(&p).unwrap_err();
        assert!(e.contains("faces, found"), "{e}");
        std::fs::write(&p, &text[..text.len() * 9 / 10]).unwrap();
        check(&p).unwrap_err();
        // More faces than claimed: the extra lines are ignored.
        std::fs::write(&p, format!("{text}3 0 1 2\n3 1 2 3\n")).unwrap();
        assert_eq!(check(&p).unwrap(), k);
    }
}

#[test]
#[ignore = "needs ../shared data"]
fn shared_off_files_agree_across_pool_sizes() {
    let Some(d) = common::shared_data_dir() else {
        eprintln!("shared data missing: skipped");
        return;
    };
    let files = common::files_under(&d, &|p: &Path| {
        p.extension().is_some_and(|e| e.eq_ignore_ascii_case("off"))
    });
    assert!(files.len() >= 100, "found {}", files.len());
    for f in &files {
        check(f).unwrap_or_else(|e| panic!("{e}"));
    }
}
