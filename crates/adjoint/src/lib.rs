//! `adjoint`: adjoint operators of functional maps (Huang & Ovsjanikov,
//! SGP 2017, §§3–4), the area-corrected adjoint (Prop. 3.2) and
//! area-preservation / conformality diagnostics.
//!
//! # Direction convention
//! `C = C_{X,Y} : L²(X) → L²(Y)` is a `k_Y × k_X` matrix induced by a
//! pointwise map `T : Y → X`. Its adjoint with respect to inner-product
//! (Gram) matrices `H_X` (`k_X × k_X`) and `H_Y` (`k_Y × k_Y`) is
//!
//! `X = X_{Y,X} = H_X⁻¹ Cᵀ H_Y` (`k_X × k_Y`, `L²(Y) → L²(X)`),
//!
//! the unique matrix with `⟨X g, f⟩_{H_X} = ⟨g, C f⟩_{H_Y}` for all `f, g`
//! (Theorem 3.1 / eq. 6–7; the paper's `N` is our X, its `M` our Y). It maps
//! functions in the direction of `T`, like the inverse map `C_{Y,X}`, and
//! equals it iff `T` is area-preserving (area inner product) or conformal
//! (conformal inner product), Prop. 3.1.
//!
//! | inner product | Gram in basis `B` | LB-basis form (eq. 10) | function |
//! |---|---|---|---|
//! | area `∫fg` | `Bᵀ A B` | `X^A = Cᵀ` | [`area_adjoint`], [`area_adjoint_lb`] |
//! | conformal `∫∇f·∇g` | `Bᵀ W B` (PSD) | `X^C = Δ_X⁺ Cᵀ Δ_Y` | [`conformal_adjoint`], [`conformal_adjoint_lb`] |
//! | custom SPD / PSD | given | — | [`adjoint_spd`], [`adjoint_psd`] |
//!
//! Pseudo-inverses zero eigenvalues `|μ| ≤ rel_tol·max|μ|`
//! ([`PINV_REL_TOL`] = 1e-8).
//!
//! # Scope
//! Dense `k × k` algebra on reduced bases (k up to a few hundred) plus the
//! Gram matrices of a basis on a mesh. Not for: estimating maps (see
//! `fmap-core`, `coupled-solve`), pointwise recovery (`pointwise`), cycle
//! consistency (`consistency`).
//!
//! # Example
//! ```
//! use adjoint::{adjoint_spd, InnerProduct};
//! use faer::Mat;
//! // C_{X,Y}: k_X = 2 -> k_Y = 3, and SPD inner products on both sides.
//! let c = Mat::from_fn(3, 2, |i, j| (i + 2 * j) as f64 - 1.0);
//! let h_x = Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 0.5 });
//! let h_y = Mat::from_fn(3, 3, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 });
//! let x = adjoint_spd(c.as_ref(), h_x.as_ref(), h_y.as_ref(), InnerProduct::Custom).unwrap();
//! assert_eq!((x.k_to(), x.k_from()), (2, 3)); // k_X × k_Y
//! // defining identity <X g, f>_{H_X} = <g, C f>_{H_Y}
//! let f = Mat::from_fn(2, 1, |i, _| 1.0 - i as f64 * 3.0);
//! let g = Mat::from_fn(3, 1, |i, _| 0.5 + i as f64);
//! let lhs = (x.apply(g.as_ref()).transpose() * &h_x * &f)[(0, 0)];
//! let rhs = (g.transpose() * &h_y * (&c * &f))[(0, 0)];
//! assert!((lhs - rhs).abs() < 1e-12 * rhs.abs().max(1.0));
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]
// Dense kernels index several arrays with the same (i, j); iterator chains
// would obscure the formulas.
#![allow(clippy::needless_range_loop)]

pub mod adjoint_map;
pub mod area_correction;
pub mod basis_adjoint;
mod check;
pub mod diagnostics;
pub mod error;
pub mod inner_product;
pub mod pseudo_inverse;

pub use adjoint_map::{adjoint_psd, adjoint_spd, area_adjoint_lb, conformal_adjoint_lb, Adjoint};
pub use area_correction::{area_corrected_adjoint, kappa, kappa_coefficients};
pub use basis_adjoint::{area_adjoint, conformal_adjoint};
pub use diagnostics::{adjoint_diagnostics, AdjointDiagnostics};
pub use error::AdjointError;
pub use inner_product::{area_gram, conformal_gram, InnerProduct};
pub use pseudo_inverse::{diag_pseudo_inverse, psd_pseudo_inverse, PINV_REL_TOL};

/// `M_f = Φ_kᵀ A diag(f) Φ_k`: fmap-core's one implementation (`M_κ` of
/// Prop. 3.2 is `multiplication_operator(basis, &kappa(..)?, k)`).
pub use fmap_core::operators::multiplication_operator;
