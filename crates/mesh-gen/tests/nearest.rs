//! Bucket-grid nearest neighbour equals brute force.

use mesh_gen::nearest::NearestPoints;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn matches_brute_force(pts in prop::collection::vec(prop::array::uniform3(-2.0f64..2.0), 1..300),
                           qs in prop::collection::vec(prop::array::uniform3(-3.0f64..3.0), 1..30)) {
        let nn = NearestPoints::new(&pts);
        for q in qs {
            let d = |p: &[f64; 3]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
            let got = nn.nearest(q) as usize;
            let best = pts.iter().map(d).fold(f64::INFINITY, f64::min);
            prop_assert_eq!(d(&pts[got]), best);
        }
    }
}

/// Regression: a degenerate set (one point, or all points equal) used to get
/// a 1e-12 bucket size, so a far query walked ~1e12 empty shells (a hang
/// found by the proptest above).
#[test]
fn degenerate_point_sets_terminate() {
    let one = [[0.5, -1.0, 2.0]];
    let nn = mesh_gen::nearest::NearestPoints::new(&one);
    assert_eq!(nn.nearest([3.0, 3.0, -3.0]), 0);
    let same = [[1.0, 1.0, 1.0]; 5];
    let nn = mesh_gen::nearest::NearestPoints::new(&same);
    assert_eq!(nn.nearest([-3.0, 2.0, 0.0]), 0);
}
