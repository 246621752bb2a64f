//! pointwise ↔ functional conversions.
mod common;

use common::{deformed, dense_basis, permuted};
use faer::{Mat, Par};
use fmap_core::convert::{fmap_to_pointwise, pointwise_to_fmap, pointwise_to_fmap_lstsq, Recovery};
use fmap_core::{FmapError, PointMap};

#[test]
fn random_permutation_recovered_exactly_at_full_rank() {
    let x = mesh_gen::icosphere(1); // 42 vertices
    let n = x.n_vertices();
    let (y, perm) = permuted(&x, 42);
    let bx = dense_basis(&x, n);
    let by = dense_basis(&y, n);
    let t = PointMap::new(perm.clone(), n);
    let c = pointwise_to_fmap(&t, &bx, n, &by, n, Par::Seq).unwrap();
    // Full rank: C is orthogonal (same areas).
    let ctc = c.c.transpose() * &c.c;
    assert!(common::max_abs_diff(&ctc, &Mat::identity(n, n)) < 1e-9);
    for rec in [Recovery::Spectral, Recovery::Dirac, Recovery::Adjoint] {
        let back = fmap_to_pointwise(&c, &bx, &by, rec, Par::Seq).unwrap();
        assert_eq!(back.target, perm, "{rec:?}");
    }
}

#[test]
fn dirac_recovery_is_exact_at_full_rank_on_deformed_copy() {
    // At full rank Φ_X Φ_Xᵀ = A_X⁻¹, so rows of A_X Φ_X Cᵀ equal rows of
    // A_Y Φ_Y exactly for the identity map: Dirac recovery is exact even
    // though the areas differ.
    let x = mesh_gen::icosphere(2);
    let n = x.n_vertices();
    let y = deformed(&x, 0.2);
    let (bx, by) = (dense_basis(&x, n), dense_basis(&y, n));
    let c = pointwise_to_fmap(&PointMap::identity(n), &bx, n, &by, n, Par::Seq).unwrap();
    let back = fmap_to_pointwise(&c, &bx, &by, Recovery::Dirac, Par::Seq).unwrap();
    assert_eq!(back, PointMap::identity(n));
}

#[test]
fn ground_truth_fmap_converts_back_to_identity_on_deformed_copy() {
    let x = mesh_gen::icosphere(3); // 642 vertices
    let y = deformed(&x, 0.1);
    let k = 60;
    let (bx, by) = (dense_basis(&x, k), dense_basis(&y, k));
    let n = x.n_vertices();
    let c = pointwise_to_fmap(&PointMap::identity(n), &bx, k, &by, k, Par::Seq).unwrap();
    for rec in [Recovery::Spectral, Recovery::Dirac] {
        let back = fmap_to_pointwise(&c, &bx, &by, rec, Par::Seq).unwrap();
        let wrong = back
            .target
            .iter()
            .enumerate()
            .filter(|(i, &t)| *i as u32 != t)
            .count();
        assert_eq!(
            wrong, 0,
            "{rec:?}: {wrong} of {n} vertices mapped elsewhere"
        );
    }
}

#[test]
fn seq_and_parallel_conversions_agree() {
    let x = mesh_gen::icosphere(3);
    let y = deformed(&x, 0.1);
    let k = 30;
    let (bx, by) = (dense_basis(&x, k), dense_basis(&y, k));
    let t = PointMap::identity(x.n_vertices());
    let c1 = pointwise_to_fmap(&t, &bx, k, &by, k, Par::Seq).unwrap();
    let c2 = pointwise_to_fmap(&t, &bx, k, &by, k, Par::rayon(2)).unwrap();
    assert!(common::max_abs_diff(&c1.c, &c2.c) < 1e-12);
    let p1 = fmap_to_pointwise(&c1, &bx, &by, Recovery::Spectral, Par::Seq).unwrap();
    let p2 = fmap_to_pointwise(&c1, &bx, &by, Recovery::Spectral, Par::rayon(2)).unwrap();
    assert_eq!(p1, p2);
}

#[test]
fn lstsq_variant_matches_area_weighted_when_map_is_in_span() {
    // A permuted copy maps each eigenspace onto itself; cut k at a spectral gap.
    let x = mesh_gen::icosphere(2);
    let n = x.n_vertices();
    let (y, perm) = permuted(&x, 7);
    let bx = dense_basis(&x, 40);
    let by = dense_basis(&y, 40);
    let k = (10..39)
        .find(|&k| bx.eigenvalues[k] - bx.eigenvalues[k - 1] > 1e-3 * bx.eigenvalues[k])
        .unwrap();
    let t = PointMap::new(perm.clone(), n);
    let c_area = pointwise_to_fmap(&t, &bx, k, &by, k, Par::Seq).unwrap();
    // Every third vertex of Y as the sample set.
    let samples: Vec<u32> = (0..n as u32).step_by(3).collect();
    let targets: Vec<u32> = samples.iter().map(|&s| perm[s as usize]).collect();
    let c_ls = pointwise_to_fmap_lstsq(&samples, &targets, &bx, k, &by, k).unwrap();
    assert!(common::max_abs_diff(&c_area.c, &c_ls.c) < 1e-8, "k = {k}");
}

