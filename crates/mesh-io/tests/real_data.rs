//! Checks on the shared benchmark meshes (not shipped; skipped when absent).
//! Run with `cargo test -p mesh-io --test real_data -- --ignored`.

use std::path::Path;

mod common;

#[test]
#[ignore = "needs ../shared data"]
fn every_shared_mesh_loads_strictly_and_validates() {
    let Some(d) = common::shared_data_dir() else {
        eprintln!("shared data missing: skipped");
        return;
    };
    let files = common::files_under(&d, &|p: &Path| mesh_io::MeshFormat::from_path(p).is_ok());
    assert!(files.len() >= 116, "found {}", files.len());
    for f in &files {
        let m = mesh_io::read_mesh_strict(f).unwrap_or_else(|e| panic!("{e}"));
        let r = mesh_io::validate(&m);
        assert!(
            r.n_faces > 0 && r.components.len() == 1,
            "{}: {r}",
            f.display()
        );
        assert_eq!(r.unreferenced_vertices, 0, "{}", f.display());
        // Round trip through binary PLY is exact.
        let mut buf = Vec::new();
        mesh_io::write_ply_to(
            &mut buf,
            &m,
            mesh_io::PlyEncoding::BinaryLittleEndian,
            "x.ply",
        )
        .unwrap();
        assert_eq!(mesh_io::parse_ply(&buf, "x.ply").unwrap(), m);
    }
}

#[test]
#[ignore = "needs ../shared data"]
fn faust_r_vts_ground_truth() {
    let Some(d) = common::shared_data_dir() else {
        return;
    };
    let dir = d.join("FAUST_r/vtx_5k");
    let a = mesh_io::read_mesh(dir.join("tr_reg_000.off")).unwrap();
    let b = mesh_io::read_mesh(dir.join("tr_reg_001.off")).unwrap();
    let va = mesh_io::read_vts(dir.join("corres/tr_reg_000.vts"), Some(a.n_vertices())).unwrap();
    let vb = mesh_io::read_vts(dir.join("corres/tr_reg_001.vts"), Some(b.n_vertices())).unwrap();
    assert_eq!(va.len(), 5000);
    let pairs = mesh_io::gt_pairs_from_vts(&va, &vb).unwrap();
    assert_eq!(pairs.len(), 5000);
    assert!(pairs
        .iter()
        .all(|&(y, x)| (y as usize) < b.n_vertices() && (x as usize) < a.n_vertices()));
    // Ground truth between two poses of one subject maps points to nearby
    // body locations: mean distance well below the body size (~1.8 m).
    let mean: f64 = pairs
        .iter()
        .map(|&(y, x)| {
            mesh_io::mesh::norm(mesh_io::mesh::sub(
                b.positions[y as usize],
                a.positions[x as usize],
            ))
        })
        .sum::<f64>()
        / pairs.len() as f64;
    assert!(mean < 0.5, "mean GT displacement {mean}");
    // FAUST_r .vts index the 5000 template samples: they cover only ~3500
    // distinct remeshed vertices, so the dense map is refused.
    let e = mesh_io::gt_dense_from_vts(&va, &vb, b.n_vertices()).unwrap_err();
    assert!(
        e.to_string().contains("1484 of 5000 vertices missing"),
        "{e}"
    );
    // An index bound that is too small is reported with its line.
    let e = mesh_io::read_vts(dir.join("corres/tr_reg_000.vts"), Some(100)).unwrap_err();
    assert!(
        matches!(e, mesh_io::MeshIoError::IndexOutOfRange { .. }),
        "{e}"
    );
}

#[test]
#[ignore = "needs ../shared data"]
fn lion2cat_is_zero_based_into_cat() {
    let Some(d) = common::shared_data_dir() else {
        return;
    };
    let dir = d.join("pyFM_cat_lion");
    let cat = mesh_io::read_mesh(dir.join("cat-00.off")).unwrap();
    let lion = mesh_io::read_mesh(dir.join("lion-00.off")).unwrap();
    let t = mesh_io::read_vertex_map(dir.join("lion2cat"), Some(cat.n_vertices())).unwrap();
    assert_eq!(t.len(), lion.n_vertices());
    // Sumner OBJ poses keep the file's vertex order (7207 cat vertices).
    let s = d.join("SumnerDT_cat_lion");
    let cat_obj = mesh_io::read_mesh(s.join("cat-poses/cat-reference.obj")).unwrap();
    assert_eq!(cat_obj.n_vertices(), 7207);
    assert_eq!(cat_obj.n_faces(), 14410);
    let t2 = mesh_io::read_vertex_map(s.join("lion2cat"), Some(7207)).unwrap();
    assert_eq!(t2.len(), 5000);
}
