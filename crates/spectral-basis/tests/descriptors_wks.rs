//! WKS: naive pyFM-formula oracle, normalisation, scale behaviour, zero
//! eigenvalue handling.

mod descriptors_common;

use descriptors_common::*;
use spectral_basis::descriptors::{wks, wks_at, wks_energies, WksOptions};
use spectral_basis::LbBasis;

/// pyFM's `auto_WKS` + `WKS(scaled=True)` written out with plain loops.
fn naive_wks(basis: &LbBasis, n_e: usize) -> (Vec<f64>, f64, Vec<Vec<f64>>) {
    let lmax = basis.eigenvalues.iter().fold(0.0f64, |m, l| m.max(l.abs()));
    let nz: Vec<usize> = (0..basis.k())
        .filter(|&j| basis.eigenvalues[j].abs() > 1e-8 * lmax)
        .collect();
    let logs: Vec<f64> = nz
        .iter()
        .map(|&j| basis.eigenvalues[j].abs().ln())
        .collect();
    let (e0, e1) = (logs[0], *logs.last().unwrap());
    let sigma = 7.0 * (e1 - e0) / n_e as f64;
    let (a, b) = (e0 + 2.0 * sigma, e1 - 2.0 * sigma);
    let energies: Vec<f64> = (0..n_e)
        .map(|i| a + (b - a) * i as f64 / (n_e - 1) as f64)
        .collect();
    let mut out = vec![vec![0.0; n_e]; basis.n_vertices()];
    for (e, &en) in energies.iter().enumerate() {
        let c: Vec<f64> = logs
            .iter()
            .map(|l| (-(en - l) * (en - l) / (2.0 * sigma * sigma)).exp())
            .collect();
        let sum: f64 = c.iter().sum();
        for (x, row) in out.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (ci, &j) in c.iter().zip(&nz) {
                acc += ci * basis.vectors[(x, j)] * basis.vectors[(x, j)];
            }
            row[e] = acc / sum;
        }
    }
    (energies, sigma, out)
}

#[test]
fn wks_matches_naive_pyfm_formula() {
    let basis = dense_basis(&bumpy_sphere(2, 0.08, 21), 40);
    let n_e = 50;
    let (e_ref, s_ref, w_ref) = naive_wks(&basis, n_e);
    let (e, s) = wks_energies(&basis, n_e, &WksOptions::default());
    assert!((s - s_ref).abs() <= 1e-14 * s_ref);
    for (a, b) in e.iter().zip(&e_ref) {
        assert!((a - b).abs() <= 1e-12);
    }
    let w = wks(&basis, n_e, &WksOptions::default());
    assert_eq!((w.nrows(), w.ncols()), (basis.n_vertices(), n_e));
    let scale = max_abs(&w);
    for (x, row) in w_ref.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!((w[(x, j)] - v).abs() <= 1e-12 * scale);
        }
    }
    // wks == wks_at with the automatic energies.
    let w2 = wks_at(&basis, &e, s);
    assert!(max_abs(&(&w - &w2)) <= 1e-14 * scale);
}

#[test]
fn normalised_wks_integrates_to_one() {
    // Σ_x A_x φ_j(x)² = 1 and the per-energy normalisation give
    // Σ_x A_x WKS(x, e) = 1 for every energy.
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 2), 30);
    let w = wks(&basis, 40, &WksOptions::default());
    for e in 0..w.ncols() {
        let integral: f64 = (0..basis.n_vertices())
            .map(|x| basis.mass[x] * w[(x, e)])
            .sum();
        assert!((integral - 1.0).abs() <= 1e-10, "e={e}: {integral}");
    }
}

