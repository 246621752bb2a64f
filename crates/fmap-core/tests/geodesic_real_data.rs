//! Exact geodesics on real benchmark meshes (needs ../shared/data; ignored by default).

mod geodesic_support;
use geodesic_support as common;

use fmap_core::geodesic::ExactGeodesic;
use std::time::Instant;

#[test]
#[ignore = "needs ../shared data"]
fn faust_r_exact_rows_are_finite_and_self_consistent() {
    let Some(root) = common::data_root() else {
        eprintln!("shared data missing: skipped");
        return;
    };
    for name in ["tr_reg_000", "tr_reg_017"] {
        let mesh = common::read_off(&root.join(format!("FAUST_r/vtx_5k/{name}.off")));
        let solver = ExactGeodesic::new(&mesh).unwrap();
        let n = mesh.n_vertices() as u32;
        let t0 = Instant::now();
        let mut windows = 0;
        let srcs = [0, n / 3, 2 * n / 3, n - 1];
        for &s in &srcs {
            let (d, info) = solver.distances_with_info(&[s]).unwrap();
            assert!(
                d.iter().all(|x| x.is_finite()),
                "{name}: non-finite distance"
            );
            assert_eq!(info.relaxed_vertices, 0, "{name} source {s}");
            windows += info.windows_created;
        }
        eprintln!(
            "{name}: n = {n}, {:.1} ms per full exact row, {} windows per row",
            t0.elapsed().as_secs_f64() * 1e3 / srcs.len() as f64,
            windows / srcs.len()
        );
    }
}

#[test]
#[ignore = "needs ../shared data"]
fn tosca_hires_exact_row_is_finite() {
    let Some(root) = common::data_root() else {
        eprintln!("shared data missing: skipped");
        return;
    };
    let mesh = common::read_off(&root.join("TOSCA_hires/cat0.off"));
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let t0 = Instant::now();
    let (d, info) = solver.distances_with_info(&[0]).unwrap();
    assert!(d.iter().all(|x| x.is_finite()));
    assert_eq!(info.relaxed_vertices, 0);
    eprintln!(
        "TOSCA cat0: n = {}, {:.1} ms per exact row, {} windows",
        mesh.n_vertices(),
        t0.elapsed().as_secs_f64() * 1e3,
        info.windows_created
    );
}
