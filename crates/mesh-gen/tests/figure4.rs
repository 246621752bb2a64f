//! The Figure 4 sphere pair: expansion on the left, stronger contraction on top.

mod common;
use common::vertex_areas;
use mesh_gen::figure4::{BUMP_AXIS, CAP_AXIS};
use mesh_gen::figure4_spheres;
use mesh_gen::topology::check_closed_manifold;

#[test]
fn regions_expand_and_contract_as_documented() {
    let (m, n, a, b) = figure4_spheres();
    assert_eq!(m.faces, n.faces);
    check_closed_manifold(&m).unwrap();
    check_closed_manifold(&n).unwrap();
    assert!(a.iter().all(|&x| x == 0.0 || x == 1.0) && b.iter().all(|&x| x == 0.0 || x == 1.0));
    assert!(
        a.iter().zip(&b).all(|(x, y)| x * y == 0.0),
        "regions overlap"
    );
    let (am, an) = (vertex_areas(&m), vertex_areas(&n));
    let mass = |area: &[f64], r: &[f64]| area.iter().zip(r).map(|(x, y)| x * y).sum::<f64>();
    let ratio_a = mass(&an, &a) / mass(&am, &a);
    let ratio_b = mass(&an, &b) / mass(&am, &b);
    assert!(
        mass(&am, &a) > 0.05 && mass(&am, &b) > 0.05,
        "regions are not tiny"
    );
    assert!(ratio_a > 1.4, "left region should expand, ratio {ratio_a}");
    assert!(ratio_b < 0.5, "top region should contract, ratio {ratio_b}");
    assert!(
        ratio_b.ln().abs() > ratio_a.ln().abs(),
        "top deformation is the stronger one"
    );
    // far from both axes nothing moves
    let dot = |p: [f64; 3], q: [f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    for (p, q) in m.positions.iter().zip(&n.positions) {
        if dot(*p, BUMP_AXIS) < 0.75f64.cos() && dot(*p, CAP_AXIS) < 0.85f64.cos() {
            assert_eq!(p, q);
        }
    }
    // region A points outwards on the left (−x), region B on top (+y)
    for (v, p) in m.positions.iter().enumerate() {
        if a[v] == 1.0 {
            assert!(p[0] < -0.9);
        }
        if b[v] == 1.0 {
            assert!(p[1] > 0.9);
        }
    }
}