#[test]
fn conversion_errors_are_typed() {
    let x = mesh_gen::icosphere(1);
    let bx = dense_basis(&x, 10);
    let wrong = PointMap::identity(5);
    assert!(matches!(
        pointwise_to_fmap(&wrong, &bx, 10, &bx, 10, Par::Seq),
        Err(FmapError::SizeMismatch { .. })
    ));
    assert!(matches!(
        pointwise_to_fmap_lstsq(&[0, 1], &[0, 1], &bx, 10, &bx, 10),
        Err(FmapError::TooFewSamples { needed: 10, got: 2 })
    ));
    assert!(matches!(
        pointwise_to_fmap_lstsq(&[0, 99], &[0, 1], &bx, 1, &bx, 1),
        Err(FmapError::IndexOutOfRange { .. })
    ));
    let mut c = fmap_core::FunctionalMap::new(Mat::zeros(3, 3));
    c.c[(1, 1)] = f64::NAN;
    assert!(matches!(
        fmap_to_pointwise(&c, &bx, &bx, Recovery::Spectral, Par::Seq),
        Err(FmapError::NonFinite { .. })
    ));
}

#[test]
fn adjoint_recovery_is_the_nearest_row_of_phi_x_to_phi_y_c() {
    // Recovery::Adjoint against its definition (brute force over all rows,
    // lowest index on ties) for a non-orthogonal, rectangular C, where it
    // differs from Recovery::Spectral; and equal to Spectral for an
    // orthogonal C (‖Φ_Y[y] C − Φ_X[x]‖ = ‖Φ_Y[y] − Φ_X[x] Cᵀ‖ then).
    let x = mesh_gen::icosphere(2);
    let y = deformed(&x, 0.15);
    let (kx, ky) = (12, 9);
    let (bx, by) = (dense_basis(&x, kx), dense_basis(&y, ky));
    let mut state = 7u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let c = Mat::from_fn(ky, kx, |i, j| if i == j { 1.0 } else { 0.0 } + 0.6 * rnd());
    let fm = fmap_core::FunctionalMap::new(c.clone());
    let got = fmap_to_pointwise(&fm, &bx, &by, Recovery::Adjoint, Par::Seq).unwrap();
    let (px, py) = (bx.truncated(kx), by.truncated(ky));
    let q = py * &c;
    let want: Vec<u32> = (0..y.n_vertices())
        .map(|i| {
            let d = |j: usize| {
                (0..kx)
                    .map(|k| (q[(i, k)] - px[(j, k)]).powi(2))
                    .sum::<f64>()
            };
            (0..x.n_vertices())
                .min_by(|&a, &b| d(a).total_cmp(&d(b)))
                .unwrap() as u32
        })
        .collect();
    let agree = got.target.iter().zip(&want).filter(|(a, b)| a == b).count();
    // The GEMM form of the distances may order near-ties differently.
    assert!(agree >= y.n_vertices() - 2, "{agree} of {}", y.n_vertices());
    let spectral = fmap_to_pointwise(&fm, &bx, &by, Recovery::Spectral, Par::Seq).unwrap();
    let differ = spectral
        .target
        .iter()
        .zip(&got.target)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differ > y.n_vertices() / 10,
        "only {differ} differ from Spectral"
    );
    // Orthogonal square C (a rotation of the leading block): both agree.
    let k = 9;
    let (bx, by) = (dense_basis(&x, k), dense_basis(&y, k));
    let q = faer::Mat::from_fn(k, k, |i, j| if i == j { 1.0 } else { 0.0 } + 0.3 * rnd()).qr();
    let rot = fmap_core::FunctionalMap::new(q.compute_Q());
    let a = fmap_to_pointwise(&rot, &bx, &by, Recovery::Adjoint, Par::Seq).unwrap();
    let s = fmap_to_pointwise(&rot, &bx, &by, Recovery::Spectral, Par::Seq).unwrap();
    let same = a
        .target
        .iter()
        .zip(&s.target)
        .filter(|(p, q)| p == q)
        .count();
    assert!(same >= x.n_vertices() - 2, "{same} of {}", x.n_vertices());
}
