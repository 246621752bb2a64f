//! Property tests on small random perturbed meshes: `ΦᵀAΦ = I`, Rayleigh
//! quotients equal the eigenvalues, residuals within tolerance.

use faer::Mat;
use proptest::prelude::*;
use spectral_basis::{compute_basis, BasisOptions};

fn jittered_grid(nx: usize, ny: usize, jitter: f64, seed: u64) -> mesh_io::TriMesh {
    let mut m = mesh_gen::grid(nx, ny, 1.0, 1.0);
    let h = 1.0 / nx.max(ny) as f64;
    let mut s = seed | 1;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for (idx, p) in m.positions.iter_mut().enumerate() {
        let (i, j) = (idx % (nx + 1), idx / (nx + 1));
        let interior = i > 0 && j > 0 && i < nx && j < ny;
        if interior {
            p[0] += jitter * h * rnd();
            p[1] += jitter * h * rnd();
        }
        p[2] = 0.2 * (3.0 * p[0]).sin() * p[1] + 0.05 * rnd() * h;
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]
    #[test]
    fn eigenpairs_satisfy_invariants(
        nx in 18usize..30, ny in 18usize..30, jitter in 0.0f64..0.6, seed in any::<u64>(), k in 4usize..24
    ) {
        let mesh = jittered_grid(nx, ny, jitter, seed);
        let (basis, report) = compute_basis(&mesh, k, &BasisOptions::default()).unwrap();
        let n = mesh.n_vertices();
        let w = dec_operators::cotan_laplacian(&mesh);
        let phi = &basis.vectors;
        let wphi = w.as_ref() * phi.as_ref();
        let aphi = Mat::<f64>::from_fn(n, k, |i, j| basis.mass[i] * phi[(i, j)]);
        let g = phi.transpose() * &aphi;
        let lref = basis.eigenvalues[k - 1].max(1.0 / mesh.surface_area());
        for i in 0..k {
            for j in 0..k {
                let e = if i == j { 1.0 } else { 0.0 };
                prop_assert!((g[(i, j)] - e).abs() < 1e-10);
            }
            let rq: f64 = (0..n).map(|r| phi[(r, i)] * wphi[(r, i)]).sum();
            prop_assert!((rq - basis.eigenvalues[i]).abs() <= 1e-10 * lref);
            let res: f64 = (0..n).map(|r| (wphi[(r, i)] - basis.eigenvalues[i] * aphi[(r, i)]).powi(2)).sum::<f64>().sqrt();
            let an: f64 = (0..n).map(|r| aphi[(r, i)].powi(2)).sum::<f64>().sqrt();
            prop_assert!(res / an <= 1e-10 * lref * (1.0 + 1e-6));
            if i > 0 { prop_assert!(basis.eigenvalues[i] >= basis.eigenvalues[i - 1]); }
        }
        prop_assert!(report.max_relative_residual <= 1e-10);
    }
}
