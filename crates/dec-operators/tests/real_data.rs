//! Checks on the shared benchmark meshes (not shipped): operator invariants
//! and intrinsic Delaunay statistics. Skips meshes that are missing.
//! Run: `cargo test -p dec-operators --test real_data -- --ignored --nocapture`.

use dec_operators::*;
use std::path::Path;

const MESHES: [&str; 6] = [
    "FAUST/tr_reg_000.off",
    "FAUST_r/vtx_5k/tr_reg_000.off",
    "TOSCA_r/vtx_5k/cat0.off",
    "SCAPE_a/shapes_test/mesh052.off",
    "pyFM_cat_lion/cat-00.off",
    "TOSCA_hires/cat0.off",
];

/// Upper-triangle off-diagonal entries of `w` that are positive (> tol).
fn positive_off_diagonals(w: &faer::sparse::SparseColMat<usize, f64>, tol: f64) -> usize {
    let w = w.as_ref();
    (0..w.ncols())
        .map(|j| {
            w.row_idx_of_col_raw(j)
                .iter()
                .zip(w.val_of_col(j))
                .filter(|(&i, &v)| i < j && v > tol)
                .count()
        })
        .sum()
}

fn max_row_sum(w: &faer::sparse::SparseColMat<usize, f64>) -> (f64, f64) {
    let w = w.as_ref();
    let mut rows = vec![0.0f64; w.nrows()];
    let mut scale = 0.0f64;
    for j in 0..w.ncols() {
        for (&i, &v) in w.row_idx_of_col_raw(j).iter().zip(w.val_of_col(j)) {
            rows[i] += v;
            scale = scale.max(v.abs());
        }
    }
    (rows.iter().fold(0.0, |m, r| m.max(r.abs())), scale)
}

#[test]
#[ignore = "needs ../shared data"]
fn operators_and_idt_on_benchmark_meshes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    let mut seen = 0;
    for rel in MESHES {
        let path = root.join(rel);
        let Ok(mesh) = mesh_io::read_mesh(&path) else {
            eprintln!("skip {rel}: not readable");
            continue;
        };
        seen += 1;
        validate_mesh(&mesh).unwrap();
        let area = mesh.surface_area();
        for total in [
            lumped_mass(&mesh).iter().sum::<f64>(),
            voronoi_mass(&mesh).iter().sum::<f64>(),
        ] {
            assert!((total - area).abs() <= 1e-10 * area, "{rel}: mass total");
        }
        let w = cotan_laplacian(&mesh);
        let (rs, scale) = max_row_sum(&w);
        assert!(rs <= 1e-10 * scale, "{rel}: W·1 = {rs}");
        let pos_before = positive_off_diagonals(&w, 1e-12);
        match intrinsic_delaunay(&mesh) {
            Ok((tri, report)) => {
                let wi = tri.cotan_laplacian();
                let pos_after = positive_off_diagonals(&wi, 1e-12);
                let (rs, scale) = max_row_sum(&wi);
                assert!(rs <= 1e-10 * scale, "{rel}: W_idt·1 = {rs}");
                assert!(pos_after <= report.n_negative_boundary_edges, "{rel}");
                let total: f64 = tri.lumped_mass().iter().sum();
                assert!((total - area).abs() <= 1e-10 * area);
                eprintln!(
                    "{rel}: n={} faces={} W>0 off-diag before={pos_before} after={pos_after} \
                     flips={} non-Delaunay before={} min cot sum {:.3e} -> {:.3e}, \
                     obtuse boundary edges={}",
                    mesh.n_vertices(),
                    mesh.n_faces(),
                    report.n_flips,
                    report.n_non_delaunay_before,
                    report.min_interior_cot_sum_before,
                    report.min_interior_cot_sum_after,
                    report.n_negative_boundary_edges
                );
            }
            Err(e) => eprintln!("{rel}: W>0 off-diag={pos_before}; IDT refused: {e}"),
        }
    }
    if seen == 0 {
        eprintln!(
            "no shared data found under {}; nothing checked",
            root.display()
        );
    }
}
