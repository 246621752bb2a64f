//! `consistency`: jointly deformed regions across a shape collection — the
//! paper's Section 6 and Algorithm 1 — plus the pairwise shape-difference
//! baselines, a consistent latent basis and cycle-consistency reports.
//!
//! # Conventions
//! - `C_ij : L²(S_i) → L²(S_j)` (`m × m`, LB bases), induced by a pointwise
//!   map `T_ji : S_j → S_i`; `X_ij` is the adjoint of `C_ji`, so it also maps
//!   `L²(S_i) → L²(S_j)` (the paper's Section 6.2 notation).
//! - Functions on the collection are stacked `f = (f_1ᵀ, …, f_nᵀ)ᵀ`
//!   (`nm` coefficients), unit Euclidean norm (= unit L² norm in the
//!   A-orthonormal bases).
//!
//! Not for: estimating the maps (use `fmap-core` / `coupled-solve`);
//! reading files or drawing pictures: the crate computes only. Its callers
//! load the collections (`adjmap highlight`'s manifest loader in
//! `adjmap-cli`, `cargo xtask bench-consistency`) and draw the highlight
//! functions with `viz::highlight` from [`Highlights::vertex_fields`] and
//! [`Highlights::compact_views`].
//!
//! ```
//! use consistency::{CollectionShape, ShapeCollection, highlight_deformations, HighlightOptions};
//! // Two copies of a sphere with the identity map: every function is
//! // consistent and nothing deforms, so the highlight scores are ~0.
//! let mesh = mesh_gen::icosphere(1);
//! let w = dec_operators::cotan_laplacian(&mesh).to_dense();
//! let basis = spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(&mesh), 12);
//! let shape = |name: &str| CollectionShape { name: name.into(), basis: basis.clone(), mesh: None };
//! let n = mesh.n_vertices() as u32;
//! let col = ShapeCollection::from_pointwise(vec![shape("a"), shape("b")], 12, |_, _| (0..n).collect())
//!     .unwrap();
//! let h = highlight_deformations(&col, &HighlightOptions::default()).unwrap();
//! assert!(h.scores[0].abs() < 1e-8);
//! ```
#![warn(missing_docs)]

pub mod collection;
pub mod cycle;
pub mod highlight;
pub mod latent;
pub mod manifest;
pub mod pairwise;
pub mod quadratic;

pub use collection::{CollectionShape, FitReport, ShapeCollection};
pub use cycle::{cycle_report, CycleReport};
pub use highlight::{highlight_deformations, EpsilonRule, HighlightOptions, Highlights};
pub use latent::latent_basis;
pub use pairwise::{shape_difference_modes, ShapeDifferenceModes};
pub use quadratic::{consistency_form, InnerProduct};

/// Errors of the `consistency` crate.
#[derive(Debug, thiserror::Error)]
pub enum ConsistencyError {
    /// A collection needs at least two shapes.
    #[error("a collection needs at least 2 shapes, got {0}")]
    TooFewShapes(usize),
    /// A basis has fewer eigenfunctions than the requested `m`.
    #[error("shape {shape} has {have} basis functions, {need} requested")]
    BasisTooSmall {
        /// Shape index.
        shape: usize,
        /// Basis size available.
        have: usize,
        /// Requested `m`.
        need: usize,
    },
    /// A functional map has the wrong size.
    #[error("map C_{from}{to} is {rows} × {cols}, expected {m} × {m}")]
    MapShape {
        /// Source shape.
        from: usize,
        /// Target shape.
        to: usize,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Expected size.
        m: usize,
    },
    /// A pointwise map does not fit the shapes it connects.
    #[error("pointwise map for C_{from}{to} has the wrong length or out-of-range indices")]
    PointMapSize {
        /// Source shape of `C`.
        from: usize,
        /// Target shape of `C`.
        to: usize,
    },
    /// A map has NaN or infinite entries.
    #[error("map C_{from}{to} has NaN or infinite entries")]
    NonFinite {
        /// Source shape.
        from: usize,
        /// Target shape.
        to: usize,
    },
    /// Computing an adjoint failed.
    #[error("adjoint: {0}")]
    Adjoint(String),
    /// A shape needed for pictures has no mesh.
    #[error("shape {0} has no mesh to render")]
    MissingMesh(usize),
    /// A manifest is malformed ([`manifest::parse_manifest`]); names the file.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A least-squares map fit from sparse correspondences is ill-posed.
    #[error("fitting C_{from}{to} from correspondences: {reason}")]
    IllPosedFit {
        /// Source shape.
        from: usize,
        /// Target shape.
        to: usize,
        /// What failed (condition number or residual).
        reason: String,
    },
    /// The dense symmetric eigen-decomposition did not converge.
    #[error("dense symmetric eigen-decomposition failed")]
    EigenFailed,
}
