//! Point-cloud Laplacian: Laplacian properties, the unit-sphere spectrum
//! from Fibonacci samples (converging with the sample count, and close to
//! the mesh Laplacian's), linear precision on a jittered planar sample
//! (where the local Delaunay stars are the Delaunay triangulation's),
//! noise, duplicates, errors.

mod common;

use common::*;
use dec_operators::*;
use faer::Mat;

fn fibonacci_sphere(n: usize) -> Vec<[f64; 3]> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).sqrt();
            let t = golden * i as f64;
            [r * t.cos(), y, r * t.sin()]
        })
        .collect()
}

fn laplacian(points: &[[f64; 3]]) -> (Mat<f64>, Vec<f64>, PointCloudReport) {
    let (w, mass, report) =
        point_cloud_laplacian(points, &PointCloudLaplacianOptions::default()).unwrap();
    (dense(&w), mass, report)
}

/// Symmetric, zero row sums, non-positive off-diagonals, positive mass.
fn assert_laplacian(w: &Mat<f64>, mass: &[f64]) {
    let n = mass.len();
    let scale = max_abs(w);
    for i in 0..n {
        let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
        assert!(row.abs() <= 1e-10 * scale, "row {i} sums to {row}");
        assert!(mass[i] > 0.0, "mass[{i}] = {}", mass[i]);
        for j in 0..n {
            assert!((w[(i, j)] - w[(j, i)]).abs() <= 1e-12 * scale);
            if i != j {
                assert!(w[(i, j)] <= 1e-10 * scale, "W[{i},{j}] = {}", w[(i, j)]);
            }
        }
    }
}

#[test]
fn sphere_samples_give_the_sphere_spectrum() {
    // exact: 0, 2 (×3), 6 (×5); the area 4π
    let mut errors = Vec::new();
    for n in [150, 400, 1000] {
        let pts = fibonacci_sphere(n);
        let (w, mass, report) = laplacian(&pts);
        assert_laplacian(&w, &mass);
        assert_eq!(report.n_points_without_triangles, 0);
        let area: f64 = mass.iter().sum();
        assert!(
            (area / (4.0 * std::f64::consts::PI) - 1.0).abs() < 0.02,
            "area {area}"
        );
        let ev = generalized_eigenvalues(&w, &mass);
        assert!(ev[0].abs() < 1e-8, "{}", ev[0]);
        let err = unit_sphere_spectrum_error(&ev);
        eprintln!(
            "n = {n}: {:?}, max rel error {err:.3e}, {report:?}",
            &ev[1..9]
        );
        errors.push(err);
    }
    assert!(errors[2] < errors[0], "{errors:?}");
    assert!(errors[2] < 2e-2, "{errors:?}");
}

#[test]
fn planar_samples_have_linear_precision_and_the_delaunay_weights() {
    // a jittered planar grid: every local star is the Delaunay star, so W
    // kills linear functions at interior points and equals the cotangent
    // Laplacian of the Delaunay triangulation (checked through W·x = 0)
    let grid = jittered_grid(14, 14, 0.25, 0.0, 3);
    let pts = grid.positions.clone();
    let (w, mass, report) = laplacian(&pts);
    assert_laplacian(&w, &mass);
    assert_eq!(report.n_points_without_triangles, 0);
    let n = pts.len();
    // linear precision away from the boundary: the tufted cover folds the
    // sample's boundary (front glued to back), and flips across the fold
    // change the stars of the points next to it, so only points at least
    // three grid cells inside are checked (the interior of a 14 × 14 grid)
    let (lo, hi) = bounding_box(&pts);
    let cell = (hi[0] - lo[0]) / 13.0;
    let deep =
        |p: &[f64; 3]| (0..2).all(|a| p[a] > lo[a] + 3.0 * cell && p[a] < hi[a] - 3.0 * cell);
    let mut worst = 0.0f64;
    let mut checked = 0;
    for i in (0..n).filter(|&i| deep(&pts[i])) {
        checked += 1;
        for axis in [0usize, 1] {
            let wx: f64 = (0..n).map(|j| w[(i, j)] * pts[j][axis]).sum();
            worst = worst.max(wx.abs());
        }
    }
    assert!(checked >= 36, "{checked}");
    assert_eq!(
        report.robust.mollify_delta, 0.0,
        "no slivers on a planar sample"
    );
    assert!(
        worst < 1e-9 * max_abs(&w),
        "W·x at interior points: {worst}"
    );
    // the mass is the area of the sampled square up to the outer strip
    let area: f64 = mass.iter().sum();
    let square = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    assert!((area - square).abs() < 1e-9 * square, "{area} vs {square}");
}

