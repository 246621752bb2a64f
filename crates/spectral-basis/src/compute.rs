//! [`compute_basis`]: mesh → cotangent `W`, mass `A` → [`eigsh()`] → [`LbBasis`].

use crate::basis::LbBasis;
use crate::components::count_components;
use crate::eigsh::eigsh;
use crate::error::SpectralError;
use crate::mass::MassRef;
use crate::options::{BasisOptions, MassKind};
use crate::report::ConvergenceReport;
use faer::sparse::SparseColMat;
use mesh_io::TriMesh;

/// The mass matrix of one kind, owned.
pub(crate) enum OwnedMass {
    Diagonal(Vec<f64>),
    Sparse(SparseColMat<usize, f64>),
}

impl OwnedMass {
    fn as_ref(&self) -> MassRef<'_> {
        match self {
            OwnedMass::Diagonal(d) => MassRef::Diagonal(d),
            OwnedMass::Sparse(s) => MassRef::Sparse(s.as_ref()),
        }
    }
}

fn mass_matrix(mesh: &TriMesh, kind: MassKind) -> Result<OwnedMass, SpectralError> {
    match kind {
        MassKind::Lumped => Ok(OwnedMass::Diagonal(dec_operators::lumped_mass(mesh))),
        MassKind::Voronoi => Ok(OwnedMass::Diagonal(dec_operators::voronoi_mass(mesh))),
        MassKind::Fem => Ok(OwnedMass::Sparse(dec_operators::fem_mass(mesh))),
    }
}

/// Validates the mesh: non-empty, finite coordinates, face indices in range.
pub(crate) fn validate_mesh(mesh: &TriMesh) -> Result<(), SpectralError> {
    if mesh.n_vertices() == 0 || mesh.n_faces() == 0 {
        return Err(SpectralError::EmptyMesh);
    }
    if mesh.positions.iter().flatten().any(|c| !c.is_finite()) {
        return Err(SpectralError::NonFinite {
            what: "vertex positions",
        });
    }
    let n = mesh.n_vertices();
    for (fi, f) in mesh.faces.iter().enumerate() {
        if let Some(&v) = f.iter().find(|&&v| v as usize >= n) {
            return Err(SpectralError::BadFaceIndex {
                face: fi,
                vertex: v as usize,
                n_vertices: n,
            });
        }
    }
    Ok(())
}

/// The first `k` Laplace–Beltrami eigenpairs of a triangle mesh:
/// `W φ = λ A φ` with the cotangent stiffness `W`
/// ([`dec_operators::cotan_laplacian()`], PSD) and the mass `A` chosen by
/// `opts.mass`.
///
/// Returns the basis (`Φ`: `n_vertices × k`, `ΦᵀAΦ = I`, eigenvalues
/// ascending, signs by [`crate::sign_rule`]) and the solver report, which also
/// carries the number of connected components and warnings (degenerate
/// faces, zero-eigenvalue count ≠ component count, shift retries).
///
/// # Errors
/// [`SpectralError::EmptyMesh`], [`SpectralError::NonFinite`],
/// [`SpectralError::BadFaceIndex`], [`SpectralError::SingularMass`] (a vertex
/// in no face of positive area), plus everything [`eigsh()`] returns.
///
/// # Performance
/// Assembly O(n_faces); see [`eigsh()`] for the solve.
///
/// # Example
/// ```
/// use spectral_basis::{compute_basis, BasisOptions};
/// let sphere = mesh_gen::icosphere(2); // 162 vertices, unit radius
/// let (basis, report) = compute_basis(&sphere, 4, &BasisOptions::default()).unwrap();
/// // λ_0 = 0 (one component), then the l = 1 triplet close to l(l+1) = 2.
/// assert!(basis.eigenvalues[0].abs() < 1e-9);
/// assert!((basis.eigenvalues[1] - 2.0).abs() < 0.05);
/// assert_eq!(report.near_zero_eigenvalues, 1);
/// ```
pub fn compute_basis(
    mesh: &TriMesh,
    k: usize,
    opts: &BasisOptions,
) -> Result<(LbBasis, ConvergenceReport), SpectralError> {
    validate_mesh(mesh)?;
    let w = dec_operators::cotan_laplacian(mesh);
    let mass = mass_matrix(mesh, opts.mass)?;
    let mut warnings = Vec::new();
    let areas = dec_operators::face_areas(mesh);
    let total: f64 = areas.iter().sum();
    let degenerate = areas
        .iter()
        .filter(|&&a| a <= 1e-12 * total / areas.len() as f64)
        .count();
    if degenerate > 0 {
        warnings.push(format!(
            "{degenerate} near-zero-area face(s) (area <= 1e-12 x mean); their cotangent weights are dropped"
        ));
    }
    let res = eigsh(&w, mass.as_ref(), k, opts)?;
    let mut report = res.report;
    report.warnings.splice(0..0, warnings);
    let comps = count_components(mesh);
    report.connected_components = Some(comps);
    let expected_zero = comps.min(k);
    if report.near_zero_eigenvalues != expected_zero {
        report.warnings.push(format!(
            "{} near-zero eigenvalue(s) but {} connected component(s)",
            report.near_zero_eigenvalues, comps
        ));
    }
    let weights = mass.as_ref().lumped_weights();
    Ok((
        LbBasis {
            eigenvalues: res.eigenvalues,
            vectors: res.vectors,
            mass: weights,
        },
        report,
    ))
}
