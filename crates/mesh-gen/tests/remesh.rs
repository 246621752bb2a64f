//! Remeshing, perturbations and ground-truth transport: closed forms and
//! invariants (topology, surface, counts, quality, determinism, round trips).

use mesh_gen::remesh::{
    self, add_fins, decimate, permute_vertices, quality, remesh_anisotropic, remesh_isotropic,
    transport, AnisotropicParams, IsotropicParams, Resolution,
};
use mesh_gen::{grid, icosphere, MeshGenError};
use mesh_io::TriMesh;
use std::path::Path;

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn iso(n: usize) -> IsotropicParams {
    IsotropicParams::new(Resolution::Vertices(n))
}

/// Manifold, oriented, no degenerate faces; returns the report.
fn assert_clean(m: &TriMesh, what: &str) -> mesh_io::ValidationReport {
    let r = mesh_io::validate(m);
    assert!(r.is_manifold(), "{what}: not manifold: {r:?}");
    assert!(r.consistently_oriented, "{what}: orientation");
    assert_eq!(r.degenerate_faces.total(), 0, "{what}: degenerate faces");
    assert_eq!(r.unreferenced_vertices, 0, "{what}: unreferenced vertices");
    r
}

fn assert_count(m: &TriMesh, target: usize, what: &str) {
    let rel = m.n_vertices() as f64 / target as f64 - 1.0;
    assert!(
        rel.abs() <= 0.05,
        "{what}: {} vertices for target {target}",
        m.n_vertices()
    );
}

