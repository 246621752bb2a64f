//! Issue #6: jointly deformed regions on collections with sparse ground
//! truth (TOSCA_r `.vts`). Two fixes are pinned here:
//! - maps fitted by area-weighted least squares on the listed pairs only
//!   (`ShapeCollection::from_correspondences`), with the dense pull-back as
//!   the exact special case;
//! - the default ε rule keeps only functions that the maps transport
//!   consistently (relative residual ≤ 10 %), so the highlights are not
//!   band-edge functions that are inconsistent under the maps themselves.

use consistency::highlight::choose_epsilon;
use consistency::{
    highlight_deformations, CollectionShape, ConsistencyError, EpsilonRule, HighlightOptions,
    ShapeCollection,
};
use faer::Mat;
use mesh_io::TriMesh;
use rand::seq::SliceRandom;
use rand::SeedableRng;

fn basis(mesh: &TriMesh, k: usize) -> spectral_basis::LbBasis {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(mesh), k)
}

/// A sphere with a bump of height `h` around `dir` (same connectivity).
fn bumped(base: &TriMesh, dir: [f64; 3], h: f64) -> TriMesh {
    let mut out = base.clone();
    for p in &mut out.positions {
        let d = [p[0] - dir[0], p[1] - dir[1], p[2] - dir[2]];
        let r = 1.0 + h * (-(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / 0.3).exp();
        for x in p.iter_mut() {
            *x *= r;
        }
    }
    out
}

fn shapes(meshes: &[TriMesh], k: usize) -> Vec<CollectionShape> {
    meshes
        .iter()
        .enumerate()
        .map(|(i, m)| CollectionShape {
            name: format!("s{i}"),
            basis: basis(m, k),
            mesh: None,
        })
        .collect()
}

fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_l2() / b.norm_l2()
}

fn three_spheres() -> Vec<TriMesh> {
    let s = mesh_gen::icosphere(3);
    vec![
        s.clone(),
        bumped(&s, [1.0, 0.0, 0.0], 0.4),
        bumped(&s, [0.0, 1.0, 0.0], 0.3),
    ]
}

#[test]
fn least_squares_on_every_vertex_once_is_the_pull_back() {
    let meshes = three_spheres();
    let m = 12;
    let sh = shapes(&meshes, m);
    let n = meshes[0].n_vertices() as u32;
    let dense = ShapeCollection::from_pointwise(sh.clone(), m, |_, _| (0..n).collect()).unwrap();
    // Same pairs in a scrambled order: the fit must not depend on it.
    let mut order: Vec<u32> = (0..n).collect();
    order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(3));
    let (lsq, report) = ShapeCollection::from_correspondences(sh, m, 1e6, |_, _| {
        order.iter().map(|&v| (v, v)).collect()
    })
    .unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let d = rel_diff(&lsq.maps[i][j], &dense.maps[i][j]);
            assert!(d < 1e-9, "C_{i}{j}: least squares vs pull-back {d:e}");
            // A-orthonormal basis, all vertices once: Gram = I.
            assert!((report.condition[i][j] - 1.0).abs() < 1e-8);
            assert!((report.covered_area[i][j] - 1.0).abs() < 1e-12);
        }
    }
}

/// Relative Frobenius errors of the least-squares and nearest-fill maps
/// against the full-ground-truth maps, when identity ground truth is known
/// on a random `fraction` of the vertices only. Returns the worst pair.
fn subsample_errors(fraction: f64) -> (f64, f64, f64) {
    let meshes = three_spheres();
    let m = 15;
    let sh = shapes(&meshes, m);
    let nv = meshes[0].n_vertices();
    let full =
        ShapeCollection::from_pointwise(sh.clone(), m, |_, _| (0..nv as u32).collect()).unwrap();
    let mut ids: Vec<u32> = (0..nv as u32).collect();
    ids.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(11));
    let kept: Vec<u32> = ids[..(nv as f64 * fraction) as usize].to_vec();
    let (lsq, report) = ShapeCollection::from_correspondences(sh.clone(), m, 1e6, |_, _| {
        kept.iter().map(|&v| (v, v)).collect()
    })
    .unwrap();
    // The NN-filled dense map of the old loader, from the same pairs.
    let dense = ShapeCollection::from_pointwise(sh, m, |_, j| {
        consistency::manifest::dense_map_from_vts(&meshes[j], &kept, &kept)
    })
    .unwrap();
    let (mut e_lsq, mut e_nn, mut cond) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..3 {
        for j in 0..3 {
            if i == j {
                continue;
            }
            e_lsq = e_lsq.max(rel_diff(&lsq.maps[i][j], &full.maps[i][j]));
            e_nn = e_nn.max(rel_diff(&dense.maps[i][j], &full.maps[i][j]));
            cond = cond.max(report.condition[i][j]);
            let cov = report.covered_area[i][j];
            assert!(
                (cov - fraction).abs() < 0.1,
                "covered area {cov} vs {fraction}"
            );
        }
    }
    eprintln!(
        "{:.0} % listed: worst map error least squares {e_lsq:.4}, nearest fill {e_nn:.4}, cond {cond:.2}",
        100.0 * fraction
    );
    (e_lsq, e_nn, cond)
}

#[test]
fn least_squares_from_a_subsample_converges_to_the_full_map() {
    // TOSCA_r lists ≈ 78 % of the vertices of every horse.
    let (lsq_40, nn_40, cond_40) = subsample_errors(0.4);
    let (lsq_80, nn_80, cond_80) = subsample_errors(0.8);
    // well-posed fits whose error shrinks as coverage grows (→ 0 at full
    // coverage, see the test above), on par with the nearest-fill map
    assert!(cond_40 < 10.0 && cond_80 < cond_40, "{cond_40} {cond_80}");
    assert!(lsq_80 < lsq_40, "{lsq_80} vs {lsq_40}");
    assert!(lsq_40 < 0.1 && lsq_80 < 0.05, "{lsq_40} {lsq_80}");
    assert!(lsq_40 < 1.5 * nn_40 && lsq_80 < 1.5 * nn_80);
}

