//! Estimation: closed forms vs dense oracles, residuals, scale invariance.
mod common;

use common::{deformed, dense_basis, max_abs_diff, random_mat, scaled, test_descriptors};
use faer::Mat;
use fmap_core::estimate::{
    estimate_fmap, EstimateOptions, FmapProblem, FmapSolver, LinearSolver, SolveMethod,
    WeightPreset,
};
use fmap_core::FmapError;
use mesh_io::TriMesh;

fn problem(x: &TriMesh, y: &TriMesh, k: usize, with_ops: bool) -> FmapProblem {
    let (bx, by) = (dense_basis(x, k), dense_basis(y, k));
    let (ax, ay) = (x.surface_area(), y.surface_area());
    let (dx, dy) = (test_descriptors(&bx, ax, 6), test_descriptors(&by, ay, 6));
    let mut p = FmapProblem::from_descriptors(&bx, k, dx.as_ref(), &by, k, dy.as_ref());
    if with_ops {
        p.add_multiplication_ops(&bx, dx.as_ref(), &by, dy.as_ref())
            .unwrap();
    }
    p
}

fn opts(preset: WeightPreset, solver: LinearSolver, fix: bool) -> EstimateOptions {
    let mut o = EstimateOptions::preset(preset);
    o.solver = solver;
    o.fix_constant = fix;
    o
}

#[test]
fn rowwise_closed_form_equals_dense_direct_solve() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let p = problem(&x, &y, 15, false);
    for preset in [
        WeightPreset::ScaleFree,
        WeightPreset::Pyfm,
        WeightPreset::AdjointFmapsMatlab,
    ] {
        for fix in [true, false] {
            let r = estimate_fmap(&p, &opts(preset, LinearSolver::RowWise, fix)).unwrap();
            let d = estimate_fmap(&p, &opts(preset, LinearSolver::Direct, fix)).unwrap();
            assert_eq!(r.info.method, SolveMethod::RowWise);
            assert_eq!(d.info.method, SolveMethod::Direct);
            // Both residuals are ~1e-14; the systems have cond ~1e7 (pyFM's raw
            // weights), so agreement is checked to 1e-7 relative.
            let scale = d.map.c.norm_l2();
            assert!(
                max_abs_diff(&r.map.c, &d.map.c) < 1e-7 * scale,
                "{preset:?} fix={fix} diff {} scale {scale} res {} {}",
                max_abs_diff(&r.map.c, &d.map.c),
                r.info.residual,
                d.info.residual
            );
            assert!(r.info.residual < 1e-10 && d.info.residual < 1e-10);
            if fix {
                let c0 = r.map.c[(0, 0)];
                assert!((c0.abs() - (y.surface_area() / x.surface_area()).sqrt()).abs() < 1e-12);
                assert!((1..15).all(|i| r.map.c[(i, 0)] == 0.0));
            }
        }
    }
}

#[test]
fn dense_assembly_equals_matrix_free_operator() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let p = problem(&x, &y, 8, true);
    let solver = FmapSolver::new(&p, &EstimateOptions::default()).unwrap();
    let op = solver.normal_operator();
    let h = op.assemble_dense(0.0);
    let c = random_mat(8, 8, 5);
    let vec_c = Mat::<f64>::from_fn(64, 1, |q, _| c[(q % 8, q / 8)]);
    let hc = &h * &vec_c;
    let applied = op.apply(c.as_ref());
    let hc_mat = Mat::<f64>::from_fn(8, 8, |i, j| hc[(i + 8 * j, 0)]);
    assert!(max_abs_diff(&hc_mat, &applied) < 1e-11 * applied.norm_l2());
    // H is symmetric.
    assert!(max_abs_diff(&h, &h.transpose().to_owned()) < 1e-12 * h.norm_l2());
}

