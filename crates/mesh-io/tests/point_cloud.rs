//! Faceless files read as point clouds, in file order, from every text and
//! binary format that can hold one; meshes stay meshes.

use mesh_io::{read_shape, write_mesh, PlyEncoding, Shape, TriMesh};

fn cloud() -> TriMesh {
    let mut m = TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.25, -2.0, 3.5],
            [0.1, 0.2, 0.3],
            [9.0, 8.0, 7.0],
        ],
        vec![],
    );
    m.normals = Some(vec![[0.0, 0.0, 1.0]; 4]);
    m
}

#[test]
fn faceless_files_are_point_clouds_in_file_order() {
    let dir = tempfile::tempdir().unwrap();
    let m = cloud();
    for ext in ["xyz", "ply", "off", "obj"] {
        let p = dir.path().join(format!("c.{ext}"));
        write_mesh(&p, &m).unwrap();
        match read_shape(&p).unwrap() {
            Shape::Cloud(c) => {
                assert_eq!(c.positions, m.positions, "{ext}");
                assert_eq!(c.n_points(), 4);
                assert_eq!(c.normals.as_ref(), m.normals.as_ref(), "{ext}");
            }
            Shape::Mesh(_) => panic!("{ext}: a faceless file read as a mesh"),
        }
    }
    let p = dir.path().join("ascii.ply");
    mesh_io::write_ply(&p, &m, PlyEncoding::Ascii).unwrap();
    assert!(matches!(read_shape(&p).unwrap(), Shape::Cloud(_)));
    // a hand-written vertex-only PLY (no face element at all)
    let p = dir.path().join("vonly.ply");
    std::fs::write(
        &p,
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
         property float z\nend_header\n1 2 3\n4 5 6\n",
    )
    .unwrap();
    match read_shape(&p).unwrap() {
        Shape::Cloud(c) => assert_eq!(c.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]),
        other => panic!("{other:?}"),
    }
}

#[test]
fn meshes_stay_meshes_and_xyz_refuses_faces() {
    let dir = tempfile::tempdir().unwrap();
    let tri = TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![[0, 1, 2]],
    );
    let p = dir.path().join("t.off");
    write_mesh(&p, &tri).unwrap();
    assert_eq!(read_shape(&p).unwrap(), Shape::Mesh(tri.clone()));
    let e = write_mesh(dir.path().join("t.xyz"), &tri).unwrap_err();
    assert!(e.to_string().contains("points only"), "{e}");
    assert!(
        !dir.path().join("t.xyz").exists(),
        "a refused write left a file"
    );
}
