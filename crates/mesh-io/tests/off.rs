//! OFF reader quirks, writer, and bad inputs.
mod common;

use mesh_io::{parse_off, MeshIoError};

#[test]
fn plain_off_with_quirks() {
    let src = "# leading comment\r\nOFF\r\n\r\n4 2 0   # counts\r\n0 0 0\r\n  1   0 0  \r\n1 1 0\r\n0 1 0\r\n3 0 1 2\r\n3 0 2 3\r\n";
    let m = parse_off(src.as_bytes(), "q.off").unwrap();
    assert_eq!(
        m.positions,
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0]
        ]
    );
    assert_eq!(m.faces, vec![[0, 1, 2], [0, 2, 3]]);
    assert!(m.colors.is_none() && m.normals.is_none());
}

#[test]
fn counts_on_keyword_line_and_missing_ne_and_headerless() {
    let a = parse_off(b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "a.off").unwrap();
    let b = parse_off(b"OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "b.off").unwrap();
    let c = parse_off(b"3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "c.off").unwrap();
    let d = parse_off(b"off\n3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "d.off").unwrap();
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(a, d);
    assert_eq!(a.faces, vec![[0, 1, 2]]);
}

#[test]
fn polygon_fan_and_face_colors_ignored() {
    let src = "OFF\n5 1 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4 255 0 0\n";
    let m = parse_off(src.as_bytes(), "p.off").unwrap();
    assert_eq!(m.faces, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
}

#[test]
fn coff_noff_cnoff() {
    let coff = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
    let m = parse_off(coff.as_bytes(), "c.off").unwrap();
    assert_eq!(m.colors, Some(vec![[255, 0, 0], [0, 255, 0], [0, 0, 255]]));
    let coff_f = "COFF\n3 1 0\n0 0 0 1.0 0.5 0 1\n1 0 0 0 0 0.0 1\n0 1 0 0.2 0.2 0.2\n3 0 1 2\n";
    let m = parse_off(coff_f.as_bytes(), "cf.off").unwrap();
    assert_eq!(m.colors.unwrap()[0], [255, 128, 0]);
    let noff = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    let m = parse_off(noff.as_bytes(), "n.off").unwrap();
    assert_eq!(m.normals, Some(vec![[0.0, 0.0, 1.0]; 3]));
    let cnoff = "CNOFF\n3 1 0\n0 0 0 0 0 1 1 2 3 255\n1 0 0 0 0 1 1 2 3 255\n0 1 0 0 0 1 1 2 3 255\n3 0 1 2\n";
    let m = parse_off(cnoff.as_bytes(), "cn.off").unwrap();
    assert_eq!(m.colors, Some(vec![[1, 2, 3]; 3]));
    assert_eq!(m.normals.as_ref().unwrap()[2], [0.0, 0.0, 1.0]);
}

#[test]
fn nan_kept_by_default() {
    let m = parse_off(b"OFF\n3 1 0\nnan 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "n.off").unwrap();
    assert!(m.positions[0][0].is_nan());
    assert!(m.positions[1][1].is_infinite());
}

fn err(src: &[u8]) -> MeshIoError {
    let e = parse_off(src, "bad.off").expect_err("should fail");
    common::assert_names(&e, "bad.off");
    e
}

#[test]
fn hostile_counts_fail_before_allocating() {
    assert!(matches!(
        err(b"OFF\n999999999999 1 0"),
        MeshIoError::HostileCount {
            claimed: 999999999999,
            ..
        }
    ));
    assert!(matches!(
        err(b"OFF\n3 99999999999999 0\n0 0 0\n1 0 0\n0 1 0\n"),
        MeshIoError::HostileCount { .. }
    ));
    assert!(matches!(
        err(b"OFF\n18446744073709551615 18446744073709551615 0\n"),
        MeshIoError::HostileCount { .. }
    ));
    assert!(matches!(
        err(b"OFF\n99999999999999999999999 1 0\n"),
        MeshIoError::Parse { .. }
    ));
}

#[test]
fn truncated_and_malformed() {
    assert!(matches!(err(b""), MeshIoError::Truncated { .. }));
    assert!(matches!(err(b"OFF\n"), MeshIoError::Truncated { .. }));
    // A missing face is reported as truncation (the count is plausible for
    // the file size; only absurd counts are `HostileCount`).
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n");
    assert!(matches!(e, MeshIoError::Truncated { .. }), "{e}");
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n# padding comment, long enough\n");
    assert!(
        matches!(
            e,
            MeshIoError::Truncated {
                at: mesh_io::Location::Line(7),
                ..
            }
        ),
        "{e}"
    );
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n");
    assert!(
        matches!(
            e,
            MeshIoError::Parse {
                at: mesh_io::Location::Line(4),
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("zero"));
    assert!(matches!(
        err(b"OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n# pad\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n# pad\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(err(b"MESH\n3 1 0\n"), MeshIoError::Parse { .. }));
    assert!(matches!(
        err(b"OFF BINARY\n3 1 0\n"),
        MeshIoError::Unsupported { .. }
    ));
    assert!(matches!(
        err(b"4OFF\n3 1 0\n"),
        MeshIoError::Unsupported { .. }
    ));
    assert!(matches!(err(b"OFF\n3 1 0 7\n"), MeshIoError::Parse { .. }));
}

#[test]
fn out_of_range_indices() {
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    assert!(
        matches!(
            e,
            MeshIoError::IndexOutOfRange {
                index: 3,
                n: 3,
                at: mesh_io::Location::Line(6),
                ..
            }
        ),
        "{e}"
    );
    assert!(matches!(
        err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
        MeshIoError::IndexOutOfRange { index: -1, .. }
    ));
}

#[test]
fn writer_emits_variant_keyword() {
    let mut m = common::grid(1, 1);
    let mut buf = Vec::new();
    mesh_io::write_off_to(&mut buf, &m, "w.off").unwrap();
    assert!(buf.starts_with(b"OFF\n4 2 0\n"));
    m.colors = Some(vec![[1, 2, 3]; 4]);
    m.normals = Some(vec![[0.0, 0.0, 1.0]; 4]);
    buf.clear();
    mesh_io::write_off_to(&mut buf, &m, "w.off").unwrap();
    assert!(buf.starts_with(b"CNOFF\n"));
    assert_eq!(parse_off(&buf, "w.off").unwrap(), m);
    m.faces.push([0, 1, 9]);
    let e = mesh_io::write_off_to(Vec::new(), &m, "w.off").unwrap_err();
    assert!(matches!(e, MeshIoError::InvalidInput { .. }));
}

/// Issue #18 row 18: messages that name the actual problem.
#[test]
fn malformed_body_messages_name_the_problem() {
    // A 2-vertex face: said so, not "header claims 1 faces, but only 24 bytes remain".
    let e = err(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    assert!(
        e.to_string()
            .contains("face 0: 2 vertices (need at least 3)"),
        "{e}"
    );
    // COFF with colourless vertex lines: the count includes the colour.
    let e = err(b"COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    let m = e.to_string();
    assert!(
        m.contains("expected at least 6 numbers (x y z r g b [a]") && m.contains("found 3"),
        "{m}"
    );
    // Short vertex lines with a plausible count: the short line is named.
    let e = err(b"OFF\n3 1 0\n0 0\n1 0\n0 1\n3 0 1 2\n");
    assert!(
        matches!(
            e,
            MeshIoError::Parse {
                at: mesh_io::Location::Line(3),
                ..
            }
        ),
        "{e}"
    );
    // Absurd counts still fail before allocating.
    assert!(matches!(
        err(b"OFF\n3 1000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
        MeshIoError::HostileCount { .. }
    ));
}
