//! Validation report on meshes with known topology.
mod common;

use mesh_io::{validate, TriMesh};

#[test]
fn closed_genus_0_and_1() {
    let r = validate(&common::octahedron());
    assert_eq!((r.n_vertices, r.n_faces, r.n_edges), (6, 8, 12));
    assert_eq!(r.euler_characteristic, 2);
    assert_eq!(r.genus, Some(0));
    assert!(r.is_closed() && r.orientable && r.consistently_oriented);
    assert!(r.problems().is_empty(), "{:?}", r.problems());
    assert!((r.surface_area - 8.0 * 3f64.sqrt() / 2.0).abs() < 1e-12);
    assert_eq!(r.bbox, Some([[-1.0; 3], [1.0; 3]]));
    let t = validate(&common::torus(8, 6));
    assert_eq!(t.euler_characteristic, 0);
    assert_eq!(t.genus, Some(1));
    assert!(t.to_string().contains("genus=1 closed clean"), "{t}");
}

#[test]
fn grid_has_one_boundary_loop() {
    let r = validate(&common::grid(4, 3));
    assert_eq!(r.boundary_loops, vec![14]);
    assert_eq!(r.boundary_edges, 14);
    assert_eq!(r.genus, Some(0));
    assert_eq!(r.euler_characteristic, 1);
    assert!((r.surface_area - 1.0).abs() < 1e-12);
    assert!(r.is_manifold() && !r.is_closed());
}

#[test]
fn defects_are_counted() {
    let mut m = common::grid(2, 2); // 9 vertices, 8 faces
    m.positions.push([5.0, 5.0, 5.0]); // 9: unreferenced
    m.positions.push([0.0, 0.0, -0.0]); // 10: duplicate of vertex 0 (signed zero)
    m.positions.push([f64::NAN, 0.0, 0.0]); // 11: NaN, unreferenced
    m.faces.push([0, 0, 1]); // repeated index
    m.faces.push([0, 1, 2]); // zero area (collinear y=0 row)
    m.faces.push(m.faces[0]); // duplicate face
    let r = validate(&m);
    assert_eq!(r.unreferenced_vertices, 3);
    assert_eq!(r.duplicate_vertices, 1);
    assert_eq!(r.non_finite_vertices, 1);
    assert_eq!(r.degenerate_faces.repeated_index, 1);
    assert_eq!(r.degenerate_faces.zero_area, 1);
    assert_eq!(r.duplicate_faces, 1);
    assert!(r.non_manifold_edges >= 1); // the duplicated face makes 3-face edges
    assert!(r.genus.is_none());
    let s = r.to_string();
    assert!(
        s.contains("3 unreferenced vertices") && s.contains("1 repeated-index faces"),
        "{s}"
    );
}

#[test]
fn non_manifold_vertex_bowtie_and_components() {
    // Two triangles touching at vertex 0 only.
    let m = TriMesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
            [9.0, 9.0, 9.0],
            [9.0, 8.0, 9.0],
            [8.0, 9.0, 9.0],
        ],
        vec![[0, 1, 2], [0, 3, 4], [5, 6, 7]],
    );
    let r = validate(&m);
    assert_eq!(r.non_manifold_vertices, 1);
    assert_eq!(r.non_manifold_edges, 0);
    assert_eq!(r.components.len(), 2);
    assert_eq!(r.components[0].vertices, 5);
    assert_eq!(r.components[0].faces, 2);
    assert_eq!(
        r.boundary_loops.len(),
        2,
        "bow-tie boundary is one graph component"
    );
}

#[test]
fn orientation_inconsistent_and_non_orientable() {
    let mut m = common::octahedron();
    m.faces[3] = [m.faces[3][0], m.faces[3][2], m.faces[3][1]];
    let r = validate(&m);
    assert!(r.orientable && !r.consistently_oriented);
    // Möbius strip: non-orientable.
    let n = 8u32;
    let mut p = Vec::new();
    for i in 0..n {
        let t = i as f64 / n as f64 * std::f64::consts::TAU;
        for s in [-0.3, 0.3] {
            let (h, c) = (s * (t / 2.0).cos(), s * (t / 2.0).sin());
            p.push([(1.0 + h) * t.cos(), (1.0 + h) * t.sin(), c]);
        }
    }
    let mut f = Vec::new();
    for i in 0..n {
        let (a, b) = (2 * i, 2 * i + 1);
        let (c, d) = if i + 1 < n {
            (2 * i + 2, 2 * i + 3)
        } else {
            (1, 0)
        };
        f.push([a, c, b]);
        f.push([b, c, d]);
    }
    let r = validate(&TriMesh::new(p, f));
    assert!(!r.orientable && !r.consistently_oriented);
    assert_eq!(r.boundary_loops.len(), 1);
    assert!(r.genus.is_none());
}

#[test]
fn report_serializes() {
    // serde Serialize is derived; check field names via the Debug-free path.
    fn assert_ser<T: serde::Serialize>(_: &T) {}
    assert_ser(&validate(&common::grid(1, 1)));
}

/// Issue #18 row 12: an empty mesh and a point cloud are not "clean".
#[test]
fn empty_and_faceless_meshes_are_problems() {
    let empty = mesh_io::TriMesh::default();
    let p = mesh_io::validate(&empty).problems();
    assert_eq!(p, vec!["empty mesh (0 vertices, 0 faces)".to_string()]);
    let pts = mesh_io::TriMesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0]], vec![]);
    let p = mesh_io::validate(&pts).problems();
    assert!(p[0].starts_with("no faces"), "{p:?}");
}
