//! Smoothness of a pointwise map as edge-length distortion.

use crate::error::FmapError;
use crate::geodesic::rows::map_par;
use crate::geodesic::DistanceSolver;
use crate::PointMap;
use faer::Par;
use mesh_io::mesh::{norm, sub};
use mesh_io::TriMesh;

/// How image edge lengths on X are measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DistortionMetric {
    /// `ℓ_X(a, b) = |p_a − p_b|` (chord in R³). Cheap; the default.
    #[default]
    Euclidean,
    /// `ℓ_X(a, b)` = geodesic distance on X from the solver passed to
    /// [`edge_distortion`] (grouped queries by `T(u)`).
    Geodesic,
}

/// Mean edge-length ratio of `T : Y → X` over the undirected edges `(u, v)`
/// of Y:
///
/// `(1/|E|) Σ ℓ_X(T(u), T(v)) / |p_u − p_v|`,
///
/// 1 for an isometry restricted to edges, 0 if every edge collapses,
/// large for a noisy map. Edge lengths on Y are Euclidean (edges are
/// straight); on X they are Euclidean or geodesic per `metric` (geodesic
/// needs `solver_x`).
///
/// # Errors
/// Size mismatches, or [`DistortionMetric::Geodesic`] without a solver.
pub fn edge_distortion(
    mesh_y: &TriMesh,
    mesh_x: &TriMesh,
    map: &PointMap,
    metric: DistortionMetric,
    solver_x: Option<&dyn DistanceSolver>,
    par: Par,
) -> Result<f64, FmapError> {
    if map.n_source() != mesh_y.n_vertices() || map.n_target != mesh_x.n_vertices() {
        return Err(FmapError::SizeMismatch {
            what: "point map vs meshes (n_Y, n_X)",
            expected: mesh_y.n_vertices(),
            got: map.n_source(),
        });
    }
    let mut edges: Vec<(u32, u32)> = mesh_y
        .faces
        .iter()
        .flat_map(|f| (0..3).map(move |i| (f[i].min(f[(i + 1) % 3]), f[i].max(f[(i + 1) % 3]))))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    if edges.is_empty() {
        return Err(FmapError::Empty { what: "edges of Y" });
    }
    let len_y: Vec<f64> = edges
        .iter()
        .map(|&(u, v)| {
            norm(sub(
                mesh_y.positions[u as usize],
                mesh_y.positions[v as usize],
            ))
        })
        .collect();
    let img: Vec<f64> = match metric {
        DistortionMetric::Euclidean => edges
            .iter()
            .map(|&(u, v)| {
                let (a, b) = (map.target[u as usize], map.target[v as usize]);
                norm(sub(
                    mesh_x.positions[a as usize],
                    mesh_x.positions[b as usize],
                ))
            })
            .collect(),
        DistortionMetric::Geodesic => {
            let solver = solver_x.ok_or(FmapError::Empty {
                what: "geodesic solver on X for edge distortion",
            })?;
            // group edges by T(u)
            let mut order: Vec<usize> = (0..edges.len()).collect();
            order.sort_by_key(|&k| (map.target[edges[k].0 as usize], k));
            let mut groups: Vec<(u32, Vec<usize>)> = Vec::new();
            for k in order {
                let a = map.target[edges[k].0 as usize];
                match groups.last_mut() {
                    Some((ga, ks)) if *ga == a => ks.push(k),
                    _ => groups.push((a, vec![k])),
                }
            }
            let res = map_par(groups.len(), par, |g| {
                let (a, ks) = &groups[g];
                let t: Vec<u32> = ks
                    .iter()
                    .map(|&k| map.target[edges[k].1 as usize])
                    .collect();
                solver.distances_to_targets(&[*a], &t)
            });
            let mut out = vec![0.0; edges.len()];
            for ((_, ks), r) in groups.iter().zip(res) {
                for (&k, d) in ks.iter().zip(r?) {
                    out[k] = d;
                }
            }
            out
        }
    };
    let mut sum = 0.0;
    let mut cnt = 0usize;
    for (l, i) in len_y.iter().zip(&img) {
        if *l > 0.0 {
            sum += (i / l).abs();
            cnt += 1;
        }
    }
    if cnt == 0 {
        return Err(FmapError::DegenerateMesh {
            reason: "all edges of Y have zero length",
        });
    }
    Ok(sum / cnt as f64)
}
