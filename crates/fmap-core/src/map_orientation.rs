//! Local orientation check of a pointwise map, independent of the
//! descriptors that produced it.
//!
//! For `T : Y → X` (`target[y] = x`, the crate's direction) and a set of
//! patch centres `v` on Y (farthest-point samples), each patch is the edge
//! ball `B(v, r)` of Y. Its vertices are written in the tangent plane of the
//! patch (`p_i`, 2-D; normal: the mean vertex normal over the ball) and their
//! images in the tangent plane of the image (`q_i`, 2-D; the mean normal of
//! the image vertices). Mean normals keep the check reliable under noise of
//! the order of an edge length (scans, point clouds), which tilts single
//! vertex normals by tens of degrees. The least-squares Jacobian `J`
//! (`q − q̄ ≈ J (p − p̄)`) is split into its conformal and anti-conformal parts,
//! `J = σ₊ R₊ + σ₋ R₋` (`R₊` a rotation, `R₋` a reflection), and the patch
//! gets the **signed conformality** `s = (σ₊ − σ₋)/(σ₊ + σ₋) ∈ [−1, 1]`:
//! `+1` an orientation-preserving similarity, `−1` a mirror image, near `0`
//! a degenerate (collapsed or sheared) patch.
//!
//! A patch is *torn* when its images do not stay local: the mean distance of
//! the images from their centroid exceeds `tear_factor` times that of the
//! patch itself (the map scatters the patch), or `J` collapses. Torn patches
//! have no orientation and count apart.
//!
//! # Conventions
//! Normals are the area-weighted vertex normals of the faces' vertex order
//! (right-hand rule); both meshes must be consistently oriented, both
//! outward or both inward. The patch radius is a fraction of `√area(Y)`, so
//! the check is scale invariant; the tear test compares lengths on Y and X
//! after dividing each by `√area` of its mesh.
//!
//! # Example
//! The identity of a sphere preserves orientation everywhere; its mirror
//! image `(x, y, z) ↦ (−x, y, z)` reverses it everywhere:
//! ```
//! use fmap_core::map_orientation::{map_orientation, OrientationOptions};
//! use fmap_core::PointMap;
//!
//! let s = mesh_gen::icosphere(3);
//! let n = s.n_vertices();
//! let id = PointMap::new((0..n as u32).collect(), n);
//! let opts = OrientationOptions::default();
//! let r = map_orientation(&s, &s, &id, &opts).unwrap();
//! assert!(r.preserved > 0.99 && r.reversed == 0.0);
//! // The mirror: vertex i goes to the vertex nearest to (−x, y, z).
//! let mirror: Vec<u32> = s.positions.iter().map(|p| {
//!     let q = [-p[0], p[1], p[2]];
//!     (0..n).min_by(|&a, &b| {
//!         let d = |i: usize| (0..3).map(|k| (s.positions[i][k] - q[k]).powi(2)).sum::<f64>();
//!         d(a).total_cmp(&d(b))
//!     }).unwrap() as u32
//! }).collect();
//! let r = map_orientation(&s, &s, &PointMap::new(mirror, n), &opts).unwrap();
//! assert!(r.reversed > 0.99 && r.preserved == 0.0);
//! ```

use crate::error::FmapError;
use crate::geodesic::{fps, EdgeGraph, Metric};
use crate::types::PointMap;
use mesh_io::TriMesh;

/// Options of [`map_orientation`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct OrientationOptions {
    /// Patch centres (Euclidean farthest-point samples of Y). Default 300.
    pub n_patches: usize,
    /// Patch radius as a fraction of `√area(Y)`. Default 0.05 (≈ 9 cm on a
    /// 1.7 m body; chosen on FAUST_r tr_reg_000–019: well above the ~1–2 %
    /// noise of a good map, well below a limb).
    pub radius: f64,
    /// `|s|` below this counts as neither preserved nor reversed. Default 0.2.
    pub min_conformality: f64,
    /// Image spread over patch spread (both per `√area`) above which a patch
    /// is torn. Default 3.
    pub tear_factor: f64,
}

impl Default for OrientationOptions {
    fn default() -> Self {
        Self {
            n_patches: 300,
            radius: 0.05,
            min_conformality: 0.2,
            tear_factor: 3.0,
        }
    }
}

