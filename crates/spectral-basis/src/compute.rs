//! [`compute_basis`]: mesh → cotangent `W`, mass `A` → [`eigsh()`] → [`LbBasis`].

use crate::basis::LbBasis;
use crate::components::count_components;
use crate::eigsh::eigsh;
use crate::error::SpectralError;
use crate::mass::MassRef;
use crate::options::{BasisOptions, Laplacian, MassKind};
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
    if mesh.n_faces() == 0 && mesh.n_vertices() > 0 {
        return compute_point_cloud_basis(&mesh.positions, k, opts);
    }
    validate_mesh(mesh)?;
    let mut warnings = Vec::new();
    let (w, mass) = match opts.laplacian {
        Laplacian::Cotan => (
            dec_operators::cotan_laplacian(mesh),
            mass_matrix(mesh, opts.mass)?,
        ),
        Laplacian::Robust => {
            let (w, m, r) = dec_operators::robust_laplacian(mesh, &Default::default())
                .map_err(|e| SpectralError::Laplacian(e.to_string()))?;
            warnings.push(format!(
                "robust Laplacian: {} non-manifold edge(s), {} intrinsic flip(s), mollification {:.2e}",
                r.n_non_manifold_edges, r.n_flips, r.mollify_delta
            ));
            if opts.mass != MassKind::Lumped {
                warnings.push(
                    "the robust Laplacian's mass is lumped; the requested mass kind is ignored"
                        .into(),
                );
            }
            (w, OwnedMass::Diagonal(m))
        }
    };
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

/// [`compute_basis`] of a point cloud (`n` points, the order of the
/// basis's rows): `W φ = λ A φ` with the point-cloud Laplacian of Sharp &
/// Crane 2020 (`dec_operators::point_cloud_laplacian`, 30 neighbours,
/// lumped mass; `opts.laplacian` and `opts.mass` do not apply). The report
/// has no component count (a point cloud has no connectivity).
///
/// # Errors
/// [`SpectralError::Laplacian`] (non-finite or too few points, no local
/// triangle at all), [`SpectralError::SingularMass`] (a point without any
/// local triangle), plus everything [`eigsh()`] returns.
///
/// # Example
/// ```
/// // 500 points on the unit sphere: λ₁..λ₃ close to l(l+1) = 2
/// let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
/// let pts: Vec<[f64; 3]> = (0..500)
///     .map(|i| {
///         let y = 1.0 - 2.0 * (i as f64 + 0.5) / 500.0;
///         let r = (1.0 - y * y).sqrt();
///         [r * (golden * i as f64).cos(), y, r * (golden * i as f64).sin()]
///     })
///     .collect();
/// let (basis, _) =
///     spectral_basis::compute_point_cloud_basis(&pts, 4, &Default::default()).unwrap();
/// assert!(basis.eigenvalues[0].abs() < 1e-8);
/// assert!((basis.eigenvalues[1] - 2.0).abs() < 0.05);
/// ```
pub fn compute_point_cloud_basis(
    points: &[[f64; 3]],
    k: usize,
    opts: &BasisOptions,
) -> Result<(LbBasis, ConvergenceReport), SpectralError> {
    let (w, mass, r) = dec_operators::point_cloud_laplacian(
        points,
        &dec_operators::PointCloudLaplacianOptions::default(),
    )
    .map_err(|e| SpectralError::Laplacian(e.to_string()))?;
    let res = eigsh(&w, MassRef::Diagonal(&mass), k, opts)?;
    let mut report = res.report;
    report.warnings.insert(
        0,
        format!(
            "point-cloud Laplacian: {} local triangles, {} point(s) without one, {} intrinsic flip(s)",
            r.n_triangles, r.n_points_without_triangles, r.robust.n_flips
        ),
    );
    Ok((
        LbBasis {
            eigenvalues: res.eigenvalues,
            vectors: res.vectors,
            mass,
        },
        report,
    ))
}
