//! Robust (tufted-cover) Laplacian: agreement with the cotan / intrinsic
//! Delaunay Laplacians on manifolds, Laplacian properties on non-manifold
//! input, orientation independence, sphere spectrum, mollification, errors.

mod common;

use common::*;
use dec_operators::*;
use faer::Mat;
use mesh_io::TriMesh;

fn robust(mesh: &TriMesh, factor: f64) -> (Mat<f64>, Vec<f64>, RobustReport) {
    let opts = RobustLaplacianOptions::with_mollify_factor(factor);
    let (w, mass, report) = robust_laplacian(mesh, &opts).unwrap();
    (dense(&w), mass, report)
}

fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    max_abs(&(a - b)) / max_abs(b)
}

fn total_area(mesh: &TriMesh) -> f64 {
    face_areas(mesh).iter().sum()
}

/// Symmetric, `W·1 = 0`, off-diagonals `≤ 0`, PSD, positive mass summing to
/// the input area.
fn assert_laplacian_properties(mesh: &TriMesh, w: &Mat<f64>, mass: &[f64], area_tol: f64) {
    let n = mesh.n_vertices();
    let scale = max_abs(w);
    assert!(scale > 0.0 && scale.is_finite());
    for i in 0..n {
        let row: f64 = (0..n).map(|j| w[(i, j)]).sum();
        assert!(row.abs() <= 1e-12 * scale, "row {i} sums to {row}");
        for j in 0..n {
            assert!(w[(i, j)].is_finite());
            assert!((w[(i, j)] - w[(j, i)]).abs() <= 1e-14 * scale);
            if i != j {
                assert!(w[(i, j)] <= 1e-12 * scale, "W[{i},{j}] = {}", w[(i, j)]);
            }
        }
        assert!(mass[i] > 0.0, "mass[{i}] = {}", mass[i]);
    }
    let area = total_area(mesh);
    let sum: f64 = mass.iter().sum();
    assert!(
        (sum - area).abs() <= area_tol * area,
        "mass sums to {sum}, area {area}"
    );
    let ev = generalized_eigenvalues(w, mass);
    assert!(ev[0] >= -1e-9 * ev[n - 1], "negative eigenvalue {}", ev[0]);
}

#[test]
fn delaunay_icosphere_gives_cotan_and_lumped_mass() {
    let mesh = mesh_gen::icosphere(2);
    let w0 = dense(&cotan_laplacian(&mesh));
    let m0 = lumped_mass(&mesh);
    for factor in [0.0, 1e-5] {
        let (w, mass, report) = robust(&mesh, factor);
        eprintln!("icosphere(2), factor {factor}: {report:?}");
        assert_eq!(report.n_flips, 0);
        assert_eq!(report.mollify_delta, 0.0);
        assert_eq!(report.n_non_manifold_edges, 0);
        assert_eq!(report.n_boundary_edges, 0);
        assert_eq!(report.n_cover_edges, 3 * mesh.n_faces());
        assert!(
            rel_diff(&w, &w0) <= 1e-12,
            "W differs by {}",
            rel_diff(&w, &w0)
        );
        for (a, b) in mass.iter().zip(&m0) {
            assert!((a - b).abs() <= 1e-12 * b, "mass {a} vs {b}");
        }
    }
}

#[test]
fn non_delaunay_closed_manifold_gives_intrinsic_delaunay_laplacian() {
    let mesh = perturbed_icosphere(2, 0.12, 7);
    let w_cot = dense(&cotan_laplacian(&mesh));
    let n = mesh.n_vertices();
    let positive = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .filter(|&(i, j)| i != j && w_cot[(i, j)] > 1e-12)
        .count();
    assert!(positive > 0, "fixture should have negative cotan weights");

    let (tri, idt) = intrinsic_delaunay(&mesh).unwrap();
    let w_idt = dense(&tri.cotan_laplacian());
    let (w, mass, report) = robust(&mesh, 0.0);
    eprintln!("perturbed icosphere(2): idt {idt:?}\nrobust {report:?}");
    assert!(idt.n_flips > 0);
    // the cover of a closed oriented manifold is two copies of it (the flip
    // count may depend on the queue order; the Delaunay result does not)
    assert!(report.n_flips > 0);
    assert!(report.min_interior_cot_sum_before < 0.0);
    assert!(report.min_interior_cot_sum_after >= -DELAUNAY_TOL);
    assert!(
        rel_diff(&w, &w_idt) <= 1e-12,
        "W differs by {}",
        rel_diff(&w, &w_idt)
    );
    assert!(rel_diff(&w, &w_cot) > 1e-3, "flips should change W");
    for (a, b) in mass.iter().zip(&tri.lumped_mass()) {
        assert!((a - b).abs() <= 1e-12 * b, "mass {a} vs {b}");
    }
    assert_laplacian_properties(&mesh, &w, &mass, 1e-12);
}

