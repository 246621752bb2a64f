//! `check_input`: the input checks and Laplacian decision the CLI and the
//! Python package share, case by case (closed cases: each mesh is built to
//! have exactly the defect named).

use adjmap_pipeline::{
    check_input, InputProblem, LaplacianOption, NonManifold, Notice, ShapeKind,
    NON_MANIFOLD_TOLERANCE,
};
use mesh_io::TriMesh;
use spectral_basis::Laplacian;

/// `mesh` with `fins` extra triangles, each on an existing edge (face `7 i`'s
/// first edge) and a new vertex: `fins` non-manifold edges.
fn finned(mesh: &TriMesh, fins: usize) -> TriMesh {
    let mut m = mesh.clone();
    for i in 0..fins {
        let [a, b, _] = mesh.faces[7 * i];
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let v = m.positions.len() as u32;
        m.positions.push([
            (pa[0] + pb[0]) / 2.0,
            (pa[1] + pb[1]) / 2.0 + 0.01,
            (pa[2] + pb[2]) / 2.0 + 0.01,
        ]);
        m.faces.push([a, b, v]);
    }
    TriMesh::new(m.positions, m.faces)
}

#[test]
fn each_defect_gets_the_decision_of_its_option() {
    let clean = mesh_gen::icosphere(3); // 1920 edges
    let edges = 3 * clean.n_faces() / 2;
    for opt in [LaplacianOption::Auto, LaplacianOption::Cotan] {
        let d = check_input(&clean, opt).unwrap();
        assert_eq!(
            (d.kind, d.laplacian, d.laplacian_name),
            (ShapeKind::Mesh, Laplacian::Cotan, "cotan")
        );
        assert_eq!(d.notice(), None);
    }
    let d = check_input(&clean, LaplacianOption::Robust).unwrap();
    assert_eq!(
        (d.laplacian, d.laplacian_name, d.notice()),
        (Laplacian::Robust, "robust", None)
    );

    // A few defects (at most the tolerance): cotangent with a warning.
    let few = finned(&clean, 2);
    for opt in [LaplacianOption::Auto, LaplacianOption::Cotan] {
        let d = check_input(&few, opt).unwrap();
        assert_eq!(d.laplacian, Laplacian::Cotan);
        let Some(Notice::Warning(w)) = d.notice() else {
            panic!("{opt:?}: a warning expected, got {:?}", d.notice())
        };
        assert!(
            w.starts_with("2 non-manifold edges (first at vertices "),
            "{w}"
        );
    }
    // Explicitly robust: no notice.
    assert_eq!(
        check_input(&few, LaplacianOption::Robust).unwrap().notice(),
        None
    );

    // Above the tolerance: auto switches with a note, cotan refuses.
    let n_many = (NON_MANIFOLD_TOLERANCE * edges as f64) as usize + 2;
    let many = finned(&clean, n_many);
    let d = check_input(&many, LaplacianOption::Auto).unwrap();
    assert_eq!(
        (d.laplacian, d.laplacian_name),
        (Laplacian::Robust, "robust")
    );
    assert!(
        matches!(d.notice(), Some(Notice::Note(n)) if n.contains("using the robust Laplacian"))
    );
    match check_input(&many, LaplacianOption::Cotan) {
        Err(InputProblem::TooNonManifoldForCotan {
            defects:
                NonManifold {
                    edges,
                    first_edge: Some(_),
                    ..
                },
        }) => assert_eq!(edges, n_many),
        other => panic!("{other:?}"),
    }
    // At exactly the tolerance's count it is still "few".
    let at = finned(&clean, (NON_MANIFOLD_TOLERANCE * edges as f64) as usize);
    assert_eq!(
        check_input(&at, LaplacianOption::Auto).unwrap().laplacian,
        Laplacian::Cotan
    );
}

#[test]
fn refused_inputs_name_their_problem() {
    let clean = mesh_gen::icosphere(2);
    let mut nan = clean.clone();
    nan.positions[5][1] = f64::NAN;
    nan.positions[9][0] = f64::INFINITY;
    assert_eq!(
        check_input(&nan, LaplacianOption::Auto),
        Err(InputProblem::NonFinite { count: 2, first: 5 })
    );
    let mut rep = clean.clone();
    rep.faces[3][1] = rep.faces[3][0];
    assert_eq!(
        check_input(&rep, LaplacianOption::Robust),
        Err(InputProblem::DegenerateFaces { count: 1 })
    );
    let mut flat = clean.clone();
    let [a, b, c] = flat.faces[0];
    let (pa, pb) = (flat.positions[a as usize], flat.positions[b as usize]);
    flat.positions[c as usize] = [
        (pa[0] + pb[0]) / 2.0,
        (pa[1] + pb[1]) / 2.0,
        (pa[2] + pb[2]) / 2.0,
    ];
    assert!(matches!(
        check_input(&flat, LaplacianOption::Auto),
        Err(InputProblem::DegenerateFaces { count }) if count >= 1
    ));
    let mut unref = clean.clone();
    unref.positions.push([5.0, 5.0, 5.0]);
    let unref = TriMesh::new(unref.positions, unref.faces);
    let e = check_input(&unref, LaplacianOption::Auto).unwrap_err();
    assert_eq!(e, InputProblem::UnreferencedVertices { count: 1 });
    assert_eq!(e.to_string(), "1 unreferenced vertices");

    let cloud = TriMesh::new(clean.positions.clone(), Vec::new());
    let d = check_input(&cloud, LaplacianOption::Robust).unwrap();
    assert_eq!(
        (d.kind, d.laplacian_name),
        (ShapeKind::PointCloud, "point-cloud")
    );
    assert_eq!(
        check_input(&cloud, LaplacianOption::Cotan),
        Err(InputProblem::CloudWithCotan {
            points: clean.n_vertices()
        })
    );
}
