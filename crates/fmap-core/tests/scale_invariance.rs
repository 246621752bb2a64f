//! Scale and translation invariance of the whole default pipeline
//! (`match_shapes` on bases from `spectral_basis::compute_basis`): scaling
//! either input uniformly by 1e-6 … 1e6, or translating it, must give the
//! same pointwise map. The basis part holds because it is solved on the
//! area-normalised pencil (λ/s², φ/s); the map because the pipeline runs on
//! unit-area copies of its inputs. Without that normalisation, X·1e-6 left
//! 1 of 1380 vertices with the same image.

use fmap_core::pipeline::{match_shapes, PipelineOptions};
use mesh_io::TriMesh;
use spectral_basis::{compute_basis, BasisOptions};

fn tiny(name: &str) -> TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../fixtures/tiny/faust/{name}.off"));
    mesh_io::read_mesh(&path).unwrap()
}

fn transformed(mesh: &TriMesh, s: f64, t: [f64; 3]) -> TriMesh {
    let mut m = mesh.clone();
    for p in &mut m.positions {
        for d in 0..3 {
            p[d] = s * p[d] + t[d];
        }
    }
    m
}

fn pipeline_map(x: &TriMesh, y: &TriMesh) -> Vec<u32> {
    let k = 30;
    let (bx, _) = compute_basis(x, k, &BasisOptions::default()).unwrap();
    let (by, _) = compute_basis(y, k, &BasisOptions::default()).unwrap();
    let mut o = PipelineOptions::default();
    o.descriptors.k_descr = k;
    o.k_init = 15;
    o.k_final = k;
    o.zoomout_samples = Some(300);
    match_shapes(x, &bx, y, &by, &o).unwrap().point_map.target
}

#[test]
fn pointwise_map_is_unchanged_by_scaling_or_translating_either_input() {
    let (x, y) = (tiny("tr_reg_000"), tiny("tr_reg_001"));
    let reference = pipeline_map(&x, &y);
    let n = reference.len();
    let cases = [
        ("X·1e-6", transformed(&x, 1e-6, [0.0; 3]), y.clone()),
        ("Y·1e6", x.clone(), transformed(&y, 1e6, [0.0; 3])),
        ("X·1e-2", transformed(&x, 1e-2, [0.0; 3]), y.clone()),
        ("Y·1e5", x.clone(), transformed(&y, 1e5, [0.0; 3])),
        ("X+t", transformed(&x, 1.0, [5.0, -3.0, 2.0]), y.clone()),
    ];
    for (what, xs, ys) in cases {
        let m = pipeline_map(&xs, &ys);
        let same = m.iter().zip(&reference).filter(|(a, b)| a == b).count();
        // Rounding of the scaled coordinates may flip a few nearest-
        // neighbour ties; the map is otherwise identical.
        assert!(
            same as f64 >= 0.995 * n as f64,
            "{what}: {same}/{n} identical"
        );
    }
}
