//! Descriptor pipeline and the default shape-matching pipeline.
//!
//! [`match_shapes`]: descriptors (WKS/HKS, subsampled, normalised, optional
//! landmark kernels) → coefficients → [`crate::estimate`] fit at `k_init`
//! (Laplacian + descriptor commutativity + orientation terms) → ZoomOut to
//! `k_final` → pointwise map `T : Y → X`.
//!
//! # Symmetry flips
//! Intrinsic descriptors cannot tell left from right. The default pipeline
//! therefore fits two candidates, one with the orientation-preserving
//! operators of Ren et al. 2018 and one with the orientation-reversing ones
//! (target operator negated), refines both with ZoomOut, and keeps the one
//! whose refined map commutes better with the orientation operators:
//! score `s(C) = E₊/(E₊ + E₋)`, `E_± = Σ_q ‖C O_q ∓ P_q C‖²` on the leading
//! `k_init × k_init` block (`s < ½` ⇔ orientation-preserving), after a short
//! ZoomOut to `k_check = min(2·k_init, k_final)`; only the winner is refined
//! further (ZoomOut is sequential, so this equals refining it from scratch).
//! This needs
//! consistently oriented faces on both meshes.

use crate::error::FmapError;
use crate::estimate::{EstimateOptions, FmapProblem, FmapSolver};
use crate::geodesic::{fps, Metric};
use crate::operators::orientation_operator;
use crate::refine::{zoomout_refine, ZoomOutOptions};
use crate::types::{FunctionalMap, PointMap};
use faer::{Mat, MatRef, Par};
use mesh_io::TriMesh;
use spectral_basis::descriptors::{
    hks, hks_default_times, wave_kernel_map, wks, wks_energies, WksOptions,
};
use spectral_basis::LbBasis;
use std::time::Instant;

/// Which spectral descriptor.
#[derive(Clone, Debug, PartialEq)]
pub enum DescriptorKind {
    /// Wave kernel signature with `n` automatic energies.
    Wks {
        /// Number of energies.
        n: usize,
    },
    /// Heat kernel signature with `n` default (Sun et al.) times.
    Hks {
        /// Number of times.
        n: usize,
    },
}

/// How descriptor columns are normalised before projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DescriptorNormalization {
    /// Each shape's column divided by its own `L²(A)` norm (pyFM).
    #[default]
    OwnNorm,
    /// Both shapes' columns divided by the source (X) norms (the paper's
    /// MATLAB `build_funmap`).
    SourceNorm,
    /// No normalisation.
    None,
}

/// Options of [`compute_descriptors`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct DescriptorOptions {
    /// Descriptor family. Default WKS with 100 energies.
    pub kind: DescriptorKind,
    /// Eigenpairs used to compute descriptors (`≤ basis.k()`). Default 50.
    pub k_descr: usize,
    /// Keep every `subsample`-th column. Default 5.
    pub subsample: usize,
    /// Column normalisation. Default [`DescriptorNormalization::OwnNorm`].
    pub normalization: DescriptorNormalization,
    /// Landmark pairs `(x, y)`: appends the wave kernel maps at each pair
    /// (same subsampling). Default none.
    pub landmarks: Vec<(u32, u32)>,
}

impl Default for DescriptorOptions {
    fn default() -> Self {
        Self {
            kind: DescriptorKind::Wks { n: 100 },
            k_descr: 50,
            subsample: 5,
            normalization: DescriptorNormalization::OwnNorm,
            landmarks: Vec::new(),
        }
    }
}

fn truncated_basis(b: &LbBasis, k: usize) -> LbBasis {
    LbBasis {
        eigenvalues: b.eigenvalues[..k].to_vec(),
        vectors: b.truncated(k).to_owned(),
        mass: b.mass.clone(),
    }
}

fn every(m: Mat<f64>, s: usize) -> Mat<f64> {
    let cols: Vec<usize> = (0..m.ncols()).step_by(s.max(1)).collect();
    Mat::from_fn(m.nrows(), cols.len(), |i, j| m[(i, cols[j])])
}

