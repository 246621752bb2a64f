//! The default shape-matching pipeline.
//!
//! [`match_shapes`]: descriptors ([`crate::descriptors`]: WKS/HKS,
//! subsampled, normalised, optional landmark kernels) → coefficients → [`crate::estimate`] fit at `k_init`
//! (Laplacian + descriptor commutativity + orientation terms) → ZoomOut to
//! `k_final` → pointwise map `T : Y → X`.
//!
//! # Symmetry flips
//! Intrinsic descriptors cannot tell left from right. The default pipeline
//! therefore fits two candidates, one with the orientation-preserving
//! operators of Ren et al. 2018 and one with the orientation-reversing ones
//! (target operator negated), and refines both with ZoomOut to the check
//! size `k_check = min(2·k_init, k_final)`. Each gets the orientation score
//! `s(C) = E₊/(E₊ + E₋)`, `E_± = Σ_q ‖C O_q ∓ P_q C‖²` on the leading
//! `k_init × k_init` block (`s < ½` ⇔ orientation-preserving).
//!
//! # Orientation twins
//! A human body has a second, weaker intrinsic near-symmetry: front ↔ back.
//! Its composition with left ↔ right is a half-turn about the body axis,
//! which preserves orientation, so a fit can land on it and the orientation
//! term cannot object. The low eigenfunctions do not see front from back,
//! so the half-turn and the correct map differ in their leading block only
//! by the left–right sense, which the *reversing* candidate often has right
//! (it is then the front–back mirror image). Each first fit therefore gets
//! an **orientation twin** ([`PipelineOptions::twin_block`]): the fit of the
//! other orientation with its leading `m × m` block held to the candidate's
//! check-size map (`m` extra descriptor columns `e_i ↦ C₀ e_i`, `i < m`).
//!
//! # Selection
//! Under the default [`Selection::Conformality`] every distinct candidate is
//! refined to `k_final` and the winner is the refined pointwise map of
//! highest mean signed conformality ([`crate::map_orientation`]: local
//! Jacobians on patches of Y; a mirror image scores negative, a half-turn
//! distorts the feet and the face). [`Selection::OrientationScore`] (the
//! lowest `s`, only the winner refined) is the cheaper former default.
//! Both need consistently oriented faces on both meshes.

use crate::convert::nn_rows;
use crate::descriptors::truncated_basis;
use crate::error::FmapError;
use crate::estimate::{EstimateOptions, FmapProblem, FmapSolver};
use crate::operators::{orientation_operators, GradientScaling, OrientationSign};
use crate::progress::stage;
use crate::refine::{zoomout_refine, ZoomOutOptions};
use crate::types::{FunctionalMap, PointMap};
use faer::{Mat, MatRef, Par};
use mesh_io::TriMesh;
use spectral_basis::descriptors::{wks, WksOptions};
use spectral_basis::LbBasis;
use std::time::Instant;

pub use crate::descriptors::{
    compute_descriptors, normalize_columns_l2, DescriptorKind, DescriptorNormalization,
    DescriptorOptions, MAX_LANDMARK_DESCRIPTOR_COLUMNS,
};

