//! Implicit surface → clean closed manifold triangle mesh (surface nets,
//! cleaning, relaxation, checks, deterministic retries).

use crate::error::MeshGenError;
use crate::surface_nets::{laplacian_smooth, project_to_surface, surface_nets, Grid};
use crate::topology::{check_closed_manifold, keep_largest_component};
use mesh_io::TriMesh;

/// Settings of [`polygonise`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolygoniseParams {
    /// Grid spacing `h` (metres); the vertex count scales like `area / h²`.
    pub h: f64,
    /// Grid origin offset, in cells (`[0, 1)³`); changes connectivity.
    pub offset: [f64; 3],
    /// Relaxation rounds (uniform Laplacian step 0.5, then projection back
    /// onto `f = 0`). Default 3.
    pub relax_rounds: usize,
    /// How many shifted grids to try before giving up. Default 8.
    pub max_tries: usize,
}

impl PolygoniseParams {
    /// Spacing `h`, offset ½ cell, 3 relaxation rounds, 8 tries.
    pub fn new(h: f64) -> Self {
        PolygoniseParams {
            h,
            offset: [0.5, 0.5, 0.5],
            relax_rounds: 3,
            max_tries: 8,
        }
    }
}

/// Polygonise `{field = 0}` inside the box `[lo, hi]` (the field must be
/// positive outside it): surface nets on a grid of spacing `params.h`,
/// keep the largest component, relax, project onto the surface, and check
/// with [`check_closed_manifold`]. On failure, retry on grids shifted by a
/// fixed deterministic sequence of sub-cell offsets.
///
/// # Errors
/// [`MeshGenError::Polygonise`] if every grid fails (features thinner than
/// about two cells), [`MeshGenError::InvalidParameter`] for `h ≤ 0`.
///
/// # Performance
/// `O(V_box / h³)` field evaluations per try.
pub fn polygonise(
    field: &dyn Fn([f64; 3]) -> f64,
    lo: [f64; 3],
    hi: [f64; 3],
    params: &PolygoniseParams,
) -> Result<TriMesh, MeshGenError> {
    let h = params.h;
    if !(h > 0.0 && h.is_finite()) {
        return Err(MeshGenError::InvalidParameter(format!(
            "grid spacing h = {h}"
        )));
    }
    let mut last = MeshGenError::InvalidParameter("max_tries = 0".into());
    for t in 0..params.max_tries {
        let shift = [0.381_966, 0.618_034, 0.236_068];
        let mut off = [0.0; 3];
        for a in 0..3 {
            off[a] = (params.offset[a] + t as f64 * shift[a]).fract();
        }
        let grid = Grid::covering(lo, hi, 2.0 * h, h, off);
        let raw = surface_nets(field, &grid);
        let mut mesh = keep_largest_component(&raw);
        // Projection first so relaxation works on surface points.
        project_to_surface(&mut mesh, field, 0.05 * h, h, 4);
        for _ in 0..params.relax_rounds {
            laplacian_smooth(&mut mesh, 0.5);
            project_to_surface(&mut mesh, field, 0.05 * h, h, 4);
        }
        match check_closed_manifold(&mesh) {
            Ok(_) => return Ok(mesh),
            Err(e) => last = e,
        }
    }
    Err(MeshGenError::Polygonise {
        tries: params.max_tries,
        last: Box::new(last),
    })
}