fn l2_norms(m: MatRef<'_, f64>, mass: &[f64]) -> Vec<f64> {
    (0..m.ncols())
        .map(|j| {
            (0..m.nrows())
                .map(|i| mass[i] * m[(i, j)].powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// Divides every column of `m` (`n × c`, per-vertex values) by its
/// `L²(A)` norm `(Σ_i a_i m_ij²)^½` (`mass` = the `n` lumped areas `a_i`),
/// in place: pyFM's descriptor normalisation
/// ([`DescriptorNormalization::OwnNorm`] for one shape). Columns of zero
/// norm are left as they are. Cost O(n·c), no allocation beyond `c` norms.
///
/// # Errors
/// [`FmapError::SizeMismatch`] if `mass.len() != m.nrows()` (`m` unchanged).
pub fn normalize_columns_l2(m: &mut Mat<f64>, mass: &[f64]) -> Result<(), FmapError> {
    if mass.len() != m.nrows() {
        return Err(FmapError::SizeMismatch {
            what: "mass entries vs descriptor rows",
            expected: m.nrows(),
            got: mass.len(),
        });
    }
    let norms = l2_norms(m.as_ref(), mass);
    scale_cols(m, &norms);
    Ok(())
}

fn scale_cols(m: &mut Mat<f64>, norms: &[f64]) {
    for (j, &n) in norms.iter().enumerate() {
        if n > 0.0 {
            for i in 0..m.nrows() {
                m[(i, j)] /= n;
            }
        }
    }
}

/// Most descriptor columns the landmarks of [`compute_descriptors`] add in
/// total (each landmark's wave kernel map is subsampled more coarsely when
/// `#landmarks · n_energies / subsample` would exceed it; up to 10 landmarks
/// with the default 100 energies and subsample 5 are unaffected). Bounds the
/// descriptor memory to `n · (base + 200)` values and the number of
/// commutativity operators of the fit, whatever the landmark count.
pub const MAX_LANDMARK_DESCRIPTOR_COLUMNS: usize = 200;

/// Column step for `n_landmarks` wave kernel maps of `n_energies` columns
/// each: `subsample`, or coarser so that the total stays within
/// [`MAX_LANDMARK_DESCRIPTOR_COLUMNS`] (at least one column per landmark).
fn landmark_step(n_landmarks: usize, n_energies: usize, subsample: usize) -> usize {
    let s = subsample.max(1);
    if n_landmarks == 0 {
        return s;
    }
    let per = (MAX_LANDMARK_DESCRIPTOR_COLUMNS / n_landmarks).max(1);
    // `every(m, step)` keeps ceil(n_energies / step) columns.
    s.max(n_energies.div_ceil(per)).max(1)
}

/// Per-vertex descriptors on both shapes (`n_X × m`, `n_Y × m`).
///
/// # Errors
/// [`FmapError::IndexOutOfRange`] for a bad landmark,
/// [`FmapError::SizeMismatch`] if `k_descr` exceeds a basis.
///
/// # Performance
/// `O(n·k_descr·n_descr)` per shape.
pub fn compute_descriptors(
    basis_x: &LbBasis,
    basis_y: &LbBasis,
    opts: &DescriptorOptions,
) -> Result<(Mat<f64>, Mat<f64>), FmapError> {
    for b in [basis_x, basis_y] {
        if opts.k_descr > b.k() || opts.k_descr < 3 {
            return Err(FmapError::SizeMismatch {
                what: "descriptor eigenpairs k_descr (3 ≤ k_descr ≤ basis k)",
                expected: b.k(),
                got: opts.k_descr,
            });
        }
    }
    for &(lx, ly) in &opts.landmarks {
        for (l, b, what) in [
            (lx, basis_x, "landmark on X"),
            (ly, basis_y, "landmark on Y"),
        ] {
            if l as usize >= b.n_vertices() {
                return Err(FmapError::IndexOutOfRange {
                    what,
                    index: l as usize,
                    bound: b.n_vertices(),
                });
            }
        }
    }
    let per_shape = |b: &LbBasis, lms: Vec<u32>| -> Mat<f64> {
        let tb = truncated_basis(b, opts.k_descr);
        let wopts = WksOptions::default();
        let base = match opts.kind {
            DescriptorKind::Wks { n } => wks(&tb, n, &wopts),
            DescriptorKind::Hks { n } => hks(&tb, &hks_default_times(&tb, n)),
        };
        let mut blocks = vec![every(base, opts.subsample)];
        if !lms.is_empty() {
            let n = match opts.kind {
                DescriptorKind::Wks { n } | DescriptorKind::Hks { n } => n,
            };
            let (energies, sigma) = wks_energies(&tb, n, &wopts);
            // At most MAX_LANDMARK_DESCRIPTOR_COLUMNS columns over all
            // landmarks: memory O(n · budget), not O(n · #landmarks · n_energies).
            let step = landmark_step(lms.len(), energies.len(), opts.subsample);
            for l in lms {
                blocks.push(every(
                    wave_kernel_map(&tb, l as usize, &energies, sigma),
                    step,
                ));
            }
        }
        let total: usize = blocks.iter().map(|b| b.ncols()).sum();
        let mut out = Mat::<f64>::zeros(b.n_vertices(), total);
        let mut c = 0;
        for blk in blocks {
            out.as_mut().subcols_mut(c, blk.ncols()).copy_from(&blk);
            c += blk.ncols();
        }
        out
    };
    let mut dx = per_shape(basis_x, opts.landmarks.iter().map(|p| p.0).collect());
    let mut dy = per_shape(basis_y, opts.landmarks.iter().map(|p| p.1).collect());
    match opts.normalization {
        DescriptorNormalization::OwnNorm => {
            normalize_columns_l2(&mut dx, &basis_x.mass)?;
            normalize_columns_l2(&mut dy, &basis_y.mass)?;
        }
        DescriptorNormalization::SourceNorm => {
            let nx = l2_norms(dx.as_ref(), &basis_x.mass);
            scale_cols(&mut dx, &nx);
            scale_cols(&mut dy, &nx);
        }
        DescriptorNormalization::None => {}
    }
    Ok((dx, dy))
}

/// Options of [`match_shapes`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct PipelineOptions {
    /// Descriptor options.
    pub descriptors: DescriptorOptions,
    /// Size of the initial fit `k_init × k_init`. Default 20.
    pub k_init: usize,
    /// Estimation options (default `ScaleFree` preset).
    pub estimate: EstimateOptions,
    /// ZoomOut target size. Default 100.
    pub k_final: usize,
    /// ZoomOut step. Default 1.
    pub zoomout_step: usize,
    /// Euclidean farthest-point samples per shape for ZoomOut (`None` = all
    /// vertices). Default `Some(1000)`.
    pub zoomout_samples: Option<usize>,
    /// Fit and refine the orientation-reversing candidate too and keep the
    /// better-oriented one (see module docs). Default true.
    pub flip_check: bool,
    /// Parallelism. Default `Par::Seq`.
    pub par: Par,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        Self {
            descriptors: DescriptorOptions::default(),
            k_init: 20,
            estimate: EstimateOptions::default(),
            k_final: 100,
            zoomout_step: 1,
            zoomout_samples: Some(1000),
            flip_check: true,
            par: Par::Seq,
        }
    }
}

/// One orientation candidate of [`match_shapes`].
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Whether the fit used orientation-reversing operators.
    pub reversing: bool,
    /// Index of the initial map among those the fit returned (0 for
    /// [`match_shapes`]).
    pub fit_index: usize,
    /// Initial fit `C_{X,Y}` (`k_init × k_init`).
    pub init: FunctionalMap,
    /// ZoomOut result at the check size `k_check × k_check`
    /// (`k_check = min(2·k_init, k_final)`).
    pub checked: FunctionalMap,
    /// Orientation score `E₊/(E₊+E₋)` of `checked` (below ½:
    /// orientation-preserving).
    pub orientation_score: f64,
}

/// Wall-clock seconds of the stages of [`match_shapes`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PipelineTimings {
    /// Descriptors, projections and operators.
    pub descriptors: f64,
    /// Farthest-point sampling for ZoomOut.
    pub sampling: f64,
    /// Initial fits (all candidates).
    pub fit: f64,
    /// ZoomOut to the check size (all candidates).
    pub check: f64,
    /// ZoomOut of the winner to `k_final` incl. the final recovery.
    pub zoomout: f64,
}