/// The same on a rectangular map (`k_Y = 6`, `k_X = 9`) with non-symmetric
/// orientation-type operators next to the (symmetric) multiplication ones:
/// a dense assembly that confused `E` with `Eᵀ`, or `k_X` with `k_Y`, fails.
#[test]
fn dense_assembly_equals_matrix_free_operator_on_rectangular_nonsymmetric_ops() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let (kx, ky) = (9, 6);
    let (bx, by) = (dense_basis(&x, kx), dense_basis(&y, ky));
    let (dx, dy) = (
        test_descriptors(&bx, x.surface_area(), 6),
        test_descriptors(&by, y.surface_area(), 6),
    );
    let mut p = FmapProblem::from_descriptors(&bx, kx, dx.as_ref(), &by, ky, dy.as_ref());
    p.add_multiplication_ops(&bx, dx.as_ref(), &by, dy.as_ref())
        .unwrap();
    p.orient_ops = (0..3)
        .map(|s| (random_mat(kx, kx, 20 + s), random_mat(ky, ky, 30 + s)))
        .collect();
    let mut o = EstimateOptions::default();
    o.w_orient = 0.7;
    o.w_dcomm = 0.3;
    let solver = FmapSolver::new(&p, &o).unwrap();
    let op = solver.normal_operator();
    let h = op.assemble_dense(0.25);
    let c = random_mat(ky, kx, 5);
    let vec_c = Mat::<f64>::from_fn(kx * ky, 1, |q, _| c[(q % ky, q / ky)]);
    let hc = &h * &vec_c;
    let applied = op.apply(c.as_ref()) + faer::Scale(0.25) * &c;
    let hc_mat = Mat::<f64>::from_fn(ky, kx, |i, j| hc[(i + ky * j, 0)]);
    assert!(
        max_abs_diff(&hc_mat, &applied) < 1e-11 * applied.norm_l2(),
        "{}",
        max_abs_diff(&hc_mat, &applied)
    );
}

#[test]
fn gradient_of_energy_is_normal_operator_minus_rhs() {
    // Finite differences of E against H(C) − B.
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.1);
    let p = problem(&x, &y, 6, true);
    let solver = FmapSolver::new(&p, &EstimateOptions::preset(WeightPreset::Pyfm)).unwrap();
    let op = solver.normal_operator();
    let c = random_mat(6, 6, 9);
    let g = op.apply(c.as_ref()) - op.rhs();
    let h = 1e-6;
    for (i, j) in [(0, 0), (2, 3), (5, 1)] {
        let mut cp = c.clone();
        cp[(i, j)] += h;
        let mut cm = c.clone();
        cm[(i, j)] -= h;
        let fd = (op.energy(cp.as_ref()) - op.energy(cm.as_ref())) / (2.0 * h);
        assert!(
            (fd - g[(i, j)]).abs() < 1e-6 * (1.0 + g[(i, j)].abs()),
            "({i},{j}) {fd} vs {}",
            g[(i, j)]
        );
    }
}

#[test]
fn cg_matches_direct_with_commutativity_terms() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let p = problem(&x, &y, 12, true);
    for fix in [true, false] {
        let d = estimate_fmap(
            &p,
            &opts(WeightPreset::ScaleFree, LinearSolver::Direct, fix),
        )
        .unwrap();
        let mut o = opts(WeightPreset::ScaleFree, LinearSolver::Cg, fix);
        o.residual_tol = 1e-10;
        let c = estimate_fmap(&p, &o).unwrap();
        assert_eq!(c.info.method, SolveMethod::Cg);
        assert!(c.info.iterations > 0);
        assert!(
            max_abs_diff(&c.map.c, &d.map.c) < 1e-7 * d.map.c.norm_l2(),
            "fix={fix}"
        );
        // Auto picks the direct solver at this size.
        let a = estimate_fmap(&p, &opts(WeightPreset::ScaleFree, LinearSolver::Auto, fix)).unwrap();
        assert_eq!(a.info.method, SolveMethod::Direct);
    }
}

#[test]
fn solution_is_a_minimum_of_the_energy() {
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let p = problem(&x, &y, 10, true);
    let o = EstimateOptions::default();
    let solver = FmapSolver::new(&p, &o).unwrap();
    let est = solver.solve().unwrap();
    let e0 = solver.energy(&est.map.c);
    for seed in 0..5 {
        let mut pert = random_mat(10, 10, seed) * faer::Scale(1e-3);
        pert.col_mut(0).fill(0.0); // keep the fixed column
        let e1 = solver.energy(&(&est.map.c + &pert));
        assert!(e1 > e0, "perturbation {seed} lowered the energy");
    }
}

/// Transfer operator `K = Φ_Y C Φ_Xᵀ A_X` (`n_Y × n_X`): maps vertex
/// functions of X to Y; independent of eigenvector signs and of rotations
/// inside eigenspaces, and of mesh scale for a pull-back.
fn transfer(c: &Mat<f64>, x: &TriMesh, y: &TriMesh) -> Mat<f64> {
    let k = c.nrows();
    let (bx, by) = (dense_basis(x, k), dense_basis(y, k));
    let right = Mat::<f64>::from_fn(k, x.n_vertices(), |i, v| bx.vectors[(v, i)] * bx.mass[v]);
    by.vectors.as_ref() * c * right
}

