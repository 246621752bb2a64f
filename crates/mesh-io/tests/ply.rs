//! PLY reader (ASCII and binary, quirks), writer, bad inputs.
mod common;

use mesh_io::{parse_ply, MeshIoError, PlyEncoding};

const ASCII: &str = "ply\r\nformat ascii 1.0\r\ncomment hi\r\nobj_info x\r\nelement vertex 4\r\nproperty float y\r\nproperty uchar red\r\nproperty double x\r\nproperty uchar green\r\nproperty int extra\r\nproperty uchar blue\r\nproperty float z\r\nelement edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nelement face 1\r\nproperty uchar flags\r\nproperty list uint int vertex_index\r\nproperty list uchar float texcoord\r\nend_header\r\n0 10 0 20 7 30 0\r\n0 11 1 21 7 31 0\r\n1 12 1 22 7 32 0\r\n1 13 0 23 7 33 0\r\n0 1\r\n9 4 0 1 2 3 2 0.5 0.5\r\n";

#[test]
fn ascii_any_order_extra_elements_colors_polygon() {
    let m = parse_ply(ASCII.as_bytes(), "a.ply").unwrap();
    assert_eq!(
        m.positions,
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0]
        ]
    );
    assert_eq!(
        m.colors,
        Some(vec![[10, 20, 30], [11, 21, 31], [12, 22, 32], [13, 23, 33]])
    );
    assert_eq!(m.faces, vec![[0, 1, 2], [0, 2, 3]]);
}

/// Builds a binary PLY with float positions, normals, uchar colors, a short
/// index count type and an extra element.
fn binary(be: bool, truncate: usize) -> Vec<u8> {
    let fmt = if be {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut d = format!("ply\nformat {fmt} 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty double nx\nproperty double ny\nproperty double nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement material 1\nproperty list uchar uchar name\nelement face 1\nproperty list ushort uint vertex_indices\nend_header\n").into_bytes();
    let f32b = |x: f32| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    let f64b = |x: f64| if be { x.to_be_bytes() } else { x.to_le_bytes() };
    for (i, p) in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]]
        .iter()
        .enumerate()
    {
        for x in p {
            d.extend_from_slice(&f32b(*x));
        }
        for x in [0.0, 0.0, 1.0] {
            d.extend_from_slice(&f64b(x));
        }
        d.extend_from_slice(&[i as u8, 2 * i as u8, 3 * i as u8]);
    }
    d.extend_from_slice(&[3, b'a', b'b', b'c']);
    d.extend_from_slice(&if be {
        3u16.to_be_bytes()
    } else {
        3u16.to_le_bytes()
    });
    for i in [0u32, 1, 2] {
        d.extend_from_slice(&if be { i.to_be_bytes() } else { i.to_le_bytes() });
    }
    d.truncate(d.len() - truncate);
    d
}

#[test]
fn binary_le_and_be() {
    for be in [false, true] {
        let m = parse_ply(&binary(be, 0), "b.ply").unwrap();
        assert_eq!(
            m.positions,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]]
        );
        assert_eq!(m.normals, Some(vec![[0.0, 0.0, 1.0]; 3]));
        assert_eq!(m.colors, Some(vec![[0, 0, 0], [1, 2, 3], [2, 4, 6]]));
        assert_eq!(m.faces, vec![[0, 1, 2]]);
    }
}

#[test]
fn binary_truncated_mid_element_is_typed_error() {
    // Fast path (our writer's layout: double xyz, uchar/int lists).
    let mut m = common::grid(2, 2);
    m.faces[3] = [0, 1, 2];
    let mut ours = Vec::new();
    mesh_io::write_ply_to(&mut ours, &m, PlyEncoding::BinaryLittleEndian, "w.ply").unwrap();
    let hl = ours.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    for cut in 1..(ours.len() - hl) {
        let e = parse_ply(&ours[..ours.len() - cut], "cut.ply").expect_err("truncated");
        assert!(
            matches!(
                e,
                MeshIoError::Truncated { .. } | MeshIoError::HostileCount { .. }
            ),
            "cut {cut}: {e}"
        );
        common::assert_names(&e, "cut.ply");
    }
    // Fast path with a quad in the middle and an out-of-range index.
    let mut quad = ours[..hl].to_vec();
    quad = String::from_utf8(quad)
        .unwrap()
        .replace("element face 8", "element face 2")
        .into_bytes();
    let body_v = &ours[hl..hl + 9 * 24];
    quad.extend_from_slice(body_v);
    quad.push(4);
    for i in [0i32, 1, 4, 3] {
        quad.extend_from_slice(&i.to_le_bytes());
    }
    quad.push(3);
    for i in [0i32, 1, 2] {
        quad.extend_from_slice(&i.to_le_bytes());
    }
    let q = parse_ply(&quad, "q.ply").unwrap();
    assert_eq!(q.faces, vec![[0, 1, 4], [0, 4, 3], [0, 1, 2]]);
    let n = quad.len();
    quad[n - 4..].copy_from_slice(&(-5i32).to_le_bytes());
    assert!(matches!(
        parse_ply(&quad, "q.ply"),
        Err(MeshIoError::IndexOutOfRange { index: -5, .. })
    ));
    quad[n - 4..].copy_from_slice(&9i32.to_le_bytes());
    assert!(matches!(
        parse_ply(&quad, "q.ply"),
        Err(MeshIoError::IndexOutOfRange { index: 9, n: 9, .. })
    ));
    // Generic path (ushort list counts, extra element).
    let full = binary(false, 0);
    let header_len = full.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    for cut in 1..(full.len() - header_len) {
        let e = parse_ply(&full[..full.len() - cut], "cut.ply").expect_err("truncated");
        common::assert_names(&e, "cut.ply");
        assert!(
            matches!(
                e,
                MeshIoError::Truncated { .. } | MeshIoError::HostileCount { .. }
            ),
            "cut {cut}: {e}"
        );
    }
}

