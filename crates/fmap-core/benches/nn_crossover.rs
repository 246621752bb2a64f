//! Measures the k-d tree / brute-force crossover of `NnIndex` on real LB
//! embeddings (FAUST_r tr_reg_000 vs tr_reg_004, k = 100 sparse basis).
//! `cargo bench -p fmap-core --bench nn_crossover -- [n_points]`; skips when
//! `/work/shared/data` (or `$ADJMAP_DATA`) is missing.
use faer::{Mat, Par};
use fmap_core::nn_search::{NnBackend, NnIndex};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use spectral_basis::{compute_basis, BasisOptions};
use std::time::Instant;

fn kd<const K: usize>(p: &Mat<f64>, q: &Mat<f64>) -> (f64, Vec<u32>) {
    let pts: Vec<[f64; K]> = (0..p.nrows())
        .map(|i| std::array::from_fn(|j| if j < p.ncols() { p[(i, j)] } else { 0.0 }))
        .collect();
    let t = Instant::now();
    let tree = ImmutableKdTree::<f64, K>::new_from_slice(&pts).unwrap();
    let mut out = Vec::new();
    for i in 0..q.nrows() {
        let qa: [f64; K] = std::array::from_fn(|j| if j < q.ncols() { q[(i, j)] } else { 0.0 });
        out.push(
            tree.query(&qa)
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute()
                .item,
        );
    }
    (t.elapsed().as_secs_f64(), out)
}

fn main() {
    let root = format!(
        "{}/FAUST_r/vtx_5k/",
        std::env::var("ADJMAP_DATA").unwrap_or_else(|_| "/work/shared/data".into())
    );
    let Ok(mx) = mesh_io::read_mesh(format!("{root}tr_reg_000.off")) else {
        eprintln!("FAUST_r not found under {root}; skipping");
        return;
    };
    let my = mesh_io::read_mesh(format!("{root}tr_reg_004.off")).unwrap();
    let mut o = BasisOptions::default();
    o.par = Par::Seq;
    let (bx, _) = compute_basis(&mx, 100, &o).unwrap();
    let (by, _) = compute_basis(&my, 100, &o).unwrap();
    let nsub: usize = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with("--"))
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000);
    for d in [4usize, 8, 12, 16, 24, 32, 48, 64, 100] {
        let px = Mat::<f64>::from_fn(nsub.min(bx.n_vertices()), d, |i, j| {
            bx.vectors[(i * bx.n_vertices() / nsub.min(bx.n_vertices()), j)]
        });
        let qy = Mat::<f64>::from_fn(nsub.min(by.n_vertices()), d, |i, j| {
            by.vectors[(i * by.n_vertices() / nsub.min(by.n_vertices()), j)]
        });
        let t = Instant::now();
        let idx = NnIndex::new(px.as_ref(), NnBackend::BruteForce);
        let b = idx.nearest(qy.as_ref(), Par::Seq);
        let tb = t.elapsed().as_secs_f64();
        let (tk, k) = match d {
            4 => kd::<4>(&px, &qy),
            8 => kd::<8>(&px, &qy),
            12 => kd::<12>(&px, &qy),
            16 => kd::<16>(&px, &qy),
            24 => kd::<24>(&px, &qy),
            32 => kd::<32>(&px, &qy),
            48 => kd::<48>(&px, &qy),
            64 => kd::<64>(&px, &qy),
            _ => kd::<100>(&px, &qy),
        };
        let agree = b.iter().zip(&k).filter(|(a, b)| a == b).count();
        println!(
            "n={nsub} d={d}: brute {:.1} ms, kd {:.1} ms, agree {agree}/{}",
            tb * 1e3,
            tk * 1e3,
            b.len()
        );
    }
}
