//! Solver settings: [`BasisOptions`], [`MassKind`], [`ShiftRule`].

use faer::Par;
use serde::{Deserialize, Serialize};

/// Which mass matrix `A` to pair with the cotangent stiffness `W`
/// (lumped — the default and pyFM's choice —, mixed Voronoi, or Galerkin
/// FEM); the one enum of `dec-operators`, re-exported.
pub use dec_operators::MassKind;

/// How the shift `σ < 0` of the shift-invert operator `(W − σA)⁻¹A` is chosen.
///
/// The shift must be scale-free: `λ` scales as `1 / area`, so an absolute
/// `σ = −0.01` means different things on a unit sphere and on a mesh in
/// millimetres. The eigenpairs do not depend on the shift, only speed and
/// attainable accuracy do: with `|σ| ≪ λ_k` the Krylov estimates stall
/// above their tolerance, and such a result is accepted on its true
/// residuals; a shift more than
/// [`FALLBACK_SHIFT_RATIO`](crate::eigsh::FALLBACK_SHIFT_RATIO) away from
/// the default rule's that still does not converge is re-solved once with
/// the default. Both add a warning to the report.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ShiftRule {
    /// `σ = −c / area`, where `area = 1ᵀA1` is the total surface area: the
    /// same relative shift as `σ = −c` on an area-normalised mesh.
    /// Default `c = 0.01`.
    AreaNormalized(f64),
    /// Use this `σ` (must be negative) verbatim — scipy/pyFM's `sigma = −0.01`.
    Absolute(f64),
    /// `σ = −c · λ̂_k` with Weyl's estimate `λ̂_k = 4πk / area` of the
    /// `k`-th eigenvalue. Default, with `c = 0.05`.
    ///
    /// Why: the Krylov iteration on `S = (W − σA)⁻¹A` loses accuracy in the
    /// small Ritz values `θ_k = 1/(λ_k − σ)` in proportion to
    /// `θ_max / θ_k = 1 + λ_k/|σ|`; with `σ = −0.01/area` that ratio is
    /// ~10⁵ at k = 100 and the residual tolerance 1e-10 becomes
    /// unreachable, while `c = 0.05` keeps it near 20 and changes the
    /// convergence factor `(λ_ncv − σ)/(λ_k − σ)` by only ~2 %.
    WeylScaled(f64),
}

impl Default for ShiftRule {
    fn default() -> Self {
        ShiftRule::WeylScaled(0.05)
    }
}

impl ShiftRule {
    /// The shift `σ` for a problem of total area `area` and `k` wanted pairs.
    pub fn sigma(self, area: f64, k: usize) -> f64 {
        match self {
            ShiftRule::AreaNormalized(c) => -c.abs() / area,
            ShiftRule::Absolute(s) => s,
            ShiftRule::WeylScaled(c) => -c.abs() * 4.0 * std::f64::consts::PI * k as f64 / area,
        }
    }

    /// The same shift for the area-normalised pencil `(W, A/area)` that
    /// [`crate::eigsh()`] solves: `σ · area`, computed without the
    /// division for the area-relative rules (so it is bitwise the same at
    /// every scale).
    pub(crate) fn sigma_unit_area(self, area: f64, k: usize) -> f64 {
        match self {
            ShiftRule::Absolute(s) => s * area,
            rule => rule.sigma(1.0, k),
        }
    }
}

/// Largest `k` for which the automatic block size is 4 (8 above).
pub const AUTO_BLOCK_SMALL_K: usize = 120;

/// Which discrete Laplace–Beltrami operator [`crate::compute_basis`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Laplacian {
    /// Cotangent stiffness and the mass of [`BasisOptions::mass`]
    /// (`dec_operators::cotan_laplacian`). Default.
    #[default]
    Cotan,
    /// The robust Laplacian of Sharp & Crane 2020 (tufted cover +
    /// intrinsic Delaunay, `dec_operators::robust_laplacian`) with its lumped
    /// mass: for non-manifold, non-orientable or badly triangulated meshes
    /// (the mass kind is then ignored, with a warning).
    Robust,
}

