//! Parallel distance rows and farthest-point sampling.

use faer::Par;
use geodesic::{distance_matrix, distance_rows, fps, EdgeGraph, ExactGeodesic, Metric};

#[test]
fn parallel_rows_equal_sequential_rows() {
    let mesh = mesh_gen::icosphere(2);
    let solver = ExactGeodesic::new(&mesh).unwrap();
    let srcs: Vec<u32> = (0..20).map(|i| i * 7).collect();
    let seq = distance_rows(&solver, &srcs, Par::Seq).unwrap();
    let par = distance_rows(&solver, &srcs, Par::rayon(2)).unwrap();
    assert_eq!(seq, par);
    let m = distance_matrix(&solver, &srcs, Par::rayon(2)).unwrap();
    assert_eq!((m.nrows(), m.ncols()), (20, mesh.n_vertices()));
    for (i, row) in seq.iter().enumerate() {
        for (v, &d) in row.iter().enumerate() {
            assert_eq!(m[(i, v)], d);
        }
        // symmetry d(s_i, s_j) = d(s_j, s_i)
        for (j, &sj) in srcs.iter().enumerate() {
            assert!((row[sj as usize] - seq[j][srcs[i] as usize]).abs() < 1e-9);
        }
    }
    assert!(distance_rows(&solver, &[], Par::Seq).is_err());
}

#[test]
fn fps_is_deterministic_distinct_and_spread() {
    let mesh = mesh_gen::icosphere(3);
    for metric in [
        Metric::Euclidean,
        Metric::Dijkstra,
        Metric::Heat,
        Metric::Exact,
    ] {
        let a = fps(&mesh, 30, 0, metric).unwrap();
        let b = fps(&mesh, 30, 0, metric).unwrap();
        assert_eq!(a, b);
        assert_eq!(a[0], 0);
        let mut s = a.clone();
        s.sort_unstable();
        s.dedup();
        assert_eq!(s.len(), 30, "{metric:?}: duplicates");
        // second sample is (nearly) antipodal to the first on the unit sphere
        let p = mesh.positions[a[1] as usize];
        let q = mesh.positions[0];
        let dotp = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
        assert!(
            dotp < -0.95,
            "{metric:?}: second sample not antipodal ({dotp})"
        );
    }
}

#[test]
fn exact_fps_covering_radius_is_monotone() {
    // the covering radius max_v min_i d(v, s_i) never increases as samples are added
    let mesh = mesh_gen::grid(20, 20, 1.0, 1.0);
    let samples = fps(&mesh, 25, 0, Metric::Exact).unwrap();
    let g = ExactGeodesic::new(&mesh).unwrap();
    let mut last = f64::INFINITY;
    for k in 1..=samples.len() {
        let d = g.distances(&samples[..k]).unwrap();
        let r = d.iter().copied().fold(0.0, f64::max);
        assert!(r <= last + 1e-12);
        last = r;
    }
    // the Dijkstra variant is valid too
    let dj = fps(&mesh, 10, 0, Metric::Dijkstra).unwrap();
    let graph = EdgeGraph::new(&mesh).unwrap();
    assert!(graph.distances(&dj).unwrap().iter().all(|x| x.is_finite()));
    assert!(fps(&mesh, 10_000, 0, Metric::Exact).is_err());
    assert!(fps(&mesh, 3, 10_000, Metric::Exact).is_err());
}

/// Euclidean farthest-point sampling against its definition, written out:
/// after each sample, every vertex's distance to the nearest chosen sample;
/// the next sample is the farthest vertex, smallest index on ties. On a grid
/// (many exactly equal distances, so the tie rule decides) and on a jittered
/// sphere, every sample agrees.
#[test]
fn euclidean_fps_equals_its_definition_including_ties() {
    use rand::{Rng, SeedableRng};
    let reference = |mesh: &mesh_io::TriMesh, m: usize, seed: u32| -> Vec<u32> {
        let pos = &mesh.positions;
        let dist = |a: [f64; 3], b: [f64; 3]| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        };
        let mut out = vec![seed];
        while out.len() < m {
            let mut best = (0usize, f64::NEG_INFINITY);
            for (v, &q) in pos.iter().enumerate() {
                let d = out
                    .iter()
                    .map(|&s| dist(pos[s as usize], q))
                    .fold(f64::INFINITY, f64::min);
                if d > best.1 {
                    best = (v, d);
                }
            }
            out.push(best.0 as u32);
        }
        out
    };
    let grid = mesh_gen::grid(13, 9, 1.2, 0.8);
    let mut sphere = mesh_gen::icosphere(3);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for p in &mut sphere.positions {
        let s = 1.0 + 0.05 * (rng.random::<f64>() - 0.5);
        *p = p.map(|c| c * s);
    }
    for (mesh, m, seed) in [(&grid, 60, 0), (&grid, 40, 57), (&sphere, 80, 11)] {
        let got = fps(mesh, m, seed, Metric::Euclidean).unwrap();
        assert_eq!(got, reference(mesh, m, seed), "seed {seed}");
    }
}
