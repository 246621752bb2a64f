//! [`match_shapes`]: two shapes and their bases to maps both ways.

use crate::options::{
    LandmarkRestart, MatchOptions, Method, PointRecovery, Refine,
    LANDMARK_RESTART_MIN_CONFORMALITY_GAP, LANDMARK_RESTART_SIZES,
};
use crate::report::{
    CandidateSummary, Correspondence, Diagnostics, InitReport, LandmarkRestartReport,
    PipelineSeconds, RefinedSummary,
};
use crate::PipelineError;
use adjoint::{adjoint_diagnostics, area_adjoint_lb};
use coupled_solve::Params;
use fmap_core::convert::{fmap_to_pointwise, pointwise_to_fmap, Recovery};
use fmap_core::eval;
use fmap_core::map_orientation::{map_orientation, OrientationOptions};
use fmap_core::pipeline::{DescriptorOptions, MatchResult, PipelineOptions};
use fmap_core::progress::stage;
use fmap_core::refine::{icp_refine, zoomout_refine, IcpOptions, ZoomOutOptions};
use fmap_core::{FunctionalMap, PointMap};
use mesh_io::TriMesh;
use spectral_basis::LbBasis;
use std::time::Instant;

/// Reversed fraction of the final map above which [`match_shapes`] warns
/// (a likely left–right flip; a threshold on the local check's output,
/// not tuned on data).
pub const REVERSED_WARNING: f64 = 0.2;

