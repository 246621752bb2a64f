//! The evaluation protocol on a real FAUST_r pair (needs ../shared/data; ignored by default).

mod geodesic_support;
use geodesic_support as data;

use faer::Par;
use fmap_core::eval::{evaluate_with, EvalInput, EvalParams, GroundTruth};
use fmap_core::geodesic::{ExactGeodesic, HeatSolver};
use fmap_core::PointMap;
use std::time::Instant;

/// Brute-force 3-D nearest neighbour of every vertex of `y` among `x`.
fn nearest(y: &mesh_io::TriMesh, x: &mesh_io::TriMesh) -> Vec<u32> {
    y.positions
        .iter()
        .map(|p| {
            let mut best = (f64::INFINITY, 0u32);
            for (i, q) in x.positions.iter().enumerate() {
                let d = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
                if d < best.0 {
                    best = (d, i as u32);
                }
            }
            best.1
        })
        .collect()
}

/// `base` moved `steps` random edge steps per vertex, plus a fraction of
/// vertices sent to uniformly random vertices (seeded).
fn random_steps(
    mesh: &mesh_io::TriMesh,
    base: &[u32],
    steps: usize,
    outliers: f64,
    seed: u64,
) -> PointMap {
    use rand::{Rng, SeedableRng};
    let n = mesh.n_vertices();
    let mut nbr = vec![Vec::new(); n];
    for f in &mesh.faces {
        for i in 0..3 {
            nbr[f[i] as usize].push(f[(i + 1) % 3]);
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let target = base
        .iter()
        .map(|&start| {
            if rng.random_bool(outliers) {
                return rng.random_range(0..n as u32);
            }
            let mut v = start;
            for _ in 0..steps {
                let l = &nbr[v as usize];
                v = l[rng.random_range(0..l.len())];
            }
            v
        })
        .collect();
    PointMap::new(target, n)
}

#[test]
#[ignore = "needs ../shared data"]
fn faust_r_pair_exact_evaluation_of_all_5k_ground_truth_pairs() {
    let Some(root) = data::data_root() else {
        eprintln!("shared data missing: skipped");
        return;
    };
    let dir = root.join("FAUST_r/vtx_5k");
    let (a, b) = ("tr_reg_000", "tr_reg_001");
    // map T: Y = B → X = A, ground truth pairs (B.vts[k], A.vts[k])
    let mesh_x = data::read_off(&dir.join(format!("{a}.off")));
    let mesh_y = data::read_off(&dir.join(format!("{b}.off")));
    let ax = data::read_vts(&dir.join(format!("corres/{a}.vts")));
    let by = data::read_vts(&dir.join(format!("corres/{b}.vts")));
    let ax_sym = data::read_vts(&dir.join(format!("corres/{a}.sym.vts")));
    let gt = GroundTruth::from_index_lists(&by, &ax).unwrap();
    let sym_gt = GroundTruth::from_index_lists(&by, &ax_sym).unwrap();

    let t0 = Instant::now();
    let solver = ExactGeodesic::new(&mesh_x).unwrap();
    let t_build = t0.elapsed().as_secs_f64();

    // 1. the ground truth itself: zero error except where B.vts lists a
    //    vertex of B twice (with two different partners on A)
    let mut gt_target = nearest(&mesh_y, &mesh_x);
    for (&y, &x) in by.iter().zip(&ax) {
        gt_target[y as usize] = x;
    }
    let conflicting = by
        .iter()
        .zip(&ax)
        .filter(|(&y, &x)| gt_target[y as usize] != x)
        .count();
    eprintln!(
        "{conflicting} of {} ground-truth pairs conflict (duplicate y)",
        by.len()
    );
    // 2. a realistic imperfect map: 3-D nearest neighbours across poses
    let nn = PointMap::new(nearest(&mesh_y, &mesh_x), mesh_x.n_vertices());
    // 3. the left–right flipped ground truth
    let mut flip_target = gt_target.clone();
    for (&y, &x) in by.iter().zip(&ax_sym) {
        flip_target[y as usize] = x;
    }
    // 4. a "good method" map: the ground truth moved 3 random edge steps
    //    (seeded), and the same with 3 % of the vertices sent anywhere
    let perturbed = random_steps(&mesh_x, &gt_target, 3, 0.0, 1);
    let outliers = random_steps(&mesh_x, &gt_target, 3, 0.03, 2);
    let gt_map = PointMap::new(gt_target, mesh_x.n_vertices());
    let flip_map = PointMap::new(flip_target, mesh_x.n_vertices());
    let cases = [
        ("ground truth", &gt_map, true),
        ("ground truth + 3 random steps", &perturbed, false),
        ("ground truth + 3 steps + 3 % outliers", &outliers, false),
        ("3-D nearest neighbour", &nn, false),
        ("flipped", &flip_map, true),
    ];
    for (name, map, with_sym) in cases {
        let input = EvalInput {
            mesh_x: &mesh_x,
            mesh_y: &mesh_y,
            map,
            gt: &gt,
            sym_gt: with_sym.then_some(&sym_gt),
            back_map: None,
        };
        for par in [Par::rayon(2), Par::Seq].into_iter().take(1) {
            let r = evaluate_with(&input, &solver, &EvalParams::default().with_par(par)).unwrap();
            eprintln!(
                "{name} ({par:?}): n = {}, mean err {:.4}, sym err {:?}, auc {:.3}, coverage {:.3}, smooth {:.3}, flipped {:?}, {:.2} s (+{t_build:.2} s build)",
                r.n_evaluated,
                r.mean_geodesic_error,
                r.mean_symmetric_error,
                r.auc,
                r.coverage,
                r.smoothness,
                r.flipped,
                r.seconds
            );
            assert!(r.curve.iter().all(|p| p[1].is_finite()));
            match name {
                "ground truth" => {
                    // zero on consistent pairs; conflicting pairs are the only errors
                    assert!(r.mean_geodesic_error <= conflicting as f64 / by.len() as f64);
                    assert_eq!(r.flipped, Some(false));
                }
                "flipped" => assert_eq!(r.flipped, Some(true)),
                _ => assert!(r.mean_geodesic_error > 0.0),
            }
        }
    }
    // heat-method evaluation of the same map for comparison (pyFM style)
    let t1 = Instant::now();
    let heat = HeatSolver::new(&mesh_x).unwrap();
    let input = EvalInput {
        mesh_x: &mesh_x,
        mesh_y: &mesh_y,
        map: &nn,
        gt: &gt,
        sym_gt: None,
        back_map: None,
    };
    let rh = evaluate_with(
        &input,
        &heat,
        &EvalParams::default().with_par(Par::rayon(2)),
    )
    .unwrap();
    eprintln!(
        "heat-method evaluation of the nearest-neighbour map: mean err {:.4}, {:.2} s total",
        rh.mean_geodesic_error,
        t1.elapsed().as_secs_f64()
    );
}
