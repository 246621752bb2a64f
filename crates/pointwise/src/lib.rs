//! `pointwise`: pointwise maps from functional maps — nearest neighbours
//! \[OBCS*12\], the adjoint-driven change of basis of Huang & Ovsjanikov
//! (SGP 2017, Section 7) and the probabilistic baseline of Rodolà, Möller &
//! Cremers (VMV 2015, "RMC15").
//!
//! # Direction convention
//! The workspace's grammar (`docs/ARCHITECTURE.md`): all recovery functions
//! take `C_{X,Y} : L²(X) → L²(Y)`, a `k_Y × k_X`
//! [`fmap_core::FunctionalMap`] (columns: basis of X, rows: basis of Y),
//! induced by `T : Y → X`, and return that `T` as a
//! [`fmap_core::PointMap`] with `target[y] = x` (`y` a vertex of Y, `x` of X,
//! `n_target = n_X`): X is the shape the recovered map lands on, Y the one
//! it starts from.
//!
//! **The paper's symbols.** Section 7 names the shapes M and N: it recovers
//! `T : N → M` from `C_{M,N} : L²(M) → L²(N)`. Its **M is our X and its N
//! our Y**, so its `C_{M,N}`, `C_{N,M}`, `X^A_{M,N}`, `H̃_N`, `Δ_N`, `Φ_N`,
//! `k_M` are `C_{X,Y}`, `C_{Y,X}`, `X^A_{X,Y}`, `H̃_Y`, `Δ_Y`, `Φ_Y`, `k_X`
//! here (and parameters are named `c_xy`, `basis_x`, `basis_y`, …). `X^A`
//! is the paper's symbol for an adjoint (a matrix), not the shape X; `M_κ`
//! (Prop. 3.2's multiplication matrix) and RMC15's M-step keep their names.
//! The bases are [`spectral_basis::LbBasis`] with `Φᵀ A Φ = I`, so the area
//! adjoint of `C_{X,Y}` is `C_{X,Y}ᵀ`, and `X^A_{X,Y}` (the adjoint of
//! `C_{Y,X}`) is `k_Y × k_X` like `C_{X,Y}`.
//!
//! # Contents
//! - [`nn_recovery`]: \[OBCS*12\] in its spectral and Dirac forms
//!   ([`Embedding`]), delegating to `fmap_core::convert::fmap_to_pointwise`.
//! - [`recover_with_inverse`]: Section 7 with a given `C_{Y,X}`:
//!   `H̃_Y = C_{Y,X}ᵀ C_{Y,X}`, `Δ_Y φ = μ H̃_Y φ` ([`basis_change()`]),
//!   search in `Φ̃_Y = Φ_Y e` ([`nn_in_changed_basis`]); Prop. 7.1.
//! - [`recover_from_fmap`]: Section 7 from `C_{X,Y}` alone: `X^A` via the κ
//!   identity ([`estimate_adjoint`], Prop. 3.2), `H̃ = argmin_{H ⪰ 0}
//!   ‖X^A − H C‖_F` ([`fit_psd`], FISTA + PSD projection), then as above with
//!   `C̃ = e⁻¹ C`.
//! - [`rmc15()`]: EM in the spectral embedding with a sparse (k-candidate)
//!   E-step; see `docs/RMC15.md`.
//! - [`map_quality`]: geodesic errors, accuracy curve, coverage via
//!   `fmap_core::eval`.
//!
//! Not in scope: computing functional maps (`fmap-core`), map refinement
//! such as ICP/ZoomOut (`fmap-core`), bijective assignment solvers.
//!
//! # Example
//! Exact recovery between a sphere and a deformed copy (same connectivity,
//! ground truth = identity) from a `20 × 20` map:
//! ```
//! use faer::{Mat, Par};
//! use fmap_core::{FunctionalMap, PointMap};
//! use pointwise::{nn_recovery, recover_from_fmap, ChangeOfBasisParams, Embedding};
//!
//! let mesh_x = mesh_gen::icosphere(2); // 162 vertices
//! let mut mesh_y = mesh_x.clone();
//! for p in &mut mesh_y.positions {
//!     let s = 1.0 + 0.3 * (2.0 * p[0]).sin() * p[2];
//!     *p = [s * p[0], s * p[1], 1.1 * s * p[2]];
//! }
//! let basis = |mesh: &mesh_io::TriMesh| {
//!     let w = dec_operators::cotan_laplacian(mesh).to_dense();
//!     spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(mesh), 20)
//! };
//! let (bx, by) = (basis(&mesh_x), basis(&mesh_y));
//! // C_{X,Y} = Φ_Yᵀ A_Y Φ_X (T = identity), 20 × 20.
//! let c = FunctionalMap::new(by.project(bx.vectors.as_ref(), 20));
//! let cob = recover_from_fmap(&c, &bx, &by, &ChangeOfBasisParams::default()).unwrap();
//! let truth = PointMap::identity(162);
//! let hits = |t: &PointMap| t.target.iter().zip(&truth.target).filter(|(a, b)| a == b).count();
//! assert_eq!(hits(&cob.map), 162);
//! let nn = nn_recovery(&c, &bx, &by, Embedding::Spectral, Par::Seq).unwrap();
//! assert!(hits(&nn) <= 162);
//! assert!(cob.fit.unwrap().kkt_residual <= 1e-9);
//! # let _ = Mat::<f64>::zeros(1, 1);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod adjoint_estimate;
pub mod basis_change;
pub mod change_of_basis;
mod checks;
mod dense;
pub mod error;
pub mod nn;
pub mod psd_fit;
pub mod quality;
pub mod rmc15;
mod search;

pub use adjoint_estimate::{estimate_adjoint, AdjointEstimate};
pub use basis_change::{basis_change, BasisChange, BasisChangeParams};
pub use change_of_basis::{
    nn_in_changed_basis, recover_from_fmap, recover_with_inverse, ChangeOfBasisParams,
    ChangeOfBasisRecovery,
};
pub use error::PointwiseError;
pub use nn::{nn_recovery, Embedding};
pub use psd_fit::{fit_psd, fit_symmetric_unconstrained, project_psd, PsdFitInfo, PsdFitParams};
pub use quality::{map_quality, MapQuality};
pub use rmc15::{rmc15, Rmc15Params, Rmc15Result, Rmc15Update};