/// Axis-aligned bounding box (x, y) of a planar sample.
fn bounding_box(pts: &[[f64; 3]]) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in pts {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
}

#[test]
fn noise_duplicates_and_point_order() {
    let base = fibonacci_sphere(400);
    // 1 % radial noise: still a Laplacian, spectrum within a few percent
    let noisy: Vec<[f64; 3]> = base
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let s = 1.0 + 0.01 * noise(7, i as u64);
            [p[0] * s, p[1] * s, p[2] * s]
        })
        .collect();
    let (w, mass, _) = laplacian(&noisy);
    assert_laplacian(&w, &mass);
    let ev = generalized_eigenvalues(&w, &mass);
    assert!(
        (ev[1] / 2.0 - 1.0).abs() < 0.05 && (ev[8] / 6.0 - 1.0).abs() < 0.08,
        "{:?}",
        &ev[..9]
    );
    // an exact duplicate point: both copies get triangles and mass
    let mut dup = base.clone();
    dup.push(base[17]);
    let (w, mass, report) = laplacian(&dup);
    assert_eq!(report.n_points_without_triangles, 0);
    assert!(mass[17] > 0.0 && mass[400] > 0.0);
    assert_laplacian(&w, &mass);
    // reversing the point order permutes W and the mass
    let rev: Vec<[f64; 3]> = base.iter().rev().copied().collect();
    let (w1, m1, _) = laplacian(&base);
    let (w2, m2, _) = laplacian(&rev);
    let n = base.len();
    let mut worst = 0.0f64;
    for i in 0..n {
        assert!((m1[i] - m2[n - 1 - i]).abs() <= 1e-12 * m1[i]);
        for j in 0..n {
            worst = worst.max((w1[(i, j)] - w2[(n - 1 - i, n - 1 - j)]).abs());
        }
    }
    assert!(worst <= 1e-10 * max_abs(&w1), "{worst}");
}

#[test]
fn bad_inputs_are_typed_errors() {
    let pts = fibonacci_sphere(50);
    let mut nan = pts.clone();
    nan[3][1] = f64::NAN;
    assert!(matches!(
        point_cloud_laplacian(&nan, &PointCloudLaplacianOptions::default()),
        Err(DecError::NonFiniteCoordinate { vertex: 3 })
    ));
    assert!(matches!(
        point_cloud_laplacian(&pts[..3], &PointCloudLaplacianOptions::default()),
        Err(DecError::InvalidOption { .. })
    ));
    assert!(matches!(
        point_cloud_laplacian(&pts, &PointCloudLaplacianOptions::with_neighbors(2)),
        Err(DecError::InvalidOption { .. })
    ));
    // all points identical: no triangle at all, a typed error, no panic
    let same = vec![[1.0, 2.0, 3.0]; 10];
    let e = point_cloud_laplacian(&same, &PointCloudLaplacianOptions::default()).unwrap_err();
    eprintln!("identical points: {e}");
    // collinear points: no triangle either
    let line: Vec<[f64; 3]> = (0..20).map(|i| [i as f64, 0.0, 0.0]).collect();
    assert!(point_cloud_laplacian(&line, &PointCloudLaplacianOptions::default()).is_err());
}

