//! The line fast paths and the streaming reader must agree with the
//! general tokenizer path on every input, errors included.
use super::*;
use proptest::prelude::*;

/// `parse_off` with the line fast paths disabled.
fn parse_general(data: &[u8]) -> Result<TriMesh> {
    let file = Path::new("m.off");
    let head = parse_head(data, data.len() as u64, file)?;
    let mut body = Body::new(&head);
    body.fast = false;
    let (done, line) = body.lines(&data[head.body..], head.line, &head, file)?;
    if !done {
        return Err(body.truncated(&head, line, file));
    }
    Ok(body.finish())
}

fn bits(m: &TriMesh) -> (Vec<u64>, Vec<u64>) {
    let b = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect();
    (
        b(&m.positions),
        m.normals.as_deref().map(b).unwrap_or_default(),
    )
}

/// general == parse_off == read_off_path (results bit-exact, errors by
/// message). Returns whether parsing succeeded.
fn agree(data: &[u8]) -> std::result::Result<bool, TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.off");
    std::fs::write(&p, data).unwrap();
    let g = parse_general(data);
    let f = parse_off(data, "m.off");
    let s = read_off_path(&p);
    let streamed = stream_off(&p);
    match (&g, &f, &s) {
        (Ok(g), Ok(f), Ok(s)) => {
            prop_assert_eq!(bits(g), bits(f));
            prop_assert_eq!(bits(g), bits(s));
            prop_assert_eq!(&g.faces, &f.faces);
            prop_assert_eq!(&g.faces, &s.faces);
            prop_assert_eq!(&g.colors, &f.colors);
            prop_assert_eq!(&g.colors, &s.colors);
            prop_assert!(streamed.is_some(), "a valid file must stream");
        }
        (Err(g), Err(f), Err(s)) => {
            prop_assert_eq!(g.to_string(), f.to_string());
            // The streaming reader names the real path.
            prop_assert_eq!(
                g.to_string().replacen("m.off", "", 1),
                s.to_string().replacen(&p.display().to_string(), "", 1)
            );
            prop_assert!(streamed.is_none());
        }
        _ => prop_assert!(
            false,
            "general {:?} / fast {:?} / stream {:?}",
            g.is_ok(),
            f.is_ok(),
            s.is_ok()
        ),
    }
    par_agrees(&p, &g)?;
    Ok(g.is_ok())
}

/// A rayon pool with a single thread (parallel parts run in turn).
fn one_thread_pool() -> &'static rayon::ThreadPool {
    static POOL: std::sync::OnceLock<rayon::ThreadPool> = std::sync::OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
    })
}

/// The parallel streaming decoder with tiny parts (every line boundary
/// is a candidate cut) gives the general path's mesh bit for bit, or
/// `None` exactly when the general path fails (the caller then reports
/// `parse_off`'s error, checked in [`agree`]); in the global pool and in
/// a one-thread pool.
fn par_agrees(p: &Path, g: &Result<TriMesh>) -> std::result::Result<(), TestCaseError> {
    let tiny = |pieces, step| par::Split {
        pieces,
        min_piece: 1,
        step,
        buffer: 4096,
    };
    // Small steps (97, 211, 61, 150 bytes) start parts in the face
    // section too.
    let runs = [
        stream_off_with(p, tiny(2, usize::MAX)),
        stream_off_with(p, tiny(3, usize::MAX)),
        stream_off_with(p, tiny(8, usize::MAX)),
        stream_off_with(p, tiny(2, 97)),
        stream_off_with(p, tiny(3, 211)),
        stream_off_with(p, tiny(1, 61)),
        one_thread_pool().install(|| stream_off_with(p, tiny(4, 150))),
        one_thread_pool().install(|| stream_off(p)),
    ];
    for (i, r) in runs.iter().enumerate() {
        match (g, r) {
            (Ok(g), Some(r)) => {
                prop_assert_eq!(bits(g), bits(r), "run {}", i);
                prop_assert_eq!(&g.faces, &r.faces, "run {}", i);
                prop_assert_eq!(&g.colors, &r.colors, "run {}", i);
                prop_assert_eq!(&g.normals.is_some(), &r.normals.is_some());
            }
            (Err(_), None) => {}
            _ => prop_assert!(
                false,
                "run {}: general ok {} / parallel {}",
                i,
                g.is_ok(),
                r.is_some()
            ),
        }
    }
    Ok(())
}

/// Number spellings the fast path must get right or hand over.
fn num() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => any::<f64>().prop_map(|x| format!("{x}")),
        2 => (-1e3..1e3f64).prop_map(|x| format!("{x:e}")),
        2 => (-1e3..1e3f64).prop_map(|x| format!("{x:.20}")),
        1 => prop_oneof![
            Just("inf".to_string()), Just("NaN".to_string()), Just("+1.5".to_string()),
            Just("1.".to_string()), Just(".5".to_string()), Just("1e".to_string()),
            Just("0x1".to_string()), Just("1.5#c".to_string()), Just("-0".to_string()),
            Just("123456789012345678901234567890".to_string()),
        ],
    ]
}

