//! ZoomOut 20 → 60 on a generated mesh (dense basis of a deformed icosphere).

use criterion::{criterion_group, criterion_main, Criterion};
use faer::{Mat, Par};
use fmap_core::convert::pointwise_to_fmap;
use fmap_core::refine::{zoomout_refine, ZoomOutOptions};
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;

fn deformed(mesh: &TriMesh, amp: f64) -> TriMesh {
    let positions = mesh
        .positions
        .iter()
        .map(|p| {
            let s = 1.0 + amp * (2.0 * p[0]).sin() * (1.5 * p[1]).cos() + 0.5 * amp * p[2];
            [p[0] * s * 1.1, p[1] * s, p[2] * s * 0.9]
        })
        .collect();
    TriMesh::new(positions, mesh.faces.clone())
}

fn basis(mesh: &TriMesh, k: usize) -> spectral_basis::LbBasis {
    let w: Mat<f64> = dec_operators::cotan_laplacian(mesh).to_dense();
    spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(mesh), k)
}

fn bench(c: &mut Criterion) {
    let x = mesh_gen::icosphere(4); // 2562 vertices
    let y = deformed(&x, 0.1);
    let (bx, by) = (basis(&x, 60), basis(&y, 60));
    let n = x.n_vertices();
    let c0 = pointwise_to_fmap(&PointMap::identity(n), &bx, 20, &by, 20, Par::Seq).unwrap();
    let c0 = FunctionalMap::new(c0.c);
    let mut g = c.benchmark_group("zoomout");
    g.sample_size(10);
    g.bench_function("full_20_to_60_step1_n2562", |b| {
        b.iter(|| zoomout_refine(&c0, &bx, &by, &ZoomOutOptions::to_size(60, 1)).unwrap())
    });
    let samples: Vec<u32> = (0..n as u32).step_by(3).collect();
    let mut o = ZoomOutOptions::to_size(60, 1);
    o.samples_x = Some(samples.clone());
    o.samples_y = Some(samples);
    g.bench_function("sampled854_20_to_60_step1_n2562", |b| {
        b.iter(|| zoomout_refine(&c0, &bx, &by, &o).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
