//! Lazily cached geometry quantities of one mesh.

use crate::DecError;
use faer::sparse::SparseColMat;
use mesh_io::TriMesh;
use std::cell::OnceCell;

type Sparse = SparseColMat<usize, f64>;

/// A validated mesh with its operators computed on first access and cached
/// (geometry-central's `require*` pattern without refcounts). Each accessor
/// returns exactly what the free function of the same name returns.
///
/// Not `Sync` (uses [`OnceCell`]); build one per thread or clone the results.
///
/// # Example
/// ```
/// let mesh = mesh_gen::icosphere(1);
/// let geom = dec_operators::MeshGeometry::new(&mesh).unwrap();
/// let total: f64 = geom.lumped_mass().iter().sum();
/// assert!((total - mesh.surface_area()).abs() < 1e-12);
/// assert_eq!(geom.cotan_laplacian().nrows(), 42); // computed once, then cached
/// ```
#[derive(Debug)]
pub struct MeshGeometry<'m> {
    mesh: &'m TriMesh,
    face_areas: OnceCell<Vec<f64>>,
    face_normals: OnceCell<Vec<[f64; 3]>>,
    vertex_normals: OnceCell<Vec<[f64; 3]>>,
    lumped_mass: OnceCell<Vec<f64>>,
    voronoi_mass: OnceCell<Vec<f64>>,
    fem_mass: OnceCell<Sparse>,
    cotan_laplacian: OnceCell<Sparse>,
    gradient: OnceCell<Sparse>,
    divergence: OnceCell<Sparse>,
}

impl<'m> MeshGeometry<'m> {
    /// Wraps a mesh after [`validate_mesh`](crate::validate_mesh); nothing is
    /// computed yet.
    ///
    /// # Errors
    /// As [`validate_mesh`](crate::validate_mesh).
    pub fn new(mesh: &'m TriMesh) -> Result<Self, DecError> {
        crate::validate_mesh(mesh)?;
        Ok(Self {
            mesh,
            face_areas: OnceCell::new(),
            face_normals: OnceCell::new(),
            vertex_normals: OnceCell::new(),
            lumped_mass: OnceCell::new(),
            voronoi_mass: OnceCell::new(),
            fem_mass: OnceCell::new(),
            cotan_laplacian: OnceCell::new(),
            gradient: OnceCell::new(),
            divergence: OnceCell::new(),
        })
    }

    /// The wrapped mesh.
    pub fn mesh(&self) -> &'m TriMesh {
        self.mesh
    }

    /// Drops every cached quantity.
    pub fn clear_cache(&mut self) {
        *self = Self {
            mesh: self.mesh,
            face_areas: OnceCell::new(),
            face_normals: OnceCell::new(),
            vertex_normals: OnceCell::new(),
            lumped_mass: OnceCell::new(),
            voronoi_mass: OnceCell::new(),
            fem_mass: OnceCell::new(),
            cotan_laplacian: OnceCell::new(),
            gradient: OnceCell::new(),
            divergence: OnceCell::new(),
        };
    }

    /// [`face_areas`](crate::face_areas) (`n_faces`).
    pub fn face_areas(&self) -> &[f64] {
        self.face_areas.get_or_init(|| crate::face_areas(self.mesh))
    }

    /// [`face_normals`](crate::face_normals) (`n_faces`, unit).
    pub fn face_normals(&self) -> &[[f64; 3]] {
        self.face_normals
            .get_or_init(|| crate::face_normals(self.mesh))
    }

    /// [`vertex_normals`](crate::vertex_normals) (`n_vertices`, unit,
    /// area-weighted).
    pub fn vertex_normals(&self) -> &[[f64; 3]] {
        self.vertex_normals
            .get_or_init(|| crate::vertex_normals(self.mesh))
    }

    /// Diagonal of the lumped mass, [`lumped_mass`](fn@crate::lumped_mass)
    /// (`n_vertices`).
    pub fn lumped_mass(&self) -> &[f64] {
        self.lumped_mass.get_or_init(|| {
            let mut m = vec![0.0; self.mesh.n_vertices()];
            for (f, a) in self.mesh.faces.iter().zip(self.face_areas()) {
                for &v in f {
                    m[v as usize] += a / 3.0;
                }
            }
            m
        })
    }

    /// Diagonal of the mixed Voronoi mass,
    /// [`voronoi_mass`](fn@crate::voronoi_mass) (`n_vertices`).
    pub fn voronoi_mass(&self) -> &[f64] {
        self.voronoi_mass
            .get_or_init(|| crate::voronoi_mass(self.mesh))
    }

    /// Galerkin mass, [`fem_mass`](fn@crate::fem_mass) (`n_vertices × n_vertices`).
    pub fn fem_mass(&self) -> &Sparse {
        self.fem_mass.get_or_init(|| crate::fem_mass(self.mesh))
    }

    /// Cotangent stiffness `W`,
    /// [`cotan_laplacian`](fn@crate::cotan_laplacian) (`n_vertices × n_vertices`).
    pub fn cotan_laplacian(&self) -> &Sparse {
        self.cotan_laplacian
            .get_or_init(|| crate::cotan_laplacian(self.mesh))
    }

    /// Gradient `G`, [`gradient`](fn@crate::gradient) (`3·n_faces × n_vertices`).
    pub fn gradient(&self) -> &Sparse {
        self.gradient.get_or_init(|| crate::gradient(self.mesh))
    }

    /// Divergence `−Gᵀ D`, [`divergence`](fn@crate::divergence)
    /// (`n_vertices × 3·n_faces`).
    pub fn divergence(&self) -> &Sparse {
        self.divergence.get_or_init(|| crate::divergence(self.mesh))
    }
}
