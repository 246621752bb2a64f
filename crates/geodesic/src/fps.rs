//! Farthest-point sampling.

use super::{EdgeGraph, ExactGeodesic, HeatSolver};
use crate::error::GeodesicError;
use mesh_io::TriMesh;

/// Distance used by [`fps`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Metric {
    /// Straight-line distance in R³.
    Euclidean,
    /// Shortest paths along edges ([`EdgeGraph`]).
    Dijkstra,
    /// Heat-method geodesics ([`HeatSolver`]).
    Heat,
    /// Exact polyhedral geodesics ([`ExactGeodesic`]); each new sample only
    /// propagates up to the current covering radius.
    Exact,
}

/// Lowers the covering distances `mind` of [`fps`] by the distances from a
/// new sample (a row truncated at the current covering radius where the
/// solver can stop early).
type LowerFn<'a> = Box<dyn FnMut(u32, &mut [f64]) -> Result<(), GeodesicError> + 'a>;

/// Farthest-point sampling: `samples[0] = seed_vertex`, then repeatedly the
/// vertex farthest (in `metric`) from all chosen samples. Deterministic; ties
/// go to the smallest vertex index. Returns `n_samples` distinct vertices
/// (vertices of components without a sample count as infinitely far).
///
/// # Errors
/// `seed_vertex ≥ n`, `n_samples > n` ([`GeodesicError::SizeMismatch`]) or a
/// mesh the chosen solver rejects.
///
/// # Performance
/// `n_samples` distance queries; with [`Metric::Exact`] and
/// [`Metric::Dijkstra`] each is truncated at the current covering radius.
pub fn fps(
    mesh: &TriMesh,
    n_samples: usize,
    seed_vertex: u32,
    metric: Metric,
) -> Result<Vec<u32>, GeodesicError> {
    let n = mesh.n_vertices();
    if seed_vertex as usize >= n {
        return Err(GeodesicError::IndexOutOfRange {
            what: "fps seed vertex",
            index: seed_vertex as usize,
            bound: n,
        });
    }
    if n_samples > n {
        return Err(GeodesicError::SizeMismatch {
            what: "fps samples (at most n vertices)",
            expected: n,
            got: n_samples,
        });
    }
    if n_samples == 0 {
        return Ok(Vec::new());
    }
    let by_rows = |row: Box<dyn Fn(u32, f64) -> Result<Vec<f64>, GeodesicError>>| -> LowerFn<'_> {
        Box::new(move |s, mind: &mut [f64]| {
            let radius = mind.iter().copied().fold(0.0f64, f64::max);
            let d = row(s, radius)?;
            for (m, &x) in mind.iter_mut().zip(&d) {
                if x < *m {
                    *m = x;
                }
            }
            Ok(())
        })
    };
    let mut lower: LowerFn<'_> = match metric {
        Metric::Euclidean => euclidean_lower(mesh),
        Metric::Dijkstra => {
            let g = EdgeGraph::new(mesh)?;
            by_rows(Box::new(move |s, r| g.distances_within(&[s], r)))
        }
        Metric::Heat => {
            let h = HeatSolver::new(mesh)?;
            by_rows(Box::new(move |s, _| h.distance(&[s])))
        }
        Metric::Exact => {
            let e = ExactGeodesic::new(mesh)?;
            by_rows(Box::new(move |s, r| e.distances_within(&[s], r)))
        }
    };
    let mut samples = Vec::with_capacity(n_samples);
    let mut mind = vec![f64::INFINITY; n];
    let mut next = seed_vertex;
    loop {
        samples.push(next);
        mind[next as usize] = 0.0;
        if samples.len() == n_samples {
            break;
        }
        lower(next, &mut mind)?;
        mind[next as usize] = 0.0;
        next = farthest(&mind, &samples);
    }
    Ok(samples)
}

/// The next sample: the vertex farthest from the chosen ones (`mind`, 0 at
/// the samples), smallest index on ties; when every remaining vertex
/// coincides with a sample, the first unused vertex. `O(n)`.
fn farthest(mind: &[f64], samples: &[u32]) -> u32 {
    let mut best = 0usize;
    for v in 1..mind.len() {
        if mind[v] > mind[best] {
            best = v;
        }
    }
    if mind[best] <= 0.0 {
        let used: std::collections::HashSet<u32> = samples.iter().copied().collect();
        best = (0..mind.len() as u32)
            .find(|v| !used.contains(v))
            .unwrap_or(0) as usize;
    }
    best as u32
}

/// The covering-distance update of [`fps`] with [`Metric::Euclidean`],
/// without a distance row per sample: positions in three coordinate arrays,
/// one pass computing `‖p_s − q‖` with the same operations as a row would
/// and lowering `mind` (compiled for AVX2 through `pulp` when the CPU has
/// it; `sqrt` is exact in every instruction set, so the samples are the
/// same). `O(n)` per sample, no allocation per sample.
fn euclidean_lower(mesh: &TriMesh) -> LowerFn<'_> {
    let coord = |c: usize| -> Vec<f64> { mesh.positions.iter().map(|p| p[c]).collect() };
    let (xs, ys, zs) = (coord(0), coord(1), coord(2));
    struct Lower<'a> {
        p: [f64; 3],
        xyz: [&'a [f64]; 3],
        mind: &'a mut [f64],
    }
    impl pulp::WithSimd for Lower<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _simd: S) {
            let [xs, ys, zs] = self.xyz;
            let p = self.p;
            let it = self.mind.iter_mut().zip(xs).zip(ys).zip(zs);
            for (((m, &x), &y), &z) in it {
                let d = ((p[0] - x).powi(2) + (p[1] - y).powi(2) + (p[2] - z).powi(2)).sqrt();
                *m = if d < *m { d } else { *m };
            }
        }
    }
    let arch = pulp::Arch::new();
    Box::new(move |s, mind: &mut [f64]| {
        arch.dispatch(Lower {
            p: mesh.positions[s as usize],
            xyz: [&xs, &ys, &zs],
            mind,
        });
        Ok(())
    })
}

/// A seed for farthest-point sampling that does not depend on the vertex
/// order, position or rotation of the mesh: the vertex farthest from the
/// vertex centroid (ties: smallest index). Cost `O(n)`.
pub fn canonical_seed(mesh: &TriMesh) -> u32 {
    let n = mesh.n_vertices().max(1) as f64;
    let c = mesh.positions.iter().fold([0.0; 3], |a, p| {
        [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]
    });
    let d = |p: &[f64; 3]| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
    let mut best = (0u32, f64::NEG_INFINITY);
    for (i, p) in mesh.positions.iter().enumerate() {
        if d(p) > best.1 {
            best = (i as u32, d(p));
        }
    }
    best.0
}
