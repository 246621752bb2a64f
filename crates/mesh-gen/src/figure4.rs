//! The deformed sphere pair of the paper's Figure 4.

use crate::primitives::icosphere;
use crate::vec3::{add, cross, dot, normalized, scale, V3};
use mesh_io::TriMesh;
use std::f64::consts::PI;

/// Axis of the expanded bump ("left").
pub const BUMP_AXIS: [f64; 3] = [-1.0, 0.0, 0.0];
/// Axis of the contracted cap ("top", +y as in the other fixtures).
pub const CAP_AXIS: [f64; 3] = [0.0, 1.0, 0.0];

/// The sphere pair `(M, N, region_a, region_b)` of Figure 4 (Huang &
/// Ovsjanikov 2017): `M` is the unit icosphere of level 4 (2562 vertices),
/// `N` the same connectivity deformed twice:
///
/// * **region A — expansion on the left** (around [`BUMP_AXIS`] = −x): a
///   radial bump `r = 1 + 0.35 φ(θ_A)`, `φ(θ) = ½(1 + cos(π θ / 0.65))` for
///   `θ < 0.65` rad, so areas there grow (≈ ×1.8 at the centre);
/// * **region B — contraction at the top** (around [`CAP_AXIS`] = +y): an
///   intrinsic squeeze, the polar angle from the axis is remapped
///   `θ ↦ θ (1 − 0.6 ψ(θ))`, `ψ(θ) = ½(1 + cos(π θ / 0.8))` for `θ < 0.8`
///   (monotone, C¹), so areas near the pole shrink (≈ ×0.16 at the centre)
///   while the surface stays on the unit sphere.
///
/// The top deformation is the stronger one in `|log(area ratio)|`, as in the
/// paper's figure. `region_a[v]` / `region_b[v]` are 0/1 masks (per vertex,
/// valid on both meshes since they share vertices) of the cores
/// `θ_A < 0.35` and `θ_B < 0.3` (the two deformed zones are disjoint: 0.65 + 0.8 < π/2) (angles measured on `M`).
///
/// # Example
/// ```
/// let (m, n, a, b) = mesh_gen::figure4_spheres();
/// assert_eq!(m.faces, n.faces);
/// assert!(a.iter().zip(&b).all(|(x, y)| x * y == 0.0)); // disjoint regions
/// ```
pub fn figure4_spheres() -> (TriMesh, TriMesh, Vec<f64>, Vec<f64>) {
    let m = icosphere(4);
    let a_axis = normalized(BUMP_AXIS);
    let b_axis = normalized(CAP_AXIS);
    let (theta_a_max, theta_b_max) = (0.65, 0.8);
    let mut region_a = Vec::with_capacity(m.n_vertices());
    let mut region_b = Vec::with_capacity(m.n_vertices());
    let positions: Vec<V3> = m
        .positions
        .iter()
        .map(|&p| {
            let ta = dot(p, a_axis).clamp(-1.0, 1.0).acos();
            let tb = dot(p, b_axis).clamp(-1.0, 1.0).acos();
            region_a.push(if ta < 0.35 { 1.0 } else { 0.0 });
            region_b.push(if tb < 0.3 { 1.0 } else { 0.0 });
            // contraction: rotate p towards the pole in the plane (axis, p)
            let mut q = p;
            if tb < theta_b_max && tb > 1e-12 {
                let psi = 0.5 * (1.0 + (PI * tb / theta_b_max).cos());
                let tb_new = tb * (1.0 - 0.6 * psi);
                let perp = normalized(cross(cross(b_axis, p), b_axis));
                q = add(scale(b_axis, tb_new.cos()), scale(perp, tb_new.sin()));
            }
            // expansion: radial bump
            let r = if ta < theta_a_max {
                1.0 + 0.35 * 0.5 * (1.0 + (PI * ta / theta_a_max).cos())
            } else {
                1.0
            };
            scale(q, r)
        })
        .collect();
    let n = TriMesh::new(positions, m.faces.clone());
    (m, n, region_a, region_b)
}