/// One patch of [`OrientationReport`].
#[derive(Clone, Debug, PartialEq)]
pub struct PatchOrientation {
    /// Patch centre (vertex of Y).
    pub vertex: u32,
    /// Signed conformality `s ∈ [−1, 1]` of the fitted Jacobian (module
    /// docs); `NaN` for torn patches.
    pub signed_conformality: f64,
    /// Whether the patch is torn (images not local, or `J` collapsed).
    pub torn: bool,
}

/// Output of [`map_orientation`]; fractions are of the patches (the
/// farthest-point centres cover Y roughly uniformly by area).
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationReport {
    /// Fraction of patches with `s ≥ min_conformality`.
    pub preserved: f64,
    /// Fraction of patches with `s ≤ −min_conformality`.
    pub reversed: f64,
    /// Fraction of torn patches.
    pub torn: f64,
    /// Mean `s` over the patches that are not torn (0 if all are).
    pub mean_conformality: f64,
    /// Every patch, in farthest-point order.
    pub patches: Vec<PatchOrientation>,
}

use mesh_io::mesh::{cross, dot, sub};
fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(a, a).sqrt();
    (n > 0.0 && n.is_finite()).then(|| a.map(|c| c / n))
}

/// Orthonormal tangent frame `(e₁, e₂)` with `e₁ × e₂ = n`.
fn frame(n: [f64; 3]) -> Option<([f64; 3], [f64; 3])> {
    let n = unit(n)?;
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = unit(cross(helper, n))?;
    let e2 = cross(n, e1);
    Some((e1, e2))
}

/// `Σ_i normals[i]` over the vertices `idx` (repeats count).
fn normal_sum(normals: &[[f64; 3]], idx: impl Iterator<Item = usize>) -> [f64; 3] {
    idx.fold([0.0; 3], |a, i| {
        let n = normals[i];
        [a[0] + n[0], a[1] + n[1], a[2] + n[2]]
    })
}

fn total_area(mesh: &TriMesh) -> f64 {
    mesh.faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| mesh.positions[i as usize]);
            0.5 * dot(cross(sub(b, a), sub(c, a)), cross(sub(b, a), sub(c, a))).sqrt()
        })
        .sum()
}

