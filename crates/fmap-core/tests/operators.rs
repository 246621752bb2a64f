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

/// The batched operators on a curved, irregular surface: each column equals
/// its single-function call bit for bit (sequential and on two threads), the
/// face gradients equal `G f` of dec-operators' sparse gradient bit for bit,
/// and every operator equals an independent assembly through `G`:
/// `O_f = Φᵀ X`, `X[v, j] = Σ_{t ∋ v} |t|/3 ⟨n_t × ∇f|_t, (G Φ_j)|_t⟩`.
#[test]
fn batched_orientation_operators_equal_single_calls_and_a_gradient_assembly() {
    use faer::sparse::linalg::matmul::sparse_dense_matmul;
    use faer::{Accum, Par};
    use fmap_core::operators::orientation_operators;
    use rand::{Rng, SeedableRng};
    let mut mesh = mesh_gen::icosphere(2);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for p in &mut mesh.positions {
        let s = 1.0 + 0.2 * rng.random::<f64>();
        *p = [s * p[0], 0.7 * s * p[1], 1.3 * s * p[2]];
    }
    let (n, k, m) = (mesh.n_vertices(), 6, 3);
    let basis = LbBasis {
        eigenvalues: vec![0.0; k],
        vectors: Mat::from_fn(n, k, |_, _| rng.random::<f64>() - 0.5),
        mass: dec_operators::lumped_mass(&mesh),
    };
    let fs = Mat::<f64>::from_fn(n, m, |_, _| rng.random::<f64>() * 2.0 - 1.0);
    let g = dec_operators::gradient(&mesh);
    let mut gphi = Mat::<f64>::zeros(g.nrows(), k);
    sparse_dense_matmul(
        gphi.as_mut(),
        Accum::Replace,
        g.as_ref(),
        basis.vectors.as_ref(),
        1.0,
        Par::Seq,
    );
    let normals = dec_operators::face_normals(&mesh);
    let areas = dec_operators::face_areas(&mesh);
    let (asis, pres) = (GradientScaling::AsIs, OrientationSign::Preserving);
    let seq = orientation_operators(&mesh, &basis, k, fs.as_ref(), asis, pres, Par::Seq).unwrap();
    let two =
        orientation_operators(&mesh, &basis, k, fs.as_ref(), asis, pres, Par::rayon(2)).unwrap();
    assert_eq!((seq.len(), two.len()), (m, m));
    for c in 0..m {
        let f: Vec<f64> = fs.col(c).iter().copied().collect();
        let single = orientation_operator(&mesh, &basis, k, &f, asis, pres).unwrap();
        assert!(
            single == seq[c] && single == two[c],
            "column {c}: batch differs"
        );
        let grads = face_gradients(&mesh, &f).unwrap();
        let mut gf = Mat::<f64>::zeros(g.nrows(), 1);
        let fm = faer::MatRef::from_column_major_slice(&f, n, 1);
        sparse_dense_matmul(gf.as_mut(), Accum::Replace, g.as_ref(), fm, 1.0, Par::Seq);
        for (t, gt) in grads.iter().enumerate() {
            assert_eq!(
                *gt,
                [gf[(3 * t, 0)], gf[(3 * t + 1, 0)], gf[(3 * t + 2, 0)]]
            );
        }
        let mut x = Mat::<f64>::zeros(n, k);
        for (t, fc) in mesh.faces.iter().enumerate() {
            let [a, b] = [normals[t], grads[t]];
            let r = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            for j in 0..k {
                let d: f64 = (0..3).map(|e| r[e] * gphi[(3 * t + e, j)]).sum();
                for &v in fc {
                    x[(v as usize, j)] += areas[t] / 3.0 * d;
                }
            }
        }
        let want = basis.vectors.transpose() * &x;
        let scale = want.norm_max();
        assert!(scale > 0.1, "degenerate test operator");
        assert!(
            (&single - &want).norm_max() <= 1e-12 * scale,
            "column {c}: {} vs {scale}",
            (&single - &want).norm_max()
        );
    }
}