/// The Laplace–Beltrami spectrum of the torus of revolution
/// `((R + r cos θ) cos φ, (R + r cos θ) sin φ, r sin θ)` by separation of
/// variables: `f = g(θ) e^{imφ}` turns `Δf = −λf` into the periodic
/// Sturm–Liouville problem `∫ (ρ/r) g'² + m² (r/ρ) g² dθ = λ ∫ r ρ g² dθ`
/// (`ρ = R + r cos θ`), solved here by second-order finite differences on
/// `n_theta` nodes (relative error `O(n_theta⁻²)`, ~1e-5 at 600).
/// Returns the smallest `count` eigenvalues over `m = 0..=m_max`, each
/// `m > 0` twice (`cos mφ`, `sin mφ`).
fn torus_spectrum(big_r: f64, r: f64, n_theta: usize, m_max: usize, count: usize) -> Vec<f64> {
    let h = std::f64::consts::TAU / n_theta as f64;
    let rho = |t: f64| big_r + r * t.cos();
    let mut all = Vec::new();
    for m in 0..=m_max {
        // K g = λ M g with M = diag(r ρ_i h), K from the midpoint rule
        let mut k = Mat::<f64>::zeros(n_theta, n_theta);
        let mass: Vec<f64> = (0..n_theta).map(|i| r * rho(i as f64 * h) * h).collect();
        for i in 0..n_theta {
            let j = (i + 1) % n_theta;
            let c = rho((i as f64 + 0.5) * h) / r / h; // ∫ (ρ/r) g'² over a cell
            k[(i, i)] += c;
            k[(j, j)] += c;
            k[(i, j)] -= c;
            k[(j, i)] -= c;
            k[(i, i)] += (m * m) as f64 * r / rho(i as f64 * h) * h;
        }
        for (mi, ev) in generalized_eigenvalues(&k, &mass).into_iter().enumerate() {
            if mi > 8 {
                break;
            }
            all.push(ev);
            if m > 0 {
                all.push(ev);
            }
        }
    }
    all.sort_by(f64::total_cmp);
    all.truncate(count);
    all
}

#[test]
fn torus_samples_converge_to_the_torus_spectrum() {
    let (big_r, r) = (1.0, 0.4);
    let reference = torus_spectrum(big_r, r, 600, 6, 16);
    // the reference itself: m = 0..=6 covers the first 16 (λ grows like m²/R²)
    assert!(reference[0].abs() < 1e-10 && reference[15] < 36.0 / (big_r + r).powi(2));
    let mut errors = Vec::new();
    for (nu, nv) in [(30, 12), (45, 18), (66, 26)] {
        // a jittered parameter grid (denser on the inner side, like a mesh)
        let pts: Vec<[f64; 3]> = (0..nu * nv)
            .map(|i| {
                let (a, b) = ((i % nu) as f64, (i / nu) as f64);
                let phi = std::f64::consts::TAU * (a + 0.2 * noise(5, i as u64)) / nu as f64;
                let th = std::f64::consts::TAU * (b + 0.2 * noise(6, i as u64)) / nv as f64;
                let rho = big_r + r * th.cos();
                [rho * phi.cos(), rho * phi.sin(), r * th.sin()]
            })
            .collect();
        let (w, mass, report) = laplacian(&pts);
        assert_laplacian(&w, &mass);
        assert_eq!(report.n_points_without_triangles, 0);
        let area: f64 = mass.iter().sum();
        let exact_area = 4.0 * std::f64::consts::PI.powi(2) * big_r * r;
        let ev = generalized_eigenvalues(&w, &mass);
        let err = (1..16)
            .map(|i| (ev[i] - reference[i]).abs() / reference[i])
            .fold(0.0, f64::max);
        eprintln!(
            "{} points: area {area:.4} (exact {exact_area:.4}), eigenvalues 1–15 max rel error {err:.3e}",
            pts.len()
        );
        errors.push((err, area / exact_area - 1.0));
    }
    // measured: 0.17, 0.034, 0.015 (areas +18 %, −0.4 %, −0.1 %); the
    // coarsest sample has 12 points around the tube, fewer than the 30
    // neighbours reach
    assert!(
        errors[2].0 < errors[1].0 && errors[1].0 < errors[0].0,
        "{errors:?}"
    );
    assert!(
        errors[2].0 < 0.025 && errors[2].1.abs() < 0.01,
        "{errors:?}"
    );
}