/// Output of [`match_shapes`].
#[derive(Clone, Debug)]
pub struct MatchResult {
    /// The chosen `T : Y → X` (`target[y] = x`).
    pub point_map: PointMap,
    /// The chosen refined `C_{X,Y}` (`k_final × k_final`).
    pub fmap: FunctionalMap,
    /// ZoomOut fixed-point residual of the result.
    pub zoomout_residual: f64,
    /// All candidates (one per orientation and initial fit), chosen one
    /// first (stable sort by orientation score).
    pub candidates: Vec<Candidate>,
    /// Stage timings.
    pub timings: PipelineTimings,
}

fn orientation_score(c: MatRef<'_, f64>, ops: &[(Mat<f64>, Mat<f64>)]) -> f64 {
    let k = ops.first().map(|o| o.0.nrows()).unwrap_or(0);
    if k == 0 {
        return 0.5;
    }
    let cb = c.submatrix(0, 0, k, k);
    let (mut ep, mut em) = (0.0, 0.0);
    for (o, p) in ops {
        let a = cb * o;
        let b = p * cb;
        ep += (&a - &b).squared_norm_l2();
        em += (&a + &b).squared_norm_l2();
    }
    if ep + em > 0.0 {
        ep / (ep + em)
    } else {
        0.5
    }
}

