//! Exact geodesics: closed forms on planar meshes and the unit sphere.

use geodesic::{dijkstra_distances, ExactGeodesic};
use mesh_io::TriMesh;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn euclid(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// A planar grid with interior vertices jittered (still a triangulation of a
/// convex planar region, but with irregular, partly obtuse triangles).
fn jittered_grid(nx: usize, ny: usize, seed: u64) -> TriMesh {
    let mut m = mesh_gen::grid(nx, ny, 2.0, 1.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (hx, hy) = (2.0 / nx as f64, 1.0 / ny as f64);
    for j in 1..ny {
        for i in 1..nx {
            let p = &mut m.positions[j * (nx + 1) + i];
            p[0] += hx * rng.random_range(-0.3..0.3);
            p[1] += hy * rng.random_range(-0.3..0.3);
        }
    }
    m
}

#[test]
fn flat_grid_matches_euclidean_distance() {
    for mesh in [mesh_gen::grid(12, 9, 1.0, 0.75), jittered_grid(14, 10, 7)] {
        let solver = ExactGeodesic::new(&mesh).unwrap();
        let n = mesh.n_vertices() as u32;
        for src in [0, n / 2 + 3, n - 1] {
            let (d, info) = solver.distances_with_info(&[src]).unwrap();
            assert_eq!(info.relaxed_vertices, 0);
            let mut max_err: f64 = 0.0;
            for (v, &dv) in d.iter().enumerate() {
                let e = euclid(mesh.positions[v], mesh.positions[src as usize]);
                max_err = max_err.max((dv - e).abs());
            }
            assert!(max_err < 1e-10, "source {src}: max error {max_err:e}");
        }
    }
}

#[test]
fn flat_grid_multi_source_is_min_of_single_sources() {
    let mesh = jittered_grid(10, 10, 3);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let srcs = [5u32, 40, 97];
    let multi = solver.distances(&srcs).unwrap();
    let singles: Vec<Vec<f64>> = srcs
        .iter()
        .map(|&s| solver.distances(&[s]).unwrap())
        .collect();
    for v in 0..mesh.n_vertices() {
        let m = singles.iter().map(|r| r[v]).fold(f64::INFINITY, f64::min);
        assert!((multi[v] - m).abs() < 1e-10);
    }
}

/// A non-convex planar region (an L shape): geodesics must bend around the
/// reflex boundary corner, so distance = Euclidean only where visible.
#[test]
fn l_shaped_region_bends_around_reflex_corner() {
    // 8×8 grid on [0,2]², remove the faces of the top-right quadrant
    let g = mesh_gen::grid(8, 8, 2.0, 2.0);
    let faces: Vec<[u32; 3]> = g
        .faces
        .iter()
        .copied()
        .filter(|f| {
            let c = f.iter().fold([0.0, 0.0], |acc, &v| {
                let p = g.positions[v as usize];
                [acc[0] + p[0] / 3.0, acc[1] + p[1] / 3.0]
            });
            !(c[0] > 1.0 && c[1] > 1.0)
        })
        .collect();
    let mesh = TriMesh::new(g.positions.clone(), faces);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    // source at (2, 0) (vertex 8); target (0.5, 2) = vertex 8*9 + 2
    let d = solver.distances(&[8]).unwrap();
    let corner = [1.0, 1.0];
    let expect = ((2.0f64 - 1.0).powi(2) + 1.0).sqrt() + ((1.0f64 - 0.5).powi(2) + 1.0).sqrt();
    let _ = corner;
    assert!(
        (d[8 * 9 + 2] - expect).abs() < 1e-10,
        "{} vs {expect}",
        d[8 * 9 + 2]
    );
}

fn great_circle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
    c.acos()
}

#[test]
fn sphere_error_decreases_with_resolution() {
    let mut errors = Vec::new();
    for level in 2..=4 {
        let mesh = mesh_gen::icosphere(level);
        let solver = ExactGeodesic::new(&mesh).unwrap();
        let (d, info) = solver.distances_with_info(&[0]).unwrap();
        assert_eq!(info.relaxed_vertices, 0, "level {level}");
        assert!(d.iter().all(|x| x.is_finite()));
        let mut max_rel: f64 = 0.0;
        for (v, &dv) in d.iter().enumerate() {
            let gc = great_circle(mesh.positions[0], mesh.positions[v]);
            // polyhedral distances never exceed the great circle on an
            // inscribed polyhedron; skip the source itself
            if gc > 0.1 {
                max_rel = max_rel.max((dv - gc).abs() / gc);
            }
        }
        let dj = dijkstra_distances(&mesh, &[0]).unwrap();
        let dj_err = dj
            .iter()
            .zip(&d)
            .map(|(a, b)| (a - b).abs() / b.max(1e-12))
            .skip(1)
            .fold(0.0f64, f64::max);
        eprintln!(
            "icosphere level {level}: n = {}, exact max rel err vs great circle = {max_rel:.3e}, dijkstra max rel dev vs exact = {dj_err:.3e}, windows = {}",
            mesh.n_vertices(),
            info.windows_created
        );
        errors.push(max_rel);
    }
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    assert!(errors[2] < 5e-3, "level 4 error {}", errors[2]);
}

#[test]
fn exact_is_below_dijkstra_and_consistent_under_truncation() {
    let mesh = mesh_gen::icosphere(3);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let full = solver.distances(&[17]).unwrap();
    let dj = dijkstra_distances(&mesh, &[17]).unwrap();
    for v in 0..mesh.n_vertices() {
        assert!(full[v] <= dj[v] + 1e-12);
        // never shorter than the straight chord
        assert!(full[v] >= euclid(mesh.positions[17], mesh.positions[v]) - 1e-12);
    }
    let within = solver.distances_within(&[17], 1.0).unwrap();
    for v in 0..mesh.n_vertices() {
        if full[v] <= 1.0 {
            assert!((within[v] - full[v]).abs() < 1e-12);
        } else {
            assert!(within[v] >= full[v] - 1e-12);
        }
    }
    let targets = [3u32, 100, 641, 17];
    let to = solver.distances_to(&[17], &targets).unwrap();
    for (k, &t) in targets.iter().enumerate() {
        assert!((to[k] - full[t as usize]).abs() < 1e-12);
    }
}

#[test]
fn symmetric_in_source_and_target() {
    let mesh = jittered_grid(6, 6, 1);
    let mut m3 = mesh.clone();
    // lift into a non-planar height field
    for p in &mut m3.positions {
        p[2] = 0.3 * (3.0 * p[0]).sin() * (2.0 * p[1]).cos();
    }
    let solver = ExactGeodesic::new(&m3).unwrap();
    let n = m3.n_vertices();
    let rows: Vec<Vec<f64>> = (0..n as u32)
        .map(|s| solver.distances(&[s]).unwrap())
        .collect();
    for (a, row) in rows.iter().enumerate() {
        for (b, other) in rows.iter().enumerate() {
            assert!((row[b] - other[a]).abs() < 1e-9, "{a} {b}");
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let mesh = mesh_gen::grid(2, 2, 1.0, 1.0);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    assert!(solver.distances(&[]).is_err());
    assert!(solver.distances(&[9]).is_err());
    let mut bad = mesh.clone();
    bad.positions[0][0] = f64::NAN;
    assert!(ExactGeodesic::new(&bad).is_err());
}

/// A bumpy sphere and a wavy height field have many saddle vertices; the
/// shadow-cone restriction of pseudo-source windows must not change any
/// distance compared with emitting windows over the whole one-ring.
#[test]
fn shadow_cone_pseudo_sources_match_full_fan_reference() {
    let mut sphere = mesh_gen::icosphere(3);
    for p in &mut sphere.positions {
        let r = 1.0 + 0.15 * (5.0 * p[0]).sin() * (4.0 * p[1]).cos() * (3.0 * p[2] + 1.0).sin();
        for c in p.iter_mut() {
            *c *= r;
        }
    }
    let mut field = jittered_grid(16, 12, 11);
    for p in &mut field.positions {
        p[2] = 0.25 * (4.0 * p[0]).sin() * (5.0 * p[1]).cos();
    }
    for (name, mesh) in [("bumpy sphere", sphere), ("height field", field)] {
        let solver = ExactGeodesic::new(&mesh).unwrap();
        let n = mesh.n_vertices() as u32;
        let (mut w_fast, mut w_ref) = (0, 0);
        for src in [0, n / 3, n - 2] {
            let (fast, fi) = solver.distances_with_info(&[src]).unwrap();
            let (reference, ri) = solver.distances_full_fan(&[src]).unwrap();
            assert_eq!(fi.relaxed_vertices, 0);
            assert_eq!(ri.relaxed_vertices, 0);
            for v in 0..mesh.n_vertices() {
                assert!(
                    (fast[v] - reference[v]).abs() < 1e-10,
                    "{name} src {src} v {v}: {} vs {}",
                    fast[v],
                    reference[v]
                );
            }
            w_fast += fi.windows_created;
            w_ref += ri.windows_created;
        }
        eprintln!("{name}: windows shadow-cone {w_fast} vs full fan {w_ref}");
    }
}
