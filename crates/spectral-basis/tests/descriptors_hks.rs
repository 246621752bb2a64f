//! HKS: symmetry, dense heat-kernel oracle, default times, scaling.

mod descriptors_common;

use descriptors_common::*;
use spectral_basis::descriptors::{heat_trace, hks, hks_default_times};

#[test]
fn hks_is_constant_on_the_icosahedron() {
    // All 12 vertices of the icosahedron are equivalent under its rotation
    // group; truncations at eigenspace boundaries (multiplicities 1, 3, 5, 3)
    // keep the HKS invariant.
    let mesh = mesh_gen::icosphere(0);
    let full = dense_basis(&mesh, 12);
    let times = hks_default_times(&full, 6);
    for k in [4, 9, 12] {
        let h = hks(&truncate(&full, k), &times);
        assert_eq!((h.nrows(), h.ncols()), (12, 6));
        for t in 0..times.len() {
            let v0 = h[(0, t)];
            for x in 0..12 {
                assert!(
                    (h[(x, t)] - v0).abs() <= 1e-8 * v0,
                    "k={k} t={t} x={x}: {} vs {v0}",
                    h[(x, t)]
                );
            }
        }
    }
}

#[test]
fn hks_respects_icosphere_symmetries() {
    // Level 2: the 12 valence-5 vertices form one orbit of the rotation group,
    // and the antipodal map is a symmetry. k = 16 keeps whole eigenspaces
    // (spherical degrees l ≤ 3); check that there is a clear gap after it.
    let mesh = mesh_gen::icosphere(2);
    let b17 = dense_basis(&mesh, 17);
    let l = &b17.eigenvalues;
    assert!(
        l[16] - l[15] > 0.2 * l[15],
        "no spectral gap at k=16: {l:?}"
    );
    let basis = truncate(&b17, 16);
    let times = hks_default_times(&basis, 5);
    let h = hks(&basis, &times);
    for t in 0..times.len() {
        for x in 1..12 {
            assert!((h[(x, t)] - h[(0, t)]).abs() <= 1e-8 * h[(0, t)]);
        }
        for (x, p) in mesh.positions.iter().enumerate() {
            let anti = mesh
                .positions
                .iter()
                .position(|q| (0..3).all(|c| (q[c] + p[c]).abs() < 1e-12))
                .expect("icosphere is centrally symmetric");
            assert!((h[(x, t)] - h[(anti, t)]).abs() <= 1e-8 * h[(x, t)]);
        }
    }
}

fn check_against_dense_heat_kernel(mesh: &mesh_io::TriMesh) {
    let n = mesh.n_vertices();
    let basis = dense_basis(mesh, n);
    let mut times = hks_default_times(&basis, 4);
    times.push(0.0);
    let h = hks(&basis, &times);
    for (ti, &t) in times.iter().enumerate() {
        let k = dense_heat_kernel(mesh, t);
        let scale = (0..n).map(|x| k[(x, x)].abs()).fold(0.0, f64::max);
        for x in 0..n {
            let err = (h[(x, ti)] - k[(x, x)]).abs();
            assert!(
                err <= 1e-8 * scale,
                "t={t} x={x}: err {err:e}, scale {scale:e}"
            );
        }
    }
}

#[test]
fn hks_equals_dense_heat_kernel_diagonal_on_closed_mesh() {
    check_against_dense_heat_kernel(&bumpy_sphere(1, 0.1, 7));
}

#[test]
fn hks_equals_dense_heat_kernel_diagonal_with_boundary() {
    check_against_dense_heat_kernel(&mesh_gen::grid(6, 5, 1.0, 0.7));
}

#[test]
fn default_times_follow_sun_et_al() {
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 3), 30);
    let times = hks_default_times(&basis, 7);
    let c = 4.0 * 10f64.ln();
    let lambda_1 = basis.eigenvalues[1]; // λ_0 ≈ 0 is skipped
    let lambda_max = basis.eigenvalues[29];
    assert!(basis.eigenvalues[0].abs() < 1e-8 * lambda_max);
    assert!((times[0] - c / lambda_max).abs() <= 1e-12 * times[0]);
    assert!((times[6] - c / lambda_1).abs() <= 1e-12 * times[6]);
    let ratio = times[1] / times[0];
    for w in times.windows(2) {
        assert!((w[1] / w[0] - ratio).abs() <= 1e-10 * ratio);
    }
}

#[test]
fn hks_integrates_to_heat_trace() {
    // Σ_x A_x φ_j(x)² = 1 gives Σ_x A_x HKS(x, t) = Σ_j exp(−t λ_j).
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 11), 25);
    let times = hks_default_times(&basis, 5);
    let h = hks(&basis, &times);
    let z = heat_trace(&basis, &times);
    for t in 0..times.len() {
        let integral: f64 = (0..basis.n_vertices())
            .map(|x| basis.mass[x] * h[(x, t)])
            .sum();
        assert!((integral - z[t]).abs() <= 1e-10 * z[t]);
    }
}

#[test]
fn hks_scaling_law() {
    // Scaling by s: λ → λ/s², φ → φ/s, so HKS_s(x, s² t) = HKS(x, t) / s².
    let mesh = bumpy_sphere(2, 0.05, 5);
    let s = 2.5;
    let b = dense_basis(&mesh, 20);
    let bs = dense_basis(&scaled(&mesh, s), 20);
    let times = hks_default_times(&b, 4);
    let times_s: Vec<f64> = times.iter().map(|t| t * s * s).collect();
    let h = hks(&b, &times);
    let hs = hks(&bs, &times_s);
    let tol = 1e-8 * max_abs(&h);
    for t in 0..times.len() {
        for x in 0..mesh.n_vertices() {
            assert!((hs[(x, t)] * s * s - h[(x, t)]).abs() <= tol);
        }
    }
}