fn err(src: &[u8]) -> MeshIoError {
    let e = parse_ply(src, "bad.ply").expect_err("should fail");
    common::assert_names(&e, "bad.ply");
    e
}

#[test]
fn hostile_counts() {
    let h = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    assert!(matches!(
        err(h),
        MeshIoError::HostileCount {
            claimed: 4000000000,
            ..
        }
    ));
    let h = b"ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
    assert!(matches!(err(h), MeshIoError::HostileCount { .. }));
    // A list count far beyond the remaining bytes.
    let mut h = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar x\nproperty uchar y\nproperty uchar z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n".to_vec();
    h.extend_from_slice(&[0; 9]);
    h.extend_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(err(&h), MeshIoError::HostileCount { .. }));
}

#[test]
fn malformed_headers_and_bodies() {
    assert!(matches!(err(b"plx\n"), MeshIoError::Parse { .. }));
    assert!(matches!(
        err(b"ply\nformat ascii 1.0\nelement vertex 1\n"),
        MeshIoError::Truncated { .. }
    ));
    assert!(matches!(
        err(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err(b"ply\nformat weird 1.0\nend_header\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err(b"ply\nelement vertex 0\nend_header\n"),
        MeshIoError::Parse { .. }
    ));
    let body = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n";
    let e = err(body);
    assert!(
        matches!(
            e,
            MeshIoError::Parse {
                at: mesh_io::Location::Line(12),
                ..
            }
        ),
        "{e}"
    );
    let oob = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
    assert!(matches!(
        err(oob),
        MeshIoError::IndexOutOfRange { index: 3, n: 3, .. }
    ));
    let neg = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n";
    assert!(matches!(
        err(neg),
        MeshIoError::IndexOutOfRange { index: -1, .. }
    ));
    let two = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n";
    assert!(matches!(err(two), MeshIoError::Parse { .. }));
}

#[test]
fn writer_encodings_round_trip_exactly() {
    let mut m = common::torus(5, 4);
    m.colors = Some((0..m.n_vertices()).map(|i| [i as u8, 7, 200]).collect());
    m.normals = Some(m.positions.clone());
    for enc in [
        PlyEncoding::BinaryLittleEndian,
        PlyEncoding::BinaryBigEndian,
        PlyEncoding::Ascii,
    ] {
        let mut buf = Vec::new();
        mesh_io::write_ply_to(&mut buf, &m, enc, "w.ply").unwrap();
        assert_eq!(parse_ply(&buf, "w.ply").unwrap(), m, "{enc:?}");
    }
}

#[test]
fn duplicate_property_is_an_error_naming_it() {
    // Which `x` is the coordinate? Ambiguous, so refused (docs/CLI.md,
    // "Borderline inputs").
    let dup = ASCII.replacen("property int extra\r\n", "property float x\r\n", 1);
    let e = parse_ply(dup.as_bytes(), "dup.ply").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, MeshIoError::Parse { .. }), "{msg}");
    assert!(
        msg.contains("dup.ply") && msg.contains("duplicate property `x`"),
        "{msg}"
    );
    assert!(msg.contains("vertex"), "{msg}");
}

#[test]
fn bytes_after_the_last_binary_element_are_ignored() {
    // Documented decision (docs/CLI.md): the PLY format defines no footer;
    // padding after the last element is accepted.
    let ok = binary(false, 0);
    let mut padded = ok.clone();
    padded.extend_from_slice(b"JUNK\0\0\0\0");
    let (a, b) = (
        parse_ply(&ok, "b.ply").unwrap(),
        parse_ply(&padded, "p.ply").unwrap(),
    );
    assert_eq!(a.positions, b.positions);
    assert_eq!(a.faces, b.faces);
}