/// Options of [`match_shapes`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct PipelineOptions {
    /// Descriptor options.
    pub descriptors: DescriptorOptions,
    /// Size of the initial fit `k_init × k_init`. Default 20.
    ///
    /// 30 was tried and not adopted: on the 22 FAUST_r training pairs
    /// (tr_reg_000–019, `cargo xtask tune-matcher --k-init {10,20,30}
    /// --samples 200`, orientation-score selection) it was better (mean
    /// geodesic error 0.0948 / 0.0488 / 0.0297, worst pair 0.358 / 0.490 /
    /// 0.113), but on the 47 held-out listed pairs, same command, it was
    /// worse (0.0627, 8 pairs above 0.1, worst 0.476, against 0.0568, 5,
    /// 0.477 at 20) and the fixture remeshing invariances degraded (+0.018 /
    /// +0.027 against +0.010 / +0.004). Numbers: docs/BENCHMARKS.md,
    /// "Matcher selection on the FAUST_r split".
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
    /// Size `m` of the leading block that the orientation twin of each
    /// first fit holds (module docs, "Orientation twins"); 0 = no twins.
    /// Twins need `flip_check` and a positive `estimate.w_orient`. Default
    /// 10.
    ///
    /// Chosen on the 22 FAUST_r training pairs (tr_reg_000–019, `cargo
    /// xtask tune-matcher --samples 200`): the best candidate of the pool had
    /// mean geodesic error 0.0306 without twins and 0.0274 / 0.0273 with
    /// m = 6 / 10. On the 47 held-out pairs, m = 10: 0.0235 with 1 pair
    /// above 0.1, against 0.0307 with 5 without twins. Numbers:
    /// docs/BENCHMARKS.md, "Matcher selection on the FAUST_r split".
    pub twin_block: usize,
    /// How the winning candidate is chosen. Default
    /// [`Selection::Conformality`].
    pub selection: Selection,
    /// Parallelism. Default `Par::Seq`.
    pub par: Par,
    /// Told each stage as it starts ([`crate::progress::stage`]: descriptors,
    /// sampling, fit, check, zoomout). Default none; never changes a result.
    pub stages: crate::progress::StageHook,
}

/// How [`match_shapes_with`] chooses among its candidates.
#[derive(Clone, Debug, PartialEq)]
pub enum Selection {
    /// Every candidate whose check-size map is not a near-duplicate of a
    /// better-scored one is refined to `k_final`; the winner is the refined
    /// pointwise map of highest mean signed conformality
    /// ([`crate::map_orientation::OrientationReport::mean_conformality`]).
    /// Only candidates with orientation score below ½ are refined, when
    /// there are any (on the FAUST_r runs below the picks were the same as
    /// refining all, with 2.2 instead of 4.7 refinements per pair). The
    /// default.
    ///
    /// Chosen on FAUST_r with the orientation twins of
    /// [`PipelineOptions::twin_block`] = 10 (`cargo xtask tune-matcher
    /// --samples 200`, all candidates refined): on the 22 training pairs
    /// (tr_reg_000–019) it picked maps of mean geodesic error 0.0322, 1 pair
    /// above 0.1, against 0.0633 / 2 for [`Selection::OrientationScore`] on
    /// the same pool; the product of descriptor error and orientation score
    /// was better there (0.0273) but worse on the 47 held-out pairs (0.0609
    /// against 0.0349), which therefore took part in this choice among the
    /// fourteen rules compared. With the pipeline's near-duplicate skipping
    /// (one refinement per group of check-size maps closer than 0.01), the
    /// default measured train 0.0534 / 2 and held-out 0.0338 / 2, against
    /// 0.0488 / 2 and 0.0568 / 5 for the former default (orientation score,
    /// no twins). Since the orientation check takes its patch frames from
    /// mean normals (b99b59a; a fix for noisy point clouds, then measured on
    /// the same split): train 0.0306 / 1, held-out 0.0350 / 3. Numbers:
    /// docs/BENCHMARKS.md, "Matcher selection on the FAUST_r split".
    Conformality {
        /// Orientation-check options.
        orientation: crate::map_orientation::OrientationOptions,
    },
    /// The lowest orientation score `E₊/(E₊+E₋)` at the check size (the
    /// operator-commutativity test of Ren et al. 2018 alone); only the
    /// winner is refined to `k_final`. The default until the orientation
    /// twins: cheaper (one refinement), but a twin that is a half-turn often
    /// scores lower than the correct map.
    OrientationScore,
    /// Every candidate whose check-size map is not a near-duplicate of a
    /// better-scored one is refined to `k_final`; each refined pointwise map
    /// is scored by the local orientation check of
    /// [`crate::map_orientation`] (reversed fraction `R`) and by its
    /// pointwise descriptor error `E` (full-band WKS at `k_final`, module
    /// docs). The winner minimises `E + reversed_weight · R`.
    ///
    /// Not the default: on the 22 FAUST_r listed pairs with both shapes in
    /// tr_reg_000–019 (`cargo xtask tune-matcher`, 200 ground-truth samples
    /// per pair) it chose worse maps than [`Selection::OrientationScore`]
    /// (mean geodesic error 0.067 vs 0.050, 3 vs 2 pairs above 0.1). It is
    /// kept because it scores every candidate and so exposes the pool to
    /// study; its diagnostics are reported per candidate.
    Refined {
        /// Weight of the reversed fraction against the relative descriptor
        /// error (0.1 suggested).
        reversed_weight: f64,
        /// Orientation-check options.
        orientation: crate::map_orientation::OrientationOptions,
    },
    /// Every distinct candidate is refined to `k_final` as under
    /// [`Selection::Refined`]; the winner is the candidate of least metric
    /// distortion ([`crate::map_distortion`], intrinsic, blind to a global
    /// mirror image) among those whose local orientation check
    /// ([`crate::map_orientation`]) finds less reversed than preserved
    /// area (which sees exactly the mirror images); if no candidate passes,
    /// the one with the least reversed fraction.
    ///
    /// Not the default: on the 22 FAUST_r training pairs (tr_reg_000–019,
    /// `cargo xtask tune-matcher --samples 200`) it chose worse maps than
    /// [`Selection::OrientationScore`] (mean geodesic error 0.0525 vs
    /// 0.0488, 2 vs 2 pairs above 0.1). The failures that remain there are
    /// front–back confusions (a half-turn about the body axis: orientation
    /// preserving and, at 32 samples of edge-graph distance, nearly
    /// isometric, distortion 0.026 against 0.02–0.06 for good maps), which
    /// neither feature sees; the candidate pool holds no good map for them
    /// (best 0.092 and 0.198).
    Distortion {
        /// Orientation-check options.
        orientation: crate::map_orientation::OrientationOptions,
        /// Distortion options.
        distortion: crate::map_distortion::DistortionOptions,
    },
}

