//! What an input must satisfy before any numerics, and the Laplacian it
//! gets: one decision for `adjmap match` / `basis` / `eval` and the Python
//! package, which add the file (or mesh) name and their own spelling of the
//! fix (`--laplacian robust` there, `laplacian="robust"` here).
//!
//! Checks, in this order: finite coordinates; the non-manifold policy of
//! the chosen [`LaplacianOption`] ([`auto_laplacian`]); no degenerate
//! (repeated-index or zero-area) faces; no unreferenced vertices. A shape
//! without faces is a point cloud: finite coordinates and not `cotan`.
//!
//! ```
//! use adjmap_pipeline::{check_input, InputProblem, LaplacianOption};
//! let mesh = mesh_gen::icosphere(1);
//! let d = check_input(&mesh, LaplacianOption::Auto).unwrap();
//! assert_eq!(d.laplacian_name, "cotan");
//! assert!(d.notice().is_none());
//! let cloud = mesh_io::TriMesh::new(mesh.positions.clone(), Vec::new());
//! assert_eq!(check_input(&cloud, LaplacianOption::Auto).unwrap().laplacian_name, "point-cloud");
//! assert!(matches!(
//!     check_input(&cloud, LaplacianOption::Cotan),
//!     Err(InputProblem::CloudWithCotan { points: 42 })
//! ));
//! ```

use crate::laplacian_choice::{auto_laplacian, AutoLaplacian, NON_MANIFOLD_TOLERANCE};
use crate::option_names::{named_option, OptionValue, ValueName};
use crate::ShapeKind;
use mesh_io::TriMesh;
use spectral_basis::Laplacian;
use std::fmt;

/// The Laplacian an input asks for (`--laplacian`, `laplacian=`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LaplacianOption {
    /// Cotangent for (nearly) manifold meshes, robust above
    /// [`NON_MANIFOLD_TOLERANCE`] non-manifold edges, the point-cloud
    /// Laplacian for point clouds. The default.
    #[default]
    Auto,
    /// Cotangent; refuses point clouds and meshes above the tolerance.
    Cotan,
    /// Robust (tufted cover + intrinsic Delaunay) for any mesh; the
    /// point-cloud Laplacian for point clouds.
    Robust,
}

impl OptionValue for LaplacianOption {
    const OPTION: &'static str = "laplacian";
    const VALUES: &'static [ValueName<Self>] = &[
        ValueName::new(
            "auto",
            LaplacianOption::Auto,
            "Cotangent for manifold meshes and meshes with at most 1 % non-manifold edges, \
             robust above, the point-cloud Laplacian for point clouds (a note says which, \
             when it is not cotangent)",
        ),
        ValueName::new(
            "cotan",
            LaplacianOption::Cotan,
            "Cotangent Laplacian (refuses point clouds and meshes with more than 1 % \
             non-manifold edges)",
        ),
        ValueName::new(
            "robust",
            LaplacianOption::Robust,
            "Robust Laplacian (Sharp & Crane 2020: tufted cover + intrinsic Delaunay) for \
             any mesh; the point-cloud Laplacian for point clouds",
        ),
    ];
}
named_option!(LaplacianOption);

/// Non-manifold defects of a mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NonManifold {
    /// Edges with more than two faces.
    pub edges: usize,
    /// Vertices whose faces do not form one fan.
    pub vertices: usize,
    /// The first non-manifold edge by smallest `(min, max)` vertex pair.
    pub first_edge: Option<(u32, u32)>,
}

impl fmt::Display for NonManifold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} non-manifold edges", self.edges)?;
        if let Some((a, b)) = self.first_edge {
            write!(f, " (first at vertices {a}, {b})")?;
        }
        write!(f, ", {} non-manifold vertices", self.vertices)
    }
}

/// The decision for an accepted input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputDecision {
    /// Mesh or point cloud.
    pub kind: ShapeKind,
    /// The Laplacian of its basis (`Robust` for a point cloud: the
    /// point-cloud Laplacian, which `spectral_basis` picks for a shape
    /// without faces).
    pub laplacian: Laplacian,
    /// `"cotan"`, `"robust"` or `"point-cloud"`, for reports.
    pub laplacian_name: &'static str,
    /// Non-manifold defects that were accepted.
    pub defects: Option<NonManifold>,
}

/// What to tell the user about an accepted input.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Notice {
    /// Defects accepted with the cotangent Laplacian.
    Warning(String),
    /// "auto" chose the robust Laplacian for them.
    Note(String),
}

impl InputDecision {
    /// The warning or note for accepted non-manifold defects (none for a
    /// clean mesh, a point cloud or an explicit `robust`).
    pub fn notice(&self) -> Option<Notice> {
        let d = self.defects?;
        let pct = NON_MANIFOLD_TOLERANCE * 100.0;
        match self.laplacian {
            Laplacian::Cotan => Some(Notice::Warning(format!(
                "{d}; continuing with the cotangent Laplacian (below {pct}% of the edges)"
            ))),
            _ => Some(Notice::Note(format!(
                "{d} (more than {pct}% of the edges): using the robust Laplacian (tufted cover + intrinsic Delaunay)"
            ))),
        }
    }
}

