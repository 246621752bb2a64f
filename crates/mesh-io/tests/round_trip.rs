//! Property: write → read gives the same mesh, for every format and path API.
mod common;

use mesh_io::{MeshFormat, PlyEncoding, TriMesh};
use proptest::prelude::*;

fn arb_mesh() -> impl Strategy<Value = TriMesh> {
    (1usize..40).prop_flat_map(|nv| {
        let coord = prop_oneof![
            any::<f64>().prop_filter("finite", |x| x.is_finite()),
            -10.0f64..10.0,
            Just(0.0),
            Just(-0.0),
        ];
        (
            proptest::collection::vec([coord.clone(), coord.clone(), coord], nv),
            proptest::collection::vec([0..nv as u32, 0..nv as u32, 0..nv as u32], 0..60),
            proptest::option::of(proptest::collection::vec(any::<[u8; 3]>(), nv)),
            proptest::option::of(proptest::collection::vec(
                [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0],
                nv,
            )),
            proptest::option::of(proptest::collection::vec([0.0f64..1.0, 0.0f64..1.0], nv)),
        )
            .prop_map(|(positions, faces, colors, normals, uvs)| TriMesh {
                positions,
                faces,
                normals,
                colors,
                uvs,
            })
    })
}

fn f32_rounded(m: &TriMesh) -> TriMesh {
    let r = |v: &[[f64; 3]]| {
        v.iter()
            .map(|p| p.map(|x| x as f32 as f64))
            .collect::<Vec<_>>()
    };
    TriMesh {
        positions: r(&m.positions),
        faces: m.faces.clone(),
        normals: m.normals.as_deref().map(r),
        colors: m.colors.clone(),
        uvs: m.uvs.as_ref().map(|t| {
            t.iter()
                .map(|t| [t[0] as f32 as f64, (1.0 - (1.0 - t[1]) as f32 as f64)])
                .collect()
        }),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn in_memory_text_and_binary_formats(m in arb_mesh()) {
        let mut buf = Vec::new();
        // OFF has no texture coordinates.
        let no_uv = TriMesh { uvs: None, ..m.clone() };
        mesh_io::write_off_to(&mut buf, &m, "p.off").unwrap();
        prop_assert_eq!(&mesh_io::parse_off(&buf, "p.off").unwrap(), &no_uv);
        buf.clear();
        mesh_io::write_obj_to(&mut buf, &m, "p.obj").unwrap();
        prop_assert_eq!(&mesh_io::parse_obj(&buf, "p.obj").unwrap(), &m);
        for enc in [PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian, PlyEncoding::Ascii] {
            buf.clear();
            mesh_io::write_ply_to(&mut buf, &m, enc, "p.ply").unwrap();
            prop_assert_eq!(&mesh_io::parse_ply(&buf, "p.ply").unwrap(), &m);
        }
    }

    #[test]
    fn gltf_round_trip_is_f32_exact(m in arb_mesh()) {
        // glTF stores f32: keep coordinates in f32 range.
        let mut m = m;
        for p in m.positions.iter_mut() {
            *p = p.map(|x| x.clamp(-1e30, 1e30));
        }
        for c in [mesh_io::GltfContainer::Json, mesh_io::GltfContainer::Binary] {
            let mut buf = Vec::new();
            mesh_io::write_gltf_to(&mut buf, &m, c, "p.glb").unwrap();
            let back = mesh_io::parse_gltf(&buf, "p.glb", None).unwrap();
            let want = f32_rounded(&m);
            prop_assert_eq!(&back.positions, &want.positions);
            prop_assert_eq!(&back.faces, &want.faces);
            prop_assert_eq!(&back.colors, &want.colors);
            prop_assert_eq!(back.normals.is_some(), want.normals.is_some());
            // v is flipped (1 − v) on write and back on read, in f32.
            match (&back.uvs, &want.uvs) {
                (Some(b), Some(w)) => prop_assert!(b.iter().zip(w).all(|(b, w)| (b[0] - w[0]).abs() < 1e-7 && (b[1] - w[1]).abs() < 1e-7)),
                (b, w) => prop_assert_eq!(b.is_some(), w.is_some()),
            }
        }
    }
}

#[test]
fn files_by_extension_any_case_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = common::torus(7, 5);
    m.colors = Some((0..m.n_vertices()).map(|i| [i as u8, 1, 2]).collect());
    for ext in ["off", "OBJ", "Ply", "gltf", "GLB"] {
        let p = dir.path().join(format!("m.{ext}"));
        mesh_io::write_mesh(&p, &m).unwrap();
        let back = mesh_io::read_mesh(&p).unwrap();
        let fmt = MeshFormat::from_path(&p).unwrap();
        if matches!(fmt, MeshFormat::Gltf | MeshFormat::Glb) {
            assert_eq!(back, f32_rounded(&m), "{ext}");
        } else {
            assert_eq!(back, m, "{ext}");
        }
        // Overwrite is atomic: no temp files left behind.
        mesh_io::write_mesh(&p, &m).unwrap();
    }
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 5, "temp files left: {names:?}");
    // Format override ignores the extension.
    let p = dir.path().join("m.dat");
    assert!(matches!(
        mesh_io::write_mesh(&p, &m),
        Err(mesh_io::MeshIoError::UnknownFormat { .. })
    ));
    mesh_io::write_mesh_as(&p, &m, MeshFormat::Ply).unwrap();
    assert_eq!(mesh_io::read_mesh_as(&p, MeshFormat::Ply).unwrap(), m);
    // A failing write leaves the previous file intact and no temp file.
    let mut bad = m.clone();
    bad.faces.push([0, 0, 10_000]);
    let off = p.with_extension("off");
    assert!(mesh_io::write_mesh(&off, &bad).is_err());
    assert_eq!(mesh_io::read_mesh(&off).unwrap(), m, "previous file intact");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        6,
        "no temp file left"
    );
}

#[test]
fn strict_read_rejects_nan() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nan.off");
    std::fs::write(&p, "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n").unwrap();
    assert!(mesh_io::read_mesh(&p).unwrap().positions[1][1].is_nan());
    let e = mesh_io::read_mesh_strict(&p).unwrap_err();
    assert!(
        matches!(e, mesh_io::MeshIoError::NonFinite { vertex: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("nan.off"));
    let e = mesh_io::read_mesh(dir.path().join("missing.ply")).unwrap_err();
    assert!(matches!(e, mesh_io::MeshIoError::Io { .. }) && e.to_string().contains("missing.ply"));
}
