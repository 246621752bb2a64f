//! Speed of the renderer (10k-vertex mesh, 512 × 512). Run:
//! `cargo bench -p viz --bench render`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // ~7k vertices: icosphere level 5 has 10 242; level 4 + 1 subdivision of a
    // grid is not available, so use level 5 (an upper bound for 7k).
    let mesh = mesh_gen::icosphere(5);
    let field: Vec<f64> = mesh.positions.iter().map(|p| p[0] * p[1]).collect();
    c.bench_function("render_10k_vertices_512", |b| {
        b.iter(|| {
            black_box(viz::render::render_mesh(&mesh, Some(&field), &Default::default()).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
