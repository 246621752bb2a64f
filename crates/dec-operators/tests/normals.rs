//! Face and vertex normals.

use dec_operators::{face_normals, vertex_normals};
use mesh_io::TriMesh;

#[test]
fn icosphere_normals_point_outward_and_are_unit() {
    let mesh = mesh_gen::icosphere(3);
    for (f, n) in mesh.faces.iter().zip(face_normals(&mesh)) {
        let c: Vec<f64> = (0..3)
            .map(|d| {
                f.iter()
                    .map(|&v| mesh.positions[v as usize][d])
                    .sum::<f64>()
                    / 3.0
            })
            .collect();
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-14);
        assert!(n[0] * c[0] + n[1] * c[1] + n[2] * c[2] > 0.9);
    }
    // area-weighted vertex normals converge to the position on the unit sphere
    for (p, n) in mesh.positions.iter().zip(vertex_normals(&mesh)) {
        let cos = p[0] * n[0] + p[1] * n[1] + p[2] * n[2];
        assert!(cos > 1.0 - 1e-3, "cos = {cos}");
    }
}

#[test]
fn vertex_normal_is_area_weighted() {
    // two faces at a fold: big horizontal one, small vertical one
    let mesh = TriMesh::new(
        vec![[0.0; 3], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, -1.0]],
        vec![[0, 1, 2], [0, 3, 1]],
    );
    let n = vertex_normals(&mesh)[0];
    // face 0: normal +z, area 8; face 1: normal +y... (0,0,-1)×(4,0,0) → (0,-4,0)
    let fnr = face_normals(&mesh);
    assert_eq!(fnr[0], [0.0, 0.0, 1.0]);
    assert_eq!(fnr[1], [0.0, -1.0, 0.0]);
    let expect = [0.0, -2.0 / 68f64.sqrt(), 8.0 / 68f64.sqrt()];
    for d in 0..3 {
        assert!((n[d] - expect[d]).abs() < 1e-14);
    }
}

#[test]
fn degenerate_and_isolated_get_zero_normals() {
    let mesh = TriMesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [5.0, 5.0, 5.0]],
        vec![[0, 1, 2]],
    );
    assert_eq!(face_normals(&mesh), vec![[0.0; 3]]);
    assert_eq!(vertex_normals(&mesh)[3], [0.0; 3]);
}
