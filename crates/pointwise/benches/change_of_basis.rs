//! Speed target: change-of-basis recovery for a 5k → 7k-vertex pair
//! ≤ 0.5 s (60 × 60 map, 40 search columns, setting 2: from `C_{X,Y}` alone,
//! single thread). Generated meshes of the deformed-sphere family:
//! X with 7002 vertices, Y with 5002.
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
    // X: 2 + 70·100 = 7002 vertices; Y: 2 + 50·100 = 5002 vertices.
    let px = DeformedSphereParams {
        rings: 70,
        segments: 100,
        ..Default::default()
    };
    let py = DeformedSphereParams {
        rings: 50,
        segments: 100,
        ..Default::default()
    };
    let (mesh_x, mesh_y) = (px.sphere(2, 5), py.sphere(6, 1));
    let mut opts = BasisOptions::default();
    opts.tol = 1e-8;
    let bx = compute_basis(&mesh_x, 60, &opts).expect("basis of X").0;
    let by = compute_basis(&mesh_y, 60, &opts).expect("basis of Y").0;
    // Ground truth Y → X by nearest position on the unit sphere direction.
    let dir = |p: [f64; 3]| {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / r, p[1] / r, p[2] / r]
    };
    let dx: Vec<[f64; 3]> = mesh_x.positions.iter().map(|&p| dir(p)).collect();
    let target: Vec<u32> = mesh_y
        .positions
        .iter()
        .map(|&p| {
            let q = dir(p);
            let mut best = (f64::INFINITY, 0u32);
            for (i, d) in dx.iter().enumerate() {
                let e = (d[0] - q[0]).powi(2) + (d[1] - q[1]).powi(2) + (d[2] - q[2]).powi(2);
                if e < best.0 {
                    best = (e, i as u32);
                }
            }
            best.1
        })
        .collect();
    let t = PointMap::new(target, mesh_x.n_vertices());
    let c = fmap_core::convert::pointwise_to_fmap(&t, &bx, 60, &by, 60, Par::Seq).expect("C");
    (bx, by, c)
}

fn bench(c: &mut Criterion) {
    let (bx, by, fmap) = bases();
    let params = ChangeOfBasisParams {
        search_columns: Some(40),
        ..Default::default()
    };
    let mut g = c.benchmark_group("change_of_basis");
    g.sample_size(10);
    g.bench_function("recover_from_fmap_5k_to_7k_k60_cols40_seq", |b| {
        b.iter(|| recover_from_fmap(&fmap, &bx, &by, &params).expect("recovery"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