/// Three or more triangles ("pages") sharing the spine `(0, 1)`, fanned
/// around it; the first page is obtuse at vertex 0.
fn book(pages: usize) -> TriMesh {
    let mut positions = vec![[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    let mut faces = Vec::new();
    for p in 0..pages {
        let a = std::f64::consts::TAU * p as f64 / pages as f64;
        let (r, z) = if p == 0 {
            (0.2, -0.3) // obtuse at vertex 0, opposite the free edge (1, v)
        } else {
            (1.0 + 0.3 * p as f64, 0.3 + 0.1 * p as f64)
        };
        positions.push([r * a.cos(), r * a.sin(), z]);
        let v = positions.len() as u32 - 1;
        // alternate orientations: the book is not consistently oriented
        faces.push(if p % 2 == 0 { [0, 1, v] } else { [1, 0, v] });
    }
    TriMesh::new(positions, faces)
}

/// `icosphere(level)` plus a fin triangle on the edge of its first face, its
/// tip at `scale ×` the edge midpoint (`1.05`: obtuse fin, `1.6`: acute).
fn finned_icosphere(level: u32, scale: f64) -> TriMesh {
    let mut m = mesh_gen::icosphere(level);
    let [a, b, _] = m.faces[0];
    let (pa, pb) = (m.positions[a as usize], m.positions[b as usize]);
    let tip = [0, 1, 2].map(|d| scale * 0.5 * (pa[d] + pb[d]));
    m.positions.push(tip);
    let v = m.positions.len() as u32 - 1;
    m.faces.push([a, b, v]);
    m
}

/// Two unit icospheres touching at one shared vertex (non-manifold vertex).
fn touching_spheres(level: u32) -> TriMesh {
    let a = mesh_gen::icosphere(level);
    let b = mesh_gen::icosphere(level);
    let n = a.n_vertices() as u32;
    // vertex 0 of `a` sits at p0; put `b` mirrored so that its vertex 0
    // coincides with it, then drop b's copy of that vertex
    let p0 = a.positions[0];
    let mut positions = a.positions.clone();
    for p in &b.positions[1..] {
        positions.push([0, 1, 2].map(|d| 2.0 * p0[d] - p[d]));
    }
    let remap = |i: u32| if i == 0 { 0 } else { n + i - 1 };
    let mut faces = a.faces.clone();
    faces.extend(
        b.faces
            .iter()
            .map(|f| [remap(f[0]), remap(f[2]), remap(f[1])]),
    );
    TriMesh::new(positions, faces)
}

/// A Möbius strip of `n` quads (non-orientable, one boundary loop).
fn moebius(n: usize) -> TriMesh {
    let mut positions = Vec::with_capacity(2 * n);
    for i in 0..n {
        let t = std::f64::consts::TAU * i as f64 / n as f64;
        let dir = [t.cos(), t.sin(), 0.0];
        for s in [-0.3, 0.3] {
            let (c, z) = ((0.5 * t).cos(), (0.5 * t).sin());
            positions.push([dir[0] * (1.0 + s * c), dir[1] * (1.0 + s * c), s * z]);
        }
    }
    let mut faces = Vec::with_capacity(2 * n);
    for i in 0..n {
        let (a, b) = (2 * i as u32, 2 * i as u32 + 1);
        // after a full turn the two sides of the strip are swapped
        let (c, d) = if i + 1 < n { (a + 2, b + 2) } else { (1, 0) };
        faces.push([a, c, d]);
        faces.push([a, d, b]);
    }
    TriMesh::new(positions, faces)
}

#[test]
fn non_orientable_mesh_gives_valid_laplacian() {
    let mesh = moebius(16);
    assert!(matches!(
        IntrinsicTriangulation::from_mesh(&mesh).unwrap_err(),
        DecError::InconsistentOrientation { .. }
    ));
    let (w, mass, report) = robust(&mesh, 1e-5);
    eprintln!("moebius(16): {report:?}");
    assert_eq!(report.n_non_manifold_edges, 0);
    assert_eq!(report.n_boundary_edges, 32);
    assert_laplacian_properties(&mesh, &w, &mass, 1e-9);
}

#[test]
fn non_manifold_meshes_give_valid_laplacians() {
    let cases = [
        ("book of 3", book(3), 1),
        ("book of 5", book(5), 1),
        ("finned icosphere", finned_icosphere(1, 1.6), 1),
        ("obtuse fin", finned_icosphere(1, 1.05), 1),
        ("touching spheres", touching_spheres(1), 0),
    ];
    for (name, mesh, non_manifold) in cases {
        assert!(intrinsic_delaunay(&mesh).is_err() || non_manifold == 0);
        let (w, mass, report) = robust(&mesh, 1e-5);
        eprintln!("{name}: {report:?}");
        assert_eq!(report.n_non_manifold_edges, non_manifold, "{name}");
        assert!(report.min_interior_cot_sum_after >= -DELAUNAY_TOL, "{name}");
        assert_laplacian_properties(&mesh, &w, &mass, 1e-9);
    }
    // the obtuse first page and the obtuse fin need flips on the cover
    for mesh in [book(3), finned_icosphere(1, 1.05)] {
        let (_, _, report) = robust(&mesh, 0.0);
        assert!(report.min_interior_cot_sum_before < 0.0);
        assert!(report.n_flips > 0);
    }
}

#[test]
fn face_orientation_does_not_matter() {
    for mesh in [
        finned_icosphere(1, 1.05),
        book(4),
        perturbed_icosphere(1, 0.1, 3),
    ] {
        let (w, mass, _) = robust(&mesh, 1e-5);
        let mut flipped = mesh.clone();
        for (f, t) in flipped.faces.iter_mut().enumerate() {
            if noise(11, f as u64) > 0.0 {
                t.swap(1, 2);
            }
        }
        let (w2, mass2, _) = robust(&flipped, 1e-5);
        assert!(
            rel_diff(&w2, &w) <= 1e-12,
            "W differs by {}",
            rel_diff(&w2, &w)
        );
        for (a, b) in mass.iter().zip(&mass2) {
            assert!((a - b).abs() <= 1e-12 * b);
        }
    }
}

#[test]
fn sphere_spectrum_converges_to_l_l_plus_1() {
    // exact eigenvalues of the unit sphere: 0, 2 (×3), 6 (×5)
    let mut errors = Vec::new();
    for level in 1..=3 {
        let mesh = mesh_gen::icosphere(level);
        let (w, mass, _) = robust(&mesh, 1e-5);
        let ev = generalized_eigenvalues(&w, &mass);
        assert!(ev[0].abs() < 1e-9);
        let err = unit_sphere_spectrum_error(&ev);
        eprintln!(
            "icosphere({level}), n = {}: {:?}, max rel error {err:.3e}",
            mesh.n_vertices(),
            &ev[1..9]
        );
        errors.push(err);
    }
    assert!(errors[1] < 0.5 * errors[0], "{errors:?}");
    assert!(errors[2] < 0.5 * errors[1], "{errors:?}");
    assert!(errors[2] < 0.01, "{errors:?}");
}

/// A good triangle and a separate collinear (zero-area) one, plus a sliver
/// glued to the good triangle.
fn degenerate_mesh() -> TriMesh {
    let positions = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, -1e-14, 0.0], // sliver tip below edge (0, 1)
        [3.0, 0.0, 0.0],
        [4.0, 0.0, 0.0],
        [5.0, 0.0, 0.0], // collinear with 4, 5
    ];
    TriMesh::new(positions, vec![[0, 1, 2], [1, 0, 3], [4, 5, 6]])
}

