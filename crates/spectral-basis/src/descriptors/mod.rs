//! Spectral shape descriptors on an [`LbBasis`](crate::LbBasis): the heat
//! kernel signature (HKS, Sun et al. 2009), the wave kernel signature (WKS,
//! Aubry et al. 2011) and their landmark versions (heat / wave kernel maps,
//! as in pyFM's `lm_HKS` / `lm_WKS`).
//!
//! # Conventions
//! - All descriptors use all `k = basis.k()` eigenpairs `(λ_j, φ_j)` of
//!   `W φ = λ A φ` with `Φᵀ A Φ = I`; truncate the basis first
//!   ([`LbBasis::truncated`](crate::LbBasis::truncated) / build a smaller
//!   basis) to use fewer.
//! - Outputs are dense `n × m` matrices: one row per vertex, one column per
//!   time / energy, values at vertices (pointwise, not integrated against `A`).
//!   Project them with [`LbBasis::project`](crate::LbBasis::project).
//! - Descriptors depend on eigenvectors only through products
//!   `φ_j(x) φ_j(y)` summed with weights that depend only on `λ_j`, so they
//!   are independent of eigenvector signs, and of the choice of basis inside
//!   an eigenspace whenever the truncation keeps whole eigenspaces.
//! - An eigenvalue is treated as zero when `|λ_j| ≤ ZERO_EIGENVALUE_RTOL ·
//!   max_j |λ_j|` ([`ZERO_EIGENVALUE_RTOL`]); the WKS and the automatic time
//!   / energy ranges skip those (constant functions per component).
//! - Kernels run sequentially (`faer::Par::Seq`): they are cheap
//!   (O(n·k·m)) and are called from already-parallel code.

mod heat;
mod landmarks;
mod spectrum;
mod wave;

pub use heat::{heat_kernel_map, heat_trace, hks, hks_default_times};
pub use landmarks::{heat_kernel_maps, wave_kernel_maps};
pub use spectrum::ZERO_EIGENVALUE_RTOL;
pub use wave::{wave_kernel_map, wks, wks_at, wks_energies, WksOptions};
