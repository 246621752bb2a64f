//! Inputs that crashed a reader during fuzzing, kept as regressions.

/// gltf-json 1.4.1's validation hook indexes `accessors[POSITION]` before
/// checking it exists (found by the smoke fuzzer, now `crates/fuzz-targets`: a mutation renamed the
/// `accessors` key). Must be a typed error, not a panic.
#[test]
fn gltf_position_refers_to_missing_accessor() {
    let docs = [
        r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]}"#,
        r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":7}}]}],"accessors":[]}"#,
        r#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"NORMAL":3}}]}]}"#,
    ];
    for d in docs {
        let e = mesh_io::parse_gltf(d.as_bytes(), "crash.gltf", None).unwrap_err();
        assert!(matches!(e, mesh_io::MeshIoError::Gltf { .. }), "{e}");
        assert!(e.to_string().contains("crash.gltf"));
    }
}

/// The `gltf` crate's GLB splitter computes `length - 12` unchecked (overflow
/// panic in debug builds); we parse the container ourselves.
#[test]
fn glb_length_field_smaller_than_header() {
    for len in [0u32, 4, 11] {
        let mut d = b"glTF\x02\0\0\0".to_vec();
        d.extend_from_slice(&len.to_le_bytes());
        let e = mesh_io::parse_gltf(&d, "crash.glb", None).unwrap_err();
        assert!(matches!(e, mesh_io::MeshIoError::Gltf { .. }), "{e}");
    }
}
