//! Closed-form spectra: unit sphere `λ = l(l+1)` with multiplicity `2l+1`,
//! flat rectangle with Neumann boundary `λ = (mπ/a)² + (nπ/b)²`.

use spectral_basis::{compute_basis, BasisOptions};

/// Exact sphere eigenvalues, ascending, first `k`.
fn sphere_exact(k: usize) -> Vec<f64> {
    let mut v = Vec::new();
    let mut l = 0usize;
    while v.len() < k {
        for _ in 0..(2 * l + 1) {
            v.push((l * (l + 1)) as f64);
        }
        l += 1;
    }
    v.truncate(k);
    v
}

#[test]
fn icosphere_first_16_converge_to_l_l_plus_1() {
    let exact = sphere_exact(16);
    let mut prev_err = f64::INFINITY;
    println!("level  n      max rel. error of λ_1..λ_15 vs l(l+1)");
    for level in [2u32, 3, 4] {
        let mesh = mesh_gen::icosphere(level);
        let (basis, report) = compute_basis(&mesh, 16, &BasisOptions::default()).unwrap();
        assert!(
            basis.eigenvalues[0].abs() < 1e-9,
            "λ_0 = {}",
            basis.eigenvalues[0]
        );
        assert_eq!(report.near_zero_eigenvalues, 1);
        let err = (1..16)
            .map(|i| (basis.eigenvalues[i] - exact[i]).abs() / exact[i])
            .fold(0.0, f64::max);
        println!("{level:>5}  {:<6} {err:.3e}", mesh.n_vertices());
        // Cotan FEM on a sphere converges at second order: error drops ~4x per level.
        assert!(
            err < prev_err / 3.0,
            "level {level}: {err} vs previous {prev_err}"
        );
        prev_err = err;
        // multiplicity structure: the l = 1 and l = 2 groups are exact multiplets
        // on the icosahedrally symmetric mesh.
        for (lo, hi) in [(1, 4), (4, 9)] {
            let spread = basis.eigenvalues[hi - 1] - basis.eigenvalues[lo];
            assert!(
                spread.abs() < 1e-8 * basis.eigenvalues[lo],
                "multiplet {lo}..{hi} spread {spread}"
            );
        }
    }
    assert!(prev_err < 5e-3, "level 4 error {prev_err}");
}

#[test]
fn neumann_rectangle_matches_closed_form() {
    let (a, b) = (2.0, 1.0);
    let mesh = mesh_gen::grid(60, 30, a, b);
    let k = 10;
    let (basis, report) = compute_basis(&mesh, k, &BasisOptions::default()).unwrap();
    let mut exact: Vec<f64> = (0..6)
        .flat_map(|m| {
            (0..6).map(move |n| {
                (m as f64 * std::f64::consts::PI / a).powi(2)
                    + (n as f64 * std::f64::consts::PI / b).powi(2)
            })
        })
        .collect();
    exact.sort_by(f64::total_cmp);
    assert!(basis.eigenvalues[0].abs() < 1e-9);
    for (i, (got, want)) in basis.eigenvalues.iter().zip(&exact).enumerate().skip(1) {
        let rel = (got - want).abs() / want;
        assert!(rel < 5e-3, "λ_{i} = {got} vs {want} (rel {rel})");
    }
    assert!(report.max_relative_residual <= 1e-10);
}
