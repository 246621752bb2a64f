//! `spectral-basis`: the Laplace–Beltrami eigenbasis `W φ = λ A φ`.
//!
//! # Scope
//! - [`compute_basis`]: the first `k` eigenpairs of the cotangent
//!   Laplacian of a [`mesh_io::TriMesh`], and [`eigsh()`], the same solver for
//!   any sparse symmetric `W` and SPD `A` (diagonal fast path or sparse).
//! - [`dense::eigs_dense`]: the O(n³) dense reference (tests, tiny meshes).
//! - [`BasisCache`]: an on-disk cache of bases keyed by a stable hash of
//!   mesh and settings.
//! - HKS/WKS descriptors live in [`descriptors`].
//!
//! Not in scope: the operators themselves (`dec-operators`), functional
//! maps (`fmap-core`), interior eigenvalues or the largest eigenvalues
//! (use faer's dense EVD on small problems).
//!
//! # Method
//! Shift-invert with faer's sparse Cholesky (AMD ordering, supernodal) of
//! `W − σA`, solved by row-major multi-right-hand-side kernels, and block
//! Krylov–Schur (block size `b = 4` for `k ≤ 120`, `8` above, grown when a
//! converged multiplet fills the block; `ncv ≈ 2k + 32`, CGS2 + CholQR2
//! orthogonalisation in the `A`-inner product, thick restart, convergence
//! checked at the end of each cycle and mid-cycle where predicted) on
//! `S = (W − σA)⁻¹A`, whose eigenvalues are `θ = 1/(λ − σ)`. When the
//! Ritz estimates reach `1e-4 · tol` the candidate is polished (one
//! inverse-iteration + Rayleigh–Ritz step in the original pencil, and a
//! second one on outlier columns) and then checked against the residual
//! tolerance. Using the
//! `A`-inner product for both diagonal and sparse `A` means one code path;
//! for a diagonal `A` it is equivalent to iterating on
//! `A^{1/2}(W − σA)⁻¹A^{1/2}`.
//!
//! # Conventions
//! - `Φ` is `n × k`, `ΦᵀAΦ = I` (checked to 1e-10 before returning);
//!   eigenvalues ascending, one `λ ≈ 0` per connected component.
//! - Shift rule ([`ShiftRule`]): `σ = −0.05 · 4πk / area` by default, i.e.
//!   5 % of Weyl's estimate of `λ_k` (scale-free; see
//!   [`ShiftRule::WeylScaled`] for why not `−0.01`). If `W − σA` fails
//!   to factor, `σ` is multiplied by 10 (up to 4 times) and the report says so.
//! - Scale: the solve runs on the area-normalised pencil `(W, A/area)` and
//!   maps back (`λ/area`, `φ/√area`), so a mesh scaled by `s` gives
//!   eigenvalues `/s²` and vectors `/s`, by the same path, at any scale
//!   (tested for `s` = 1e-6 … 1e6).
//! - Residuals: `r_i = ‖Wφ_i − λ_iAφ_i‖/‖Aφ_i‖`; the tolerance applies to the
//!   scale-free `ρ_i = r_i / λ_ref`, `λ_ref = max(λ_{k−1}, 1/area)`.
//! - Acceptance never refuses a usable basis: a pair may stop at the
//!   residual rounding allows on the mesh (estimated from `‖W‖`, `|λ|‖A‖`
//!   and the factorisation's measured backward error), and an iteration
//!   that stops early returns its best candidate when every
//!   `ρ_i ≤ usable_tol` (1e-6), each with a warning and
//!   [`ConvergenceReport::acceptance`]; `NotConverged` only above that.
//! - Sign rule ([`sign_rule`]): `Σ_i a_i φ_i³ > 0`; if that third moment
//!   is negligible, the largest-magnitude entry is made positive.
//! - Multiplets: inside a repeated eigenvalue the basis is an arbitrary (but
//!   deterministic for identical input) orthonormal basis of the eigenspace.
//! - Determinism: the start block comes from a seeded ChaCha8 stream; with
//!   `Par::Seq` results are bitwise reproducible.
//!
//! # Example
//! ```
//! use spectral_basis::{compute_basis, BasisOptions};
//! let mesh = mesh_gen::icosphere(3); // 642 vertices on the unit sphere
//! let (basis, report) = compute_basis(&mesh, 9, &BasisOptions::default()).unwrap();
//! // Spherical harmonics: λ = l(l+1) with multiplicity 2l+1.
//! for (i, l) in [(1, 1.0), (3, 1.0), (4, 2.0), (8, 2.0)] {
//!     assert!((basis.eigenvalues[i] - l * (l + 1.0)).abs() / (l * (l + 1.0)) < 0.02);
//! }
//! assert!(report.max_relative_residual <= 1e-10);
//! ```
#![warn(missing_docs)]
#![warn(rustdoc::broken_intra_doc_links)]

pub mod basis;
mod block_orth;
pub mod cache;
pub mod components;
mod compute;
pub mod dense;
pub mod descriptors;
pub mod eigsh;
pub mod error;
mod krylov_schur;
pub mod mass;
pub mod options;
mod polish;
pub mod report;
mod row_solve;
mod shift_invert;
pub mod sign_rule;
mod sparse_mul;
mod verify;

pub use basis::LbBasis;
pub use cache::BasisCache;
pub use compute::{compute_basis, compute_point_cloud_basis};
pub use dec_operators::sym_eig;
pub use eigsh::{eigsh, EigResult};
pub use error::SpectralError;
pub use mass::MassRef;
pub use options::{BasisOptions, Laplacian, MassKind, ShiftRule};
pub use report::{Acceptance, ConvergenceReport};
