//! FAUST_r real-data check of the default pipeline (not a criterion bench).
//!
//! `cargo bench -p fmap-core --bench faust_r_pipeline -- [n_pairs] [eval_samples]`
//! reads `$ADJMAP_DATA` (default `/work/shared/data`)`/FAUST_r`, runs
//! basis k=100 → WKS → fit → ZoomOut 20→100 → pointwise map single-threaded
//! on the first `n_pairs` pairs of `test_pairs_in_this_split.txt`, evaluates
//! with `fmap_core::eval` (exact geodesics), and prints one JSON line per pair
//! and a summary. Skips (exit 0) when the data is missing.

use faer::Par;
use fmap_core::eval::{evaluate, EvalInput, EvalParams, EvalSampling, GroundTruth};
use fmap_core::geodesic::Metric;
use fmap_core::pipeline::{match_shapes, PipelineOptions};
use spectral_basis::{compute_basis, BasisOptions};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let n_pairs: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(5);
    let eval_samples: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    let root =
        PathBuf::from(std::env::var("ADJMAP_DATA").unwrap_or_else(|_| "/work/shared/data".into()))
            .join("FAUST_r");
    let Ok(all_pairs) = mesh_io::read_pair_list(root.join("test_pairs_in_this_split.txt")) else {
        eprintln!("FAUST_r data not found under {}; skipping", root.display());
        return;
    };
    let pairs: Vec<(String, String)> = all_pairs.into_iter().take(n_pairs).collect();
    let opts = PipelineOptions::default();
    let mut bopts = BasisOptions::default();
    bopts.par = Par::Seq;
    let (mut sum_err, mut flips, mut sum_t) = (0.0, 0usize, 0.0);
    for (a, b) in &pairs {
        // Y = a (map starts here), X = b (map lands here, errors measured on b).
        let mesh_y =
            mesh_io::read_mesh(root.join("vtx_5k").join(format!("{a}.off"))).expect("mesh");
        let mesh_x =
            mesh_io::read_mesh(root.join("vtx_5k").join(format!("{b}.off"))).expect("mesh");
        let t0 = Instant::now();
        let (bx, _) = compute_basis(&mesh_x, 100, &bopts).expect("basis x");
        let (by, _) = compute_basis(&mesh_y, 100, &bopts).expect("basis y");
        let t_basis = t0.elapsed().as_secs_f64();
        let res = match_shapes(&mesh_x, &bx, &mesh_y, &by, &opts).expect("match");
        let t_total = t0.elapsed().as_secs_f64();
        let corres = root.join("vtx_5k").join("corres");
        let vy =
            mesh_io::read_vts(corres.join(format!("{a}.vts")), Some(mesh_y.n_vertices())).unwrap();
        let vx =
            mesh_io::read_vts(corres.join(format!("{b}.vts")), Some(mesh_x.n_vertices())).unwrap();
        let vxs = mesh_io::read_vts(
            corres.join(format!("{b}.sym.vts")),
            Some(mesh_x.n_vertices()),
        )
        .unwrap();
        let gt = GroundTruth::from_index_lists(&vy, &vx).unwrap();
        let sym = GroundTruth::from_index_lists(&vy, &vxs).unwrap();
        let mut params = EvalParams::default();
        if eval_samples > 0 {
            params = params.with_sampling(EvalSampling::Fps {
                n_samples: eval_samples,
                metric: Metric::Euclidean,
            });
        }
        let input = EvalInput {
            mesh_x: &mesh_x,
            mesh_y: &mesh_y,
            map: &res.point_map,
            gt: &gt,
            sym_gt: Some(&sym),
            back_map: None,
        };
        let rep = evaluate(&input, &params).expect("eval");
        let flipped = rep.flipped.unwrap_or(false);
        sum_err += rep.mean_geodesic_error;
        flips += usize::from(flipped);
        sum_t += t_total;
        let scores: Vec<String> = res
            .candidates
            .iter()
            .map(|c| {
                format!(
                    "{{\"reversing\":{},\"score\":{:.4}}}",
                    c.reversing, c.orientation_score
                )
            })
            .collect();
        println!(
            "{{\"pair\":\"{a}->{b}\",\"mean_geo_err\":{:.5},\"sym_err\":{:.5},\"flipped\":{flipped},\"t_basis\":{t_basis:.3},\"t_total\":{t_total:.3},\"stages\":{:?},\"candidates\":[{}]}}",
            rep.mean_geodesic_error,
            rep.mean_symmetric_error.unwrap_or(f64::NAN),
            res.timings,
            scores.join(",")
        );
    }
    let n = pairs.len().max(1) as f64;
    println!(
        "{{\"summary\":true,\"pairs\":{},\"mean_geo_err\":{:.5},\"flip_rate\":{:.4},\"mean_seconds\":{:.3}}}",
        pairs.len(),
        sum_err / n,
        flips as f64 / n,
        sum_t / n
    );
}