/// Matches `src` to `tgt`: `T : SRC → TGT` (one TGT vertex per SRC
/// vertex), its functional map `C_{X,Y}` (`X = TGT`, `Y = SRC`;
/// `k_SRC × k_TGT`, `L²(TGT) → L²(SRC)`, the pull-back by `T`), the
/// reverse map `T' : TGT → SRC` read off the **area adjoint** `C_{X,Y}ᵀ`
/// (`adjoint::area_adjoint_lb`, ≈ `C_{X,Y}⁻¹` for near-isometries, paper
/// §4) and its pull-back `C_{Y,X}`, with the adjoint-vs-inverse gaps,
/// coverage, bijectivity, round trip and the local orientation check of
/// the final map.
///
/// `src` / `tgt` are the surfaces the orientation term, the flip check and
/// the orientation diagnostic use (for a point cloud, its proxy
/// triangulation `dec_operators::point_cloud_surface`); `basis_src` /
/// `basis_tgt` their Laplace–Beltrami bases (`ΦᵀAΦ = I`) with at least
/// [`MatchOptions::basis_size`] eigenpairs and one row per vertex.
///
/// # Errors
/// [`PipelineError::InvalidOption`] for `k_init = 0`, `k_final < k_init`
/// with ZoomOut, a basis with too few eigenpairs or rows, landmarks out of
/// range; otherwise the failing stage's error, named.
///
/// # Cost
/// The pipeline methods: six `k_init` fits (three weightings × both
/// orientations; `O(k_init⁶)` dense solves for `Adjoint`), their checks
/// and ZoomOut on the samples, one full-resolution nearest-neighbour search
/// each way (blocked brute force in `k_final` dimensions, `O(n_SRC · n_TGT
/// · k_final)`), the orientation check (`O(n_SRC)`). Deterministic: the
/// same maps for every `par`.
pub fn match_shapes(
    src: &TriMesh,
    basis_src: &LbBasis,
    tgt: &TriMesh,
    basis_tgt: &LbBasis,
    opts: &MatchOptions,
) -> Result<Correspondence, PipelineError> {
    check(src, basis_src, tgt, basis_tgt, opts)?;
    let (bx, by) = (basis_tgt, basis_src);
    let par = opts.par;
    let zoom = opts.refine == Refine::Zoomout;
    let k_init = opts.k_init;
    let k_final = opts.k_final_used();
    let k_basis = opts.basis_size();
    let mut stages: Vec<(&'static str, f64)> = Vec::new();
    let mut warnings = Vec::new();

    // Landmarks as (x, y) = (tgt, src).
    let mut dopts = DescriptorOptions::default();
    dopts.k_descr = dopts.k_descr.min(k_basis);
    dopts.landmarks = opts.landmarks.iter().map(|&(s, t)| (t, s)).collect();
    let landmarks_xy = dopts.landmarks.clone();

    let init;
    // (C_{X,Y} after refinement, T : Y → X if the refinement produced one)
    let (c, tm): (FunctionalMap, Option<PointMap>) = if opts.method.is_pipeline() {
        let t = Instant::now();
        let mut o = PipelineOptions::default();
        o.descriptors = dopts;
        o.k_init = k_init;
        o.k_final = if zoom {
            k_final
        } else {
            (2 * k_init).min(k_basis)
        };
        o.zoomout_samples = opts.zoomout_samples;
        o.par = par;
        o.stages = opts.stages.clone();
        let r = if opts.method == Method::Adjoint {
            coupled_solve::match_shapes_adjoint(
                tgt,
                bx,
                src,
                by,
                &o,
                &coupled_solve::joint::default_fits(),
            )
            .map_err(PipelineError::AdjointPipeline)?
        } else {
            fmap_core::pipeline::match_shapes(tgt, bx, src, by, &o)
                .map_err(PipelineError::StandardPipeline)?
        };
        init = pipeline_report(&r);
        stages.push(("pipeline", t.elapsed().as_secs_f64()));
        if zoom {
            (r.fmap, Some(r.point_map))
        } else {
            let c0 = r
                .candidates
                .into_iter()
                .next()
                .map(|c| c.init)
                .ok_or_else(|| {
                    PipelineError::InvalidOption("the pipeline returned no candidate".into())
                })?;
            opts.stages.start(stage::REFINE);
            let t = Instant::now();
            let out = refine_small(opts.refine, c0, bx, by, par)?;
            stages.push(("refine", t.elapsed().as_secs_f64()));
            out
        }
    } else {
        opts.stages.start(stage::DESCRIPTORS);
        let t = Instant::now();
        let (f, g) = coupled_solve::pair_descriptors(bx, by, k_init, &dopts)
            .map_err(PipelineError::Estimate)?;
        stages.push(("descriptors", t.elapsed().as_secs_f64()));
        opts.stages.start(stage::FIT);
        let t = Instant::now();
        let p = Params::with_method(match opts.method {
            Method::Ergb16 => coupled_solve::Method::Ergb16,
            _ => coupled_solve::Method::Adjoint,
        });
        let (c_init, c_init_rev, rep) = coupled_solve::estimate_pair(
            f.as_ref(),
            g.as_ref(),
            &bx.eigenvalues[..k_init],
            &by.eigenvalues[..k_init],
            &p,
        )
        .map_err(PipelineError::Estimate)?;
        if !rep.converged {
            warnings.push(format!(
                "the {:?} solve stopped at relative residual {:.2e} after {} \
                 iterations, above its tolerance (summary.json \"init\".\"solver\"); \
                 the map is its best iterate",
                rep.method, rep.relative_residual, rep.iterations
            ));
        }
        let d = adjoint_diagnostics(
            &c_init,
            &c_init_rev,
            &bx.eigenvalues[..k_init],
            &by.eigenvalues[..k_init],
        )?;
        init = InitReport::Raw {
            solver: rep,
            adjoint_diagnostics: d,
        };
        stages.push(("estimate", t.elapsed().as_secs_f64()));
        opts.stages
            .start(if zoom { stage::ZOOMOUT } else { stage::REFINE });
        let t = Instant::now();
        let out = if zoom {
            let mut zo = ZoomOutOptions::to_size(k_final, 1);
            zo.par = par;
            if let Some(n) = opts.zoomout_samples {
                zo = zo.with_samples(tgt, src, n)?;
            }
            zo.landmarks = dopts.landmarks.clone();
            let z = zoomout_refine(&c_init, bx, by, &zo)?;
            (z.map, Some(z.point_map))
        } else {
            refine_small(opts.refine, c_init, bx, by, par)?
        };
        stages.push(("refine", t.elapsed().as_secs_f64()));
        out
    };

    let restart_wanted =
        zoom && !landmarks_xy.is_empty() && opts.landmark_restart != LandmarkRestart::Never;
    let mut restart_report = None;
    // The reverse map of the final C_{X,Y} when the restart decision has
    // already computed it (the decision's map was kept).
    let mut reverse = None;
    let (c, tm) = match tm {
        Some(tm) if restart_wanted => {
            opts.stages.start(stage::LANDMARK_RESTART);
            let t = Instant::now();
            // The gap of the map as it stands decides (Auto).
            let (tgt_to_src, c_yx) = reverse_map(&c, bx, by, &opts.landmarks, par)?;
            let (ky, kx) = (c.k_to(), c.k_from());
            let gap = adjoint_diagnostics(&c, &c_yx, &bx.eigenvalues[..kx], &by.eigenvalues[..ky])?
                .conformality;
            // Above the threshold, or NaN (a degenerate map): restart.
            use std::cmp::Ordering::{Equal, Less};
            let isometric = matches!(
                gap.partial_cmp(&LANDMARK_RESTART_MIN_CONFORMALITY_GAP),
                Some(Less | Equal)
            );
            let applied = opts.landmark_restart == LandmarkRestart::Always || !isometric;
            let (k0, k1) = LANDMARK_RESTART_SIZES;
            let (k0, k1) = (k0.min(k_final), k1.min(k_final));
            let out = if applied {
                landmark_restart(&tm, bx, by, k0, k1, &landmarks_xy, par)?
            } else {
                reverse = Some((tgt_to_src, c_yx));
                (c, Some(tm))
            };
            // The decision (one reverse search) and the restart if it ran.
            stages.push(("landmark_restart", t.elapsed().as_secs_f64()));
            restart_report = Some(LandmarkRestartReport {
                conformality_gap: gap,
                threshold: LANDMARK_RESTART_MIN_CONFORMALITY_GAP,
                applied,
                sizes: (k0, k1),
            });
            out
        }
        tm => (c, tm),
    };
    let k_final = c.k_from();

    opts.stages.start(stage::DIAGNOSTICS);
    let t = Instant::now();
    let src_to_tgt = match (opts.recovery, tm) {
        (PointRecovery::BasisChange, _) if !zoom => {
            let cp = pointwise::ChangeOfBasisParams {
                par,
                ..Default::default()
            };
            pointwise::recover_from_fmap(&c, bx, by, &cp)
                .map_err(PipelineError::Pointwise)?
                .map
        }
        (_, Some(tm)) => tm,
        (_, None) => fmap_to_pointwise(&c, bx, by, Recovery::Spectral, par)?,
    };
    let mut src_to_tgt = src_to_tgt;
    hold_landmarks(&mut src_to_tgt, opts.landmarks.iter().copied());
    stages.push(("pointwise", t.elapsed().as_secs_f64()));
    let c_xy = c;

    let t = Instant::now();
    let (ky, kx) = (c_xy.k_to(), c_xy.k_from());
    let (tgt_to_src, c_yx) = match reverse {
        Some(r) => r,
        None => reverse_map(&c_xy, bx, by, &opts.landmarks, par)?,
    };
    let adjoint_vs_inverse =
        adjoint_diagnostics(&c_xy, &c_yx, &bx.eigenvalues[..kx], &by.eigenvalues[..ky])?;
    let coverage = eval::coverage(&src_to_tgt, &bx.mass)?;
    let surjectivity = eval::surjectivity(&src_to_tgt);
    let round_trip = eval::round_trip_fraction(&src_to_tgt, &tgt_to_src)?;
    // Orientation of the final map, independent of how it was made.
    let orientation = map_orientation(src, tgt, &src_to_tgt, &OrientationOptions::default())
        .map_err(PipelineError::Orientation)?;
    if orientation.reversed > REVERSED_WARNING {
        warnings.push(format!(
            "the map reverses orientation on {:.0} % of SRC (local check, \
             summary.json \"orientation\"): likely a left-right flip; check the \
             picture, or add a few --landmarks",
            100.0 * orientation.reversed
        ));
    }
    stages.push(("diagnostics", t.elapsed().as_secs_f64()));
    Ok(Correspondence {
        src_to_tgt,
        tgt_to_src,
        c_xy,
        c_yx,
        k_init,
        k_final,
        init,
        diagnostics: Diagnostics {
            adjoint_vs_inverse,
            coverage,
            surjectivity,
            round_trip,
            orientation,
        },
        stage_seconds: stages,
        warnings,
        landmark_restart: restart_report,
    })
}

/// Sends each landmark's source vertex to its target vertex: `pairs`
/// are `(from, to)` in the map's own direction. The maps honour the
/// landmarks the user gave, whatever the refinement.
fn hold_landmarks(map: &mut PointMap, pairs: impl Iterator<Item = (u32, u32)>) {
    for (from, to) in pairs {
        map.target[from as usize] = to;
    }
}

/// Sizes and ranges [`match_shapes`] needs.
fn check(
    src: &TriMesh,
    basis_src: &LbBasis,
    tgt: &TriMesh,
    basis_tgt: &LbBasis,
    opts: &MatchOptions,
) -> Result<(), PipelineError> {
    let bad = |m: String| Err(PipelineError::InvalidOption(m));
    if opts.k_init == 0 {
        return bad("k_init must be at least 1".into());
    }
    if opts.refine == Refine::Zoomout && opts.k_final < opts.k_init {
        return bad(format!(
            "k_final = {} is below k_init = {}",
            opts.k_final, opts.k_init
        ));
    }
    if opts.zoomout_samples == Some(0) {
        return bad("zoomout_samples = Some(0); use None for all vertices".into());
    }
    let k = opts.basis_size();
    for (name, mesh, b) in [("SRC", src, basis_src), ("TGT", tgt, basis_tgt)] {
        if b.n_vertices() != mesh.n_vertices() {
            return bad(format!(
                "{name}: the basis has {} rows but the shape has {} vertices",
                b.n_vertices(),
                mesh.n_vertices()
            ));
        }
        if b.k() < k {
            return bad(format!(
                "{name}: the options need {k} eigenpairs but the basis has {}",
                b.k()
            ));
        }
    }
    let (ns, nt) = (src.n_vertices(), tgt.n_vertices());
    if let Some(&(s, t)) = opts
        .landmarks
        .iter()
        .find(|&&(s, t)| s as usize >= ns || t as usize >= nt)
    {
        return bad(format!(
            "landmark ({s}, {t}) out of range (SRC has {ns}, TGT {nt} vertices)"
        ));
    }
    Ok(())
}

/// The per-candidate summary of the orientation-aware pipeline.
fn pipeline_report(r: &MatchResult) -> InitReport {
    InitReport::Pipeline {
        orientation_candidates: r
            .candidates
            .iter()
            .map(|c| CandidateSummary {
                reversing: c.reversing,
                fit_index: c.fit_index,
                twin: c.twin,
                orientation_score: c.orientation_score,
                refined: c.refined.as_ref().map(|f| RefinedSummary {
                    descriptor_error: f.descriptor_error,
                    reversed_fraction: f.orientation.reversed,
                    preserved_fraction: f.orientation.preserved,
                    torn_fraction: f.orientation.torn,
                    mean_conformality: f.orientation.mean_conformality,
                    selection_score: f.selection_score,
                    zoomout_residual: f.zoomout_residual,
                }),
            })
            .collect(),
        zoomout_residual: r.zoomout_residual,
        stage_seconds: PipelineSeconds {
            descriptors: r.timings.descriptors,
            sampling: r.timings.sampling,
            fit: r.timings.fit,
            check: r.timings.check,
            zoomout: r.timings.zoomout,
        },
    }
}

/// The other direction of `C_{X,Y}` (`k_Y × k_X`): `T' : X → Y` (TGT →
/// SRC) read off the area adjoint (in LB bases the transpose), the
/// landmarks (`(src, tgt)`) held, and its pull-back `C_{Y,X}` (`k_X ×
/// k_Y`). Cost: one nearest-neighbour search `O(n_X · n_Y · k_Y)`.
fn reverse_map(
    c_xy: &FunctionalMap,
    bx: &LbBasis,
    by: &LbBasis,
    landmarks: &[(u32, u32)],
    par: faer::Par,
) -> Result<(PointMap, FunctionalMap), PipelineError> {
    let (ky, kx) = (c_xy.k_to(), c_xy.k_from());
    let c_adj = FunctionalMap::new(area_adjoint_lb(c_xy)?.matrix);
    let mut tgt_to_src = fmap_to_pointwise(&c_adj, by, bx, Recovery::Spectral, par)?;
    hold_landmarks(&mut tgt_to_src, landmarks.iter().map(|&(s, t)| (t, s)));
    let c_yx = pointwise_to_fmap(&tgt_to_src, by, ky, bx, kx, par)?;
    Ok((tgt_to_src, c_yx))
}

/// The landmark restart of [`MatchOptions::landmark_restart`]: from
/// `T : Y → X` (`tm`), the `k_from × k_from` pull-back `C_{X,Y}`, then
/// ZoomOut at every vertex to `k_to × k_to` with `landmarks` (`(x, y)`)
/// held at every step and the adjoint embedding
/// ([`Recovery::Adjoint`]: rows of `Φ_Y C` against rows of `Φ_X`).
/// Returns `C_{X,Y}` (`k_to × k_to`) and its map `T : Y → X`.
///
/// Cost: `k_to − k_from + 1` nearest-neighbour searches at full
/// resolution (`O(n_Y · n_X · k)` each, blocked brute force): with the
/// decision's reverse search, 0.5–0.6 s on one thread for 5k-vertex shapes
/// from 40 to 50 (docs/BENCHMARKS.md "Landmarks on non-isometric pairs").
fn landmark_restart(
    tm: &PointMap,
    bx: &LbBasis,
    by: &LbBasis,
    k_from: usize,
    k_to: usize,
    landmarks: &[(u32, u32)],
    par: faer::Par,
) -> Result<(FunctionalMap, Option<PointMap>), PipelineError> {
    let c0 = pointwise_to_fmap(tm, bx, k_from, by, k_from, par)?;
    let mut zo = ZoomOutOptions::to_size(k_to, 1);
    zo.par = par;
    zo.landmarks = landmarks.to_vec();
    zo.recovery = Recovery::Adjoint;
    let z = zoomout_refine(&c0, bx, by, &zo)?;
    Ok((z.map, Some(z.point_map)))
}

/// ICP or no refinement of a `k_init` map `C_{X,Y}`; returns the map and,
/// for ICP, its pointwise map `T : Y → X`.
fn refine_small(
    refine: Refine,
    c: FunctionalMap,
    bx: &LbBasis,
    by: &LbBasis,
    par: faer::Par,
) -> Result<(FunctionalMap, Option<PointMap>), PipelineError> {
    Ok(match refine {
        Refine::Icp => {
            let mut o = IcpOptions::default();
            o.par = par;
            let r = icp_refine(&c, bx, by, &o)?;
            (r.map, Some(r.point_map))
        }
        Refine::None | Refine::Zoomout => (c, None),
    })
}