#[test]
fn degenerate_triangles_are_mollified() {
    let mesh = degenerate_mesh();
    let (w, mass, report) = robust(&mesh, 1e-5);
    eprintln!("degenerate: {report:?}");
    assert!(report.mollify_delta > 0.0);
    // ε = 1e-5 × mean edge length; the collinear triangle has slack 0
    assert!(report.mollify_delta < 1e-4);
    let n = mesh.n_vertices();
    for i in 0..n {
        assert!(
            w[(i, i)] > 0.0 && w[(i, i)].is_finite(),
            "W[{i},{i}] = {}",
            w[(i, i)]
        );
    }
    // mollifying the collinear triangle (sides 1, 1, 2) adds area ≈ √δ
    assert_laplacian_properties(&mesh, &w, &mass, 2e-2);
    // without mollification the collinear triangle has zero mass and weight
    let (w0, mass0, report0) = robust(&mesh, 0.0);
    assert_eq!(report0.mollify_delta, 0.0);
    assert!(mass0[6] == 0.0 && w0[(6, 6)] == 0.0);
    assert!((0..n).all(|i| (0..n).all(|j| w0[(i, j)].is_finite())));
}

#[test]
fn invalid_input_is_reported() {
    let good = mesh_gen::icosphere(0);
    let opts = RobustLaplacianOptions::default();
    let mut nan = good.clone();
    nan.positions[3][1] = f64::NAN;
    let mut out = good.clone();
    out.faces[2][0] = 99;
    let mut rep = good.clone();
    rep.faces[4] = [1, 2, 1];
    let empty = TriMesh::new(good.positions.clone(), Vec::new());
    assert_eq!(
        robust_laplacian(&nan, &opts).unwrap_err(),
        DecError::NonFiniteCoordinate { vertex: 3 }
    );
    assert!(matches!(
        robust_laplacian(&out, &opts).unwrap_err(),
        DecError::FaceIndexOutOfRange {
            face: 2,
            index: 99,
            ..
        }
    ));
    assert_eq!(
        robust_laplacian(&rep, &opts).unwrap_err(),
        DecError::RepeatedVertexInFace { face: 4 }
    );
    assert_eq!(
        robust_laplacian(&empty, &opts).unwrap_err(),
        DecError::NoFaces
    );
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let opts = RobustLaplacianOptions::with_mollify_factor(bad);
        assert!(matches!(
            robust_laplacian(&good, &opts).unwrap_err(),
            DecError::InvalidOption {
                name: "mollify_factor",
                ..
            }
        ));
    }
}