fn sep() -> impl Strategy<Value = &'static str> {
    prop_oneof![8 => Just(" "), 1 => Just("\t"), 1 => Just("  "), 1 => Just(" \r ")]
}

fn eol() -> impl Strategy<Value = &'static str> {
    prop_oneof![
        8 => Just("\n"), 2 => Just("\r\n"), 1 => Just(" \n"), 1 => Just(" # c\n"),
        1 => Just("\n\n"), 1 => Just("\n# only a comment\n"), 1 => Just(" 7\n"),
    ]
}

/// An OFF file: `nv` vertex lines of 3 (or 6 for NOFF) numbers and
/// faces with random sizes/indices (some out of range), random
/// separators and line ends.
fn off_file() -> impl Strategy<Value = String> {
    (1usize..30, any::<bool>()).prop_flat_map(|(nv, normals)| {
        let k = if normals { 6 } else { 3 };
        let vline = (
            proptest::collection::vec((num(), sep()), k),
            eol(),
            any::<bool>(),
        );
        let face = (
            prop_oneof![8 => Just(3usize), 1 => 4usize..6, 1 => 0usize..3],
            proptest::collection::vec(0..nv as u64 + 2, 6),
            sep(),
            eol(),
        );
        (
            proptest::collection::vec(vline, nv),
            proptest::collection::vec(face, 0..30),
        )
            .prop_map(move |(vs, fs)| {
                let mut s = format!(
                    "{}\n{nv} {} 0\n",
                    if normals { "NOFF" } else { "OFF" },
                    fs.len()
                );
                for (toks, e, lead) in vs {
                    if lead {
                        s.push(' ');
                    }
                    let n = toks.len();
                    for (i, (t, sp)) in toks.into_iter().enumerate() {
                        s.push_str(&t);
                        if i + 1 < n {
                            s.push_str(sp);
                        }
                    }
                    s.push_str(e);
                }
                for (k, idx, sp, e) in fs {
                    s.push_str(&k.to_string());
                    for v in idx.iter().take(k) {
                        s.push_str(sp);
                        s.push_str(&v.to_string());
                    }
                    s.push_str(e);
                }
                s
            })
    })
}

