//! ZoomOut (Melzi, Ren, Rodolà, Sharma, Wonka, Ovsjanikov 2019).
//!
//! Starting from `C_{X,Y}` of size `k_y0 × k_x0`, repeat until the target
//! size: recover `T : Y → X` from the current `C` by nearest neighbours
//! (rows of `Φ_Y[:, :k_y]` among rows of `Φ_X[:, :k_x] Cᵀ`, or another
//! [`Recovery`] of [`ZoomOutOptions::recovery`]), then convert
//! `T` back at the next size (`k + step`). With sample sets `S_X`, `S_Y`
//! (e.g. farthest-point samples) the NN search runs between the sampled rows
//! only and the conversion is the least-squares `Φ_Y[S_Y]⁺ Φ_X[T(S_Y)]`;
//! otherwise it is the area-weighted `Φ_Yᵀ A_Y Π Φ_X`. The last `T` is always
//! computed on all vertices of Y.

use crate::convert::{
    check_indices, gather_rows, lstsq, pointwise_to_fmap, recover_rows, Recovery,
};
use crate::error::{check_finite_mat, FmapError};
use crate::geodesic::{canonical_seed, fps, Metric};
use crate::types::{FunctionalMap, PointMap};
use faer::Par;
use mesh_io::TriMesh;
use spectral_basis::LbBasis;
use std::collections::HashMap;

/// Options of [`zoomout_refine`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ZoomOutOptions {
    /// Final size `k_x1` (columns). Default 100.
    pub k_final_x: usize,
    /// Final size `k_y1` (rows). Default 100.
    pub k_final_y: usize,
    /// Basis functions added per step. Default 1.
    pub step: usize,
    /// Sampled vertices of X (rows of the NN index); `None` = all.
    pub samples_x: Option<Vec<u32>>,
    /// Sampled vertices of Y (queries and least-squares rows); `None` = all.
    /// Needs at least `k_final_y` samples.
    pub samples_y: Option<Vec<u32>>,
    /// Parallelism of the NN searches and products. Default `Par::Seq`.
    pub par: Par,
    /// Landmark pairs `(x, y)` the map is held to: every step's
    /// correspondences, and the final `T`, send `y` to `x`. With samples,
    /// the landmarks of Y join the least-squares rows (each
    /// [`Self::landmark_weight`] times). Default none.
    pub landmarks: Vec<(u32, u32)>,
    /// How many least-squares rows each landmark counts for (with samples).
    /// Default 1, not tuned: 10 and 50 were tried with 5 landmarks on
    /// TOSCA_nonIso_r gorilla_01 → man_01–04, woman_01–02 (the default
    /// `adjmap match` pipeline): mean error 0.114 (1), 0.117 (10), 0.111
    /// (50), against 0.121 without holding the landmarks.
    pub landmark_weight: usize,
    /// How every step's correspondences and the final `T` are recovered
    /// from `C` ([`Recovery`]; with samples, [`Recovery::Dirac`] weighs the
    /// sampled rows by their vertices' masses). Default
    /// [`Recovery::Spectral`], ZoomOut's own.
    pub recovery: Recovery,
}

impl Default for ZoomOutOptions {
    fn default() -> Self {
        Self {
            k_final_x: 100,
            k_final_y: 100,
            step: 1,
            samples_x: None,
            samples_y: None,
            par: Par::Seq,
            landmarks: Vec::new(),
            landmark_weight: 1,
            recovery: Recovery::Spectral,
        }
    }
}

impl ZoomOutOptions {
    /// Square target size `k × k` with the given step, other fields default.
    pub fn to_size(k: usize, step: usize) -> Self {
        Self {
            k_final_x: k,
            k_final_y: k,
            step,
            ..Self::default()
        }
    }

    /// Sets [`Self::samples_x`] / [`Self::samples_y`] to `n` spatial samples
    /// of each mesh (at least the final size of its side): Euclidean
    /// farthest-point samples seeded at [`canonical_seed`], so they do not
    /// depend on vertex order, rotation or scale. A mesh with at most that
    /// many vertices keeps `None` (all vertices). The one sampler of every
    /// ZoomOut caller (library pipeline, `adjmap match`). With
    /// `self.par` above one thread the two shapes are sampled at once.
    ///
    /// # Errors
    /// Those of [`fps`] (an empty mesh).
    ///
    /// # Cost
    /// `O(n · |V|)` per mesh.
    pub fn with_samples(
        mut self,
        mesh_x: &TriMesh,
        mesh_y: &TriMesh,
        n: usize,
    ) -> Result<Self, FmapError> {
        let pick = |m: &TriMesh, k: usize| -> Result<Option<Vec<u32>>, FmapError> {
            let s = n.max(k);
            if s < m.n_vertices() {
                Ok(Some(fps(m, s, canonical_seed(m), Metric::Euclidean)?))
            } else {
                Ok(None)
            }
        };
        // Both at once with more than one thread (each FPS is sequential).
        let (sx, sy) = if self.par.degree() > 1 {
            rayon::join(
                || pick(mesh_x, self.k_final_x),
                || pick(mesh_y, self.k_final_y),
            )
        } else {
            (pick(mesh_x, self.k_final_x), pick(mesh_y, self.k_final_y))
        };
        self.samples_x = sx?;
        self.samples_y = sy?;
        Ok(self)
    }
}

