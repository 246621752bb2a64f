//! Every mass kind goes through `compute_basis` and gives the sphere
//! spectrum; the FEM basis is orthonormal for the full Galerkin mass.

use spectral_basis::{compute_basis, BasisOptions, MassKind};

#[test]
fn all_mass_kinds_approach_sphere_spectrum() {
    let sphere = mesh_gen::icosphere(3);
    let fem = dec_operators::fem_mass(&sphere).to_dense();
    for kind in [MassKind::Lumped, MassKind::Voronoi, MassKind::Fem] {
        let (b, rep) = compute_basis(&sphere, 9, &BasisOptions::default().with_mass(kind)).unwrap();
        assert_eq!(rep.near_zero_eigenvalues, 1, "{kind:?}");
        for (i, &l) in b.eigenvalues.iter().enumerate().skip(1) {
            let exact = if i < 4 { 2.0 } else { 6.0 };
            assert!((l - exact).abs() / exact < 0.03, "{kind:?}: λ_{i} = {l}");
        }
        if kind == MassKind::Fem {
            let g = b.vectors.transpose() * &fem * &b.vectors;
            for r in 0..9 {
                for c in 0..9 {
                    let want = if r == c { 1.0 } else { 0.0 };
                    assert!(
                        (g[(r, c)] - want).abs() < 1e-9,
                        "ΦᵀAΦ[{r},{c}] = {}",
                        g[(r, c)]
                    );
                }
            }
        }
    }
}
