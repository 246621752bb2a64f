//! HKS / WKS as point descriptors on two FAUST poses of one subject
//! (identity ground truth), not shipped with the repository.
//! Run: `cargo test -p spectral-basis --test descriptors_real_data -- --ignored --nocapture`.

use faer::Mat;
use spectral_basis::descriptors::{hks, hks_default_times, wks, WksOptions};
use spectral_basis::{compute_basis, BasisOptions};
use std::path::Path;

/// For each row of `b`, the index of the nearest row of `a` (squared L2),
/// by brute force with one GEMM.
fn nearest_rows(a: &Mat<f64>, b: &Mat<f64>) -> Vec<usize> {
    let na: Vec<f64> = (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)].powi(2)).sum())
        .collect();
    let g = b * a.transpose();
    (0..b.nrows())
        .map(|i| {
            (0..a.nrows())
                .min_by(|&p, &q| (na[p] - 2.0 * g[(i, p)]).total_cmp(&(na[q] - 2.0 * g[(i, q)])))
                .unwrap()
        })
        .collect()
}

/// Columns scaled to unit maximum (descriptor channels of comparable weight).
fn normalise_columns(d: &Mat<f64>, scale: &[f64]) -> Mat<f64> {
    Mat::<f64>::from_fn(d.nrows(), d.ncols(), |i, j| d[(i, j)] / scale[j])
}

fn col_max(d: &Mat<f64>) -> Vec<f64> {
    (0..d.ncols())
        .map(|j| (0..d.nrows()).map(|i| d[(i, j)].abs()).fold(0.0, f64::max))
        .collect()
}

#[test]
#[ignore = "needs ../shared data"]
fn descriptors_match_faust_poses_better_than_chance() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/FAUST");
    let (Ok(x), Ok(y)) = (
        mesh_io::read_mesh(root.join("tr_reg_000.off")),
        mesh_io::read_mesh(root.join("tr_reg_001.off")),
    ) else {
        eprintln!("FAUST meshes not found under {}; skipped", root.display());
        return;
    };
    let k = 60;
    let (bx, _) = compute_basis(&x, k, &BasisOptions::default()).unwrap();
    let (by, _) = compute_basis(&y, k, &BasisOptions::default()).unwrap();
    let dist = |p: [f64; 3], q: [f64; 3]| {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    // chance level: mean distance between random vertex pairs (fixed stride)
    let n = x.n_vertices();
    let chance: f64 = (0..n)
        .map(|i| dist(x.positions[i], x.positions[(i * 7919 + 13) % n]))
        .sum::<f64>()
        / n as f64;

    let times = hks_default_times(&bx, 100);
    let descriptors = [
        ("HKS", hks(&bx, &times), hks(&by, &times)),
        (
            "WKS",
            wks(&bx, 100, &WksOptions::default()),
            wks(&by, 100, &WksOptions::default()),
        ),
    ];
    for (name, dx, dy) in descriptors {
        let scale = col_max(&dx);
        let nn = nearest_rows(
            &normalise_columns(&dx, &scale),
            &normalise_columns(&dy, &scale),
        );
        // ground truth: vertex v of y ↔ vertex v of x
        let errs: Vec<f64> = nn
            .iter()
            .enumerate()
            .map(|(v, &u)| dist(x.positions[u], x.positions[v]))
            .collect();
        let mean = errs.iter().sum::<f64>() / n as f64;
        let within = errs.iter().filter(|&&e| e < 0.05).count() as f64 / n as f64;
        eprintln!(
            "FAUST 000↔001, k={k}, {name}: mean Euclidean error {mean:.4} (chance {chance:.4}), \
             {:.1}% within 5 cm",
            100.0 * within
        );
        assert!(mean < 0.5 * chance, "{name} no better than chance");
    }
}
