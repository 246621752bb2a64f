//! Scale and translation invariance of the basis: for a mesh scaled by `s`
//! the eigenvalues scale by `1/s²` and the (`A`-orthonormal, sign-fixed)
//! eigenvectors by `1/s`, for `s` from 1e-6 to 1e6, with the same
//! convergence path (the solve runs on the area-normalised pencil).
//! Before the normalisation, scales 1e-2, 1e-6 and 1e6 of a FAUST_r shape
//! gave `NotConverged` at k = 100.

use mesh_io::TriMesh;
use spectral_basis::{compute_basis, BasisOptions, LbBasis};

fn tiny_faust() -> TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny/faust/tr_reg_000.off");
    mesh_io::read_mesh(&path).unwrap()
}

fn transformed(mesh: &TriMesh, s: f64, t: [f64; 3]) -> TriMesh {
    let mut m = mesh.clone();
    for p in &mut m.positions {
        for d in 0..3 {
            p[d] = s * p[d] + t[d];
        }
    }
    m
}

/// Largest relative deviation of `λ_s s²` from `λ` (over `λ_ref`) and of
/// `φ_s s` from `φ` (over `max |φ|`), pairs `1..k` (λ_0 = 0).
fn deviation(b: &LbBasis, bs: &LbBasis, s: f64) -> (f64, f64) {
    let k = b.k();
    let lref = b.eigenvalues[k - 1];
    let dl = (1..k)
        .map(|i| (bs.eigenvalues[i] * s * s - b.eigenvalues[i]).abs() / lref)
        .fold(0.0, f64::max);
    let mut dv = 0.0f64;
    for j in 1..k {
        let col = b.vectors.col(j);
        let scale = (0..col.nrows()).fold(0.0f64, |m, i| m.max(col[i].abs()));
        for i in 0..col.nrows() {
            dv = dv.max((bs.vectors[(i, j)] * s - col[i]).abs() / scale);
        }
    }
    (dl, dv)
}

#[test]
fn basis_scales_as_one_over_s_squared_and_one_over_s() {
    let mesh = tiny_faust();
    let k = 40;
    let opts = BasisOptions::default();
    let (b, rep) = compute_basis(&mesh, k, &opts).unwrap();
    for s in [1e-6, 1e-2, 1e5, 1e6] {
        let (bs, rs) = compute_basis(&transformed(&mesh, s, [0.0; 3]), k, &opts)
            .unwrap_or_else(|e| panic!("scale {s}: {e}"));
        let (dl, dv) = deviation(&b, &bs, s);
        assert!(dl <= 1e-10, "scale {s}: eigenvalue deviation {dl:e}");
        assert!(dv <= 1e-7, "scale {s}: eigenvector deviation {dv:e}");
        // Same path: the normalised solve does not see the scale.
        assert_eq!(rs.iterations, rep.iterations, "scale {s}");
        assert!(
            (rs.max_relative_residual - rep.max_relative_residual).abs()
                <= 0.5 * rep.max_relative_residual.max(1e-14),
            "scale {s}: {:e} vs {:e}",
            rs.max_relative_residual,
            rep.max_relative_residual
        );
        // Reported in original units: σ and residuals scale like λ.
        assert!(
            (rs.sigma * s * s / rep.sigma - 1.0).abs() < 1e-12,
            "scale {s}"
        );
        assert!(rs.warnings.is_empty(), "scale {s}: {:?}", rs.warnings);
    }
}

#[test]
fn basis_is_translation_invariant() {
    let mesh = tiny_faust();
    let k = 20;
    let opts = BasisOptions::default();
    let (b, _) = compute_basis(&mesh, k, &opts).unwrap();
    let (bt, _) = compute_basis(&transformed(&mesh, 1.0, [3.0, -40.0, 0.25]), k, &opts).unwrap();
    let (dl, dv) = deviation(&b, &bt, 1.0);
    // Translation by 40 costs ~log2(40) bits of the coordinates.
    assert!(dl <= 1e-9 && dv <= 1e-6, "{dl:e} {dv:e}");
}

#[test]
#[ignore = "needs ../shared data"]
fn faust_r_scaled_by_1e_minus_6_to_1e6_gives_the_same_basis_at_k_100() {
    let rel = "FAUST_r/vtx_5k/tr_reg_000.off";
    let roots = [
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
        std::path::PathBuf::from("/work/shared/data"),
    ];
    let Some(mesh) = roots
        .iter()
        .find_map(|r| mesh_io::read_mesh(r.join(rel)).ok())
    else {
        eprintln!("skipped: {rel} not found");
        return;
    };
    let opts = BasisOptions::default();
    let (b, _) = compute_basis(&mesh, 100, &opts).unwrap();
    // Before the area normalisation: 1e-6 → 33/100 pairs, 1e-2 → 98/100,
    // 1e6 → 40/100 (NotConverged).
    for s in [1e-6, 1e-2, 1e5, 1e6] {
        let (bs, rs) = compute_basis(&transformed(&mesh, s, [0.0; 3]), 100, &opts)
            .unwrap_or_else(|e| panic!("scale {s}: {e}"));
        assert!(rs.tolerance_met, "scale {s}: {rs:?}");
        let (dl, dv) = deviation(&b, &bs, s);
        assert!(dl <= 1e-10 && dv <= 1e-6, "scale {s}: {dl:e} {dv:e}");
    }
}