/// Output of [`zoomout_refine`].
#[derive(Clone, Debug)]
pub struct ZoomOutResult {
    /// `C_{X,Y}` of size `k_final_y × k_final_x`.
    pub map: FunctionalMap,
    /// `T : Y → X` recovered (on all of Y) from the final `C`.
    pub point_map: PointMap,
    /// Number of upsampling steps.
    pub steps: usize,
    /// Fixed-point residual `‖C(T) − C‖_F / ‖C‖_F`, `C(T)` the area-weighted
    /// pull-back of the final `T` at the final size: 0 iff one more ZoomOut
    /// round would not change `C`. An intrinsic quality indicator.
    pub fixed_point_residual: f64,
}

/// Runs ZoomOut from `c0` (`k_y0 × k_x0`) up to the sizes in `opts`.
///
/// # Panics
/// If the final sizes exceed the bases or are smaller than `c0`, or
/// `step == 0`.
///
/// # Errors
/// Non-finite `c0`, out-of-range samples, too few samples for the
/// least-squares conversion.
///
/// # Performance
/// Per step one NN search over `|S_X|` points with `|S_Y|` queries in `k_y`
/// dimensions (brute force GEMM `O(|S_X||S_Y|k)` above
/// [`crate::nn_search::KD_TREE_MAX_DIM`]) and an `O(|S_Y| k²)` conversion.
pub fn zoomout_refine(
    c0: &FunctionalMap,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &ZoomOutOptions,
) -> Result<ZoomOutResult, FmapError> {
    check_finite_mat("initial functional map", c0.c.as_ref())?;
    assert!(opts.step > 0, "ZoomOut step must be positive");
    let (kfx, kfy) = (opts.k_final_x, opts.k_final_y);
    assert!(
        kfx <= basis_x.k() && kfy <= basis_y.k(),
        "ZoomOut target larger than the bases"
    );
    assert!(
        kfx >= c0.k_from() && kfy >= c0.k_to(),
        "ZoomOut target smaller than the initial map"
    );
    if let Some(s) = &opts.samples_x {
        check_indices("ZoomOut samples_x", s, basis_x.n_vertices())?;
        if s.is_empty() {
            return Err(FmapError::Empty {
                what: "ZoomOut samples_x",
            });
        }
    }
    if let Some(s) = &opts.samples_y {
        check_indices("ZoomOut samples_y", s, basis_y.n_vertices())?;
        if s.len() < kfy {
            return Err(FmapError::TooFewSamples {
                needed: kfy,
                got: s.len(),
            });
        }
    }
    for &(x, y) in &opts.landmarks {
        check_indices("ZoomOut landmark on X", &[x], basis_x.n_vertices())?;
        check_indices("ZoomOut landmark on Y", &[y], basis_y.n_vertices())?;
    }
    let (c, steps) = upsample(c0.c.clone(), basis_x, basis_y, opts)?;
    let mut target = recover_rows(
        basis_x.truncated(kfx),
        basis_y.truncated(kfy),
        c.as_ref(),
        opts.recovery,
        Some((&basis_x.mass[..], &basis_y.mass[..])),
        opts.par,
    );
    pin_landmarks(&mut target, None, &landmark_targets(&opts.landmarks));
    let point_map = PointMap {
        target,
        n_target: basis_x.n_vertices(),
    };
    let back = pointwise_to_fmap(&point_map, basis_x, kfx, basis_y, kfy, opts.par)?;
    let cn = c.norm_l2();
    let fixed_point_residual = if cn > 0.0 {
        (&back.c - &c).norm_l2() / cn
    } else {
        0.0
    };
    Ok(ZoomOutResult {
        map: FunctionalMap::new(c),
        point_map,
        steps,
        fixed_point_residual,
    })
}