impl Default for Selection {
    fn default() -> Self {
        Self::Conformality {
            orientation: crate::map_orientation::OrientationOptions::default(),
        }
    }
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
            twin_block: 10,
            selection: Selection::default(),
            par: Par::Seq,
            stages: crate::progress::StageHook::none(),
        }
    }
}

/// One orientation candidate of [`match_shapes`].
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Whether the fit used orientation-reversing operators.
    pub reversing: bool,
    /// Index of the initial map among those the fit returned (0 for
    /// [`match_shapes`]); for a twin, the index of the fit it twins.
    pub fit_index: usize,
    /// Whether this is the orientation twin (module docs) of the first fit
    /// of the other orientation.
    pub twin: bool,
    /// Initial fit `C_{X,Y}` (`k_init × k_init`).
    pub init: FunctionalMap,
    /// ZoomOut result at the check size `k_check × k_check`
    /// (`k_check = min(2·k_init, k_final)`).
    pub checked: FunctionalMap,
    /// Orientation score `E₊/(E₊+E₋)` of `checked` (below ½:
    /// orientation-preserving).
    pub orientation_score: f64,
    /// Metric distortion ([`crate::map_distortion`]) of the check-size
    /// pointwise map (under [`Selection::Refined`] and
    /// [`Selection::Distortion`]; `None` otherwise or if a mesh's edge graph
    /// was rejected).
    pub check_distortion: Option<f64>,
    /// Scores of the candidate refined to `k_final` ([`Selection::Refined`];
    /// `None` for near-duplicates and under [`Selection::OrientationScore`]).
    pub refined: Option<RefinedScore>,
}