fn fixture(rel: &str) -> TriMesh {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel);
    mesh_io::read_mesh(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn icosphere_remesh_stays_a_sphere_on_the_input_surface() {
    let s = icosphere(3); // 642 vertices, an inscribed polyhedron
    let r = remesh_isotropic(&s, &iso(2000)).unwrap();
    let rep = assert_clean(&r, "sphere");
    assert_eq!(rep.euler_characteristic, 2);
    assert_eq!(rep.genus, Some(0));
    assert_eq!(rep.components.len(), 1);
    assert_count(&r, 2000, "sphere");
    // Every vertex lies on an input triangle: inside the unit sphere, and
    // outside the ball whose radius is the smallest face-plane distance.
    let inner = s
        .faces
        .iter()
        .map(|f| {
            let p = f.map(|v| s.positions[v as usize]);
            let n = mesh_io::mesh::cross(
                mesh_io::mesh::sub(p[1], p[0]),
                mesh_io::mesh::sub(p[2], p[0]),
            );
            mesh_io::mesh::dot(n, p[0]) / mesh_io::mesh::norm(n)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(inner > 0.99 && inner < 1.0);
    for p in &r.positions {
        let d = mesh_io::mesh::norm(*p);
        assert!(
            d <= 1.0 + 1e-12 && d >= inner - 1e-12,
            "radius {d} outside [{inner}, 1]"
        );
    }
    // every vertex is on the input surface: closest-point distance ~0
    let proj = remesh::projector::Projector::triangles(&s);
    for p in &r.positions {
        assert!(proj.closest(*p, None).unwrap().dist2 < 1e-24);
    }
    // a remesh of a remesh with the same target is close in size
    let q = quality::quality(&r);
    assert!(q.edge_cv < 0.15, "{q:?}");
    assert!(q.min_angle_deg > 25.0, "{q:?}");
}

#[test]
fn remeshing_an_irregular_fixture_improves_its_quality() {
    let m = fixture("tiny/faust/tr_reg_000.off"); // surface nets, 1380 vertices
    let before = quality::quality(&m);
    for target in [900usize, 2500] {
        let r = remesh_isotropic(&m, &iso(target)).unwrap();
        let rep = assert_clean(&r, "fixture");
        assert_eq!(rep.euler_characteristic, 2);
        assert_count(&r, target, "fixture");
        let after = quality::quality(&r);
        assert!(
            after.min_angle_deg > before.min_angle_deg,
            "{before:?} → {after:?}"
        );
        assert!(
            after.mean_min_angle_deg > before.mean_min_angle_deg,
            "{after:?}"
        );
        assert!(
            after.frac_min_angle_below_30 < before.frac_min_angle_below_30,
            "{after:?}"
        );
        assert!(
            after.edge_cv < 0.5 * before.edge_cv,
            "{before:?} → {after:?}"
        );
        // Vertices projected onto the flat input faces sit below the input's
        // vertices on curved parts, and chords cut the creases: the area
        // shrinks by O(h²/R²) (measured 0.961 at 900 vertices, 0.976 at 2500).
        let ratio = r.surface_area() / m.surface_area();
        assert!(ratio < 1.0 && ratio > 0.95, "area ratio {ratio}");
    }
}

#[test]
fn remeshing_is_deterministic() {
    let m = fixture("tiny/faust/tr_reg_003.off");
    let a = remesh_isotropic(&m, &iso(1700)).unwrap();
    let b = remesh_isotropic(&m, &iso(1700)).unwrap();
    assert_eq!(a, b);
    let mut buf_a = Vec::new();
    let mut buf_b = Vec::new();
    mesh_io::write_off_to(&mut buf_a, &a, "a.off").unwrap();
    mesh_io::write_off_to(&mut buf_b, &b, "b.off").unwrap();
    assert_eq!(buf_a, buf_b);
    let p = AnisotropicParams::new(2.5, Resolution::Vertices(1200));
    assert_eq!(
        remesh_anisotropic(&m, &p).unwrap(),
        remesh_anisotropic(&m, &p).unwrap()
    );
}

#[test]
fn torus_keeps_genus_one() {
    let t = mesh_gen::torus(30, 12, 2.0, 1.0);
    for target in [250usize, 1500] {
        let r = remesh_isotropic(&t, &iso(target)).unwrap();
        let rep = assert_clean(&r, "torus");
        assert_eq!(rep.euler_characteristic, 0);
        assert_eq!(rep.genus, Some(1));
        assert!(rep.boundary_loops.is_empty());
        assert_count(&r, target, "torus");
    }
}

#[test]
fn open_grid_keeps_its_boundary_and_corners() {
    let (a, b) = (2.0, 1.0);
    let g = grid(12, 6, a, b);
    let r = remesh_isotropic(&g, &iso(600)).unwrap();
    let rep = assert_clean(&r, "grid");
    assert_eq!(rep.boundary_loops.len(), 1);
    assert_eq!(rep.euler_characteristic, 1);
    assert_count(&r, 600, "grid");
    assert!(
        (r.surface_area() - a * b).abs() < 1e-9,
        "area {}",
        r.surface_area()
    );
    for corner in [[0.0, 0.0, 0.0], [a, 0.0, 0.0], [0.0, b, 0.0], [a, b, 0.0]] {
        assert!(r.positions.contains(&corner), "corner {corner:?} lost");
    }
    // boundary vertices on the rectangle's sides, everything in the plane
    let on_side = |p: [f64; 3]| {
        p[0].abs() < 1e-12
            || (p[0] - a).abs() < 1e-12
            || p[1].abs() < 1e-12
            || (p[1] - b).abs() < 1e-12
    };
    let mut edge_use = std::collections::BTreeMap::new();
    for f in &r.faces {
        for c in 0..3 {
            let (x, y) = (f[c], f[(c + 1) % 3]);
            *edge_use.entry((x.min(y), x.max(y))).or_insert(0) += 1;
        }
    }
    for (&(x, y), &n) in &edge_use {
        if n == 1 {
            assert!(on_side(r.positions[x as usize]) && on_side(r.positions[y as usize]));
        }
    }
    for p in &r.positions {
        assert_eq!(p[2], 0.0);
        assert!(p[0] >= -1e-12 && p[0] <= a + 1e-12 && p[1] >= -1e-12 && p[1] <= b + 1e-12);
    }
}

#[test]
fn anisotropic_remesh_elongates_across_the_direction() {
    let g = grid(20, 20, 1.0, 1.0);
    let mut p = AnisotropicParams::new(3.0, Resolution::Vertices(800));
    p.direction = Some([1.0, 0.0, 0.0]);
    let r = remesh_anisotropic(&g, &p).unwrap();
    let rep = assert_clean(&r, "aniso");
    assert_eq!(rep.boundary_loops.len(), 1);
    assert_count(&r, 800, "aniso");
    assert!((r.surface_area() - 1.0).abs() < 1e-9);
    let q = quality::quality(&r);
    assert!(q.mean_aspect > 2.0, "{q:?}");
    // edges are about 3 times shorter along x than along y
    let (mut sx, mut sy) = (0.0, 0.0);
    for [u, v] in quality::edges(&r) {
        let (pu, pv) = (r.positions[u as usize], r.positions[v as usize]);
        sx += (pu[0] - pv[0]).abs();
        sy += (pu[1] - pv[1]).abs();
    }
    assert!(sx / sy < 0.5 && sx / sy > 0.2, "|dx|/|dy| = {}", sx / sy);
    // the principal axis of a fixture body is its height (y)
    let body = fixture("tiny/faust/tr_reg_000.off");
    let axis = remesh::principal_axis(&body.positions);
    assert!(axis[1] > 0.95, "{axis:?}");
}

#[test]
fn decimation_subsamples_the_input_vertices() {
    let s = icosphere(4); // 2562
    let d = decimate(&s, 700).unwrap();
    assert_eq!(d.n_vertices(), 700);
    let rep = assert_clean(&d, "decimate");
    assert_eq!(rep.euler_characteristic, 2);
    // every output vertex is an input vertex, in input order
    let mut last = None;
    for p in &d.positions {
        let i = s
            .positions
            .iter()
            .position(|q| q == p)
            .expect("input vertex");
        assert!(last.is_none_or(|l| i > l));
        last = Some(i);
    }
    // an open fixture-sized grid keeps its boundary
    let g = decimate(&grid(16, 16, 1.0, 1.0), 120).unwrap();
    let rep = assert_clean(&g, "decimated grid");
    assert_eq!(rep.boundary_loops.len(), 1);
    assert!((g.surface_area() - 1.0).abs() < 1e-9);
}

/// Longest edge at every vertex.
fn local_edge(m: &TriMesh) -> Vec<f64> {
    let mut l = vec![0.0f64; m.n_vertices()];
    for [a, b] in quality::edges(m) {
        let d = dist(m.positions[a as usize], m.positions[b as usize]);
        l[a as usize] = l[a as usize].max(d);
        l[b as usize] = l[b as usize].max(d);
    }
    l
}

#[test]
#[allow(clippy::needless_range_loop)] // indices into several per-vertex arrays
fn transport_round_trips_within_the_local_edge_length() {
    let o = fixture("tiny/faust/tr_reg_005.off");
    for target in [900usize, 3000] {
        let v = remesh_isotropic(&o, &iso(target)).unwrap();
        let ov = transport::closest_vertex_map(&o, &v);
        let vo = transport::closest_vertex_map(&v, &o);
        let (lo, lv) = (local_edge(&o), local_edge(&v));
        let mut sum = 0.0;
        for x in 0..o.n_vertices() {
            let y = ov.map[x] as usize;
            let back = vo.map[y] as usize;
            let d = dist(o.positions[x], o.positions[back]);
            assert!(
                d <= lv[y] + lo[x],
                "O vertex {x}: round trip {d} > {} + {}",
                lv[y],
                lo[x]
            );
            assert!(ov.distance[x] <= lv[y] + lo[x]);
            sum += d;
        }
        let mean_edge = quality::mean_edge_length(&o).max(quality::mean_edge_length(&v));
        assert!(sum / (o.n_vertices() as f64) < 0.3 * mean_edge);
        for y in 0..v.n_vertices() {
            let x = vo.map[y] as usize;
            let d = dist(v.positions[y], v.positions[ov.map[x] as usize]);
            assert!(d <= lv[y] + lo[x], "V vertex {y}: round trip {d}");
            // V vertices lie on O: the corner is within the O triangle's size
            assert!(vo.distance[y] <= lo[x]);
        }
    }
}

#[test]
fn transported_ground_truth_follows_a_permutation() {
    let s = icosphere(2);
    let (p, old_to_new) = permute_vertices(&s, 11);
    // geometric transport recovers the permutation exactly
    let t = transport::closest_vertex_map(&s, &p);
    assert_eq!(t.map, old_to_new);
    assert!(t.distance.iter().all(|&d| d == 0.0));
    let vts = vec![5u32, 0, 161, 7];
    let moved = transport::transport_indices(&vts, &old_to_new).unwrap();
    for (k, &v) in vts.iter().enumerate() {
        assert_eq!(p.positions[moved[k] as usize], s.positions[v as usize]);
    }
    assert_eq!(transport::transport_indices(&[162], &old_to_new), Err(0));
    assert_eq!(
        transport::compose(&old_to_new, &t.map.iter().map(|_| 0).collect::<Vec<_>>())[3],
        0
    );
}

#[test]
fn fins_make_exactly_k_non_manifold_edges() {
    let s = icosphere(3);
    for k in [1usize, 3, 5] {
        let f = add_fins(&s, k, 42);
        let r = mesh_io::validate(&f);
        assert_eq!(r.non_manifold_edges, k);
        assert_eq!(f.n_vertices(), s.n_vertices() + k);
        assert_eq!(&f.faces[..s.n_faces()], &s.faces[..]);
        assert_eq!(&f.positions[..s.n_vertices()], &s.positions[..]);
        assert_eq!(r.degenerate_faces.total(), 0);
        // each apex sits outside the sphere (along the normal)
        for p in &f.positions[s.n_vertices()..] {
            assert!(mesh_io::mesh::norm(*p) > 1.0);
        }
    }
    assert_eq!(add_fins(&s, 3, 42), add_fins(&s, 3, 42));
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut s = icosphere(1);
    let f = s.faces[0];
    s.positions.push([2.0, 2.0, 2.0]);
    s.faces.push([f[0], f[1], 42]);
    assert!(matches!(
        remesh_isotropic(&s, &iso(100)),
        Err(MeshGenError::RemeshInput(_))
    ));
    let s = icosphere(1);
    assert!(matches!(
        remesh_isotropic(&s, &iso(0)),
        Err(MeshGenError::InvalidParameter(_))
    ));
    assert!(matches!(
        remesh_isotropic(&s, &IsotropicParams::new(Resolution::EdgeLength(-1.0))),
        Err(MeshGenError::InvalidParameter(_))
    ));
    assert!(matches!(
        remesh_anisotropic(&s, &AnisotropicParams::new(0.5, Resolution::Vertices(100))),
        Err(MeshGenError::InvalidParameter(_))
    ));
    assert!(matches!(
        decimate(&s, 2),
        Err(MeshGenError::InvalidParameter(_))
    ));
}