/// Any-dialect OFF file for the parallel decoder: `OFF`/`NOFF`/`COFF`/
/// `CNOFF`, integer or float colors (3 or 4 components), comment and
/// blank lines anywhere, CRLF, polygons with face colors, header counts
/// that sometimes exceed or undercut the lines present, a trailing line
/// after the last face; in a third of the files one line is replaced by
/// a bad one (bad number, color count, index, vertex count).
fn dialect_file() -> impl Strategy<Value = String> {
    let good_num = prop_oneof![
        1 => any::<f64>().prop_map(|x| format!("{x}")),
        3 => any::<f64>().prop_map(|x| format!("{x:?}")),
        3 => (-1e3..1e3f64).prop_map(|x| format!("{x}")),
        1 => (-1e3..1e3f64).prop_map(|x| format!("{x:e}")),
        1 => (-1e3..1e3f64).prop_map(|x| format!("{x:.20}")),
        1 => (-9i32..99).prop_map(|x| x.to_string()),
    ];
    let color = prop_oneof![
        3 => proptest::collection::vec(0u32..300, 3..5)
            .prop_map(|c| c.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" ")),
        1 => proptest::collection::vec(0.0..1.2f64, 3..5)
            .prop_map(|c| c.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" ")),
    ];
    let filler = prop_oneof![
        8 => Just(""), 1 => Just("\n"), 1 => Just("# comment 3 0 1 2\n"),
        1 => Just("  \t\r\n"), 1 => Just("\r\n\r\n"),
    ];
    let eol = prop_oneof![4 => Just("\n"), 2 => Just("\r\n"), 1 => Just(" # c\r\n")];
    let bad_line = prop_oneof![
        Just("1e 0 0"),
        Just("0 0"),
        Just("0 0 x 1 2 3 4 5 6"),
        Just("2 0 1"),
        Just("3 0 1 99999"),
        Just("3 0 -1 2"),
        Just("4 0 1 2"),
        Just("0 0 0 1 2"),
    ];
    let count_delta = prop_oneof![6 => Just(0i64), 1 => -2i64..3];
    (1usize..40, 0usize..4, count_delta.clone(), count_delta).prop_flat_map(
        move |(nv, kind, dv, df)| {
            let (normals, colors) = (kind & 1 == 1, kind & 2 == 2);
            let vline = (
                proptest::collection::vec(good_num.clone(), if normals { 6 } else { 3 }),
                color.clone(),
                filler.clone(),
                eol.clone(),
            );
            let face = (
                prop_oneof![6 => Just(3usize), 2 => 4usize..7],
                proptest::collection::vec(0..nv as u64, 6),
                prop_oneof![4 => Just(""), 1 => Just(" 255 0 0"), 1 => Just(" 0.5")],
                filler.clone(),
                eol.clone(),
            );
            let corrupt = prop_oneof![
                2 => Just(None),
                1 => (0..nv + 40, bad_line.clone()).prop_map(Some),
            ];
            (
                proptest::collection::vec(vline, nv),
                proptest::collection::vec(face, 0..40),
                filler.clone(),
                corrupt,
            )
                .prop_map(move |(vs, fs, tail, corrupt)| {
                    let kw = ["OFF", "NOFF", "COFF", "CNOFF"][kind];
                    let cv = (nv as i64 + dv).max(0);
                    let cf = (fs.len() as i64 + df).max(0);
                    let mut body: Vec<String> = Vec::new();
                    for (nums, c, fill, e) in vs {
                        let mut l = nums.join(" ");
                        if colors {
                            l.push(' ');
                            l.push_str(&c);
                        }
                        body.push(format!("{fill}{l}{e}"));
                    }
                    for (k, idx, fc, fill, e) in fs {
                        let mut l = k.to_string();
                        for v in idx.iter().take(k) {
                            l.push(' ');
                            l.push_str(&v.to_string());
                        }
                        body.push(format!("{fill}{l}{fc}{e}"));
                    }
                    if let Some((i, bad)) = corrupt {
                        if let Some(l) = body.get_mut(i) {
                            *l = format!("{bad}\n");
                        }
                    }
                    format!(
                        "{kw}\r\n# counts next\n{cv} {cf} 0\n{}{tail}3 0 0 0\n",
                        body.concat()
                    )
                })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn parallel_streaming_equals_the_general_path(f in dialect_file(), cut in 0usize..40) {
        agree(f.as_bytes())?;
        let b = f.as_bytes();
        agree(&b[..b.len() - cut.min(b.len())])?;
    }

    #[test]
    fn fast_paths_and_streaming_equal_the_general_path(f in off_file(), cut in 0usize..50) {
        agree(f.as_bytes())?;
        let b = f.as_bytes();
        agree(&b[..b.len() - cut.min(b.len())])?;
    }

    #[test]
    fn written_meshes_take_the_fast_paths(
        v in proptest::collection::vec(proptest::array::uniform3(any::<f64>()), 3..40),
        normals: bool,
    ) {
        let n = v.len() as u32;
        let faces: Vec<[u32; 3]> = (0..n - 2).map(|i| [i, i + 1, n - 1 - i % 2]).collect();
        let mut m = TriMesh::new(v, faces);
        if normals {
            m.normals = Some(m.positions.iter().map(|p| [p[1], p[2], p[0]]).collect());
        }
        let mut buf = Vec::new();
        write_off_to(&mut buf, &m, "w.off").unwrap();
        prop_assert!(agree(&buf)?);
        let back = parse_off(&buf, "w.off").unwrap();
        prop_assert_eq!(bits(&back), bits(&m));
        prop_assert_eq!(back.faces, m.faces);
    }
}

#[test]
fn streaming_crosses_chunk_boundaries_and_long_lines() {
    let n = 120u32;
    let mut s = String::from("OFF\n# big\n");
    let nv = (n + 1) * (n + 1);
    let nf = 2 * n * n;
    s.push_str(&format!("{nv} {nf} 0\n"));
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / 7.0, j as f64 / 3.0);
            s.push_str(&format!("{x} {y} {}\n", (x * y).sin()));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let id = |i: u32, j: u32| j * (n + 1) + i;
            s.push_str(&format!(
                "3 {} {} {}\n",
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1)
            ));
            s.push_str(&format!(
                "3 {} {} {}\r\n",
                id(i, j),
                id(i + 1, j + 1),
                id(i, j + 1)
            ));
        }
    }
    // A comment line longer than the buffer in the middle of the faces.
    let mid = s.len() - 1000;
    let cut = mid + s[mid..].find('\n').unwrap() + 1;
    s.insert_str(cut, &format!("#{}\n", "x".repeat(3 * crate::stream::CHUNK)));
    assert!(s.len() > 4 * crate::stream::CHUNK);
    assert!(agree(s.as_bytes()).unwrap());
    // An out-of-range index in the last line: the canonical error.
    let bad = format!(
        "{}3 0 1 {nv}\n",
        &s[..s.len() - s.lines().last().unwrap().len() - 2]
    );
    assert!(!agree(bad.as_bytes()).unwrap());
}
