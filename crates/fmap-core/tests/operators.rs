//! `face_gradients` and `orientation_operator` against closed forms on a
//! flat grid (both are built on dec-operators' gradient).

use faer::Mat;
use fmap_core::operators::{
    face_gradients, orientation_operator, GradientScaling, OrientationSign,
};
use fmap_core::FmapError;
use spectral_basis::LbBasis;

#[test]
fn face_gradients_are_exact_on_a_linear_function() {
    let mesh = mesh_gen::grid(6, 4, 2.0, 1.5);
    let f: Vec<f64> = mesh
        .positions
        .iter()
        .map(|p| 2.0 * p[0] - 3.0 * p[1] + 1.0)
        .collect();
    let g = face_gradients(&mesh, &f).unwrap();
    assert_eq!(g.len(), mesh.n_faces());
    for gt in &g {
        for (d, want) in [2.0, -3.0, 0.0].into_iter().enumerate() {
            assert!((gt[d] - want).abs() < 1e-12, "{gt:?}");
        }
    }
    let mut degenerate = mesh.clone();
    degenerate.faces.push([0, 1, 0]);
    let f0 = vec![0.0; degenerate.n_vertices()];
    assert!(matches!(
        face_gradients(&degenerate, &f0),
        Err(FmapError::DegenerateMesh { .. })
    ));
}

/// On the plane `z = 0` (normals +z) with `Φ = [1, x, y]` and
/// `f = α x + β y`: `n × ∇f = (−β, α, 0)`, so
/// `O_f[i, j] = ⟨n × ∇f, ∇Φ_j⟩ Σ_v Φ_i(v) A_v = ⟨n × ∇f, ∇Φ_j⟩ ∫ Φ_i` (the
/// lumped mass integrates linear functions exactly): column 0 is zero,
/// column `x` is `−β (|Ω|, ∫x, ∫y)` and column `y` is `α (|Ω|, ∫x, ∫y)`.
#[test]
fn orientation_operator_matches_the_closed_form_on_a_plane() {
    let (a, b) = (2.0, 1.5);
    let mesh = mesh_gen::grid(6, 4, a, b);
    let n = mesh.n_vertices();
    let p = &mesh.positions;
    let basis = LbBasis {
        eigenvalues: vec![0.0; 3],
        vectors: Mat::from_fn(n, 3, |i, j| [1.0, p[i][0], p[i][1]][j]),
        mass: dec_operators::lumped_mass(&mesh),
    };
    let integrals = [a * b, a * a * b / 2.0, a * b * b / 2.0];
    let f: Vec<f64> = p.iter().map(|q| 2.0 * q[0] + q[1] + 0.5).collect();
    let unit = 1.0 / 5f64.sqrt(); // 1 / |∇f|
    for (scaling, c) in [(GradientScaling::AsIs, 1.0), (GradientScaling::Unit, unit)] {
        for (sign, s) in [
            (OrientationSign::Preserving, 1.0),
            (OrientationSign::Reversing, -1.0),
        ] {
            let o = orientation_operator(&mesh, &basis, 3, &f, scaling, sign).unwrap();
            for i in 0..3 {
                for j in 0..3 {
                    let rotated = [0.0, -1.0, 2.0][j]; // ⟨n × ∇f, ∇Φ_j⟩ / c
                    let want = s * c * rotated * integrals[i];
                    assert!(
                        (o[(i, j)] - want).abs() < 1e-12,
                        "{scaling:?} {sign:?} O[{i},{j}] = {} want {want}",
                        o[(i, j)]
                    );
                }
            }
        }
    }
}
