//! The cached accessors agree with the free functions.

mod common;

use common::*;
use dec_operators::*;

#[test]
fn cached_accessors_equal_free_functions() {
    let mesh = perturbed_icosphere(2, 0.05, 77);
    let mut geom = MeshGeometry::new(&mesh).unwrap();
    assert_eq!(geom.face_areas(), face_areas(&mesh).as_slice());
    assert_eq!(geom.lumped_mass(), lumped_mass(&mesh).as_slice());
    assert_eq!(geom.voronoi_mass(), voronoi_mass(&mesh).as_slice());
    assert_eq!(geom.face_normals(), face_normals(&mesh).as_slice());
    assert_eq!(geom.vertex_normals(), vertex_normals(&mesh).as_slice());
    for (a, b) in [
        (geom.cotan_laplacian(), cotan_laplacian(&mesh)),
        (geom.fem_mass(), fem_mass(&mesh)),
        (geom.gradient(), gradient(&mesh)),
        (geom.divergence(), divergence(&mesh)),
    ] {
        assert!(max_abs(&(dense(a) - dense(&b))) == 0.0);
    }
    // cached: same allocation on the second call; cleared: recomputed
    let p1 = geom.lumped_mass().as_ptr();
    assert_eq!(p1, geom.lumped_mass().as_ptr());
    geom.clear_cache();
    assert_eq!(geom.lumped_mass(), lumped_mass(&mesh).as_slice());
    assert!(std::ptr::eq(geom.mesh(), &mesh));
}

#[test]
fn rejects_invalid_mesh() {
    let mut mesh = mesh_gen::icosphere(0);
    mesh.faces[0][0] = 99;
    assert!(matches!(
        MeshGeometry::new(&mesh),
        Err(DecError::FaceIndexOutOfRange {
            face: 0,
            index: 99,
            ..
        })
    ));
}