/// A candidate refined to `k_final` and scored ([`Selection::Refined`]).
#[derive(Clone, Debug)]
pub struct RefinedScore {
    /// Its `T : Y → X`.
    pub point_map: PointMap,
    /// Its `C_{X,Y}` (`k_final × k_final`).
    pub fmap: FunctionalMap,
    /// ZoomOut fixed-point residual.
    pub zoomout_residual: f64,
    /// Relative pointwise descriptor error
    /// `Σ_y a_y ‖G(y) − F(T(y))‖² / Σ_y a_y ‖G(y)‖²` (full-band WKS).
    pub descriptor_error: f64,
    /// Local orientation check of the refined map.
    pub orientation: crate::map_orientation::OrientationReport,
    /// Metric distortion of the refined map ([`crate::map_distortion`];
    /// `None` if the edge graph of a mesh was rejected, and under
    /// [`Selection::Conformality`], which does not use it).
    pub distortion: Option<crate::map_distortion::DistortionReport>,
    /// The score the selection rule minimised (lower is better):
    /// `descriptor_error + reversed_weight · orientation.reversed` under
    /// [`Selection::Refined`]; under [`Selection::Distortion`] the
    /// distortion for candidates passing the orientation check, else
    /// `1 + orientation.reversed`.
    pub selection_score: f64,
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
    /// All candidates (one per orientation and initial fit), the chosen one
    /// first, the others by orientation score.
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
    // Scale invariance: everything below runs on unit-area copies (positions
    // / √a, eigenvalues · a, eigenvectors · √a, masses / a); the maps are
    // converted back to the input units at the end (C · √(a_Y / a_X)).
    let (ax, ay) = (
        basis_x.mass.iter().sum::<f64>(),
        basis_y.mass.iter().sum::<f64>(),
    );
    for (a, what) in [
        (ax, "area of X (sum of masses)"),
        (ay, "area of Y (sum of masses)"),
    ] {
        if !(a.is_finite() && a > 0.0) {
            return Err(FmapError::NonFinite { what });
        }
    }
    let (mesh_x, basis_x) = &unit_area(mesh_x, basis_x, ax);
    let (mesh_y, basis_y) = &unit_area(mesh_y, basis_y, ay);
    let to_input = (ay / ax).sqrt();
    let k = opts.k_init;
    let mut timings = PipelineTimings::default();
    opts.stages.start(stage::DESCRIPTORS);
    let clock = Instant::now();
    let mut dopts = opts.descriptors.clone();
    dopts.par = opts.par;
    let (dx, dy) = compute_descriptors(basis_x, basis_y, &dopts)?;
    let mut problem =
        FmapProblem::from_descriptors(basis_x, k, dx.as_ref(), basis_y, k, dy.as_ref());
    if opts.estimate.w_dcomm > 0.0 {
        problem.add_multiplication_ops(basis_x, dx.as_ref(), basis_y, dy.as_ref())?;
    }
    let mut reverse =
        FmapProblem::from_descriptors(basis_y, k, dy.as_ref(), basis_x, k, dx.as_ref());
    reverse.comm_ops = problem
        .comm_ops
        .iter()
        .map(|(a, b)| (b.clone(), a.clone()))
        .collect();
    let need_orient = opts.estimate.w_orient > 0.0 || opts.flip_check;
    let mut orient_x = Vec::new();
    let mut orient_y = Vec::new();
    if need_orient {
        // One operator per descriptor column and shape; the columns run in
        // parallel when `opts.par` allows (each is sequential: same values).
        const AS_IS: GradientScaling = GradientScaling::AsIs;
        // The reversing candidates negate one side below (`sign`).
        const PRESERVING: OrientationSign = OrientationSign::Preserving;
        orient_x =
            orientation_operators(mesh_x, basis_x, k, dx.as_ref(), AS_IS, PRESERVING, opts.par)?;
        orient_y =
            orientation_operators(mesh_y, basis_y, k, dy.as_ref(), AS_IS, PRESERVING, opts.par)?;
    }
    let pres: Vec<(Mat<f64>, Mat<f64>)> = orient_x
        .iter()
        .cloned()
        .zip(orient_y.iter().cloned())
        .collect();
    timings.descriptors = clock.elapsed().as_secs_f64();
    opts.stages.start(stage::SAMPLING);
    let clock = Instant::now();
    let mut zo = ZoomOutOptions::to_size(opts.k_final, opts.zoomout_step);
    zo.par = opts.par;
    if let Some(n) = opts.zoomout_samples {
        zo = zo.with_samples(mesh_x, mesh_y, n)?;
    }
    // ZoomOut holds the landmarks: each step's correspondences and the
    // final map send them where the user said.
    zo.landmarks = opts.descriptors.landmarks.clone();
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
    // The fits (in order), then their checks, which are independent: in
    // parallel when `opts.par` allows (each check is sequential inside, so
    // the candidates do not depend on the thread count).
    let mut fitted: Vec<(bool, usize, FunctionalMap)> = Vec::new();
    opts.stages.start(stage::FIT);
    for &reversing in reversals {
        let mut p = problem.clone();
        let mut r = reverse.clone();
        if opts.estimate.w_orient > 0.0 {
            p.orient_ops = oriented_ops(&pres, reversing);
            let swapped: Vec<_> = pres.iter().map(|(a, b)| (b.clone(), a.clone())).collect();
            r.orient_ops = oriented_ops(&swapped, reversing);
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
            fitted.push((reversing, fit_index, init));
        }
    }
    opts.stages.start(stage::CHECK);
    let clock = Instant::now();
    let check = |init: &FunctionalMap| -> Result<Mat<f64>, FmapError> {
        let mut zo = zo_check.clone();
        zo.par = Par::Seq;
        Ok(crate::refine::zoomout::upsample(init.c.clone(), basis_x, basis_y, &zo)?.0)
    };
    // Checks `(reversing, fit_index, init)` fits into candidates, in order.
    let check_all = |fits: Vec<(bool, usize, FunctionalMap)>,
                     twin: bool|
     -> Result<Vec<Candidate>, FmapError> {
        let checked: Vec<Result<Mat<f64>, FmapError>> = if opts.par.degree() > 1 {
            use rayon::prelude::*;
            fits.par_iter().map(|f| check(&f.2)).collect()
        } else {
            fits.iter().map(|f| check(&f.2)).collect()
        };
        let mut out = Vec::with_capacity(fits.len());
        for ((reversing, fit_index, init), checked) in fits.into_iter().zip(checked) {
            let checked = checked?;
            out.push(Candidate {
                reversing,
                fit_index,
                twin,
                init,
                orientation_score: orientation_score(checked.as_ref(), &pres),
                checked: FunctionalMap::new(checked),
                check_distortion: None,
                refined: None,
            });
        }
        Ok(out)
    };
    let mut candidates = check_all(fitted, false)?;
    timings.check += clock.elapsed().as_secs_f64();
    let m = opts.twin_block.min(k);
    if m > 0 && opts.flip_check && opts.estimate.w_orient > 0.0 {
        // Orientation twins of the first fit of each orientation (module
        // docs): fitted in order, then checked like the others.
        let clock = Instant::now();
        let mut twins = Vec::new();
        for c in candidates.iter().filter(|c| c.fit_index == 0) {
            let reversing = !c.reversing;
            let p = twin_problem(&problem, &pres, reversing, c.checked.c.as_ref(), m);
            let init = FmapSolver::new(&p, &opts.estimate)?.solve()?.map;
            twins.push((reversing, c.fit_index, init));
        }
        timings.fit += clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        candidates.extend(check_all(twins, true)?);
        timings.check += clock.elapsed().as_secs_f64();
    }
    candidates.sort_by(|a, b| a.orientation_score.total_cmp(&b.orientation_score));
    opts.stages.start(stage::ZOOMOUT);
    let clock = Instant::now();
    let out = match &opts.selection {
        Selection::OrientationScore => {
            let z = zoomout_refine(&candidates[0].checked, basis_x, basis_y, &zo)?;
            (z.point_map, z.map, z.fixed_point_residual)
        }
        Selection::Conformality { .. }
        | Selection::Refined { .. }
        | Selection::Distortion { .. } => {
            select_refined(
                &mut candidates,
                (mesh_x, basis_x),
                (mesh_y, basis_y),
                &zo,
                &opts.selection,
            )?;
            let r = candidates[0]
                .refined
                .as_ref()
                .expect("select_refined scores the winner");
            (r.point_map.clone(), r.fmap.clone(), r.zoomout_residual)
        }
    };
    timings.zoomout = clock.elapsed().as_secs_f64();
    let back = |m: &mut FunctionalMap| m.c *= faer::Scale(to_input);
    for c in &mut candidates {
        back(&mut c.init);
        back(&mut c.checked);
        if let Some(r) = &mut c.refined {
            back(&mut r.fmap);
        }
    }
    let mut fmap = out.1;
    back(&mut fmap);
    Ok(MatchResult {
        point_map: out.0,
        fmap,
        zoomout_residual: out.2,
        candidates,
        timings,
    })
}