#[test]
fn scale_free_preset_is_invariant_to_mesh_scale() {
    // Two non-symmetric shapes (simple spectra), scaled by 1e±3 in turn.
    let ico = mesh_gen::icosphere(2);
    let x = deformed(&ico, 0.1);
    let y = deformed(&scaled(&ico, 1.3), 0.2);
    let k = 12;
    for with_ops in [false, true] {
        let base =
            estimate_fmap(&problem(&x, &y, k, with_ops), &EstimateOptions::default()).unwrap();
        let k_ref = transfer(&base.map.c, &x, &y);
        for s in [1e-3, 1e3] {
            for (xs, ys) in [(scaled(&x, s), y.clone()), (x.clone(), scaled(&y, s))] {
                let est =
                    estimate_fmap(&problem(&xs, &ys, k, with_ops), &EstimateOptions::default())
                        .unwrap();
                // The returned C carries exactly the pull-back factor √(area_Y/area_X).
                let ratio = est.map.c[(0, 0)].abs() / base.map.c[(0, 0)].abs();
                let expect = (ys.surface_area() / xs.surface_area() * x.surface_area()
                    / y.surface_area())
                .sqrt();
                assert!((ratio / expect - 1.0).abs() < 1e-9);
                let kk = transfer(&est.map.c, &xs, &ys);
                let rel = max_abs_diff(&kk, &k_ref) / k_ref.norm_max();
                // Non-invariant normalisations give O(1) differences; what is left
                // is eigensolver round-off amplified by cond(H) ~ 1e6.
                assert!(rel < 1e-5, "scale {s} ops={with_ops}: rel diff {rel}");
            }
        }
    }
}

#[test]
fn bad_inputs_give_typed_errors() {
    let x = mesh_gen::icosphere(1);
    let mut p = problem(&x, &x, 5, false);
    p.descr_y = Mat::zeros(4, p.descr_x.ncols());
    assert!(matches!(
        estimate_fmap(&p, &EstimateOptions::default()),
        Err(FmapError::SizeMismatch { .. })
    ));
    let mut p = problem(&x, &x, 5, false);
    p.evals_x[2] = f64::NAN;
    assert!(matches!(
        estimate_fmap(&p, &EstimateOptions::default()),
        Err(FmapError::NonFinite { .. })
    ));
    let mut p = problem(&x, &x, 5, false);
    p.area_x = 0.0;
    assert!(matches!(
        estimate_fmap(&p, &EstimateOptions::default()),
        Err(FmapError::DegenerateMesh { .. })
    ));
    // No descriptors, no Laplacian, no ridge: singular.
    let p = problem(&x, &x, 5, false);
    let mut o = EstimateOptions::default();
    o.w_descr = 0.0;
    o.w_lap = 0.0;
    o.ridge = 0.0;
    assert!(matches!(
        estimate_fmap(&p, &o),
        Err(FmapError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn multiplication_operator_closed_forms_and_typed_errors() {
    use fmap_core::operators::multiplication_operator;
    let mesh = mesh_gen::icosphere(2);
    let w = dec_operators::cotan_laplacian(&mesh).to_dense();
    let b = spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(&mesh), 12);
    let n = mesh.n_vertices();
    // D_1 = Φᵀ A Φ = I (the basis is A-orthonormal)
    let d1 = multiplication_operator(&b, &vec![1.0; n], 12).unwrap();
    let d3 = multiplication_operator(&b, &vec![3.0; n], 12).unwrap();
    for i in 0..12 {
        for j in 0..12 {
            let e = if i == j { 1.0 } else { 0.0 };
            assert!(
                (d1[(i, j)] - e).abs() < 1e-10,
                "D_1[{i},{j}] = {}",
                d1[(i, j)]
            );
            assert!((d3[(i, j)] - 3.0 * e).abs() < 1e-9);
        }
    }
    // symmetric for any f
    let f: Vec<f64> = mesh.positions.iter().map(|p| p[0] * p[1] + p[2]).collect();
    let df = multiplication_operator(&b, &f, 10).unwrap();
    assert_eq!((df.nrows(), df.ncols()), (10, 10));
    for i in 0..10 {
        for j in 0..10 {
            assert!((df[(i, j)] - df[(j, i)]).abs() < 1e-12);
        }
    }
    // typed errors, no panics
    assert!(matches!(
        multiplication_operator(&b, &f[..n - 1], 10),
        Err(fmap_core::FmapError::SizeMismatch { .. })
    ));
    assert!(matches!(
        multiplication_operator(&b, &f, 13),
        Err(fmap_core::FmapError::SizeMismatch { .. })
    ));
    let mut bad = f.clone();
    bad[3] = f64::NAN;
    assert!(matches!(
        multiplication_operator(&b, &bad, 10),
        Err(fmap_core::FmapError::NonFinite { .. })
    ));
}