/// Why an input is refused. The messages name the problem; the caller
/// prefixes the file and adds its spelling of the fix.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum InputProblem {
    /// NaN or infinite coordinates.
    #[error("{count} vertices with NaN/infinite coordinates (first: vertex {first})")]
    NonFinite {
        /// Vertices affected.
        count: usize,
        /// The first.
        first: usize,
    },
    /// More non-manifold edges than the cotangent Laplacian takes, with
    /// `cotan` asked for.
    #[error("{defects}; the cotangent Laplacian needs a nearly manifold mesh (at most 1 % of the edges non-manifold)")]
    TooNonManifoldForCotan {
        /// The defects.
        defects: NonManifold,
    },
    /// A point cloud with `cotan` asked for.
    #[error(
        "a point cloud ({points} points, no faces): the cotangent Laplacian needs a triangle mesh"
    )]
    CloudWithCotan {
        /// Points.
        points: usize,
    },
    /// Faces with a repeated vertex or zero area.
    #[error("{count} degenerate faces (repeated index or zero area)")]
    DegenerateFaces {
        /// Faces affected.
        count: usize,
    },
    /// Vertices no face uses.
    #[error("{count} unreferenced vertices")]
    UnreferencedVertices {
        /// Vertices affected.
        count: usize,
    },
}

/// The checks of the module docs for `mesh` (a point cloud when it has no
/// faces) and the Laplacian `option` gives it.
///
/// # Cost
/// `O(n + m log m)` (`mesh_io::validate`; the first non-manifold edge only
/// when there is one).
pub fn check_input(mesh: &TriMesh, option: LaplacianOption) -> Result<InputDecision, InputProblem> {
    if mesh.n_faces() == 0 {
        return check_cloud(&mesh.positions, option);
    }
    check_finite(&mesh.positions)?;
    let r = mesh_io::validate(mesh);
    let non_manifold = || NonManifold {
        edges: r.non_manifold_edges,
        vertices: r.non_manifold_vertices,
        first_edge: first_non_manifold_edge(mesh),
    };
    let defects = (r.non_manifold_edges > 0 || r.non_manifold_vertices > 0).then(non_manifold);
    let many = auto_laplacian(mesh, &r) == AutoLaplacian::Robust;
    let laplacian = match (option, many) {
        (LaplacianOption::Cotan, true) => {
            // `many` implies defects were found: the search above is reused
            return Err(InputProblem::TooNonManifoldForCotan {
                defects: defects.unwrap_or_else(non_manifold),
            });
        }
        (LaplacianOption::Auto, true) | (LaplacianOption::Robust, _) => Laplacian::Robust,
        _ => Laplacian::Cotan,
    };
    let degenerate = r.degenerate_faces.repeated_index + r.degenerate_faces.zero_area;
    if degenerate > 0 {
        return Err(InputProblem::DegenerateFaces { count: degenerate });
    }
    if r.unreferenced_vertices > 0 {
        return Err(InputProblem::UnreferencedVertices {
            count: r.unreferenced_vertices,
        });
    }
    Ok(InputDecision {
        kind: ShapeKind::Mesh,
        laplacian,
        laplacian_name: if laplacian == Laplacian::Robust {
            "robust"
        } else {
            "cotan"
        },
        // an explicit `robust` needs no notice
        defects: defects.filter(|_| option != LaplacianOption::Robust),
    })
}

/// [`check_input`] for a point cloud's points.
///
/// # Cost
/// `O(n)`.
pub fn check_cloud(
    points: &[[f64; 3]],
    option: LaplacianOption,
) -> Result<InputDecision, InputProblem> {
    if option == LaplacianOption::Cotan {
        return Err(InputProblem::CloudWithCotan {
            points: points.len(),
        });
    }
    check_finite(points)?;
    Ok(InputDecision {
        kind: ShapeKind::PointCloud,
        laplacian: Laplacian::Robust,
        laplacian_name: "point-cloud",
        defects: None,
    })
}

fn check_finite(positions: &[[f64; 3]]) -> Result<(), InputProblem> {
    let bad = |p: &&[f64; 3]| p.iter().any(|v| !v.is_finite());
    match positions.iter().position(|p| bad(&p)) {
        Some(first) => Err(InputProblem::NonFinite {
            count: positions.iter().filter(bad).count(),
            first,
        }),
        None => Ok(()),
    }
}

/// First undirected edge with more than two incident faces, by smallest key.
fn first_non_manifold_edge(mesh: &TriMesh) -> Option<(u32, u32)> {
    let mut count = std::collections::BTreeMap::new();
    for f in &mesh.faces {
        for (a, b) in [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])] {
            *count.entry((a.min(b), a.max(b))).or_insert(0usize) += 1;
        }
    }
    count.into_iter().find(|(_, c)| *c > 2).map(|(e, _)| e)
}
