//! Same input and options → bitwise the same basis.

mod common;
use common::bumpy_sphere;
use faer::Par;
use spectral_basis::{compute_basis, BasisOptions};

fn bits(m: &faer::Mat<f64>) -> Vec<u64> {
    (0..m.ncols())
        .flat_map(|j| {
            m.col_as_slice(j)
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn two_runs_are_bitwise_equal() {
    let mesh = bumpy_sphere(3, 0.1);
    let opts = BasisOptions::default();
    let (a, _) = compute_basis(&mesh, 20, &opts).unwrap();
    let (b, _) = compute_basis(&mesh, 20, &opts).unwrap();
    assert_eq!(bits(&a.vectors), bits(&b.vectors));
    assert_eq!(
        a.eigenvalues
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>(),
        b.eigenvalues
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    );
}

#[test]
fn parallel_matches_sequential_to_rounding() {
    let mesh = bumpy_sphere(3, 0.1);
    let seq = BasisOptions::default();
    let mut par = BasisOptions::default();
    par.par = Par::rayon(2);
    let (a, _) = compute_basis(&mesh, 20, &seq).unwrap();
    let (b, _) = compute_basis(&mesh, 20, &par).unwrap();
    for j in 0..20 {
        assert!((a.eigenvalues[j] - b.eigenvalues[j]).abs() < 1e-9 * a.eigenvalues[19]);
        // simple eigenvalues on the bumpy sphere + sign rule: same vectors
        let d = (0..mesh.n_vertices())
            .map(|i| (a.vectors[(i, j)] - b.vectors[(i, j)]).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-6, "vector {j} differs by {d}");
    }
}
