//! `coupled-solve`: bidirectional functional-map estimation with adjoint
//! regularisation (Huang & Ovsjanikov, SGP 2017, §5), the Coupled
//! Functional Maps baseline \[ERGB16\] and the standard one-directional
//! estimate.
//!
//! # Direction convention
//! X carries descriptor coefficients `F` (`k_X × d`) and eigenvalues `λ_X`,
//! Y carries `G` (`k_Y × d`), `λ_Y`. `C_{X,Y} : L²(X) → L²(Y)` is
//! `k_Y × k_X` (induced by a pointwise map `T : Y → X`, `C_{X,Y}F ≈ G`);
//! `C_{Y,X}` is `k_X × k_Y`. (Paper: X = M, Y = N, `C_{X,Y} = C_{M,N}`.)
//!
//! # One problem, two backends
//! The paper's §5 is one problem type, [`CoupledProblem`]: two
//! one-directional fmap-core energies `E_f(C_{X,Y})`, `E_r(C_{Y,X})` plus
//! the adjoint coupling `½β‖C_{X,Y} − C_{Y,X}ᵀ‖² +
//! ½γ‖Λ_Y C_{X,Y} − C_{Y,X}ᵀΛ_X‖²` ([`Coupling`]). It is built either from
//! raw descriptors ([`CoupledProblem::from_pair`], the paper's protocols) or
//! from fmap-core problems with operator terms ([`CoupledProblem::new`], the
//! matching pipeline's fit), and solved by [`solve_coupled`] with a
//! [`Backend`]: the Kronecker-preconditioned CG ([`pcg`], structured problems,
//! any `k`) or the dense Cholesky ([`dense`], any problem, `k ≲ 80`; the CG's
//! test oracle).
//!
//! Entry points:
//! - [`estimate_pair`] (and [`estimate_from_bases`]): the three methods on
//!   raw descriptors, with the weights of [`Params`];
//! - [`solve_adjoint_fit`] / [`match_shapes_adjoint`]: the coupled fit on
//!   fmap-core problems and fmap-core's matching pipeline started from it
//!   (what `adjmap match` runs by default).
//!
//! # Energies of [`estimate_pair`]
//! All three methods minimise `E₁(C_{X,Y}) + E₂(C_{Y,X})` plus a coupling:
//!
//! | method | coupling | solver |
//! |---|---|---|
//! | [`Method::Standard`] | none | exact, fmap-core's row-wise Cholesky |
//! | [`Method::Adjoint`] | `β‖C_{X,Y} − C_{Y,X}ᵀ‖² + γ‖Δ_Y C_{X,Y} − C_{Y,X}ᵀΔ_X‖²` | exact (CG backend to `tol`) |
//! | [`Method::Ergb16`] | `μ‖C_{X,Y}C_{Y,X} − I‖²`, `CᵀC = I` | Riemannian trust region on O(k) × O(k) to `ergb16_grad_tol` (or Wen–Yin, Procrustes–MM) |
//!
//! with `E₁ = ‖C_{X,Y}F − G‖² + α‖Δ_Y C_{X,Y} − C_{X,Y}Δ_X‖²`,
//! `E₂ = ‖C_{Y,X}G − F‖² + α‖Δ_X C_{Y,X} − C_{Y,X}Δ_Y‖²`
//! (`E₁ + E₂ + E₃ = 2E` of [`CoupledProblem::from_pair`]).
//!
//! # Weights
//! Presets of [`Params`]: the default ([`Weighting::DescriptorScaled`])
//! divides each spectrum by its largest used eigenvalue (an area
//! normalisation by Weyl's law) and multiplies all weights by the descriptor
//! scale `(‖F‖²/k_X + ‖G‖²/k_Y)/2`; [`Params::paper`] is
//! `(α, β, γ) = (0.01, 5000, 1.13)` raw; [`Params::authors_code`] is
//! `β = 500, γ = 4.54e-7` raw. The pipeline's fit takes fmap-core's
//! normalisation ([`fmap_core::estimate::WeightPreset`]) and the coupling
//! settings of [`joint::default_fits`]. Both paths' coupling weights are one
//! type, [`Coupling`] ([`Weights::coupling`] for the presets).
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
//! // 6 basis functions, 10 descriptors; Y = X with basis signs flipped.
//! let k = 6;
//! let f = Mat::from_fn(k, 10, |i, c| ((i * 7 + c * 3) % 11) as f64 - 5.0);
//! let sign = |i: usize| if i % 2 == 0 { 1.0 } else { -1.0 };
//! let g = Mat::from_fn(k, 10, |i, c| sign(i) * f[(i, c)]);
//! let lambda: Vec<f64> = (0..k).map(|i| i as f64).collect();
//! let (c_xy, c_yx, report) =
//!     estimate_pair(f.as_ref(), g.as_ref(), &lambda, &lambda, &Params::default()).unwrap();
//! assert!(report.relative_residual <= 1e-10);
//! // the exact map diag(±1) is recovered in both directions
//! for i in 0..k {
//!     assert!((c_xy.c[(i, i)] - sign(i)).abs() < 1e-6);
//!     assert!((c_yx.c[(i, i)] - sign(i)).abs() < 1e-6);
//! }
//! assert_eq!(report.method, Method::Adjoint);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]
// Dense kernels index several arrays with the same (i, j); iterator chains
// would obscure the formulas.
#![allow(clippy::needless_range_loop)]

pub mod dense;
pub mod ergb16;
pub mod error;
pub mod joint;
pub mod params;
pub mod pcg;
pub mod pipeline;
pub mod problem;
pub mod solve;

pub use dense::{DenseSystem, MAX_DENSE_UNKNOWNS};
pub use ergb16::{ergb16_energy, solve_ergb16, Ergb16Output};
pub use error::CoupledError;
pub use joint::{
    joint_energy, match_shapes_adjoint, solve_adjoint_fit, solve_adjoint_fits, AdjointFit,
};
pub use params::{Effective, Ergb16Solver, Method, Params, Weighting, Weights};
pub use pcg::PcgSystem;
pub use pipeline::{
    adjoint_energy, estimate_from_bases, estimate_pair, pair_descriptors, PairReport,
};
pub use problem::{CoupledProblem, Coupling, PairData};
pub use solve::{solve_coupled, Backend, CoupledSolution, SolveOptions};
