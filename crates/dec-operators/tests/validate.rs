//! Typed errors for bad input.

use dec_operators::{validate_mesh, DecError};
use mesh_io::TriMesh;

#[test]
fn reports_nan_out_of_range_and_empty() {
    let good = mesh_gen::icosphere(0);
    assert_eq!(validate_mesh(&good), Ok(()));
    let mut nan = good.clone();
    nan.positions[5][1] = f64::NAN;
    assert_eq!(
        validate_mesh(&nan),
        Err(DecError::NonFiniteCoordinate { vertex: 5 })
    );
    let mut inf = good.clone();
    inf.positions[2][0] = f64::INFINITY;
    assert_eq!(
        validate_mesh(&inf),
        Err(DecError::NonFiniteCoordinate { vertex: 2 })
    );
    let mut oob = good.clone();
    oob.faces[7][2] = 12;
    assert_eq!(
        validate_mesh(&oob),
        Err(DecError::FaceIndexOutOfRange {
            face: 7,
            index: 12,
            n_vertices: 12
        })
    );
    assert_eq!(validate_mesh(&TriMesh::default()), Err(DecError::NoFaces));
}

#[test]
fn error_messages_are_informative() {
    let e = DecError::NonManifoldEdge {
        a: 3,
        b: 9,
        count: 4,
    };
    assert_eq!(
        e.to_string(),
        "edge (3, 9) is shared by 4 faces (non-manifold)"
    );
}
