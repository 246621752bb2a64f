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

/// Solves with the absolute shift `sigma` and with the default shift;
/// asserts the same eigenvalues (relative 1e-8), the residual guarantee and
/// the orthonormality, and returns the report of the tiny-shift solve.
fn tiny_shift_agrees_with_default(k: usize, sigma: f64) -> spectral_basis::ConvergenceReport {
    let mesh = fixture();
    let opts = BasisOptions::default();
    let (reference, _) = compute_basis(&mesh, k, &opts).unwrap();
    let tiny = opts.with_shift(ShiftRule::Absolute(sigma));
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
    report
}

/// Whether some warning contains one of `needles`.
fn warns(warnings: &[String], needles: &[&str]) -> bool {
    warnings
        .iter()
        .any(|w| needles.iter().any(|n| w.contains(n)))
}

const STALLED: &str = "estimates stalled";
const RESOLVED: &str = "re-solved with the default shift";

#[test]
fn stalled_estimates_are_accepted_on_the_true_residuals() {
    // σ = −1e-5, k = 30: θ_0/θ_k ≈ 2·10⁶, the estimates stall near 2e-13
    // (20× above the 1e-14 Krylov tolerance); the polished vectors pass at
    // 1e-10.
    let warnings = tiny_shift_agrees_with_default(30, -1e-5).warnings;
    assert!(warns(&warnings, &[STALLED]), "{warnings:?}");
    assert!(!warns(&warnings, &[RESOLVED]), "{warnings:?}");
}

#[test]
fn hopeless_shift_is_retried_with_the_default() {
    // σ = −1e-9: θ_0/θ_k ≈ 4·10¹⁰, one of 60 pairs ever converges; the
    // iteration gives up after the stall limit (not after `max_restarts`
    // cycles, ~1 200 block steps) and re-solves with the default
    // (Weyl-scaled) shift.
    let report = tiny_shift_agrees_with_default(60, -1e-9);
    assert!(
        warns(&report.warnings, &[RESOLVED]),
        "{:?}",
        report.warnings
    );
    assert!(report.iterations < 400, "{} block steps", report.iterations);
    // σ = −1e-5 at k = 60 sits between the two regimes (here: a stalled
    // candidate is rejected, five pairs above the true-residual tolerance,
    // then the re-solve); either warning is a correct outcome.
    let report = tiny_shift_agrees_with_default(60, -1e-5);
    assert!(
        warns(&report.warnings, &[RESOLVED, "stalled"]),
        "{:?}",
        report.warnings
    );
}
