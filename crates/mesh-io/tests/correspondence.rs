//! `.vts`, plain maps, `adjmap-map` files and ground truth from `.vts` pairs.
mod common;

use mesh_io::*;
use proptest::prelude::*;

#[test]
fn vts_is_one_based_with_crlf_and_trailing_blank_lines() {
    let v = parse_vts(b"3\r\n1\r\n 2 \r\n\r\n\n", "a.vts", Some(3)).unwrap();
    assert_eq!(v, vec![2, 0, 1]);
    // A 0 in a 1-based file says so (issue #18 row 18: it used to read
    // "index -1 out of range").
    let e = parse_vts(b"1\n0\n", "a.vts", None).unwrap_err();
    assert!(
        matches!(
            e,
            MeshIoError::Parse {
                at: Location::Line(2),
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("index 0 in a 1-based file"), "{e}");
    let e = parse_vts(b"1\n4\n", "a.vts", Some(3)).unwrap_err();
    assert!(matches!(
        e,
        MeshIoError::IndexOutOfRange {
            index: 3,
            n: 3,
            at: Location::Line(2),
            ..
        }
    ));
    assert!(e.to_string().contains("a.vts"));
    assert!(matches!(
        parse_vts(b"1\n\n2\n", "a.vts", None),
        Err(MeshIoError::Parse {
            at: Location::Line(2),
            ..
        })
    ));
    assert!(matches!(
        parse_vts(b"1\n2 3\n", "a.vts", None),
        Err(MeshIoError::Parse { .. })
    ));
    assert!(matches!(
        parse_vts(b"1.5\n", "a.vts", None),
        Err(MeshIoError::Parse { .. })
    ));
}

#[test]
fn pair_lists_keep_order_and_name_bad_lines() {
    let text = b"# FAUST_r test split\ntr_reg_080 tr_reg_081\r\n\n  tr_reg_081\ttr_reg_082  \n";
    let pairs = parse_pair_list(text, "test_pairs.txt").unwrap();
    assert_eq!(
        pairs,
        vec![
            ("tr_reg_080".to_string(), "tr_reg_081".to_string()),
            ("tr_reg_081".to_string(), "tr_reg_082".to_string()),
        ]
    );
    for (bad, line) in [(&b"a b\nc\n"[..], 2), (&b"a b c\n"[..], 1)] {
        let e = parse_pair_list(bad, "p.txt").unwrap_err();
        assert!(
            matches!(e, MeshIoError::Parse { at: Location::Line(l), .. } if l == line),
            "{e}"
        );
        assert!(e.to_string().contains("p.txt"), "{e}");
    }
    assert!(matches!(
        parse_pair_list(b"a \xff\n", "p.txt").unwrap_err(),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        read_pair_list("/nonexistent/pairs.txt").unwrap_err(),
        MeshIoError::Io { .. }
    ));
}

#[test]
fn plain_map_is_zero_based() {
    assert_eq!(
        parse_vertex_map(b"0\n2\n1\n", "l2c", Some(3)).unwrap(),
        vec![0, 2, 1]
    );
    assert!(matches!(
        parse_vertex_map(b"0\n3\n", "l2c", Some(3)),
        Err(MeshIoError::IndexOutOfRange { index: 3, .. })
    ));
}

#[test]
fn map_file_header_and_bases() {
    let m = parse_map_file(
        b"# adjmap-map v1 from=3 to=2 base=1 name=x\n1\n# comment\n2\n2\n",
        "m.map",
    )
    .unwrap();
    assert_eq!(
        m,
        MapFile {
            n_from: 3,
            n_to: 2,
            target: vec![0, 1, 1]
        }
    );
    for bad in [
        &b"0\n1\n"[..],
        b"# adjmap-map v2 from=1 to=1 base=0\n0\n",
        b"# adjmap-map v1 from=1 base=0\n0\n",
        b"# adjmap-map v1 from=2 to=2 base=0\n0\n",
        b"# adjmap-map v1 from=1 to=2 base=0\n2\n",
        b"# adjmap-map v1 from=1 to=2 base=7\n0\n",
        b"# adjmap-map v1 from=99999999999 to=2 base=0\n0\n",
    ] {
        let e = parse_map_file(bad, "m.map").unwrap_err();
        assert!(e.to_string().contains("m.map"), "{e}");
    }
}

#[test]
fn ground_truth_direction_b_to_a() {
    // Shape A has 4 vertices, B has 3. Entry k: A.vts[k] <-> B.vts[k].
    let a = vec![3, 0, 2, 1];
    let b = vec![1, 2, 0, 1];
    assert_eq!(
        gt_pairs_from_vts(&a, &b).unwrap(),
        vec![(1, 3), (2, 0), (0, 2), (1, 1)]
    );
    // Dense T: B → A, first occurrence wins for B vertex 1.
    assert_eq!(gt_dense_from_vts(&a, &b, 3).unwrap(), vec![2, 3, 0]);
    let e = gt_dense_from_vts(&a, &b, 4).unwrap_err();
    assert!(
        e.to_string().contains("1 of 4 vertices missing (first: 3)"),
        "{e}"
    );
    assert!(gt_pairs_from_vts(&a, &b[..3]).is_err());
}

proptest! {
    // Each case fsyncs three files: keep the case count small.
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    #[test]
    fn writers_round_trip(v in proptest::collection::vec(0u32..1000, 0..50)) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.vts");
        write_vts(&p, &v).unwrap();
        prop_assert_eq!(&read_vts(&p, Some(1000)).unwrap(), &v);
        let p = dir.path().join("x.txt");
        write_vertex_map(&p, &v).unwrap();
        prop_assert_eq!(&read_vertex_map(&p, Some(1000)).unwrap(), &v);
        let m = MapFile { n_from: v.len(), n_to: 1000, target: v.clone() };
        let p = dir.path().join("x.map");
        write_map_file(&p, &m).unwrap();
        prop_assert_eq!(read_map_file(&p).unwrap(), m);
    }
}

/// Issue #18 row 18: an entry beyond the header's `to=` names the header.
#[test]
fn map_file_entry_beyond_header_to_names_the_header() {
    let e = parse_map_file(b"# adjmap-map v1 from=2 to=10 base=0\n3\n12\n", "h.map").unwrap_err();
    let m = e.to_string();
    assert!(m.contains("h.map") && m.contains("line 3"), "{m}");
    assert!(
        m.contains("entry 1 is 12 but the header declares to=10"),
        "{m}"
    );
    let e = parse_vertex_map(b"0\n-4\n", "m.txt", Some(3)).unwrap_err();
    assert!(e.to_string().contains("negative index -4"), "{e}");
}

#[test]
fn landmarks_parse_and_refuse_with_the_line() {
    let ok = mesh_io::parse_landmarks(b"# src tgt\n0 1\r\n\n 5\t7 \n", "l.txt", 6, 8, 10).unwrap();
    assert_eq!(ok, vec![(0, 1), (5, 7)]);
    for (data, needle) in [
        (
            &b"0 1\n1 2 3\n"[..],
            "l.txt: line 2: expected `src_vertex tgt_vertex`",
        ),
        (b"0 8\n", "l.txt: line 1: landmark (0, 8) out of range"),
        (b"-1 0\n", "line 1: expected"),
        (b"0 0\n1 1\n2 2\n", "line 3: more than 2 landmark pairs"),
        (b"\xff 0\n", "l.txt: byte 0: not UTF-8"),
    ] {
        let e = mesh_io::parse_landmarks(data, "l.txt", 6, 8, 2).unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
}