/// Orientation pairs `(O, ±P)` of a fit (`−` for the orientation-reversing
/// candidate) from the preserving pairs `(O, P)`.
fn oriented_ops(pres: &[(Mat<f64>, Mat<f64>)], reversing: bool) -> Vec<(Mat<f64>, Mat<f64>)> {
    let sign = |b: &Mat<f64>| if reversing { -b } else { b.clone() };
    pres.iter().map(|(a, b)| (a.clone(), sign(b))).collect()
}

/// The problem of an orientation twin (module docs): `problem` with the
/// orientation operators of the twin's orientation (`(O_X, ±O_Y)`, `−` when
/// `reversing`) and `m` more descriptor columns `e_i ↦ C₀[..m, i]` (`i < m`,
/// weight [`TWIN_WEIGHT`]) that hold the leading `m × m` block of `C` to that
/// of `c0` (`C_{X,Y}`, at least `m × m`) and the rest of its first `m`
/// columns to zero.
///
/// Cost `O(k·(q + m))` for the copy of the descriptor coefficients.
fn twin_problem(
    problem: &FmapProblem,
    pres: &[(Mat<f64>, Mat<f64>)],
    reversing: bool,
    c0: MatRef<'_, f64>,
    m: usize,
) -> FmapProblem {
    let mut p = problem.clone();
    p.orient_ops = oriented_ops(pres, reversing);
    let (kx, ky, q) = (p.k_x(), p.k_y(), p.descr_x.ncols());
    let mut f = Mat::<f64>::zeros(kx, q + m);
    let mut g = Mat::<f64>::zeros(ky, q + m);
    f.submatrix_mut(0, 0, kx, q).copy_from(&p.descr_x);
    g.submatrix_mut(0, 0, ky, q).copy_from(&p.descr_y);
    for i in 0..m {
        f[(i, q + i)] = TWIN_WEIGHT;
        for r in 0..m {
            g[(r, q + i)] = TWIN_WEIGHT * c0[(r, i)];
        }
    }
    p.descr_x = f;
    p.descr_y = g;
    p
}