/// The upsampling loop of ZoomOut without the final full-resolution
/// recovery: returns `C` at the target size and the number of steps.
/// Inputs must already be validated by the caller.
pub(crate) fn upsample(
    c0: faer::Mat<f64>,
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &ZoomOutOptions,
) -> Result<(faer::Mat<f64>, usize), FmapError> {
    let (kfx, kfy) = (opts.k_final_x, opts.k_final_y);
    let mut c = c0;
    let mut steps = 0;
    let pinned = landmark_targets(&opts.landmarks);
    // The least-squares rows of Y: the samples, then each landmark of Y
    // `landmark_weight` times (its target is pinned below).
    let samples_y: Option<Vec<u32>> = opts.samples_y.as_ref().map(|s| {
        let mut v = s.clone();
        for &(_, y) in &opts.landmarks {
            v.extend(std::iter::repeat_n(y, opts.landmark_weight.max(1)));
        }
        v
    });
    // Rows of the bases restricted to the samples (all columns we will need).
    let phi_x_s = opts
        .samples_x
        .as_ref()
        .map(|s| gather_rows(basis_x.truncated(kfx), s));
    let phi_y_s = samples_y
        .as_ref()
        .map(|s| gather_rows(basis_y.truncated(kfy), s));
    // Row masses for Recovery::Dirac (of the sampled rows with samples).
    let masses: Option<(Vec<f64>, Vec<f64>)> = (opts.recovery == Recovery::Dirac).then(|| {
        let pick = |m: &[f64], s: Option<&Vec<u32>>| match s {
            Some(s) => s.iter().map(|&i| m[i as usize]).collect(),
            None => m.to_vec(),
        };
        (
            pick(&basis_x.mass, opts.samples_x.as_ref()),
            pick(&basis_y.mass, samples_y.as_ref()),
        )
    });
    while c.ncols() < kfx || c.nrows() < kfy {
        let (ky, kx) = (c.nrows(), c.ncols());
        let px = match &phi_x_s {
            Some(m) => m.as_ref().subcols(0, kx),
            None => basis_x.truncated(kx),
        };
        let py = match &phi_y_s {
            Some(m) => m.as_ref().subcols(0, ky),
            None => basis_y.truncated(ky),
        };
        let nn = recover_rows(
            px,
            py,
            c.as_ref(),
            opts.recovery,
            masses.as_ref().map(|(a, b)| (&a[..], &b[..])),
            opts.par,
        );
        let (kx1, ky1) = ((kx + opts.step).min(kfx), (ky + opts.step).min(kfy));
        c = match (&samples_y, &phi_y_s) {
            (Some(sy), Some(pys)) => {
                // Targets as vertices of X.
                let mut tx: Vec<u32> = match &opts.samples_x {
                    Some(sx) => nn.iter().map(|&i| sx[i as usize]).collect(),
                    None => nn,
                };
                pin_landmarks(&mut tx, Some(sy), &pinned);
                let b = gather_rows(basis_x.truncated(kx1), &tx);
                lstsq(pys.as_ref().subcols(0, ky1), b.as_ref())?
            }
            _ => {
                let mut target: Vec<u32> = match &opts.samples_x {
                    Some(sx) => nn.iter().map(|&i| sx[i as usize]).collect(),
                    None => nn,
                };
                pin_landmarks(&mut target, None, &pinned);
                let t = PointMap {
                    target,
                    n_target: basis_x.n_vertices(),
                };
                pointwise_to_fmap(&t, basis_x, kx1, basis_y, ky1, opts.par)?.c
            }
        };
        steps += 1;
    }
    Ok((c, steps))
}

/// The landmarks `(x, y)` as a lookup `y ↦ x`, built once per ZoomOut run.
fn landmark_targets(landmarks: &[(u32, u32)]) -> HashMap<u32, u32> {
    landmarks.iter().map(|&(x, y)| (y, x)).collect()
}

/// Holds the correspondences `targets` (vertices of X) to the landmarks:
/// `targets[i]` is the target of vertex `rows[i]` of Y (`rows = None`: of
/// vertex `i`); every row that is a landmark's `y` gets its `x` (`pinned`,
/// from [`landmark_targets`]). Cost `O(|rows|)`, nothing without landmarks.
fn pin_landmarks(targets: &mut [u32], rows: Option<&[u32]>, pinned: &HashMap<u32, u32>) {
    if pinned.is_empty() {
        return;
    }
    for (i, t) in targets.iter_mut().enumerate() {
        let y = rows.map_or(i as u32, |r| r[i]);
        if let Some(&x) = pinned.get(&y) {
            *t = x;
        }
    }
}
