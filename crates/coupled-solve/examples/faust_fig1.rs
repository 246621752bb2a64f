//! The paper's Figure 1 protocol on original FAUST (same connectivity,
//! identity ground truth): 20 WKS descriptors (optionally + wave-kernel maps
//! of landmarks 500, 1500, 2500), 60 × 60 maps, pairs of different shapes,
//! evaluated on C₁₂ only (NN conversion, then spectral ICP), for the three
//! methods Standard / ERGB16 / Adjoint.
//!
//! ```text
//! cargo run --release -p coupled-solve --example faust_fig1 -- \
//!     [--data /work/shared/data/FAUST] [--pairs 36] [--landmarks] [--samples 1000]
//!     [--alpha A --beta B --gamma G --mu M] [--raw] [--no-icp] [--methods std,ergb,adj]
//! ```
//! Prints one JSON object (per-method means over pairs) on stdout.

use coupled_solve::{estimate_pair, pair_descriptors, Method, Params, Weighting};
use faer::Par;
use fmap_core::convert::{fmap_to_pointwise, Recovery};
use fmap_core::eval::{evaluate_with, EvalInput, EvalParams, EvalSampling, GroundTruth};
use fmap_core::geodesic::{ExactGeodesic, Metric};
use fmap_core::pipeline::{DescriptorKind, DescriptorOptions};
use fmap_core::refine::{icp_refine, IcpOptions};
use spectral_basis::{compute_basis, BasisOptions, LbBasis};
use std::time::Instant;

const SHAPES: [&str; 9] = [
    "000", "001", "007", "012", "017", "018", "019", "020", "024",
];