/// One initial fit of [`match_shapes_with`]: the forward problem for
/// `C_{X,Y}` (`k_init × k_init`, `L²(X) → L²(Y)`) and the same energy with
/// the roles of X and Y swapped (for `C_{Y,X}`), both already carrying the
/// candidate's orientation operators (`(O_X, ±O_Y)` forward,
/// `(O_Y, ±O_X)` reverse; `−` for the orientation-reversing candidate) and
/// the descriptor-commutativity operators.
#[derive(Clone, Copy, Debug)]
pub struct FitRequest<'a> {
    /// Problem of `C_{X,Y}` (descriptors `F` on X, `G` on Y).
    pub forward: &'a FmapProblem,
    /// Problem of `C_{Y,X}` (X and Y swapped).
    pub reverse: &'a FmapProblem,
    /// Whether this is the orientation-reversing candidate.
    pub reversing: bool,
    /// The pipeline's estimation options.
    pub estimate: &'a EstimateOptions,
}

/// The pipeline's own fit: [`FmapSolver`] on `req.forward`.
///
/// # Errors
/// See [`FmapSolver::new`] and [`FmapSolver::solve`].
pub fn default_fit(req: &FitRequest<'_>) -> Result<Vec<FunctionalMap>, FmapError> {
    Ok(vec![
        FmapSolver::new(req.forward, req.estimate)?.solve()?.map,
    ])
}

/// The default matching pipeline; returns `T : Y → X`.
///
/// Equals [`match_shapes_with`] with [`default_fit`].
///
/// # Errors
/// Degenerate meshes, size mismatches between meshes and bases, bases
/// smaller than `k_final`, and estimation failures.
///
/// # Performance
/// Dominated by ZoomOut (`(k_final − k_init)/step` NN searches over the
/// samples) and the final full-resolution NN search (`O(n_X n_Y k_final)`);
/// doubled with `flip_check`.
pub fn match_shapes(
    mesh_x: &TriMesh,
    basis_x: &LbBasis,
    mesh_y: &TriMesh,
    basis_y: &LbBasis,
    opts: &PipelineOptions,
) -> Result<MatchResult, FmapError> {
    match_shapes_with(mesh_x, basis_x, mesh_y, basis_y, opts, &mut default_fit)
}

