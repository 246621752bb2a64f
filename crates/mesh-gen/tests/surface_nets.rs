//! Surface nets + relaxation against closed forms (sphere, torus, ellipsoid).

use mesh_gen::polygonise::{polygonise, PolygoniseParams};
use mesh_gen::surface_nets::{surface_nets, Grid};
use mesh_gen::topology::check_closed_manifold;
use mesh_gen::MeshGenError;
use proptest::prelude::*;
use std::f64::consts::PI;

fn sphere(p: [f64; 3]) -> f64 {
    (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0
}

#[test]
fn sphere_area_volume_and_radius() {
    let m = polygonise(&sphere, [-1.0; 3], [1.0; 3], &PolygoniseParams::new(0.08)).unwrap();
    let r = check_closed_manifold(&m).unwrap();
    for p in &m.positions {
        assert!(
            sphere(*p).abs() < 1e-6,
            "vertex off the sphere by {}",
            sphere(*p)
        );
    }
    let area = m.surface_area();
    assert!((area / (4.0 * PI) - 1.0).abs() < 0.01, "area {area}");
    assert!(
        (r.signed_volume / (4.0 / 3.0 * PI) - 1.0).abs() < 0.02,
        "volume {}",
        r.signed_volume
    );
}

#[test]
fn raw_torus_is_a_closed_manifold_of_genus_one() {
    let torus = |p: [f64; 3]| {
        let q = (p[0] * p[0] + p[1] * p[1]).sqrt() - 1.0;
        (q * q + p[2] * p[2]).sqrt() - 0.4
    };
    let g = Grid::covering(
        [-1.4, -1.4, -0.4],
        [1.4, 1.4, 0.4],
        0.2,
        0.07,
        [0.3, 0.1, 0.6],
    );
    let m = surface_nets(&torus, &g);
    assert_eq!(
        check_closed_manifold(&m),
        Err(MeshGenError::Genus { euler: 0 })
    );
    // and the sphere-only pipeline refuses it with a typed error
    let e = polygonise(
        &torus,
        [-1.4, -1.4, -0.4],
        [1.4, 1.4, 0.4],
        &PolygoniseParams::new(0.07),
    );
    assert!(matches!(e, Err(MeshGenError::Polygonise { .. })));
}

/// Regression: a thin capsule along a grid face diagonal produced
/// checkerboard (ambiguous) faces and 4-face edges before sign
/// disambiguation; now the first grid succeeds.
#[test]
fn diagonal_thin_capsule_is_manifold_on_first_grid() {
    let h = 0.05;
    let capsule = |p: [f64; 3]| {
        let d = [1.0 / 2f64.sqrt(), -1.0 / 2f64.sqrt(), 0.0];
        let t = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]).clamp(-1.0, 1.0);
        let q = [p[0] - t * d[0], p[1] - t * d[1], p[2] - t * d[2]];
        (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt() - 1.6 * h
    };
    for k in 0..6 {
        let mut pp = PolygoniseParams::new(h);
        pp.max_tries = 1;
        pp.offset = [0.13 * k as f64, 0.29 * k as f64 % 1.0, 0.07 * k as f64];
        let m = polygonise(&capsule, [-0.8, -0.8, -0.1], [0.8, 0.8, 0.1], &pp);
        assert!(m.is_ok(), "offset {:?}: {:?}", pp.offset, m.err());
    }
}

#[test]
fn non_positive_spacing_is_a_typed_error() {
    let e = polygonise(&sphere, [-1.0; 3], [1.0; 3], &PolygoniseParams::new(0.0));
    assert!(matches!(e, Err(MeshGenError::InvalidParameter(_))));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn ellipsoids_mesh_to_their_volume(a in 0.5f64..1.2, b in 0.5f64..1.2, c in 0.5f64..1.2,
                                        ox in 0.0f64..1.0, oy in 0.0f64..1.0) {
        // exact implicit (not a distance): f = |p / r| − 1, volume 4π abc / 3
        let f = move |p: [f64; 3]| ((p[0] / a).powi(2) + (p[1] / b).powi(2) + (p[2] / c).powi(2)).sqrt() - 1.0;
        let mut pp = PolygoniseParams::new(0.08);
        pp.offset = [ox, oy, 0.5];
        let m = polygonise(&f, [-a, -b, -c], [a, b, c], &pp).unwrap();
        let r = check_closed_manifold(&m).unwrap();
        let v = 4.0 / 3.0 * PI * a * b * c;
        prop_assert!((r.signed_volume / v - 1.0).abs() < 0.03, "volume {} vs {}", r.signed_volume, v);
    }
}
