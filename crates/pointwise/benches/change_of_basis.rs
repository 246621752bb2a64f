//! Speed target: change-of-basis recovery for a 5k → 7k-vertex pair
//! ≤ 0.5 s (60 × 60 map, 40 search columns, setting 2: from `C_{M,N}` alone,
//! single thread). Generated meshes of the deformed-sphere family:
//! M with 7002 vertices, N with 5002.
//! Bases: `spectral_basis::compute_basis` (k = 60); ground truth by nearest
//! direction on the sphere. Only the recovery is timed (adjoint estimate,
//! PSD fit, basis change, nearest-neighbour search).
//! `cargo bench -p pointwise --bench change_of_basis`

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Par;
use fmap_core::{FunctionalMap, PointMap};
use mesh_gen::deformed_spheres::DeformedSphereParams;
use pointwise::{recover_from_fmap, ChangeOfBasisParams};
use spectral_basis::{compute_basis, BasisOptions, LbBasis};

fn bases() -> (LbBasis, LbBasis, FunctionalMap) {
    // M: 2 + 70·100 = 7002 vertices; N: 2 + 50·100 = 5002 vertices.
    let pm = DeformedSphereParams {
        rings: 70,
        segments: 100,
        ..Default::default()
    };
    let pn = DeformedSphereParams {
        rings: 50,
        segments: 100,
        ..Default::default()
    };
    let (mm, mn) = (pm.sphere(2, 5), pn.sphere(6, 1));
    let mut opts = BasisOptions::default();
    opts.tol = 1e-8;
    let bm = compute_basis(&mm, 60, &opts).expect("basis of M").0;
    let bn = compute_basis(&mn, 60, &opts).expect("basis of N").0;
    // Ground truth N → M by nearest position on the unit sphere direction.
    let dir = |p: [f64; 3]| {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / r, p[1] / r, p[2] / r]
    };
    let dm: Vec<[f64; 3]> = mm.positions.iter().map(|&p| dir(p)).collect();
    let target: Vec<u32> = mn
        .positions
        .iter()
        .map(|&p| {
            let q = dir(p);
            let mut best = (f64::INFINITY, 0u32);
            for (i, d) in dm.iter().enumerate() {
                let e = (d[0] - q[0]).powi(2) + (d[1] - q[1]).powi(2) + (d[2] - q[2]).powi(2);
                if e < best.0 {
                    best = (e, i as u32);
                }
            }
            best.1
        })
        .collect();
    let t = PointMap::new(target, mm.n_vertices());
    let c = fmap_core::convert::pointwise_to_fmap(&t, &bm, 60, &bn, 60, Par::Seq).expect("C");
    (bm, bn, c)
}

fn bench(c: &mut Criterion) {
    let (bm, bn, fmap) = bases();
    let params = ChangeOfBasisParams {
        search_columns: Some(40),
        ..Default::default()
    };
    let mut g = c.benchmark_group("change_of_basis");
    g.sample_size(10);
    g.bench_function("recover_from_fmap_5k_to_7k_k60_cols40_seq", |b| {
        b.iter(|| recover_from_fmap(&fmap, &bm, &bn, &params).expect("recovery"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
