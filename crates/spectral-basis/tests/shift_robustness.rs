//! A user-chosen shift close to 0 (`|σ| ≪ λ_k`, e.g. an absolute
//! `σ = −10⁻⁵` on a shape of area ~1.7) bounds by rounding how small the
//! Krylov residual estimates can get. The solver must still return the
//! same eigenpairs as with the default shift: by accepting a stalled cycle
//! on the true-residual check, or by re-solving with the default shift —
//! each with a warning — never with a `NotConverged` error or worse pairs.

use spectral_basis::{compute_basis, BasisOptions, ShiftRule};

fn fixture() -> mesh_io::TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/tiny/faust/tr_reg_000.off");
    mesh_io::read_mesh(&path).unwrap()
}

/// Solves with `σ = −10⁻⁵` and with the default shift; asserts the same
/// eigenvalues (relative 1e-8), the residual guarantee and the orthonormality,
/// and returns the warnings of the tiny-shift solve.
fn tiny_shift_agrees_with_default(k: usize) -> Vec<String> {
    let mesh = fixture();
    let opts = BasisOptions::default();
    let (reference, _) = compute_basis(&mesh, k, &opts).unwrap();
    let tiny = opts.with_shift(ShiftRule::Absolute(-1e-5));
    let (basis, report) = compute_basis(&mesh, k, &tiny).unwrap();
    assert!(report.max_relative_residual <= 1e-10, "{report:?}");
    assert!(report.orthonormality_error <= 1e-10, "{report:?}");
    let scale = reference.eigenvalues[k - 1];
    for (i, (l, r)) in basis
        .eigenvalues
        .iter()
        .zip(&reference.eigenvalues)
        .enumerate()
    {
        assert!((l - r).abs() <= 1e-8 * scale, "λ_{i}: {l} vs {r}");
    }
    report.warnings
}

#[test]
fn stalled_estimates_are_accepted_on_the_true_residuals() {
    // k = 30: θ_0/θ_k ≈ 2·10⁶, the estimates stall near 2e-13 (above the
    // 1e-14 Krylov tolerance); the polished vectors pass at 1e-10.
    let warnings = tiny_shift_agrees_with_default(30);
    assert!(
        warnings.iter().any(|w| w.contains("estimates stalled")),
        "{warnings:?}"
    );
    assert!(!warnings
        .iter()
        .any(|w| w.contains("re-solved with the default shift")));
}

#[test]
fn hopeless_shift_is_retried_with_the_default() {
    // k = 60: θ_0/θ_k ≈ 4·10⁶; a few pairs never pass the true-residual
    // check, the iteration gives up after the stall limit and re-solves
    // with the default (Weyl-scaled) shift.
    let warnings = tiny_shift_agrees_with_default(60);
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("re-solved with the default shift")),
        "{warnings:?}"
    );
}
