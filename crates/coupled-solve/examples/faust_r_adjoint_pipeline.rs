//! FAUST_r check: fmap-core's pipeline vs the same pipeline with the
//! adjoint-coupled initial fit, on the same bases and pairs.
//!
//! `cargo run --release -p coupled-solve --example faust_r_adjoint_pipeline -- N SAMPLES [beta,gamma ...]`
//! reads `$ADJMAP_DATA` (default `/work/shared/data`)`/FAUST_r`, takes the
//! first `N` pairs of `test_pairs_in_this_split.txt`, runs
//! `fmap_core::match_shapes` (`None`), `match_shapes_adjoint` with
//! `default_fits()`, and one more adjoint run per extra argument
//! `b1,g1;b2,g2;…` (a multi-start list of `beta,gamma`), evaluates `SAMPLES` farthest-point
//! samples with exact geodesics (0 = all; env `PAIRS=a:b,c:d` selects pairs) and prints one JSON line per pair
//! and method plus a summary per method. Skips when the data is missing.

use coupled_solve::joint::{default_fits, match_shapes_adjoint};
use coupled_solve::Coupling;
use fmap_core::eval::{evaluate, EvalInput, EvalParams, EvalSampling, GroundTruth};
use fmap_core::geodesic::Metric;
use fmap_core::pipeline::{match_shapes, PipelineOptions};
use spectral_basis::{compute_basis, BasisOptions};
use std::path::PathBuf;
use std::time::Instant;

fn label(s: &Option<Vec<Coupling>>) -> String {
    match s {
        None => "pipeline".into(),
        Some(l) => l
            .iter()
            .map(|f| format!("{},{}", f.beta, f.gamma))
            .collect::<Vec<_>>()
            .join(";"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n_pairs: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(5);
    let samples: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(300);
    // None = fmap-core pipeline; Some(list) = adjoint pipeline over the list.
    let mut settings: Vec<Option<Vec<Coupling>>> = vec![None, Some(default_fits())];
    for s in args.iter().skip(2) {
        // `b1,g1;b2,g2` = one multi-start setting
        let list = s
            .split(';')
            .map(|bg| {
                let mut it = bg.split(',').map(|x| x.parse::<f64>().expect("beta,gamma"));
                Coupling::new(it.next().unwrap(), it.next().unwrap_or(0.0))
            })
            .collect();
        settings.push(Some(list));
    }
    let root =
        PathBuf::from(std::env::var("ADJMAP_DATA").unwrap_or_else(|_| "/work/shared/data".into()))
            .join("FAUST_r");
    let Ok(all_pairs) = mesh_io::read_pair_list(root.join("test_pairs_in_this_split.txt")) else {
        eprintln!("FAUST_r not found under {}; skipping", root.display());
        return;
    };
    let pairs: Vec<(String, String)> = all_pairs
        .into_iter()
        .filter(|(a, b)| match std::env::var("PAIRS") {
            Ok(f) => f.split(',').any(|p| p == format!("{a}:{b}")),
            Err(_) => true,
        })
        .take(n_pairs)
        .collect();
    let opts = PipelineOptions::default();
    let dir = root.join("vtx_5k");
    let mut sums = vec![(0.0, 0usize, 0.0); settings.len()];
    for (a, b) in &pairs {
        // Y = a (map starts here), X = b (errors measured on b).
        let my = mesh_io::read_mesh(dir.join(format!("{a}.off"))).expect("mesh");
        let mx = mesh_io::read_mesh(dir.join(format!("{b}.off"))).expect("mesh");
        let (bx, _) = compute_basis(&mx, 100, &BasisOptions::default()).expect("basis");
        let (by, _) = compute_basis(&my, 100, &BasisOptions::default()).expect("basis");
        let vts = |s: &str, n| mesh_io::read_vts(dir.join("corres").join(s), Some(n)).unwrap();
        let vy = vts(&format!("{a}.vts"), my.n_vertices());
        let gt =
            GroundTruth::from_index_lists(&vy, &vts(&format!("{b}.vts"), mx.n_vertices())).unwrap();
        let sym =
            GroundTruth::from_index_lists(&vy, &vts(&format!("{b}.sym.vts"), mx.n_vertices()))
                .unwrap();
        let mut params = EvalParams::default();
        if samples > 0 {
            params = params.with_sampling(EvalSampling::Fps {
                n_samples: samples,
                metric: Metric::Euclidean,
            });
        }
        for (s, setting) in settings.iter().enumerate() {
            let t0 = Instant::now();
            let res = match setting {
                None => match_shapes(&mx, &bx, &my, &by, &opts).map_err(Into::into),
                Some(fits) => match_shapes_adjoint(&mx, &bx, &my, &by, &opts, fits),
            }
            .expect("match");
            let t = t0.elapsed().as_secs_f64();
            let input = EvalInput {
                mesh_x: &mx,
                mesh_y: &my,
                map: &res.point_map,
                gt: &gt,
                sym_gt: Some(&sym),
                back_map: None,
            };
            let rep = evaluate(&input, &params).expect("eval");
            let flipped = rep.flipped.unwrap_or(false);
            sums[s].0 += rep.mean_geodesic_error;
            sums[s].1 += usize::from(flipped);
            sums[s].2 += t;
            println!(
                "{{\"pair\":\"{a}->{b}\",\"method\":\"{}\",\"mean_geo_err\":{:.5},\"flipped\":{flipped},\"seconds\":{t:.3},\"fit_seconds\":{:.4},\"coverage\":{:.4},\"zoomout_residual\":{:.5},\"scores\":{:?}}}",
                label(setting),
                rep.mean_geodesic_error,
                res.timings.fit,
                fmap_core::eval::coverage(&res.point_map, &bx.mass).unwrap_or(f64::NAN),
                res.zoomout_residual,
                res.candidates.iter().map(|c| (c.fit_index, c.reversing, (c.orientation_score * 1e3).round() / 1e3)).collect::<Vec<_>>()
            );
        }
    }
    let n = pairs.len().max(1) as f64;
    for (s, setting) in settings.iter().enumerate() {
        println!(
            "{{\"summary\":\"{}\",\"pairs\":{},\"mean_geo_err\":{:.5},\"flips\":{},\"mean_seconds\":{:.3}}}",
            label(setting),
            pairs.len(),
            sums[s].0 / n,
            sums[s].1,
            sums[s].2 / n
        );
    }
}