#[test]
fn extreme_inputs_do_not_panic() {
    let base = finned_icosphere(1, 1.05);
    let coincident = TriMesh::new(vec![[1.0, 2.0, 3.0]; base.n_vertices()], base.faces.clone());
    let (w, mass, report) = robust(&coincident, 1e-5);
    assert_eq!(report.mollify_delta, 0.0);
    assert_eq!(max_abs(&w), 0.0);
    assert!(mass.iter().all(|&m| m == 0.0));
    for scale in [1e-150, 1e150, 1e300] {
        let mut m = base.clone();
        for p in &mut m.positions {
            *p = p.map(|c| c * scale);
        }
        let opts = RobustLaplacianOptions::default();
        let (w, mass, report) = robust_laplacian(&m, &opts).unwrap();
        eprintln!("scale {scale:e}: {report:?}");
        if scale < 1e200 {
            // W is scale-invariant, the mass scales with the area
            let (w1, mass1, _) = robust(&base, 1e-5);
            assert!(rel_diff(&dense(&w), &w1) <= 1e-10);
            assert!((mass[0] / mass1[0] / (scale * scale) - 1.0).abs() <= 1e-10);
        } else {
            // the Euclidean lengths overflow (documented): no panic
            let _ = (w, mass);
        }
    }
}
