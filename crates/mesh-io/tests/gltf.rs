//! glTF/GLB reader (transforms, indexed/non-indexed, strips, external
//! buffers) and writer; bad inputs.
mod common;

use mesh_io::{parse_gltf, write_gltf_to, GltfContainer, MeshIoError};

fn b64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let mut b = [0u8; 3];
        b[..c.len()].copy_from_slice(c);
        let n = u32::from_be_bytes([0, b[0], b[1], b[2]]);
        for i in 0..4 {
            s.push(if i <= c.len() {
                T[((n >> (18 - 6 * i)) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    s
}

/// Buffer: 3 f32 VEC3 positions (36 bytes) then u16 indices 0,1,2 (+2 pad).
fn tri_buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for x in p {
            b.extend_from_slice(&x.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

fn doc(uri: &str, extra_nodes: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,
        "scenes":[{{"nodes":[0,1]}}],
        "nodes":[{{"mesh":0,"translation":[10,0,0]}},{{"children":[2]{extra_nodes}}},{{"mesh":1,"scale":[-1,1,1]}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}},
                  {{"primitives":[{{"attributes":{{"POSITION":0}}}},{{"attributes":{{"POSITION":0}},"mode":1}}]}}],
        "buffers":[{{"byteLength":44,"uri":"{uri}"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":6}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}}]}}"#
    )
}

#[test]
fn transforms_indexed_nonindexed_and_mirror_flip() {
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&tri_buffer())
    );
    let m = parse_gltf(doc(&uri, "").as_bytes(), "t.gltf", None).unwrap();
    // Mesh 0 (indexed) translated by +10 x; mesh 1 non-indexed, mirrored in x
    // (winding flipped to keep orientation); the line primitive is skipped.
    assert_eq!(m.n_vertices(), 6);
    assert_eq!(
        &m.positions[..3],
        &[[10.0, 0.0, 0.0], [11.0, 0.0, 0.0], [10.0, 1.0, 0.0]]
    );
    assert_eq!(
        &m.positions[3..],
        &[[0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    );
    assert_eq!(m.faces, vec![[0, 1, 2], [3, 5, 4]]);
    // Both triangles have normal +z after the flip.
    for f in &m.faces {
        let [a, b, c] = f.map(|i| m.positions[i as usize]);
        let n = mesh_io::mesh::cross(mesh_io::mesh::sub(b, a), mesh_io::mesh::sub(c, a));
        assert!(n[2] > 0.0);
    }
}

#[test]
fn external_relative_buffer_and_glb_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("my buf.bin"), tri_buffer()).unwrap();
    let path = dir.path().join("ext.GLTF");
    std::fs::write(&path, doc("my%20buf.bin", "")).unwrap();
    let m = mesh_io::read_mesh(&path).unwrap();
    assert_eq!(m.n_faces(), 2);
    // Without a base directory the external file is refused.
    let e = parse_gltf(doc("my%20buf.bin", "").as_bytes(), "ext.gltf", None).unwrap_err();
    assert!(matches!(e, MeshIoError::Unsupported { .. }));
    for uri in [
        "../x.bin",
        "/etc/passwd",
        "http://example.com/a.bin",
        "file:///a.bin",
    ] {
        let e = parse_gltf(doc(uri, "").as_bytes(), "ext.gltf", Some(dir.path())).unwrap_err();
        assert!(matches!(e, MeshIoError::Unsupported { .. }), "{uri}: {e}");
    }
    // GLB written by us, read back.
    let mut glb = Vec::new();
    write_gltf_to(&mut glb, &m, GltfContainer::Binary, "w.glb").unwrap();
    assert!(glb.starts_with(b"glTF"));
    assert_eq!(parse_gltf(&glb, "w.glb", None).unwrap(), m);
}

#[test]
fn strip_and_fan_modes() {
    // 4 vertices, non-indexed strip → 2 triangles; fan → 2 triangles.
    let mut b = Vec::new();
    for p in [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ] {
        for x in p {
            b.extend_from_slice(&x.to_le_bytes());
        }
    }
    for mode in [5, 6] {
        let j = format!(
            r#"{{"asset":{{"version":"2.0"}},"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":{mode}}}]}}],
            "buffers":[{{"byteLength":48,"uri":"data:application/octet-stream;base64,{}"}}],
            "bufferViews":[{{"buffer":0,"byteLength":48}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}]}}"#,
            b64(&b)
        );
        let m = parse_gltf(j.as_bytes(), "s.gltf", None).unwrap();
        let want = if mode == 5 {
            vec![[0, 1, 2], [2, 1, 3]]
        } else {
            vec![[1, 2, 0], [2, 3, 0]]
        };
        assert_eq!(m.faces, want, "mode {mode}");
    }
}

fn err(data: &[u8]) -> MeshIoError {
    let e = parse_gltf(data, "bad.gltf", None).expect_err("should fail");
    common::assert_names(&e, "bad.gltf");
    e
}

#[test]
fn bad_inputs() {
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&tri_buffer())
    );
    // Node cycle: node 1's child 2 has child 1.
    let cyc = doc(&uri, "").replace(
        r#"{"mesh":1,"scale":[-1,1,1]}"#,
        r#"{"mesh":1,"children":[1]}"#,
    );
    assert!(matches!(err(cyc.as_bytes()), MeshIoError::Gltf { .. }));
    // Accessor beyond its view.
    let big = doc(&uri, "").replace(r#""count":3,"type":"VEC3""#, r#""count":300,"type":"VEC3""#);
    assert!(matches!(err(big.as_bytes()), MeshIoError::Gltf { .. }));
    // Buffer shorter than declared.
    let short = format!(
        "data:application/octet-stream;base64,{}",
        b64(&tri_buffer()[..20])
    );
    assert!(matches!(
        err(doc(&short, "").as_bytes()),
        MeshIoError::Gltf { .. }
    ));
    // Out-of-range index.
    let mut buf = tri_buffer();
    buf[40] = 7;
    let oob = format!("data:application/octet-stream;base64,{}", b64(&buf));
    assert!(matches!(
        err(doc(&oob, "").as_bytes()),
        MeshIoError::IndexOutOfRange { index: 7, .. }
    ));
    // Not JSON / broken GLB headers.
    assert!(matches!(err(b"{not json"), MeshIoError::Gltf { .. }));
    assert!(matches!(
        err(b"glTF\x02\0\0\0\x04\0\0\0"),
        MeshIoError::Gltf { .. }
    ));
    assert!(matches!(
        err(b"glTF\x02\0\0\0\xff\xff\xff\xff"),
        MeshIoError::Gltf { .. }
    ));
    assert!(matches!(
        err(b"glTF\x01\0\0\0\x0c\0\0\0"),
        MeshIoError::Gltf { .. }
    ));
    assert!(matches!(
        err(b"glTF\x02\0\0\0\x14\0\0\0\xff\0\0\0JSON"),
        MeshIoError::Gltf { .. }
    ));
}

#[test]
fn writer_colors_normals_and_f32_rounding() {
    let mut m = common::torus(6, 5);
    m.colors = Some(
        (0..m.n_vertices())
            .map(|i| [i as u8, 255 - i as u8, 9])
            .collect(),
    );
    m.normals = Some(
        m.positions
            .iter()
            .map(|p| {
                let n = mesh_io::mesh::norm(*p);
                p.map(|x| x / n)
            })
            .collect(),
    );
    for c in [GltfContainer::Json, GltfContainer::Binary] {
        let mut buf = Vec::new();
        write_gltf_to(&mut buf, &m, c, "w.gltf").unwrap();
        let back = parse_gltf(&buf, "w.gltf", None).unwrap();
        assert_eq!(back.faces, m.faces);
        assert_eq!(back.colors, m.colors);
        let r32 = |v: &Vec<[f64; 3]>| {
            v.iter()
                .map(|p| p.map(|x| x as f32 as f64))
                .collect::<Vec<_>>()
        };
        assert_eq!(back.positions, r32(&m.positions));
        assert_eq!(
            back.normals.as_ref().unwrap(),
            &r32(m.normals.as_ref().unwrap())
        );
    }
    let mut nan = m.clone();
    nan.positions[0][0] = f64::NAN;
    assert!(matches!(
        write_gltf_to(Vec::new(), &nan, GltfContainer::Json, "w.gltf"),
        Err(MeshIoError::InvalidInput { .. })
    ));
}

/// Issue #18 row 14: a TRIANGLES primitive whose index count is not a
/// multiple of 3 is an error, not silently truncated.
#[test]
fn triangle_index_count_not_a_multiple_of_3_is_an_error() {
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&tri_buffer())
    );
    // Non-indexed mesh 1 has 3 positions (fine); make mesh 0's index
    // accessor count 2 (its view holds 3 u16 indices).
    let d = doc(&uri, "").replace(
        r#"{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}"#,
        r#"{"bufferView":1,"componentType":5123,"count":2,"type":"SCALAR"}"#,
    );
    assert!(d.contains(r#""count":2"#));
    let e = err(d.as_bytes());
    assert!(matches!(e, MeshIoError::Gltf { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.contains("2 indices, not a multiple of 3 (2 left over)"),
        "{m}"
    );
}
