//! Intrinsic colours for correspondence pictures: a geodesic segmentation
//! of the target that does not depend on its pose.
//!
//! The target is cut into the Voronoi cells (edge-path distance) of
//! `N_SEGMENTS` geodesic farthest points — on a body: hands, feet, head and
//! torso parts — each cell gets its own colour from a fixed palette,
//! brightened towards its centre. Pulled back to the source through the map,
//! a correct map shows the same colours on the same parts in any pose; a
//! left–right flip swaps the colours of the two hands and feet, so it is
//! visible at a glance (unlike colouring by position, which depends on the
//! pose).

use fmap_core::geodesic::{fps, EdgeGraph, Metric};
use mesh_io::TriMesh;

/// Number of segments.
pub const N_SEGMENTS: usize = 8;

/// Distinct, colour-blind-friendly hues (Okabe–Ito, plus grey-blue).
const PALETTE: [[u8; 3]; N_SEGMENTS] = [
    [230, 159, 0],
    [86, 180, 233],
    [0, 158, 115],
    [240, 228, 66],
    [0, 114, 178],
    [213, 94, 0],
    [204, 121, 167],
    [120, 120, 160],
];

/// Per-vertex colours of `mesh` (`n_vertices` entries): palette colour of
/// the nearest of the segment centres, lighter near the centre. Vertices
/// unreachable from every centre are grey.
///
/// # Errors
/// Meshes the edge graph rejects (no vertices, bad indices).
///
/// # Performance
/// `2 · N_SEGMENTS` Dijkstra runs, `O(N_SEGMENTS · E log n)`.
pub fn segment_colors(mesh: &TriMesh) -> anyhow::Result<Vec<[u8; 3]>> {
    let n = mesh.n_vertices();
    // The first farthest point starts from vertex 0, an arbitrary vertex;
    // drop it so the centres are extremities and well spread.
    let k = (N_SEGMENTS + 1).min(n);
    let centres: Vec<u32> = fps(mesh, k, 0, Metric::Dijkstra)?
        .into_iter()
        .skip(usize::from(k > 1))
        .collect();
    let graph = EdgeGraph::new(mesh)?;
    let mut best = vec![(f64::INFINITY, usize::MAX); n];
    for (s, &c) in centres.iter().enumerate() {
        let d = graph.distances(&[c])?;
        for (b, &dv) in best.iter_mut().zip(&d) {
            if dv < b.0 {
                *b = (dv, s);
            }
        }
    }
    let reach = best
        .iter()
        .filter(|b| b.0.is_finite())
        .fold(0.0f64, |m, b| m.max(b.0))
        .max(f64::MIN_POSITIVE);
    Ok(best
        .iter()
        .map(|&(d, s)| {
            if s == usize::MAX {
                return [160, 160, 160];
            }
            let lift = 0.35 * (1.0 - (d / reach).min(1.0));
            PALETTE[s].map(|c| (c as f64 + lift * (255.0 - c as f64)).round() as u8)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_pose_independent_and_cover_the_mesh() {
        // A rigid motion changes every position but no colour. The sphere
        // is bumped so that no two farthest-point candidates tie (ties on a
        // perfect icosphere are broken by round-off).
        let mut m = mesh_gen::icosphere(3);
        for p in &mut m.positions {
            let s = 1.0 + 0.2 * (3.0 * p[0] + 2.0 * p[1]).sin() * (5.0 * p[2]).cos();
            *p = p.map(|c| c * s);
        }
        let mut r = m.clone();
        for p in &mut r.positions {
            *p = [10.0 + p[1], -p[0], 3.0 + p[2]];
        }
        let (a, b) = (segment_colors(&m).unwrap(), segment_colors(&r).unwrap());
        assert_eq!(a, b);
        let distinct: std::collections::BTreeSet<[u8; 3]> = a.iter().copied().collect();
        assert!(distinct.len() > N_SEGMENTS, "{}", distinct.len());
        // Every palette hue is used (each segment owns vertices).
        for hue in PALETTE {
            assert!(
                a.iter().any(|c| (0..3).all(|k| c[k] >= hue[k])),
                "{hue:?} unused"
            );
        }
    }
}
