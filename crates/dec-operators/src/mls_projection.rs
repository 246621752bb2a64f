//! Moving-least-squares projection of a point cloud onto a local quadric:
//! the denoising step before the point-cloud Laplacian of a scan.
//!
//! Noise along the normal of about one sample spacing (a depth sensor, a
//! photogrammetric scan) makes the 3-D edge lengths of the local
//! triangulations, and with them the Laplacian's metric, wrong by tens of
//! per cent; a least-squares surface through each neighbourhood averages it
//! out while keeping the curvature a plane fit would flatten.

use mesh_io::mesh::{cross, dot, sub};

use crate::point_cloud_laplacian::{neighbourhoods, tangent_frame};
use crate::DecError;

/// Each point moved along its local normal onto the least-squares quadric
/// height field `w = a + b·u + c·v + d·u² + e·u·v + f·v²` of its
/// `n_neighbors` nearest neighbours (and itself), written in the PCA frame
/// `(u, v, w)` of the neighbourhood at the point (the frame of
/// [`point_cloud_laplacian`](fn@crate::point_cloud_laplacian)): the new
/// point is `p + a·n`. One pass, every fit on the input points
/// (Jacobi-style: the order of the points does not matter). A point whose
/// neighbourhood is degenerate for a quadric (too few points off a line)
/// gets the plane fit `w = a + b·u + c·v`, and stays where it is if that is
/// degenerate too. `n` points in, `n` out, same order. Deterministic.
///
/// ```
/// use dec_operators::mls_project;
/// // a noisy sample of the unit sphere: the projection brings it closer
/// let n = 2000;
/// let pts: Vec<[f64; 3]> = (0..n)
///     .map(|i| {
///         let z = 1.0 - (2 * i + 1) as f64 / n as f64;
///         let r = (1.0 - z * z).sqrt();
///         let t = i as f64 * 2.399_963;
///         let s = 1.0 + 0.02 * ((i * 7919 % 101) as f64 / 50.0 - 1.0); // ±2 % radial noise
///         [s * r * t.cos(), s * r * t.sin(), s * z]
///     })
///     .collect();
/// let rms = |p: &[[f64; 3]]| {
///     (p.iter().map(|q| ((q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt() - 1.0).powi(2)).sum::<f64>()
///         / p.len() as f64)
///         .sqrt()
/// };
/// let smooth = mls_project(&pts, 30).unwrap();
/// assert!(rms(&smooth) < 0.3 * rms(&pts), "{} vs {}", rms(&smooth), rms(&pts));
/// ```
///
/// # Errors
/// [`DecError::NonFiniteCoordinate`], [`DecError::InvalidOption`] for
/// fewer than 4 points or `n_neighbors < 3`, [`DecError::NeighbourSearch`].
///
/// # Performance
/// One k-d tree query per point and a 6 × 6 solve: `O(n·(k log n + k))`.
pub fn mls_project(points: &[[f64; 3]], n_neighbors: usize) -> Result<Vec<[f64; 3]>, DecError> {
    let all = neighbourhoods(points, n_neighbors)?;
    Ok(points
        .iter()
        .zip(&all)
        .map(|(&p, neigh)| {
            let Some((e1, e2)) = tangent_frame(points, p, neigh) else {
                return p;
            };
            let nrm = cross(e1, e2);
            // local coordinates of the neighbourhood, the point itself first
            let local: Vec<[f64; 3]> = std::iter::once([0.0; 3])
                .chain(neigh.iter().map(|&(_, j)| {
                    let d = sub(points[j], p);
                    [dot(d, e1), dot(d, e2), dot(d, nrm)]
                }))
                .collect();
            let h = neigh
                .last()
                .map_or(1.0, |&(d2, _)| d2.sqrt())
                .max(f64::MIN_POSITIVE);
            let height = fit_height(&local, h, 6).or_else(|| fit_height(&local, h, 3));
            match height {
                Some(a) => [p[0] + a * nrm[0], p[1] + a * nrm[1], p[2] + a * nrm[2]],
                None => p,
            }
        })
        .collect())
}

/// Least-squares height at `(0, 0)` of the first `m` monomials
/// `1, u, v, u², uv, v²` (`m` = 3 or 6) through `local` (`(u, v, w)`),
/// with `u, v` scaled by `h` for conditioning; `None` when the normal
/// equations are singular to `1e-10` relative.
fn fit_height(local: &[[f64; 3]], h: f64, m: usize) -> Option<f64> {
    let mut g = [[0.0; 6]; 6];
    let mut r = [0.0; 6];
    for q in local {
        let (u, v) = (q[0] / h, q[1] / h);
        let phi = [1.0, u, v, u * u, u * v, v * v];
        for i in 0..m {
            for j in 0..m {
                g[i][j] += phi[i] * phi[j];
            }
            r[i] += phi[i] * q[2];
        }
    }
    // Gaussian elimination with partial pivoting on the m × m system
    let scale = (0..m).map(|i| g[i][i]).fold(0.0, f64::max);
    for c in 0..m {
        let piv = (c..m).max_by(|&a, &b| g[a][c].abs().total_cmp(&g[b][c].abs()))?;
        if g[piv][c].abs() <= 1e-10 * scale {
            return None;
        }
        g.swap(c, piv);
        r.swap(c, piv);
        let pivot_row = g[c];
        for row in c + 1..m {
            let f = g[row][c] / pivot_row[c];
            for (x, p) in g[row][c..m].iter_mut().zip(&pivot_row[c..m]) {
                *x -= f * p;
            }
            r[row] -= f * r[c];
        }
    }
    let mut x = [0.0; 6];
    for c in (0..m).rev() {
        let s: f64 = (c + 1..m).map(|j| g[c][j] * x[j]).sum();
        x[c] = (r[c] - s) / g[c][c];
    }
    x[0].is_finite().then_some(x[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a tilted plane are on a (linear) height field in any
    /// frame: the projection leaves them in place.
    #[test]
    fn plane_points_are_fixed() {
        let pts: Vec<[f64; 3]> = (0..400)
            .map(|i| {
                let (u, v) = ((i % 20) as f64 / 10.0 - 1.0, (i / 20) as f64 / 10.0 - 1.0);
                let (u, v) = (u + 0.013 * (i as f64).sin(), v + 0.011 * (i as f64).cos());
                [u, v, 0.3 * u - 0.7 * v + 0.2]
            })
            .collect();
        let out = mls_project(&pts, 20).unwrap();
        for (a, b) in pts.iter().zip(&out) {
            let d = sub(*a, *b);
            assert!(dot(d, d).sqrt() < 1e-9, "{a:?} moved to {b:?}");
        }
    }

    #[test]
    fn errors_are_typed() {
        assert!(matches!(
            mls_project(&[[0.0; 3]; 3], 10),
            Err(DecError::InvalidOption { .. })
        ));
        let mut p = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        p[2][2] = f64::INFINITY;
        assert!(matches!(
            mls_project(&p, 3),
            Err(DecError::NonFiniteCoordinate { vertex: 2 })
        ));
    }
}