#[test]
fn wks_scale_behaviour() {
    // Uniform scaling by s: energies shift by −2 ln s, σ is unchanged, the
    // normalised WKS is divided by s², the area-scaled WKS is invariant.
    let mesh = bumpy_sphere(2, 0.08, 9);
    let s = 3.7;
    let b = dense_basis(&mesh, 30);
    let bs = dense_basis(&scaled(&mesh, s), 30);
    let opts = WksOptions::default();
    let (e, sigma) = wks_energies(&b, 40, &opts);
    let (es, sigma_s) = wks_energies(&bs, 40, &opts);
    assert!((sigma - sigma_s).abs() <= 1e-10 * sigma);
    for (a, b) in e.iter().zip(&es) {
        assert!((a - 2.0 * s.ln() - b).abs() <= 1e-9);
    }
    let w = wks(&b, 40, &opts);
    let ws = wks(&bs, 40, &opts);
    let tol = 1e-8 * max_abs(&w);
    for j in 0..w.ncols() {
        for x in 0..w.nrows() {
            assert!((ws[(x, j)] * s * s - w[(x, j)]).abs() <= tol);
        }
    }
    let mut area_opts = WksOptions::default();
    area_opts.area_scaled = true;
    let wa = wks(&b, 40, &area_opts);
    let was = wks(&bs, 40, &area_opts);
    let tol = 1e-8 * max_abs(&wa);
    assert!(max_abs(&(&wa - &was)) <= tol);
    // and area scaling is just a factor on the plain one
    let area: f64 = b.mass.iter().sum();
    assert!((wa[(3, 7)] - area * w[(3, 7)]).abs() <= 1e-12 * wa[(3, 7)].abs());
}

#[test]
fn wks_is_independent_of_eigenvector_signs() {
    let b = dense_basis(&bumpy_sphere(1, 0.1, 4), 20);
    let mut flipped = b.clone();
    for j in (1..20).step_by(3) {
        for i in 0..flipped.n_vertices() {
            flipped.vectors[(i, j)] = -flipped.vectors[(i, j)];
        }
    }
    let w = wks(&b, 30, &WksOptions::default());
    let wf = wks(&flipped, 30, &WksOptions::default());
    assert!(max_abs(&(&w - &wf)) <= 1e-15 * max_abs(&w));
}

#[test]
fn zero_eigenvalues_of_all_components_are_skipped() {
    // Two disjoint spheres: λ_0 = λ_1 = 0, the energy range starts at ln λ_2.
    let a = bumpy_sphere(1, 0.05, 1);
    let mut two = a.clone();
    let off = a.n_vertices() as u32;
    two.positions
        .extend(a.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
    two.faces.extend(a.faces.iter().map(|f| f.map(|v| v + off)));
    let basis = dense_basis(&two, 24);
    assert!(basis.eigenvalues[1].abs() < 1e-10 * basis.eigenvalues[23]);
    let mut opts = WksOptions::default();
    opts.margin_sigmas = 0.0;
    let (e, _) = wks_energies(&basis, 30, &opts);
    assert!((e[0] - basis.eigenvalues[2].ln()).abs() <= 1e-12);
    assert!((e[29] - basis.eigenvalues[23].ln()).abs() <= 1e-12);
    let w = wks(&basis, 30, &WksOptions::default());
    assert!(w
        .as_ref()
        .row_iter()
        .all(|r| r.iter().all(|v| v.is_finite() && *v >= 0.0)));
}

#[test]
fn few_energies_fall_back_to_unmargined_range() {
    // With 10 energies the 2σ margins (σ = 0.7·range) would invert the range.
    let basis = dense_basis(&bumpy_sphere(1, 0.05, 8), 20);
    let (e, sigma) = wks_energies(&basis, 10, &WksOptions::default());
    let lo = basis.eigenvalues[1].ln();
    let hi = basis.eigenvalues[19].ln();
    assert!((sigma - 7.0 * (hi - lo) / 10.0).abs() <= 1e-12 * sigma);
    assert!((e[0] - lo).abs() <= 1e-12 && (e[9] - hi).abs() <= 1e-12);
    assert!(e.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn far_energy_gives_zero_column() {
    let basis = dense_basis(&bumpy_sphere(1, 0.05, 8), 10);
    let w = wks_at(&basis, &[1e4], 0.1);
    assert!(w.as_ref().col(0).iter().all(|v| *v == 0.0));
}
