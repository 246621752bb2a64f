//! The manifold checker accepts spheres and rejects each kind of defect.

use mesh_gen::topology::{check_closed_manifold, keep_largest_component, signed_volume};
use mesh_gen::{icosphere, MeshGenError};
use mesh_io::TriMesh;

/// Torus as an `n × m` grid with wrap-around (Euler characteristic 0).
fn torus(n: usize, m: usize) -> TriMesh {
    mesh_gen::torus(n, m, 2.0, 1.0)
}

#[test]
fn icosphere_passes_with_exact_counts() {
    let m = icosphere(2);
    let r = check_closed_manifold(&m).unwrap();
    assert_eq!(
        (r.n_vertices, r.n_faces, r.n_edges, r.euler),
        (162, 320, 480, 2)
    );
    // volume of the inscribed polyhedron: below 4π/3 but close
    assert!(r.signed_volume < 4.0 / 3.0 * std::f64::consts::PI && r.signed_volume > 3.9);
}

#[test]
fn open_mesh_is_rejected() {
    let mut m = icosphere(1);
    m.faces.pop();
    assert!(matches!(
        check_closed_manifold(&m),
        Err(MeshGenError::NonManifoldEdge { uses: 1, .. })
    ));
}

#[test]
fn one_flipped_face_is_rejected() {
    let mut m = icosphere(1);
    m.faces[3].swap(0, 1);
    assert!(matches!(
        check_closed_manifold(&m),
        Err(MeshGenError::NonManifoldEdge { .. })
    ));
}

#[test]
fn inward_orientation_is_rejected() {
    let mut m = icosphere(1);
    for f in &mut m.faces {
        f.swap(1, 2);
    }
    assert!(signed_volume(&m) < 0.0);
    assert!(matches!(
        check_closed_manifold(&m),
        Err(MeshGenError::InwardOrientation { .. })
    ));
}

#[test]
fn two_spheres_are_two_components_and_largest_is_kept() {
    let a = icosphere(1);
    let b = icosphere(0);
    let mut pos = a.positions.clone();
    let off = pos.len() as u32;
    pos.extend(b.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
    let mut faces = a.faces.clone();
    faces.extend(b.faces.iter().map(|f| f.map(|v| v + off)));
    let m = TriMesh::new(pos, faces);
    assert_eq!(
        check_closed_manifold(&m),
        Err(MeshGenError::Components { components: 2 })
    );
    let k = keep_largest_component(&m);
    assert_eq!(k.positions, a.positions);
    assert_eq!(k.faces, a.faces);
}

#[test]
fn torus_has_wrong_genus() {
    assert_eq!(
        check_closed_manifold(&torus(12, 8)),
        Err(MeshGenError::Genus { euler: 0 })
    );
}

#[test]
fn pinched_vertex_is_rejected() {
    // two tetrahedra sharing one vertex: edges fine, vertex link two cycles
    let pos = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, -1.0],
    ];
    let tet = |a: u32, b: u32, c: u32, d: u32| vec![[a, c, b], [a, b, d], [a, d, c], [b, c, d]];
    let mut faces = tet(0, 1, 2, 3);
    faces.extend(tet(0, 4, 6, 5));
    let m = TriMesh::new(pos, faces);
    assert!(matches!(
        check_closed_manifold(&m),
        Err(MeshGenError::NonManifoldVertex { vertex: 0 })
    ));
}

#[test]
fn degenerate_and_nan_are_rejected() {
    let mut m = icosphere(1);
    let f = m.faces[0];
    m.positions[f[1] as usize] = m.positions[f[0] as usize];
    assert!(matches!(
        check_closed_manifold(&m),
        Err(MeshGenError::DegenerateFace { .. })
    ));
    let mut m = icosphere(1);
    m.positions[5][1] = f64::NAN;
    assert_eq!(
        check_closed_manifold(&m),
        Err(MeshGenError::NonFinite { vertex: 5 })
    );
}