/// The matching pipeline of [`match_shapes`] with the initial `k_init` fit
/// replaced by `fit`, called once per orientation with a [`FitRequest`]; it
/// returns one or more initial maps `C_{X,Y}` (`k_init × k_init`, in the
/// units of [`FmapSolver`]'s output, e.g. one per weight setting). Every
/// returned map becomes a [`Candidate`]; all candidates are refined to the
/// check size and the one with the lowest orientation score wins (module
/// docs). Used by `coupled-solve` to put the paper's adjoint-coupled
/// bidirectional estimate into this pipeline.
///
/// # Errors
/// As [`match_shapes`], plus whatever `fit` returns, and
/// [`FmapError::SizeMismatch`] if `fit` returns a map of the wrong size.
///
/// # Performance
/// As [`match_shapes`] plus the cost of `fit`; the reverse problem costs one
/// more projection of the descriptors (`O(n·k_init·m)`).
pub fn match_shapes_with(
    mesh_x: &TriMesh,
    basis_x: &LbBasis,
    mesh_y: &TriMesh,
    basis_y: &LbBasis,
    opts: &PipelineOptions,
    fit: &mut dyn FnMut(&FitRequest<'_>) -> Result<Vec<FunctionalMap>, FmapError>,
) -> Result<MatchResult, FmapError> {
    for (m, b, what) in [
        (mesh_x, basis_x, "basis_x vertices"),
        (mesh_y, basis_y, "basis_y vertices"),
    ] {
        if m.n_vertices() != b.n_vertices() {
            return Err(FmapError::SizeMismatch {
                what,
                expected: m.n_vertices(),
                got: b.n_vertices(),
            });
        }
        if b.k() < opts.k_final || opts.k_final < opts.k_init {
            return Err(FmapError::SizeMismatch {
                what: "basis size vs k_final",
                expected: opts.k_final,
                got: b.k(),
            });
        }
    }
    let k = opts.k_init;
    let mut timings = PipelineTimings::default();
    let clock = Instant::now();
    let (dx, dy) = compute_descriptors(basis_x, basis_y, &opts.descriptors)?;
    let mut problem =
        FmapProblem::from_descriptors(basis_x, k, dx.as_ref(), basis_y, k, dy.as_ref());
    if opts.estimate.w_dcomm > 0.0 {
        problem.add_multiplication_ops(basis_x, dx.as_ref(), basis_y, dy.as_ref());
    }
    let mut reverse =
        FmapProblem::from_descriptors(basis_y, k, dy.as_ref(), basis_x, k, dx.as_ref());
    reverse.comm_ops = problem
        .comm_ops
        .iter()
        .map(|(a, b)| (b.clone(), a.clone()))
        .collect();
    let col = |m: &Mat<f64>, j: usize| -> Vec<f64> { m.col(j).iter().copied().collect() };
    let need_orient = opts.estimate.w_orient > 0.0 || opts.flip_check;
    let mut orient_x = Vec::new();
    let mut orient_y = Vec::new();
    if need_orient {
        for j in 0..dx.ncols() {
            orient_x.push(orientation_operator(
                mesh_x,
                basis_x,
                k,
                &col(&dx, j),
                false,
                false,
            )?);
            orient_y.push(orientation_operator(
                mesh_y,
                basis_y,
                k,
                &col(&dy, j),
                false,
                false,
            )?);
        }
    }
    let pres: Vec<(Mat<f64>, Mat<f64>)> = orient_x
        .iter()
        .cloned()
        .zip(orient_y.iter().cloned())
        .collect();
    timings.descriptors = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let samples = |m: &TriMesh| -> Result<Option<Vec<u32>>, FmapError> {
        match opts.zoomout_samples {
            Some(s) if s < m.n_vertices() => {
                Ok(Some(fps(m, s.max(opts.k_final), 0, Metric::Euclidean)?))
            }
            _ => Ok(None),
        }
    };
    let mut zo = ZoomOutOptions::to_size(opts.k_final, opts.zoomout_step);
    zo.samples_x = samples(mesh_x)?;
    zo.samples_y = samples(mesh_y)?;
    zo.par = opts.par;
    timings.sampling = clock.elapsed().as_secs_f64();
    let k_check = (2 * k).min(opts.k_final);
    let mut zo_check = zo.clone();
    zo_check.k_final_x = k_check;
    zo_check.k_final_y = k_check;
    let reversals: &[bool] = if opts.flip_check {
        &[false, true]
    } else {
        &[false]
    };
    let mut candidates = Vec::new();
    for &reversing in reversals {
        let mut p = problem.clone();
        let mut r = reverse.clone();
        if opts.estimate.w_orient > 0.0 {
            let sign = |m: &Mat<f64>| if reversing { -m } else { m.clone() };
            p.orient_ops = pres.iter().map(|(a, b)| (a.clone(), sign(b))).collect();
            r.orient_ops = pres.iter().map(|(a, b)| (b.clone(), sign(a))).collect();
        }
        let clock = Instant::now();
        let inits = fit(&FitRequest {
            forward: &p,
            reverse: &r,
            reversing,
            estimate: &opts.estimate,
        })?;
        timings.fit += clock.elapsed().as_secs_f64();
        if inits.is_empty() {
            return Err(FmapError::Empty {
                what: "initial fits returned by the fit callback",
            });
        }
        for (fit_index, init) in inits.into_iter().enumerate() {
            if (init.c.nrows(), init.c.ncols()) != (k, k) {
                return Err(FmapError::SizeMismatch {
                    what: "initial fit C_{X,Y} (k_init x k_init)",
                    expected: k,
                    got: init.c.nrows().max(init.c.ncols()),
                });
            }
            let clock = Instant::now();
            let (checked, _) =
                crate::refine::zoomout::upsample(init.c.clone(), basis_x, basis_y, &zo_check)?;
            timings.check += clock.elapsed().as_secs_f64();
            candidates.push(Candidate {
                reversing,
                fit_index,
                init,
                orientation_score: orientation_score(checked.as_ref(), &pres),
                checked: FunctionalMap::new(checked),
            });
        }
    }
    candidates.sort_by(|a, b| a.orientation_score.total_cmp(&b.orientation_score));
    let clock = Instant::now();
    let z = zoomout_refine(&candidates[0].checked, basis_x, basis_y, &zo)?;
    timings.zoomout = clock.elapsed().as_secs_f64();
    Ok(MatchResult {
        point_map: z.point_map,
        fmap: z.map,
        zoomout_residual: z.fixed_point_residual,
        candidates,
        timings,
    })
}

#[cfg(test)]
mod tests {
    use super::normalize_columns_l2;
    use super::{landmark_step, MAX_LANDMARK_DESCRIPTOR_COLUMNS};
    use crate::FmapError;
    use faer::Mat;

    #[test]
    fn landmark_columns_stay_within_the_budget() {
        // Few landmarks: the configured subsampling, unchanged.
        assert_eq!(landmark_step(1, 100, 5), 5);
        assert_eq!(landmark_step(10, 100, 5), 5);
        for n in [11, 50, 100, 300, 1380, 100_000] {
            let step = landmark_step(n, 100, 5);
            let per = 100usize.div_ceil(step);
            assert!(per >= 1);
            assert!(
                n * per <= MAX_LANDMARK_DESCRIPTOR_COLUMNS.max(n),
                "{n} landmarks: {per} columns each"
            );
        }
    }

    #[test]
    fn columns_get_unit_l2a_norm_and_sizes_are_checked() {
        let mass = [1.0, 2.0, 3.0];
        let mut m = Mat::<f64>::from_fn(3, 2, |i, j| if j == 0 { 1.0 + i as f64 } else { 0.0 });
        normalize_columns_l2(&mut m, &mass).unwrap();
        let n0: f64 = (0..3).map(|i| mass[i] * m[(i, 0)].powi(2)).sum();
        assert!((n0 - 1.0).abs() < 1e-14);
        // A zero column stays zero.
        assert!((0..3).all(|i| m[(i, 1)] == 0.0));
        let before = m.clone();
        let e = normalize_columns_l2(&mut m, &mass[..2]).unwrap_err();
        assert!(matches!(
            e,
            FmapError::SizeMismatch {
                expected: 3,
                got: 2,
                ..
            }
        ));
        assert_eq!(m, before);
    }
}
