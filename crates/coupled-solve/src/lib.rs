//! `coupled-solve`: bidirectional functional-map estimation with adjoint
//! regularisation (Huang & Ovsjanikov, SGP 2017, §5), the Coupled
//! Functional Maps baseline \[ERGB16\] and the standard one-directional
//! pipeline, behind one entry point [`estimate_pair`].
//!
//! # Direction convention
//! Shape 1 has descriptor coefficients `F` (`k₁ × d`) and eigenvalues `λ₁`,
//! shape 2 has `G` (`k₂ × d`), `λ₂`. `C₁₂ = C_{1,2} : L²(1) → L²(2)` is
//! `k₂ × k₁` (induced by a pointwise map `2 → 1`, `C₁₂F ≈ G`); `C₂₁` is
//! `k₁ × k₂`. (Paper: shape 1 = M, shape 2 = N, `C₁₂ = C_{M,N}`.)
//!
//! # Energies
//! All three methods minimise `E₁(C₁₂) + E₂(C₂₁)` plus a coupling:
//!
//! | method | coupling | solver |
//! |---|---|---|
//! | [`Method::Standard`] | none | exact, rowwise Cholesky |
//! | [`Method::Adjoint`] | `β‖C₁₂ − C₂₁ᵀ‖² + γ‖Δ₂C₁₂ − C₂₁ᵀΔ₁‖²` | exact (PCG to `tol`) |
//! | [`Method::Ergb16`] | `μ‖C₁₂C₂₁ − I‖²`, `CᵀC = I` | Riemannian trust region on O(k) × O(k) to `ergb16_grad_tol` (or Wen–Yin, Procrustes–MM) |
//!
//! with `E₁ = ‖C₁₂F − G‖² + α‖Δ₂C₁₂ − C₁₂Δ₁‖²`,
//! `E₂ = ‖C₂₁G − F‖² + α‖Δ₁C₂₁ − C₂₁Δ₂‖²`.
//!
//! # Weights
//! [`Weighting::ScaleFree`] (default) divides each spectrum by its largest
//! used eigenvalue (an area normalisation by Weyl's law) and multiplies all
//! weights by the descriptor scale `(‖F‖²/k₁ + ‖G‖²/k₂)/2`.
//! [`Params::paper`] is `(α, β, γ) = (0.01, 5000, 1.13)` raw;
//! [`Params::authors_code`] is `β = 500, γ = 4.54e-7` raw.
//!
//! # Scope
//! Estimation of reduced-basis maps from given spectral descriptors. Not for:
//! computing bases/descriptors (`spectral-basis`), pointwise conversion, ICP
//! and evaluation (`fmap-core`), adjoint algebra (`adjoint`).
//!
//! # Example
//! ```
//! use coupled_solve::{estimate_pair, Method, Params};
//! use faer::Mat;
//! // 6 basis functions, 10 descriptors; shape 2 = shape 1 with basis signs flipped.
//! let k = 6;
//! let f = Mat::from_fn(k, 10, |i, c| ((i * 7 + c * 3) % 11) as f64 - 5.0);
//! let sign = |i: usize| if i % 2 == 0 { 1.0 } else { -1.0 };
//! let g = Mat::from_fn(k, 10, |i, c| sign(i) * f[(i, c)]);
//! let lambda: Vec<f64> = (0..k).map(|i| i as f64).collect();
//! let (c12, c21, report) =
//!     estimate_pair(f.as_ref(), g.as_ref(), &lambda, &lambda, &Params::default()).unwrap();
//! assert!(report.relative_residual <= 1e-10);
//! // the exact map diag(±1) is recovered in both directions
//! for i in 0..k {
//!     assert!((c12.c[(i, i)] - sign(i)).abs() < 1e-6);
//!     assert!((c21.c[(i, i)] - sign(i)).abs() < 1e-6);
//! }
//! assert_eq!(report.method, Method::Adjoint);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]
// Dense kernels index several arrays with the same (i, j); iterator chains
// would obscure the formulas.
#![allow(clippy::needless_range_loop)]

pub mod coupled;
pub mod dense_reference;
pub mod ergb16;
pub mod error;
pub mod joint;
pub mod params;
pub mod pipeline;
pub mod problem;
pub mod standard;

pub use coupled::{adjoint_energy, solve_adjoint_coupled, AdjointSystem, SolveInfo};
pub use dense_reference::solve_adjoint_dense;
pub use ergb16::{ergb16_energy, solve_ergb16, Ergb16Output};
pub use error::CoupledError;
pub use joint::{
    joint_energy, match_shapes_adjoint, solve_adjoint_fit, solve_adjoint_fits, AdjointFit,
    AdjointFitOptions,
};
pub use params::{Effective, Ergb16Solver, Method, Params, Weighting, Weights};
pub use pipeline::{estimate_pair, PairReport};
pub use problem::PairData;
pub use standard::solve_one_direction;