/// Weight of each held column of an orientation twin, against descriptor
/// columns of unit `L²` norm (unit-area shapes). 1 and 3 gave the same maps
/// on FAUST_r tr_reg_002→003, 005→015 and 006→032.
pub const TWIN_WEIGHT: f64 = 1.0;

/// Unit-area copies of a mesh and its basis (`a` = the sum of the masses):
/// positions `/ √a`, eigenvalues `· a`, eigenvectors `· √a`, masses `/ a`
/// (still `ΦᵀAΦ = I`). Cost `O(n·k)`.
fn unit_area(mesh: &TriMesh, basis: &LbBasis, a: f64) -> (TriMesh, LbBasis) {
    let r = a.sqrt();
    let mut m = mesh.clone();
    for p in &mut m.positions {
        *p = p.map(|c| c / r);
    }
    let mut vectors = basis.vectors.clone();
    vectors *= faer::Scale(r);
    (
        m,
        LbBasis {
            eigenvalues: basis.eigenvalues.iter().map(|l| l * a).collect(),
            vectors,
            mass: basis.mass.iter().map(|w| w / a).collect(),
        },
    )
}

/// Full-band WKS of a basis (all its eigenpairs, 100 energies), columns
/// normalised in `L²(A)`: the reference descriptors of
/// [`RefinedScore::descriptor_error`].
fn full_band_wks(b: &LbBasis) -> Result<Mat<f64>, FmapError> {
    let mut d = wks(b, 100, &WksOptions::default());
    normalize_columns_l2(&mut d, &b.mass)?;
    Ok(d)
}

