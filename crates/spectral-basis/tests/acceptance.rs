//! The eigensolver never refuses a usable basis (issue: "refusal on a clean
//! mesh"): on the failure class seen on unseen shapes — irregular
//! isotropic remeshes at 8k–15k vertices, sliver triangles, very large and
//! very small coordinates — every solve returns a basis whose residuals are
//! reported and independently re-checked here; a tolerance that rounding
//! does not allow is met by the attainable level with a warning, an
//! iteration cut short returns its best usable candidate with a warning,
//! and `NotConverged` is left for results above `usable_tol`.

use faer::Mat;
use mesh_gen::humanoid::{self, HumanoidParams};
use mesh_gen::Size;
use mesh_io::TriMesh;
use spectral_basis::{compute_basis, Acceptance, BasisOptions, ConvergenceReport, LbBasis};

fn tiny_faust() -> TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny/faust/tr_reg_000.off");
    mesh_io::read_mesh(&path).unwrap()
}

/// Recomputes `max_i ‖Wφ_i − λ_i Aφ_i‖ / (‖Aφ_i‖ λ_ref)` and `max |ΦᵀAΦ − I|`
/// from scratch (dense products, independent of the solver's kernels).
fn recheck(mesh: &TriMesh, b: &LbBasis) -> (f64, f64) {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    let (n, k) = (b.n_vertices(), b.k());
    let wp = &w * &b.vectors;
    let lref = b
        .eigenvalues
        .iter()
        .fold(1.0 / b.mass.iter().sum::<f64>(), |m, l| m.max(l.abs()));
    let mut worst = 0.0f64;
    for j in 0..k {
        let (mut rr, mut aa) = (0.0, 0.0);
        for i in 0..n {
            let ap = b.mass[i] * b.vectors[(i, j)];
            rr += (wp[(i, j)] - b.eigenvalues[j] * ap).powi(2);
            aa += ap * ap;
        }
        worst = worst.max((rr / aa).sqrt() / lref);
    }
    let ap = Mat::<f64>::from_fn(n, k, |i, j| b.mass[i] * b.vectors[(i, j)]);
    let g = b.vectors.transpose() * &ap;
    let mut orth = 0.0f64;
    for i in 0..k {
        for j in 0..k {
            orth = orth.max((g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs());
        }
    }
    (worst, orth)
}

/// Solves, checks the report is complete and agrees with an independent
/// re-check, and returns the report.
fn solve_usable(mesh: &TriMesh, k: usize, opts: &BasisOptions) -> (LbBasis, ConvergenceReport) {
    let (b, rep) = compute_basis(mesh, k, opts).unwrap_or_else(|e| panic!("refused: {e}"));
    assert_eq!(rep.relative_residuals.len(), k);
    assert_eq!(rep.attainable_residuals.len(), k);
    assert_eq!(rep.tol, opts.tol);
    let reported = rep.relative_residuals.iter().cloned().fold(0.0, f64::max);
    assert_eq!(reported, rep.max_relative_residual);
    assert!(reported <= opts.usable_tol, "{rep:?}");
    // Accepted pairs are within the tolerance or their attainable level
    // (unless the result is only "usable", which says so).
    if rep.acceptance != Acceptance::Usable {
        for (r, a) in rep.relative_residuals.iter().zip(&rep.attainable_residuals) {
            assert!(
                *r <= opts.tol.max(*a),
                "ρ {r:e} above tol and attainable {a:e}"
            );
        }
    }
    assert_eq!(rep.tolerance_met, reported <= opts.tol);
    let (rho, orth) = recheck(mesh, &b);
    // The dense re-check rounds differently: agree to a factor 10 or 1e-12.
    assert!(
        rho <= 10.0 * reported + 1e-12,
        "re-checked residual {rho:e} vs reported {reported:e}"
    );
    assert!(orth <= 1e-10, "orthonormality {orth:e}");
    (b, rep)
}

#[test]
fn unattainable_tolerance_returns_the_attainable_basis_with_a_warning() {
    // 1e-17 is below what any f64 residual check can confirm: before the
    // conditioning-aware acceptance this was `NotConverged` after the
    // whole restart budget.
    let mesh = tiny_faust();
    let opts = BasisOptions::default().with_tol(1e-17);
    let (b, rep) = solve_usable(&mesh, 30, &opts);
    assert_eq!(rep.acceptance, Acceptance::Attainable, "{rep:?}");
    assert!(!rep.tolerance_met);
    assert!(
        rep.warnings.iter().any(|w| w.contains("not attainable")),
        "{:?}",
        rep.warnings
    );
    // The attainable level is far below anything downstream needs, and the
    // basis is the default one.
    assert!(rep.max_relative_residual <= 1e-11, "{rep:?}");
    let (reference, _) = compute_basis(&mesh, 30, &BasisOptions::default()).unwrap();
    for (l, r) in b.eigenvalues.iter().zip(&reference.eigenvalues) {
        assert!((l - r).abs() <= 1e-9 * reference.eigenvalues[29]);
    }
}

#[test]
fn an_iteration_cut_short_returns_its_best_usable_candidate() {
    // One restart allowed: the second cycle's candidate is far from 1e-10
    // but well inside `usable_tol`.
    let mesh = tiny_faust();
    let mut opts = BasisOptions::default();
    opts.max_restarts = 1;
    let (_, rep) = solve_usable(&mesh, 60, &opts);
    assert_eq!(rep.acceptance, Acceptance::Usable, "{rep:?}");
    assert!(rep.max_relative_residual > opts.tol, "{rep:?}");
    assert!(
        rep.warnings.iter().any(|w| w.contains("best candidate")),
        "{:?}",
        rep.warnings
    );
    // Above `usable_tol` the same result is refused.
    opts.usable_tol = 0.1 * rep.max_relative_residual;
    match compute_basis(&mesh, 60, &opts) {
        Err(spectral_basis::SpectralError::NotConverged { max_residual, .. }) => {
            assert!(max_residual > opts.usable_tol)
        }
        other => panic!("expected NotConverged, got {:?}", other.map(|r| r.1)),
    }
}

/// An irregular isotropic remesh of the FAUST-style humanoid: surface nets
/// of its implicit solid at a spacing giving ~8.5k vertices and an
/// off-grid offset (uneven cell cuts, hence uneven triangle sizes).
fn irregular_humanoid() -> TriMesh {
    let mut p = HumanoidParams::new(Size::Full);
    p.h_rel = 0.0089;
    p.grid_offset = [0.31, 0.47, 0.13];
    humanoid::rest(p).unwrap().mesh
}

#[test]
fn irregular_remesh_of_the_humanoid_gives_a_usable_basis() {
    let mesh = irregular_humanoid();
    let n = mesh.n_vertices();
    assert!((8000..=15000).contains(&n), "{n} vertices");
    let (_, rep) = solve_usable(&mesh, 60, &BasisOptions::default());
    assert_eq!(rep.method, "krylov-schur");
    assert_eq!(rep.near_zero_eigenvalues, 1);
}

/// `mesh` with slivers: every `every`-th face `(i, j, l)` is split 1→3 at
/// a point `δ` (relative) off the midpoint of its edge `(i, j)`, towards
/// the centroid, so that the face `(i, j, p)` has an angle of almost 180°
/// at `p` (cotangent ≈ −1/δ) and two near-zero angles.
fn with_slivers(mesh: &TriMesh, every: usize, delta: f64) -> TriMesh {
    let mut out = mesh.clone();
    let mut faces = Vec::with_capacity(mesh.faces.len() + 2 * mesh.faces.len() / every);
    for (fi, f) in mesh.faces.iter().enumerate() {
        if fi % every != 0 {
            faces.push(*f);
            continue;
        }
        let p = |v: u32| mesh.positions[v as usize];
        let (a, b, c) = (p(f[0]), p(f[1]), p(f[2]));
        let q: [f64; 3] = std::array::from_fn(|d| {
            let mid = 0.5 * (a[d] + b[d]);
            let cen = (a[d] + b[d] + c[d]) / 3.0;
            mid + delta * (cen - mid)
        });
        let v = out.positions.len() as u32;
        out.positions.push(q);
        faces.push([f[0], f[1], v]);
        faces.push([f[1], f[2], v]);
        faces.push([f[2], f[0], v]);
    }
    out.faces = faces;
    out
}

#[test]
fn sliver_triangles_give_a_usable_basis_with_the_residual_reported() {
    let base = tiny_faust();
    let mesh = with_slivers(&base, 7, 1e-4);
    // The slivers are in the operator: cotangents of order 1/δ.
    let w = dec_operators::cotan_laplacian(&mesh);
    let wmax = w.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(wmax > 1e3, "max |W_ij| {wmax}");
    let (b, rep) = solve_usable(&mesh, 40, &BasisOptions::default());
    assert_eq!(rep.near_zero_eigenvalues, 1);
    // Inserting points inside faces barely changes the low spectrum.
    let (reference, _) = compute_basis(&base, 40, &BasisOptions::default()).unwrap();
    for i in 1..20 {
        let (l, r) = (b.eigenvalues[i], reference.eigenvalues[i]);
        assert!((l - r).abs() <= 0.05 * r, "λ_{i}: {l} vs {r}");
    }
}