struct Shape {
    mesh: mesh_io::TriMesh,
    basis: LbBasis,
    geo: ExactGeodesic,
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The protocol's descriptors: 20 WKS on the whole basis (+ the wave
/// kernel maps of landmarks 500, 1500, 2500), each column of unit `L²(A)`
/// norm, projected on the first `k` functions.
fn descriptor_options(basis_k: usize, landmarks: bool) -> DescriptorOptions {
    let mut d = DescriptorOptions::default();
    d.kind = DescriptorKind::Wks { n: 20 };
    d.k_descr = basis_k;
    d.subsample = 1;
    if landmarks {
        d.landmarks = vec![(500, 500), (1500, 1500), (2500, 2500)];
    }
    d
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir: String = arg(&args, "--data", "/work/shared/data/FAUST".to_string());
    let n_pairs: usize = arg(&args, "--pairs", 36);
    let samples: usize = arg(&args, "--samples", 1000);
    let landmarks = args.iter().any(|a| a == "--landmarks");
    let icp = !args.iter().any(|a| a == "--no-icp");
    let methods: String = arg(&args, "--methods", "std,ergb,adj".to_string());
    let k = 60;
    let t0 = Instant::now();
    let shapes: Vec<Shape> = SHAPES
        .iter()
        .map(|s| {
            let mesh = mesh_io::read_mesh(format!("{dir}/tr_reg_{s}.off")).expect("read mesh");
            let (basis, _) = compute_basis(&mesh, 100, &BasisOptions::default()).expect("basis");
            let geo = ExactGeodesic::new(&mesh).expect("geodesic");
            Shape { mesh, basis, geo }
        })
        .collect();
    eprintln!("bases + descriptors: {:.1} s", t0.elapsed().as_secs_f64());

    let mut base = Params::default();
    if args.iter().any(|a| a == "--raw") {
        base = Params::paper();
    }
    base.weights.alpha = arg(&args, "--alpha", base.weights.alpha);
    base.weights.beta = arg(&args, "--beta", base.weights.beta);
    base.weights.gamma = arg(&args, "--gamma", base.weights.gamma);
    base.weights.mu = arg(&args, "--mu", base.weights.mu);
    if args.iter().any(|a| a == "--raw") {
        base.weighting = Weighting::Raw;
    }
    let mut ms = Vec::new();
    for m in methods.split(',') {
        match m {
            "std" => ms.push(Method::Standard),
            "ergb" => ms.push(Method::Ergb16),
            "ergb-nodiag" => ms.push(Method::Ergb16),
            "adj" => ms.push(Method::Adjoint),
            _ => panic!("unknown method {m}"),
        }
    }
    let nodiag = methods.contains("ergb-nodiag");
    let mut pairs = Vec::new();
    for i in 0..SHAPES.len() {
        for j in i + 1..SHAPES.len() {
            pairs.push((i, j));
        }
    }
    pairs.truncate(n_pairs);
    let eval = EvalParams::default().with_sampling(EvalSampling::Fps {
        n_samples: samples,
        metric: Metric::Euclidean,
    });
    let gt = GroundTruth::Dense((0..6890u32).collect());
    // sums per method: [err, auc, cov, err_icp, auc_icp, cov_icp, solve_s, iters]
    let mut sums = vec![[0.0f64; 8]; ms.len()];
    for &(i, j) in &pairs {
        let (s1, s2) = (&shapes[i], &shapes[j]);
        let l1 = &s1.basis.eigenvalues[..k];
        let l2 = &s2.basis.eigenvalues[..k];
        let dopts = descriptor_options(s1.basis.k(), landmarks);
        let (f1, f2) = pair_descriptors(&s1.basis, &s2.basis, k, &dopts).expect("descriptors");
        for (mi, &m) in ms.iter().enumerate() {
            let mut p = base;
            p.method = m;
            p.ergb16_diagonality = !nodiag;
            let (c_xy, _c_yx, rep) =
                estimate_pair(f1.as_ref(), f2.as_ref(), l1, l2, &p).expect("estimate");
            // T : Y → X from C_XY : L²(X) → L²(Y) (X = shape i); errors measured on X
            let t = fmap_to_pointwise(&c_xy, &s1.basis, &s2.basis, Recovery::Spectral, Par::Seq)
                .unwrap();
            let input = EvalInput {
                mesh_x: &s1.mesh,
                mesh_y: &s2.mesh,
                map: &t,
                gt: &gt,
                sym_gt: None,
                back_map: None,
            };
            let r0 = evaluate_with(&input, &s1.geo, &eval).unwrap();
            let r1 = if icp {
                let ir = icp_refine(&c_xy, &s1.basis, &s2.basis, &IcpOptions::default()).unwrap();
                let input = EvalInput {
                    map: &ir.point_map,
                    ..input
                };
                evaluate_with(&input, &s1.geo, &eval).unwrap()
            } else {
                r0.clone()
            };
            let row = [
                r0.mean_geodesic_error,
                r0.auc,
                r0.coverage,
                r1.mean_geodesic_error,
                r1.auc,
                r1.coverage,
                rep.seconds,
                rep.iterations as f64,
            ];
            for q in 0..8 {
                sums[mi][q] += row[q];
            }
            eprintln!(
                "pair {}-{} {:?}: err {:.4} auc {:.3} cov {:.3} | icp err {:.4} auc {:.3} cov {:.3} | {:.3}s {} it res {:.1e}",
                SHAPES[i], SHAPES[j], m, row[0], row[1], row[2], row[3], row[4], row[5], rep.seconds, rep.iterations, rep.relative_residual
            );
        }
    }
    let n = pairs.len() as f64;
    let mut out = serde_json::Map::new();
    out.insert("pairs".into(), (pairs.len() as u64).into());
    out.insert("landmarks".into(), landmarks.into());
    out.insert("params".into(), serde_json::to_value(base).unwrap());
    for (mi, m) in ms.iter().enumerate() {
        let s = sums[mi];
        let name = format!(
            "{m:?}{}",
            if *m == Method::Ergb16 && nodiag {
                "_nodiag"
            } else {
                ""
            }
        );
        out.insert(
            name,
            serde_json::json!({
                "mean_err": s[0] / n, "auc": s[1] / n, "coverage": s[2] / n,
                "mean_err_icp": s[3] / n, "auc_icp": s[4] / n, "coverage_icp": s[5] / n,
                "solve_seconds": s[6] / n, "iterations": s[7] / n,
            }),
        );
    }
    println!("{}", serde_json::Value::Object(out));
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
}