/// `Σ_y a_y ‖G(y) − F(T(y))‖² / Σ_y a_y ‖G(y)‖²` for `T : Y → X`.
fn descriptor_error(f: MatRef<'_, f64>, g: MatRef<'_, f64>, mass_y: &[f64], t: &PointMap) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (y, &x) in t.target.iter().enumerate() {
        let (mut e, mut n) = (0.0, 0.0);
        for j in 0..g.ncols() {
            let gy = g[(y, j)];
            e += (gy - f[(x as usize, j)]).powi(2);
            n += gy * gy;
        }
        num += mass_y[y] * e;
        den += mass_y[y] * n;
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Mean distance between the images of the same probe vertices of Y under
/// two maps `Y → X` (`a[i]`, `b[i]`: images of probe `i`), per `√area(X)`.
fn probe_gap(mesh_x: &TriMesh, a: &[u32], b: &[u32], sqrt_area_x: f64) -> f64 {
    let d: f64 = a
        .iter()
        .zip(b)
        .map(|(&p, &q)| {
            let (p, q) = (mesh_x.positions[p as usize], mesh_x.positions[q as usize]);
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .sum();
    d / a.len().max(1) as f64 / sqrt_area_x
}

/// [`Selection::Refined`]: refines the distinct candidates, scores them and
/// moves the winner to the front (the rest keep their order).
fn select_refined(
    candidates: &mut Vec<Candidate>,
    (mesh_x, basis_x): (&TriMesh, &LbBasis),
    (mesh_y, basis_y): (&TriMesh, &LbBasis),
    zo: &ZoomOutOptions,
    selection: &Selection,
) -> Result<(), FmapError> {
    let default_distortion = crate::map_distortion::DistortionOptions {
        par: zo.par,
        ..Default::default()
    };
    let (orientation, distortion_opts) = match selection {
        Selection::Conformality { orientation } | Selection::Refined { orientation, .. } => {
            (orientation, &default_distortion)
        }
        Selection::Distortion {
            orientation,
            distortion,
        } => (orientation, distortion),
        Selection::OrientationScore => unreachable!("select_refined under OrientationScore"),
    };
    let f = full_band_wks(&truncated_basis(basis_x, zo.k_final_x))?;
    let g = full_band_wks(&truncated_basis(basis_y, zo.k_final_y))?;
    let ny = basis_y.n_vertices();
    let probe: Vec<usize> = match &zo.samples_y {
        Some(s) => s.iter().map(|&v| v as usize).collect(),
        None => (0..ny).collect(),
    };
    let sqrt_area_x = basis_x.mass.iter().sum::<f64>().sqrt();
    // Under `Conformality` only the candidates the operator test calls
    // orientation-preserving (score below ½) are refined, if there are any.
    let preserving = |c: &Candidate| c.orientation_score < 0.5;
    let gate =
        matches!(selection, Selection::Conformality { .. }) && candidates.iter().any(preserving);
    let eligible: Vec<bool> = candidates.iter().map(|c| !gate || preserving(c)).collect();
    // The edge graph needs an edge-manifold mesh; without it the
    // distortion is unknown (and a candidate falls back to its orientation).
    let distortion = match selection {
        // Not used by the rule: skip the edge-graph distances.
        Selection::Conformality { .. } => None,
        _ => crate::map_distortion::MapDistortion::new(mesh_y, mesh_x, distortion_opts).ok(),
    };
    let distortion_of = |t: &[u32]| distortion.as_ref().and_then(|d| d.evaluate(t).ok());
    // Check-size images of the probe vertices, to skip near-duplicate
    // candidates (whole check-size maps only for the check distortion).
    let probe_rows = |k: usize| {
        let b = basis_y.truncated(k);
        Mat::from_fn(probe.len(), k, |i, j| b[(probe[i], j)])
    };
    let mut probe_maps: Vec<Vec<u32>> = Vec::with_capacity(candidates.len());
    for (c, &ok) in candidates.iter_mut().zip(&eligible) {
        if !ok {
            probe_maps.push(Vec::new());
            continue;
        }
        let phi_x = basis_x.truncated(c.checked.k_from());
        let cc = c.checked.c.as_ref();
        if distortion.is_some() {
            let t = nn_rows(
                phi_x,
                basis_y.truncated(c.checked.k_to()),
                cc,
                None,
                None,
                zo.par,
            );
            c.check_distortion = distortion_of(&t).map(|d| d.mean);
            probe_maps.push(probe.iter().map(|&y| t[y]).collect());
        } else {
            let q = probe_rows(c.checked.k_to());
            probe_maps.push(nn_rows(phi_x, q.as_ref(), cc, None, None, zo.par));
        }
    }
    let mut kept: Vec<usize> = Vec::new();
    for i in (0..candidates.len()).filter(|&i| eligible[i]) {
        let dup = kept
            .iter()
            .any(|&j| probe_gap(mesh_x, &probe_maps[i], &probe_maps[j], sqrt_area_x) < 0.01);
        if !dup {
            kept.push(i);
        }
    }
    // The kept candidates are refined independently: in parallel when
    // `zo.par` allows, each sequential inside (the same maps at every thread
    // count).
    let refine = |i: usize, zo: &ZoomOutOptions| -> Result<RefinedScore, FmapError> {
        let z = zoomout_refine(&candidates[i].checked, basis_x, basis_y, zo)?;
        let e = descriptor_error(f.as_ref(), g.as_ref(), &basis_y.mass, &z.point_map);
        let o = crate::map_orientation::map_orientation(mesh_y, mesh_x, &z.point_map, orientation)?;
        let d = distortion_of(&z.point_map.target);
        let selection_score = match selection {
            Selection::Conformality { .. } => -o.mean_conformality,
            Selection::Refined {
                reversed_weight, ..
            } => e + reversed_weight * o.reversed,
            _ => match &d {
                Some(d) if o.reversed < o.preserved => d.mean,
                _ => 1.0 + o.reversed,
            },
        };
        Ok(RefinedScore {
            selection_score,
            distortion: d,
            point_map: z.point_map,
            fmap: z.map,
            zoomout_residual: z.fixed_point_residual,
            descriptor_error: e,
            orientation: o,
        })
    };
    let scores: Vec<Result<RefinedScore, FmapError>> = if zo.par.degree() > 1 && kept.len() > 1 {
        use rayon::prelude::*;
        let mut seq = zo.clone();
        seq.par = Par::Seq;
        kept.par_iter().map(|&i| refine(i, &seq)).collect()
    } else {
        kept.iter().map(|&i| refine(i, zo)).collect()
    };
    for (&i, r) in kept.iter().zip(scores) {
        candidates[i].refined = Some(r?);
    }
    let best = kept
        .iter()
        .copied()
        .min_by(|&a, &b| {
            let s = |i: usize| {
                candidates[i]
                    .refined
                    .as_ref()
                    .map_or(f64::INFINITY, |r| r.selection_score)
            };
            s(a).total_cmp(&s(b))
        })
        .expect("at least one candidate");
    let winner = candidates.remove(best);
    candidates.insert(0, winner);
    Ok(())
}