/// Local orientation check of `T : Y → X` (`map.target[y] = x`) with
/// `mesh_y` the domain and `mesh_x` the codomain (module docs).
///
/// # Errors
/// [`FmapError::SizeMismatch`] if the map does not fit the meshes, and the
/// mesh errors of [`EdgeGraph::new`] / [`fps`].
///
/// # Performance
/// `n_patches` truncated Dijkstra runs on Y (each `O(n_Y)` for the distance
/// array plus the ball) and a 2×2 fit per patch; about 10 ms for 300 patches
/// on a 5k-vertex mesh.
pub fn map_orientation(
    mesh_y: &TriMesh,
    mesh_x: &TriMesh,
    map: &PointMap,
    opts: &OrientationOptions,
) -> Result<OrientationReport, FmapError> {
    let (ny, nx) = (mesh_y.n_vertices(), mesh_x.n_vertices());
    if map.target.len() != ny || map.n_target != nx {
        return Err(FmapError::SizeMismatch {
            what: "orientation check: map length vs vertices of Y",
            expected: ny,
            got: map.target.len(),
        });
    }
    let graph = EdgeGraph::new(mesh_y)?;
    let n_patches = opts.n_patches.clamp(1, ny);
    let centres = fps(mesh_y, n_patches, 0, Metric::Euclidean)?;
    let (sy, sx) = (total_area(mesh_y).sqrt(), total_area(mesh_x).sqrt());
    let radius = opts.radius * sy;
    let normals_y = dec_operators::vertex_normals(mesh_y);
    let normals_x = dec_operators::vertex_normals(mesh_x);
    let mut patches = Vec::with_capacity(centres.len());
    for &v in &centres {
        let dist = graph.distances_within(&[v], radius)?;
        let ball: Vec<usize> = (0..ny).filter(|&i| dist[i] <= radius).collect();
        let tv = map.target[v as usize] as usize;
        let fit = (|| {
            if ball.len() < 4 {
                return None;
            }
            // The frames of the patch and of its image: their mean normals
            // (a centre vertex's own normal is tilted by noise).
            let (a1, a2) = frame(normal_sum(&normals_y, ball.iter().copied()))?;
            let (b1, b2) = frame(normal_sum(
                &normals_x,
                ball.iter().map(|&i| map.target[i] as usize),
            ))?;
            let py: Vec<[f64; 2]> = ball
                .iter()
                .map(|&i| {
                    let d = sub(mesh_y.positions[i], mesh_y.positions[v as usize]);
                    [dot(d, a1), dot(d, a2)]
                })
                .collect();
            let px: Vec<[f64; 2]> = ball
                .iter()
                .map(|&i| {
                    let d = sub(
                        mesh_x.positions[map.target[i] as usize],
                        mesh_x.positions[tv],
                    );
                    [dot(d, b1), dot(d, b2)]
                })
                .collect();
            Some(fit_patch(&py, &px, sy, sx, opts.tear_factor))
        })();
        let (s, torn) = match fit {
            Some(Some(s)) => (s, false),
            _ => (f64::NAN, true),
        };
        patches.push(PatchOrientation {
            vertex: v,
            signed_conformality: s,
            torn,
        });
    }
    let n = patches.len() as f64;
    let frac =
        |f: &dyn Fn(&PatchOrientation) -> bool| patches.iter().filter(|p| f(p)).count() as f64 / n;
    let m = opts.min_conformality;
    let ok: Vec<f64> = patches
        .iter()
        .filter(|p| !p.torn)
        .map(|p| p.signed_conformality)
        .collect();
    Ok(OrientationReport {
        preserved: frac(&|p| !p.torn && p.signed_conformality >= m),
        reversed: frac(&|p| !p.torn && p.signed_conformality <= -m),
        torn: frac(&|p| p.torn),
        mean_conformality: if ok.is_empty() {
            0.0
        } else {
            ok.iter().sum::<f64>() / ok.len() as f64
        },
        patches,
    })
}

/// Signed conformality of the least-squares 2×2 map `p ↦ q` (both centred),
/// or `None` if the patch is degenerate or torn. `sy`, `sx`: `√area` of the
/// two meshes (spreads are compared per unit `√area`).
fn fit_patch(p: &[[f64; 2]], q: &[[f64; 2]], sy: f64, sx: f64, tear: f64) -> Option<f64> {
    let n = p.len() as f64;
    let mean = |v: &[[f64; 2]]| {
        let s = v.iter().fold([0.0, 0.0], |a, x| [a[0] + x[0], a[1] + x[1]]);
        [s[0] / n, s[1] / n]
    };
    let (mp, mq) = (mean(p), mean(q));
    // S_pp = Σ p̃ p̃ᵀ, S_qp = Σ q̃ p̃ᵀ.
    let (mut spp, mut sqp) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
    let (mut spread_p, mut spread_q) = (0.0, 0.0);
    for (a, b) in p.iter().zip(q) {
        let pa = [a[0] - mp[0], a[1] - mp[1]];
        let qb = [b[0] - mq[0], b[1] - mq[1]];
        spread_p += (pa[0] * pa[0] + pa[1] * pa[1]).sqrt();
        spread_q += (qb[0] * qb[0] + qb[1] * qb[1]).sqrt();
        for r in 0..2 {
            for c in 0..2 {
                spp[r][c] += pa[r] * pa[c];
                sqp[r][c] += qb[r] * pa[c];
            }
        }
    }
    if spread_q / sx > tear * spread_p / sy {
        return None;
    }
    let det = spp[0][0] * spp[1][1] - spp[0][1] * spp[1][0];
    let tr = spp[0][0] + spp[1][1];
    // Ill-conditioned patch (nearly 1-D in the tangent plane), NaN included.
    if det.is_nan() || det <= 1e-6 * tr * tr {
        return None;
    }
    let inv = [
        [spp[1][1] / det, -spp[0][1] / det],
        [-spp[1][0] / det, spp[0][0] / det],
    ];
    // J = S_qp S_pp⁻¹.
    let j = |r: usize, c: usize| sqp[r][0] * inv[0][c] + sqp[r][1] * inv[1][c];
    let (a, b, c, d) = (j(0, 0), j(0, 1), j(1, 0), j(1, 1));
    let conf = 0.5 * ((a + d).powi(2) + (c - b).powi(2)).sqrt();
    let anti = 0.5 * ((a - d).powi(2) + (b + c).powi(2)).sqrt();
    // Collapsed image: J tiny against the expected similarity sx/sy.
    if conf + anti < 0.05 * sx / sy {
        return None;
    }
    Some((conf - anti) / (conf + anti))
}

