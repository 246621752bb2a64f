//! Property tests on randomly perturbed icospheres and grids: symmetry and
//! row sums of W, positivity and totals of the masses, FEM/lumped consistency,
//! cotangent formula vs an angle-based oracle, W = Gᵀ D G.

mod common;

use common::*;
use dec_operators::*;
use faer::Mat;
use mesh_io::TriMesh;
use proptest::prelude::*;

fn meshes() -> impl Strategy<Value = TriMesh> {
    prop_oneof![
        (1u32..=2, 0.0f64..0.15, any::<u64>())
            .prop_map(|(l, amp, seed)| perturbed_icosphere(l, amp, seed)),
        (
            2usize..9,
            2usize..9,
            0.0f64..0.45,
            0.0f64..0.3,
            any::<u64>()
        )
            .prop_map(|(nx, ny, j, lift, seed)| jittered_grid(nx, ny, j, lift, seed)),
    ]
}

/// W assembled from angles computed with atan2 (dense).
fn angle_based_w(mesh: &TriMesh) -> Mat<f64> {
    let n = mesh.n_vertices();
    let mut w = Mat::<f64>::zeros(n, n);
    for f in &mesh.faces {
        for c in 0..3 {
            let (a, b, o) = (
                f[(c + 1) % 3] as usize,
                f[(c + 2) % 3] as usize,
                f[c] as usize,
            );
            let p = |v: usize| mesh.positions[v];
            let u = mesh_io::mesh::sub(p(a), p(o));
            let v = mesh_io::mesh::sub(p(b), p(o));
            let h = 0.5 * cot_by_angle(u, v);
            w[(a, b)] -= h;
            w[(b, a)] -= h;
            w[(a, a)] += h;
            w[(b, b)] += h;
        }
    }
    w
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn stiffness_is_symmetric_with_zero_row_sums(mesh in meshes()) {
        let w = dense(&cotan_laplacian(&mesh));
        let scale = max_abs(&w);
        let n = mesh.n_vertices();
        for i in 0..n {
            let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
            prop_assert!(row.abs() <= 1e-12 * scale);
            for j in 0..n {
                prop_assert!((w[(i, j)] - w[(j, i)]).abs() <= 1e-14 * scale);
            }
        }
    }

    #[test]
    fn cotan_formula_matches_angle_oracle(mesh in meshes()) {
        let w = dense(&cotan_laplacian(&mesh));
        let r = angle_based_w(&mesh);
        prop_assert!(max_abs(&(&w - &r)) <= 1e-10 * max_abs(&r));
    }

    #[test]
    fn masses_are_positive_and_sum_to_area(mesh in meshes()) {
        let area = mesh.surface_area();
        let lumped = lumped_mass(&mesh);
        let voronoi = voronoi_mass(&mesh);
        let fem = dense(&fem_mass(&mesh));
        let n = mesh.n_vertices();
        prop_assert!(lumped.iter().all(|&m| m > 0.0));
        prop_assert!(voronoi.iter().all(|&m| m > 0.0));
        prop_assert!((0..n).all(|i| fem[(i, i)] > 0.0));
        let fem_total: f64 = (0..n).map(|i| (0..n).map(|j| fem[(i, j)]).sum::<f64>()).sum();
        for total in [lumped.iter().sum::<f64>(), voronoi.iter().sum::<f64>(), fem_total] {
            prop_assert!((total - area).abs() <= 1e-12 * area);
        }
    }

    #[test]
    fn fem_mass_times_one_is_lumped_mass(mesh in meshes()) {
        let fem = dense(&fem_mass(&mesh));
        let lumped = lumped_mass(&mesh);
        for (i, &l) in lumped.iter().enumerate() {
            let row: f64 = (0..mesh.n_vertices()).map(|j| fem[(i, j)]).sum();
            prop_assert!((row - l).abs() <= 1e-14 * l.max(1e-300) * 10.0);
        }
    }

    #[test]
    fn stiffness_factors_through_gradient(mesh in meshes()) {
        let g = dense(&gradient(&mesh));
        let areas = face_areas(&mesh);
        let dg = Mat::<f64>::from_fn(g.nrows(), g.ncols(), |r, c| areas[r / 3] * g[(r, c)]);
        let gtdg = g.transpose() * &dg;
        let w = dense(&cotan_laplacian(&mesh));
        prop_assert!(max_abs(&(&gtdg - &w)) <= 1e-11 * max_abs(&w));
        // Div = −Gᵀ D, so Div∘G = −W
        let div = dense(&divergence(&mesh));
        prop_assert!(max_abs(&(&div + dg.transpose())) <= 1e-14 * max_abs(&div));
    }

    #[test]
    fn idt_gives_nonnegative_weights_and_zero_row_sums(
        (nx, ny, jit, seed) in (3usize..9, 3usize..9, 0.0f64..0.45, any::<u64>())
    ) {
        let mesh = jittered_grid(nx, ny, jit, 0.0, seed);
        let (w, report) = intrinsic_delaunay_laplacian(&mesh).unwrap();
        let w = dense(&w);
        let n = mesh.n_vertices();
        let scale = max_abs(&w);
        // positive off-diagonals can only come from (unflippable) boundary
        // edges with an obtuse opposite angle, all counted in the report
        let mut positive = 0;
        for i in 0..n {
            let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
            prop_assert!(row.abs() <= 1e-12 * scale);
            for j in 0..n {
                if i < j && w[(i, j)] > 1e-12 {
                    positive += 1;
                }
                prop_assert!((w[(i, j)] - w[(j, i)]).abs() <= 1e-14 * scale);
            }
        }
        prop_assert!(positive <= report.n_negative_boundary_edges);
        prop_assert!(report.min_interior_cot_sum_after >= -DELAUNAY_TOL);
    }
}