/// Settings of [`crate::compute_basis`] and [`crate::eigsh()`].
///
/// All fields have documented defaults (`BasisOptions::default()`).
/// The struct is `#[non_exhaustive]`: outside this crate, struct literals
/// (even with `..Default::default()`) do not compile; use the `with_*`
/// builders or assign fields of a `default()` value:
/// ```
/// use spectral_basis::{BasisOptions, MassKind};
/// let opts = BasisOptions::default().with_tol(1e-9).with_par(faer::Par::Seq);
/// let mut o2 = BasisOptions::default();
/// o2.mass = MassKind::Lumped;
/// assert_eq!(opts.tol, 1e-9);
/// ```
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct BasisOptions {
    /// Discrete Laplacian. Default [`Laplacian::Cotan`]. A mesh without
    /// faces (a point cloud) always uses the point-cloud Laplacian
    /// (`dec_operators::point_cloud_laplacian`, 30 neighbours).
    pub laplacian: Laplacian,
    /// Mass matrix kind. Default [`MassKind::Lumped`]. Ignored by
    /// [`crate::eigsh()`] (which takes `A` explicitly).
    pub mass: MassKind,
    /// Tolerance on the scale-free relative residual
    /// `ρ_i = ‖Wφ_i − λ_i Aφ_i‖₂ / (‖Aφ_i‖₂ · λ_ref)`, `λ_ref = max(|λ_{k−1}|, 1/area)`
    /// (dimensionless). Default `1e-10`. Where rounding does not allow it
    /// on a problem, the attainable level is accepted instead, with a
    /// warning (see [`crate::eigsh()`]).
    pub tol: f64,
    /// The largest `ρ_i` still returned (with a warning) when the
    /// iteration stops before `tol` or the attainable level is reached;
    /// above it [`crate::SpectralError::NotConverged`]. Default `1e-6`:
    /// a basis that good is indistinguishable from a converged one for
    /// descriptors and functional maps (a relative eigenvector error of
    /// about `ρ / gap`).
    pub usable_tol: f64,
    /// Maximum number of thick restarts of the Krylov–Schur iteration.
    /// Default `100`.
    pub max_restarts: usize,
    /// Shift rule for the shift-invert operator. Default
    /// [`ShiftRule::WeylScaled`]`(0.05)`.
    pub shift: ShiftRule,
    /// Block size `b` of the block Krylov iteration (columns per operator
    /// application). Default `None` = automatic: `b = 4` for
    /// `k ≤` [`AUTO_BLOCK_SMALL_K`], `8` above (the faster choice on real
    /// meshes, see `docs/BENCHMARKS.md`), and whenever a converged cluster
    /// of numerically equal eigenvalues reaches `b` members (in exact
    /// arithmetic a block method finds at most `b` copies of a repeated
    /// eigenvalue; rounding usually supplies the others, but nothing
    /// guarantees it), the
    /// solve restarts with `b ← max(2b, 2·cluster)` and says so in the
    /// report's warnings. `Some(b)` fixes `b`; a cluster reaching it is then
    /// only reported as a warning.
    pub block_size: Option<usize>,
    /// Number of Krylov basis vectors `ncv` before a restart; `None` means
    /// `max(2k + 32, k + 4b)`, capped by `n`. Default `None`.
    pub ncv: Option<usize>,
    /// Parallelism for factorisation, solves and dense products. Default
    /// `Par::Seq` (bitwise deterministic).
    pub par: Par,
    /// Seed of the ChaCha8 stream for the start block. Default `0x5EED`.
    pub seed: u64,
    /// Apply one step of inverse iteration + Rayleigh–Ritz after
    /// convergence (lowers the residual floor caused by rounding in
    /// high-frequency directions). Default `true`.
    pub polish: bool,
    /// Problems with `n ≤ dense_threshold` are solved densely (O(n³)).
    /// Default `400`.
    pub dense_threshold: usize,
}

impl Default for BasisOptions {
    fn default() -> Self {
        Self {
            laplacian: Laplacian::Cotan,
            mass: MassKind::Lumped,
            tol: 1e-10,
            usable_tol: 1e-6,
            max_restarts: 100,
            shift: ShiftRule::default(),
            block_size: None,
            ncv: None,
            par: Par::Seq,
            seed: 0x5EED,
            dense_threshold: 400,
            polish: true,
        }
    }
}

impl BasisOptions {
    /// Sets [`BasisOptions::mass`].
    pub fn with_mass(mut self, mass: MassKind) -> Self {
        self.mass = mass;
        self
    }
    /// Sets [`BasisOptions::tol`].
    pub fn with_tol(mut self, tol: f64) -> Self {
        self.tol = tol;
        self
    }
    /// Sets [`BasisOptions::par`].
    pub fn with_par(mut self, par: Par) -> Self {
        self.par = par;
        self
    }
    /// Sets [`BasisOptions::shift`].
    pub fn with_shift(mut self, shift: ShiftRule) -> Self {
        self.shift = shift;
        self
    }
    /// Sets [`BasisOptions::block_size`] to a fixed `b`.
    pub fn with_block_size(mut self, b: usize) -> Self {
        self.block_size = Some(b);
        self
    }
    /// Sets [`BasisOptions::seed`].
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}
