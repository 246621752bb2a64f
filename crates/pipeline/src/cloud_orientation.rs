//! When a point cloud's oriented proxy triangulation is not to be trusted:
//! the rule behind the warning of `adjmap` and the Python package (the
//! orientation term and the flip check read the proxy's face orientation).

/// Fraction of a cloud proxy's triangles wound in opposite directions by
/// two stars (`n_orientation_conflicts / n_faces`) above which `adjmap`
/// and the Python package warn that the proxy's orientation, which the orientation term and the
/// flip check read, is unreliable. Chosen on FAUST_r tr_reg_000–019 (the
/// training subjects) and the generated FAUST-style fixture with the
/// earlier orientation, Hoppe's tree alone
/// (`docs/reports/clouds/cloud-orientation-*-hoppe.jsonl`): the fixture
/// clouds had 0.4 % conflicts and 0.5 % reversed vertices, the FAUST_r
/// clouds 1.8–4.9 % conflicts and 8.7–23.3 % reversed vertices in regions
/// of up to 600. With the synchronised orientation of
/// `dec_operators::cloud_orientation` (reports without `-hoppe`) those
/// clouds have 0.5–0.9 % conflicts and none warns; of the held-out
/// FAUST_r tr_reg_020–039 (0.6–1.03 %) only tr_reg_023 warns (1.03 %),
/// and SCAPE_a mesh052–056 (0.1–0.3 %) do not. The rule was not re-tuned:
/// it now flags the rare cloud whose proxy is still inconsistent, not the
/// usual one (docs/BENCHMARKS.md, point clouds).
pub const CLOUD_CONFLICT_WARNING: f64 = 0.01;

/// The warning of [`CLOUD_CONFLICT_WARNING`] for a proxy report, if due.
pub fn cloud_orientation_warning(rep: &dec_operators::PointCloudSurfaceReport) -> Option<String> {
    let fraction = rep.n_orientation_conflicts as f64 / rep.n_faces.max(1) as f64;
    (fraction > CLOUD_CONFLICT_WARNING).then(|| {
        format!(
            "the proxy triangulation's orientation is inconsistent in places ({} of {} triangles wound both ways, {:.1} %): orientation-aware matching may reverse whole regions of this cloud (docs/BENCHMARKS.md, point clouds)",
            rep.n_orientation_conflicts,
            rep.n_faces,
            100.0 * fraction
        )
    })
}

#[cfg(test)]
mod cloud_warning_tests {
    use super::*;

    fn report(faces: usize, conflicts: usize) -> dec_operators::PointCloudSurfaceReport {
        let mut r = dec_operators::PointCloudSurfaceReport::default();
        r.n_faces = faces;
        r.n_orientation_conflicts = conflicts;
        r
    }

    #[test]
    fn warns_above_one_percent_conflicts_only() {
        // the fixture humanoid's level (48 of 11 765) stays quiet, FAUST_r's
        // lowest (236 of 12 948) warns
        assert!(cloud_orientation_warning(&report(11_765, 48)).is_none());
        let w = cloud_orientation_warning(&report(12_948, 236)).expect("warning");
        assert!(w.contains("236 of 12948"), "{w}");
        assert!(cloud_orientation_warning(&report(0, 0)).is_none());
    }
}