#[test]
fn bad_correspondences_are_typed_errors() {
    let meshes = three_spheres();
    let m = 10;
    let sh = shapes(&meshes, m);
    let nv = meshes[0].n_vertices() as u32;
    // fewer pairs than basis functions: the Gram matrix is singular
    let few = ShapeCollection::from_correspondences(sh.clone(), m, 1e6, |_, _| {
        (0..5).map(|v| (v, v)).collect()
    });
    assert!(matches!(few, Err(ConsistencyError::IllPosedFit { .. })));
    let empty = ShapeCollection::from_correspondences(sh.clone(), m, 1e6, |_, _| Vec::new());
    assert!(matches!(
        empty,
        Err(ConsistencyError::PointMapSize { from: 0, to: 1 })
    ));
    let out_of_range =
        ShapeCollection::from_correspondences(sh.clone(), m, 1e6, |_, _| vec![(nv, 0)]);
    assert!(matches!(
        out_of_range,
        Err(ConsistencyError::PointMapSize { .. })
    ));
    let too_big = ShapeCollection::from_correspondences(sh.clone(), 1000, 1e6, |_, _| vec![]);
    assert!(matches!(
        too_big,
        Err(ConsistencyError::BasisTooSmall { .. })
    ));
    let one = ShapeCollection::from_correspondences(sh[..1].to_vec(), m, 1e6, |_, _| vec![]);
    assert!(matches!(one, Err(ConsistencyError::TooFewShapes(1))));
}

#[test]
fn relative_rule_threshold_is_dimensionless() {
    let mu = [0.0, 1e-4, 5e-3, 0.02, 0.05, 0.5, 2.0, 6.0];
    let rule = EpsilonRule::RelativeResidual { tol: 0.1, min_k: 1 };
    // n = 2: ε = 0.01 → 3 functions; n = 5: ε = 0.04 → 4.
    let (k, eps) = choose_epsilon(&mu, 2, 6, rule);
    assert_eq!(k, 3);
    assert!((eps - 0.01).abs() < 1e-15);
    let (k, eps) = choose_epsilon(&mu, 5, 6, rule);
    assert_eq!(k, 4);
    assert!((eps - 0.04).abs() < 1e-15);
    // never more than m, never fewer than min_k (then ε admits them)
    let loose = EpsilonRule::RelativeResidual {
        tol: 10.0,
        min_k: 1,
    };
    assert_eq!(choose_epsilon(&mu, 2, 6, loose).0, 6);
    let strict = EpsilonRule::RelativeResidual { tol: 0.0, min_k: 3 };
    assert_eq!(choose_epsilon(&mu, 2, 6, strict), (3, mu[2]));
    // the old gap rule takes the last big step here: the band edge
    let gap = choose_epsilon(&mu, 2, 6, EpsilonRule::LargestGap { min_k: 1 });
    assert_eq!(gap.0, 6);
}

#[test]
fn default_highlights_are_consistent_under_the_maps() {
    // Truncated bases make band-edge functions inconsistent under C; the
    // default rule must leave them out, and every returned highlight must
    // carry a map inconsistency ≤ ε that matches the direct sum.
    let meshes = three_spheres();
    let m = 30;
    let sh = shapes(&meshes, m);
    let n = meshes[0].n_vertices() as u32;
    let col = ShapeCollection::from_pointwise(sh, m, |_, _| (0..n).collect()).unwrap();
    let h = highlight_deformations(&col, &HighlightOptions::default()).unwrap();
    assert!((h.epsilon - 0.01 * 2.0).abs() < 1e-15 || h.k == 10);
    assert!(h.k >= 10 && h.k <= m);
    for t in 0..h.coefficients.len() {
        let f = &h.coefficients[t];
        let mut direct = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                if i == j {
                    continue;
                }
                let c = &col.maps[i][j];
                for a in 0..m {
                    let r: f64 = (0..m).map(|b| c[(a, b)] * f[i][b]).sum::<f64>() - f[j][a];
                    direct += r * r;
                }
            }
        }
        let mi = h.map_inconsistency[t];
        assert!(
            (mi - direct).abs() <= 1e-10 + 1e-8 * direct,
            "{mi} vs {direct}"
        );
        assert!(mi <= h.epsilon * (1.0 + 1e-9), "{mi} > ε = {}", h.epsilon);
        assert!(
            h.scores[t] > 10.0 * mi,
            "highlight {t}: score {} not above its map inconsistency {mi}",
            h.scores[t]
        );
    }
}

#[test]
fn manifest_epsilon_rules_parse() {
    use consistency::manifest::CollectionManifest;
    let parse = |eps: &str| -> EpsilonRule {
        let text =
            format!(r#"{{"shapes": ["a.off", "b.off"], "correspondence": "identity"{eps}}}"#);
        serde_json::from_str::<CollectionManifest>(&text)
            .unwrap()
            .epsilon
    };
    assert_eq!(parse(""), EpsilonRule::default());
    assert_eq!(
        parse(r#", "epsilon": {"relative_residual": {"tol": 0.2, "min_k": 4}}"#),
        EpsilonRule::RelativeResidual { tol: 0.2, min_k: 4 }
    );
    assert_eq!(
        parse(r#", "epsilon": {"largest_gap": {"min_k": 10}}"#),
        EpsilonRule::LargestGap { min_k: 10 }
    );
    assert_eq!(parse(r#", "epsilon": {"count": 7}"#), EpsilonRule::Count(7));
}
