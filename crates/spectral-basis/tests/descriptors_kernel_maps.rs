//! Landmark heat / wave kernel maps: peak at the landmark, diagonal and
//! symmetry identities, dense oracle, spectral projection.

mod descriptors_common;

use descriptors_common::*;
use faer::Mat;
use spectral_basis::descriptors::{
    heat_kernel_map, hks, hks_default_times, wave_kernel_map, wks_at, wks_energies, WksOptions,
};

const LANDMARKS: [usize; 5] = [0, 13, 57, 100, 161];

#[test]
fn heat_kernel_map_peaks_at_landmark() {
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 17), 60);
    // lower half of Sun et al.'s range: the kernel is still localised there
    let times: Vec<f64> = hks_default_times(&basis, 8)[..4].to_vec();
    for &l in &LANDMARKS {
        let k = heat_kernel_map(&basis, l, &times);
        assert_eq!((k.nrows(), k.ncols()), (basis.n_vertices(), times.len()));
        for t in 0..times.len() {
            assert_eq!(argmax_col(&k, t), l, "landmark {l}, time {t}");
        }
    }
}

#[test]
fn wave_kernel_map_peaks_at_landmark() {
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 17), 60);
    let (e, sigma) = wks_energies(&basis, 50, &WksOptions::default());
    for &l in &LANDMARKS {
        let k = wave_kernel_map(&basis, l, &e, sigma);
        assert_eq!((k.nrows(), k.ncols()), (basis.n_vertices(), e.len()));
        for j in 0..e.len() {
            assert_eq!(argmax_col(&k, j), l, "landmark {l}, energy {j}");
        }
    }
}

#[test]
fn kernel_map_diagonals_equal_signatures_and_cauchy_schwarz_holds() {
    let basis = dense_basis(&bumpy_sphere(2, 0.08, 5), 40);
    let times = hks_default_times(&basis, 6);
    let (e, sigma) = wks_energies(&basis, 40, &WksOptions::default());
    let h = hks(&basis, &times);
    let w = wks_at(&basis, &e, sigma);
    for &l in &LANDMARKS {
        let hk = heat_kernel_map(&basis, l, &times);
        let wk = wave_kernel_map(&basis, l, &e, sigma);
        for t in 0..times.len() {
            assert!((hk[(l, t)] - h[(l, t)]).abs() <= 1e-12 * h[(l, t)]);
            for x in 0..basis.n_vertices() {
                let bound = (h[(x, t)] * h[(l, t)]).sqrt();
                assert!(hk[(x, t)].abs() <= bound * (1.0 + 1e-12));
            }
        }
        for j in 0..e.len() {
            assert!((wk[(l, j)] - w[(l, j)]).abs() <= 1e-12 * w[(l, j)]);
            for x in 0..basis.n_vertices() {
                let bound = (w[(x, j)] * w[(l, j)]).sqrt();
                assert!(wk[(x, j)].abs() <= bound * (1.0 + 1e-12));
            }
        }
    }
}

#[test]
fn kernel_maps_are_symmetric_in_landmark_and_point() {
    let basis = dense_basis(&bumpy_sphere(1, 0.1, 6), 30);
    let times = hks_default_times(&basis, 3);
    let (e, sigma) = wks_energies(&basis, 30, &WksOptions::default());
    let (a, b) = (3, 29);
    let (ha, hb) = (
        heat_kernel_map(&basis, a, &times),
        heat_kernel_map(&basis, b, &times),
    );
    let (wa, wb) = (
        wave_kernel_map(&basis, a, &e, sigma),
        wave_kernel_map(&basis, b, &e, sigma),
    );
    for t in 0..times.len() {
        assert!((ha[(b, t)] - hb[(a, t)]).abs() <= 1e-13 * max_abs(&ha));
    }
    for j in 0..e.len() {
        assert!((wa[(b, j)] - wb[(a, j)]).abs() <= 1e-13 * max_abs(&wa));
    }
}

#[test]
fn full_basis_heat_kernel_map_equals_dense_heat_kernel_column() {
    let mesh = bumpy_sphere(1, 0.1, 12);
    let n = mesh.n_vertices();
    let basis = dense_basis(&mesh, n);
    let times = hks_default_times(&basis, 3);
    let l = 17;
    let km = heat_kernel_map(&basis, l, &times);
    for (ti, &t) in times.iter().enumerate() {
        let k = dense_heat_kernel(&mesh, t);
        let scale = (0..n).map(|x| k[(x, l)].abs()).fold(0.0, f64::max);
        for x in 0..n {
            assert!((km[(x, ti)] - k[(x, l)]).abs() <= 1e-8 * scale);
        }
    }
}

#[test]
fn heat_kernel_map_projects_to_filtered_delta() {
    // Φᵀ A K_l(·, t) = (exp(−t λ_j) φ_j(l))_j.
    let basis = dense_basis(&bumpy_sphere(2, 0.05, 1), 25);
    let times = hks_default_times(&basis, 3);
    let l = 42;
    let km = heat_kernel_map(&basis, l, &times);
    let c: Mat<f64> = basis.project(km.as_ref(), basis.k());
    for (ti, &t) in times.iter().enumerate() {
        for j in 0..basis.k() {
            let expect = (-t * basis.eigenvalues[j]).exp() * basis.vectors[(l, j)];
            assert!((c[(j, ti)] - expect).abs() <= 1e-10 * max_abs(&c));
        }
    }
}

#[test]
#[should_panic(expected = "out of range")]
fn landmark_out_of_range_panics() {
    let basis = dense_basis(&mesh_gen::icosphere(0), 6);
    let _ = heat_kernel_map(&basis, 12, &[1.0]);
}

#[test]
fn stacked_kernel_maps_use_landmark_major_layout() {
    use spectral_basis::descriptors::{heat_kernel_maps, wave_kernel_maps};
    let basis = dense_basis(&bumpy_sphere(1, 0.1, 2), 20);
    let times = hks_default_times(&basis, 3);
    let (e, sigma) = wks_energies(&basis, 30, &WksOptions::default());
    let lms = [5, 0, 41];
    let h = heat_kernel_maps(&basis, &lms, &times);
    let w = wave_kernel_maps(&basis, &lms, &e, sigma);
    assert_eq!((h.ncols(), w.ncols()), (9, 90));
    for (q, &l) in lms.iter().enumerate() {
        let hq = heat_kernel_map(&basis, l, &times);
        let wq = wave_kernel_map(&basis, l, &e, sigma);
        for x in 0..basis.n_vertices() {
            for i in 0..times.len() {
                assert_eq!(h[(x, q * times.len() + i)], hq[(x, i)]);
            }
            for i in 0..e.len() {
                assert_eq!(w[(x, q * e.len() + i)], wq[(x, i)]);
            }
        }
    }
}