#[cfg(test)]
mod tests {
    use super::{fit_patch, map_orientation, OrientationOptions};
    use crate::types::PointMap;

    /// Two noisy copies of a sphere (normal noise of one mean edge, which
    /// tilts the vertex normals by tens of degrees) under the identity: the
    /// map must not look sheared. The patch frames come from the mean normal
    /// of the patch and of its image (0.91 here); with the centre vertices'
    /// own normals the same identity scored a mean conformality of 0.735.
    #[test]
    fn noisy_surface_identity_preserves_orientation() {
        let sphere = mesh_gen::icosphere(4);
        let (y, x) = (
            mesh_gen::remesh::normal_noise(&sphere, 1.0, 7),
            mesh_gen::remesh::normal_noise(&sphere, 1.0, 8),
        );
        let n = y.n_vertices();
        let r = map_orientation(
            &y,
            &x,
            &PointMap::identity(n),
            &OrientationOptions::default(),
        )
        .unwrap();
        assert!(r.mean_conformality > 0.85, "{}", r.mean_conformality);
        assert!(r.reversed < 0.02, "{}", r.reversed);
    }

    fn patch() -> Vec<[f64; 2]> {
        (0..12)
            .map(|i| {
                let t = i as f64 * 0.5;
                [t.cos() * (1.0 + 0.1 * i as f64), t.sin()]
            })
            .collect()
    }

    #[test]
    fn similarity_is_plus_one_reflection_minus_one() {
        let p = patch();
        let rot: Vec<[f64; 2]> = p
            .iter()
            .map(|x| [0.6 * x[0] - 0.8 * x[1], 0.8 * x[0] + 0.6 * x[1]])
            .collect();
        let s = fit_patch(&p, &rot, 1.0, 1.0, 3.0).unwrap();
        assert!((s - 1.0).abs() < 1e-12, "{s}");
        let refl: Vec<[f64; 2]> = p.iter().map(|x| [x[0], -x[1]]).collect();
        let s = fit_patch(&p, &refl, 1.0, 1.0, 3.0).unwrap();
        assert!((s + 1.0).abs() < 1e-12, "{s}");
        // A shear keeps the sign; |s| = σ₂/σ₁ of J = [1 0.8; 0 1]
        // (det 1, ‖J‖²_F = 2.64, so σ₁² = (2.64 + √(2.64² − 4))/2).
        let shear: Vec<[f64; 2]> = p.iter().map(|x| [x[0] + 0.8 * x[1], x[1]]).collect();
        let s = fit_patch(&p, &shear, 1.0, 1.0, 3.0).unwrap();
        let s1sq = (2.64 + (2.64f64 * 2.64 - 4.0).sqrt()) / 2.0;
        assert!((s - 1.0 / s1sq).abs() < 1e-12, "{s} vs {}", 1.0 / s1sq);
    }

    #[test]
    fn scattered_or_collapsed_images_are_torn() {
        let p = patch();
        let far: Vec<[f64; 2]> = p.iter().map(|x| [10.0 * x[0], -7.0 * x[1]]).collect();
        assert!(fit_patch(&p, &far, 1.0, 1.0, 3.0).is_none());
        let point: Vec<[f64; 2]> = p.iter().map(|_| [0.3, 0.1]).collect();
        assert!(fit_patch(&p, &point, 1.0, 1.0, 3.0).is_none());
        // The same scatter is fine when X is 10× larger (per-√area spreads).
        assert!(fit_patch(&p, &far, 1.0, 10.0, 3.0).is_some());
    }
}
