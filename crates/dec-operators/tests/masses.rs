//! Lumped, Voronoi and FEM masses: closed forms on single triangles, the
//! obtuse rule, and per-vertex/per-face areas.

mod common;

use common::*;
use dec_operators::*;
use mesh_io::TriMesh;

fn tri(p: [[f64; 3]; 3]) -> TriMesh {
    TriMesh::new(p.to_vec(), vec![[0, 1, 2]])
}

#[test]
fn equilateral_triangle_splits_evenly() {
    let s = 3f64.sqrt();
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, s / 2.0, 0.0]];
    let area = s / 4.0;
    for m in [
        lumped_mass(&tri(p)),
        voronoi_mass(&tri(p)),
        vertex_areas(&tri(p)),
    ] {
        for v in m {
            assert!((v - area / 3.0).abs() < 1e-15);
        }
    }
}

#[test]
fn right_triangle_voronoi_closed_form() {
    // legs 1: circumcentre at the hypotenuse midpoint; right-angle corner ¼,
    // the acute corners ⅛ each.
    let m = voronoi_mass(&tri([[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]));
    assert!((m[0] - 0.25).abs() < 1e-15);
    assert!((m[1] - 0.125).abs() < 1e-15 && (m[2] - 0.125).abs() < 1e-15);
}

#[test]
fn obtuse_triangle_uses_meyer_rule() {
    // obtuse at vertex 2: it gets |f|/2, the others |f|/4 (all positive,
    // unlike the raw Voronoi formula)
    let p = [[0.0; 3], [4.0, 0.0, 0.0], [2.0, 0.5, 0.0]];
    let area = 1.0;
    let m = triangle_mixed_areas(p);
    assert!((m[2] - area / 2.0).abs() < 1e-15);
    assert!((m[0] - area / 4.0).abs() < 1e-15 && (m[1] - area / 4.0).abs() < 1e-15);
    // the raw circumcentric formula would be negative at corner 0
    let cot = triangle_cotangents(p);
    let raw0 = 0.125 * (16.0 * cot[2] + 4.25 * cot[1]);
    assert!(raw0 < 0.0, "raw Voronoi part {raw0}");
}

#[test]
fn fem_mass_single_triangle_closed_form() {
    let p = [[0.0; 3], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]];
    let m = dense(&fem_mass(&tri(p)));
    for i in 0..3 {
        for j in 0..3 {
            let expect = if i == j { 3.0 / 6.0 } else { 3.0 / 12.0 };
            assert!((m[(i, j)] - expect).abs() < 1e-15);
        }
    }
}

#[test]
fn fem_mass_integrates_products_of_linear_functions_exactly() {
    // ∫ x·y over [0,1]×[0,0.8] = (1/2)(0.64/2) = 0.16 for the exact P1 interpolant
    let mesh = mesh_gen::grid(5, 4, 1.0, 0.8);
    let m = dense(&fem_mass(&mesh));
    let x: Vec<f64> = mesh.positions.iter().map(|p| p[0]).collect();
    let y: Vec<f64> = mesh.positions.iter().map(|p| p[1]).collect();
    let n = mesh.n_vertices();
    let xmy: f64 = (0..n)
        .map(|i| (0..n).map(|j| x[i] * m[(i, j)] * y[j]).sum::<f64>())
        .sum();
    // P1 product integral differs from ∫xy only by O(h²) terms; compare with
    // the exact quadrature of the P1 interpolants triangle by triangle
    let mut exact = 0.0;
    for f in &mesh.faces {
        let area = triangle_area(f.map(|i| mesh.positions[i as usize]));
        let xs = f.map(|i| x[i as usize]);
        let ys = f.map(|i| y[i as usize]);
        let sx: f64 = xs.iter().sum();
        let sy: f64 = ys.iter().sum();
        let dot: f64 = (0..3).map(|k| xs[k] * ys[k]).sum();
        exact += area / 12.0 * (sx * sy + dot);
    }
    assert!((xmy - exact).abs() < 1e-14);
    assert!((xmy - 0.16).abs() < 5e-3);
}

#[test]
fn degenerate_triangles_have_zero_area_and_mass() {
    let mesh = tri([[0.0; 3], [1.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
    assert_eq!(face_areas(&mesh), vec![0.0]);
    assert_eq!(lumped_mass(&mesh), vec![0.0; 3]);
    assert_eq!(voronoi_mass(&mesh), vec![0.0; 3]);
    assert!(max_abs(&dense(&fem_mass(&mesh))) == 0.0);
}

#[test]
fn l2_inner_product_matches_masses() {
    let mesh = perturbed_icosphere(1, 0.1, 3);
    let lumped = dense(&l2_inner_product(&mesh, MassKind::Lumped));
    let voronoi = dense(&l2_inner_product(&mesh, MassKind::Voronoi));
    let fem = dense(&l2_inner_product(&mesh, MassKind::Fem));
    let (l, v) = (lumped_mass(&mesh), voronoi_mass(&mesh));
    for i in 0..mesh.n_vertices() {
        assert_eq!(lumped[(i, i)], l[i]);
        assert_eq!(voronoi[(i, i)], v[i]);
    }
    assert!(max_abs(&(&fem - &dense(&fem_mass(&mesh)))) == 0.0);
    // ⟨1, 1⟩_A = area for every kind
    let area = mesh.surface_area();
    for m in [&lumped, &voronoi, &fem] {
        let n = mesh.n_vertices();
        let total: f64 = (0..n).map(|i| (0..n).map(|j| m[(i, j)]).sum::<f64>()).sum();
        assert!((total - area).abs() < 1e-12 * area);
    }
}

#[test]
fn h1_inner_product_is_the_dirichlet_energy() {
    // ⟨f, f⟩_W = ∫|∇f|² = |∇f|²·area for a linear f on a planar mesh,
    // and the H¹ norm is invariant under uniform scaling in 2-D.
    let mesh = jittered_grid(6, 5, 0.3, 0.0, 1);
    let w = dense(&h1_inner_product(&mesh));
    let f: Vec<f64> = mesh.positions.iter().map(|p| 2.0 * p[0] - p[1]).collect();
    let n = mesh.n_vertices();
    let energy: f64 = (0..n)
        .map(|i| (0..n).map(|j| f[i] * w[(i, j)] * f[j]).sum::<f64>())
        .sum();
    assert!((energy - 5.0 * 0.8).abs() < 1e-12);
    let mut big = mesh.clone();
    for p in &mut big.positions {
        *p = p.map(|c| 3.0 * c);
    }
    let wb = dense(&h1_inner_product(&big));
    assert!(max_abs(&(&wb - &w)) < 1e-12 * max_abs(&w));
}
