//! `adjmap match SRC TGT -o OUT`.
//!
//! Direction: we compute `T : SRC → TGT`, so in fmap-core terms `X = TGT`,
//! `Y = SRC`, `C_{X,Y}` (`k_SRC × k_TGT`, `L²(TGT) → L²(SRC)`) is the
//! functional map induced by `T` (pull-back).
//!
//! Default (`--method adjoint --refine zoomout`):
//! `coupled_solve::match_shapes_adjoint` — fmap-core's orientation-aware
//! pipeline (WKS, orientation term, flip check between the
//! orientation-preserving and -reversing candidates) whose `k_init = 20` fit
//! is the paper's adjoint-coupled bidirectional estimate, then ZoomOut to
//! `k_final = 100` on 1000 farthest-point samples per shape. `standard` is
//! the same pipeline with the one-directional fit (`fmap_core::match_shapes`);
//! `ergb16` and `paper-adjoint` are the raw estimators of the paper's
//! benchmark (no orientation term). After any of them, the reverse map
//! `T' : TGT → SRC` is recovered from the area adjoint `C_{X,Y}ᵀ` and
//! `C_{Y,X}` is its pull-back; the adjoint-vs-inverse gaps compare the two.

use anyhow::{Context, Result};
use coupled_solve::{Method, Params};
use fmap_core::convert::{fmap_to_pointwise, pointwise_to_fmap, Recovery};
use fmap_core::eval::{self, EvalInput, EvalParams, EvalSampling};
use fmap_core::geodesic::Metric;
use fmap_core::pipeline::{compute_descriptors, match_shapes, DescriptorOptions, PipelineOptions};
use fmap_core::refine::{icp_refine, zoomout_refine, IcpOptions, ZoomOutOptions};
use fmap_core::{FunctionalMap, PointMap};
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;

use crate::args::{Cli, MatchArgs, MatchOpts, MethodArg, RecoveryArg, RefineArg, UpArg};
use crate::common;
use crate::limits::{usage, MAX_K, MAX_K_INIT, MAX_K_INIT_ADJOINT};
use crate::output;

/// Runs `adjmap match` and prints its result line.
pub fn run(cli: &Cli, a: &MatchArgs) -> Result<ExitCode> {
    let line = match_pair(cli, a)?;
    if cli.json {
        outln!("{line}");
        return Ok(ExitCode::SUCCESS);
    }
    let num = |k: &str| line[k].as_f64().unwrap_or(f64::NAN);
    let pictures: Vec<&str> = line["pictures"]
        .as_array()
        .map(|v| v.iter().filter_map(|p| p.as_str()).collect())
        .unwrap_or_default();
    outln!(
        "wrote {} (map.map, map.vts, map.txt, map_tgt_to_src.map, C_*.txt, summary.json{})",
        a.out.display(),
        if pictures.is_empty() {
            String::new()
        } else {
            format!(
                "; pictures: {} = TGT coloured by geodesic segments | SRC coloured through the map",
                pictures.join(", ")
            )
        }
    );
    outln!(
        "coverage {:.3}, round trip {:.3}, adjoint-vs-inverse gap {:.3}, orientation reversed on {:.1} % of SRC",
        num("coverage"),
        num("round_trip"),
        num("area_preservation_gap"),
        100.0 * num("reversed_fraction")
    );
    if line.get("mean_geodesic_error").is_some() {
        outln!(
            "mean geodesic error {:.4} (units of sqrt(area) of TGT), AUC {:.3}",
            num("mean_geodesic_error"),
            num("auc")
        );
    }
    outln!("{:.2} s", num("seconds"));
    Ok(ExitCode::SUCCESS)
}

/// `adjmap match` on one pair: writes every output under `a.out`
/// (atomically, all or nothing) and returns the result line (`--json`
/// output): coverage, bijectivity, round trip, adjoint gaps, reversed
/// fraction, pictures, seconds, and the evaluation's mean error and AUC
/// when a ground truth is given.
pub fn match_pair(cli: &Cli, a: &MatchArgs) -> Result<serde_json::Value> {
    let clock = Instant::now();
    let par = common::par(cli);
    let mut stages = serde_json::Map::new();
    let mut stage = |name: &str, t: Instant| {
        stages.insert(name.into(), json!(t.elapsed().as_secs_f64()));
    };

    // Limits that do not depend on the input: usage errors before any work.
    check_k_options(&a.opts)?;
    if a.out.exists() && !a.out.is_dir() {
        usage!(
            "-o {}: exists and is not a directory; --out names the output directory",
            a.out.display()
        );
    }

    let t = Instant::now();
    let pb = common::spinner(cli, "loading meshes");
    let load = |p| common::load_shape(p, a.opts.laplacian, a.opts.cloud_smoothing, cli.quiet);
    let src_shape = load(&a.src)?;
    let tgt_shape = load(&a.tgt)?;
    let (src, tgt) = (&src_shape.mesh, &tgt_shape.mesh);
    let (n_src, n_tgt) = (src.n_vertices(), tgt.n_vertices());
    let gt = common::ground_truth(&a.opts.gt, n_src, n_tgt)?;
    let landmarks = match &a.opts.landmarks {
        Some(p) => common::read_landmarks(p, n_src, n_tgt)?,
        None => Vec::new(),
    };
    stage("load", t);

    let zoom = a.opts.refine == RefineArg::Zoomout;
    let k_basis = basis_size(a);
    // k against the meshes: refused (not silently cut) like `adjmap basis`.
    for (path, n) in [(&a.src, n_src), (&a.tgt, n_tgt)] {
        if k_basis > n {
            anyhow::bail!(
                "{}: {} needs {k_basis} eigenpairs but the mesh has only {n} vertices; lower {}",
                path.display(),
                k_option_text(a),
                if zoom { "--k-final" } else { "--k-init" }
            );
        }
    }
    let t = Instant::now();
    pb.set_message(format!("eigenbases (k = {k_basis})"));
    let (bx, rep_x) = common::basis(cli, &tgt_shape, &a.tgt, k_basis)?;
    let (by, rep_y) = common::basis(cli, &src_shape, &a.src, k_basis)?;
    stage("basis", t);
    let k_init = a.opts.k_init;
    let k_final = if zoom { a.opts.k_final } else { k_init };

    // Landmarks as (x, y) = (tgt, src).
    let lm_xy: Vec<(u32, u32)> = landmarks.iter().map(|&(s, t)| (t, s)).collect();
    let mut dopts = DescriptorOptions::default();
    dopts.k_descr = dopts.k_descr.min(k_basis);
    dopts.landmarks = lm_xy;

    let init_report;
    // (C_{X,Y} after refinement, T : Y → X if the refinement produced one)
    let (c, tm): (FunctionalMap, Option<PointMap>) = if a.opts.method.is_pipeline() {
        let t = Instant::now();
        pb.set_message(format!(
            "{} fit + flip check{}",
            if a.opts.method == MethodArg::Adjoint {
                "adjoint-coupled"
            } else {
                "standard"
            },
            if zoom { " + ZoomOut" } else { "" }
        ));
        let mut o = PipelineOptions::default();
        o.descriptors = dopts;
        o.k_init = k_init;
        o.k_final = if zoom {
            k_final
        } else {
            (2 * k_init).min(k_basis)
        };
        o.zoomout_samples = (a.opts.zoomout_samples > 0).then_some(a.opts.zoomout_samples);
        o.par = par;
        let r = if a.opts.method == MethodArg::Adjoint {
            coupled_solve::match_shapes_adjoint(
                tgt,
                &bx,
                src,
                &by,
                &o,
                &coupled_solve::joint::default_fits(),
            )
            .context("adjoint-coupled matching pipeline")?
        } else {
            match_shapes(tgt, &bx, src, &by, &o).context("matching pipeline")?
        };
        init_report = json!({
            "orientation_candidates": r.candidates.iter().map(|c| json!({
                "reversing": c.reversing, "fit_index": c.fit_index,
                "orientation_score": c.orientation_score,
                "refined": c.refined.as_ref().map(|f| json!({
                    "descriptor_error": f.descriptor_error,
                    "reversed_fraction": f.orientation.reversed,
                    "preserved_fraction": f.orientation.preserved,
                    "torn_fraction": f.orientation.torn,
                    "selection_score": f.selection_score,
                    "zoomout_residual": f.zoomout_residual,
                })),
            })).collect::<Vec<_>>(),
            "zoomout_residual": r.zoomout_residual,
            "stage_seconds": {
                "descriptors": r.timings.descriptors, "sampling": r.timings.sampling,
                "fit": r.timings.fit, "check": r.timings.check, "zoomout": r.timings.zoomout,
            },
        });
        stage("pipeline", t);
        if zoom {
            (r.fmap, Some(r.point_map))
        } else {
            let init = r.candidates[0].init.clone();
            let t = Instant::now();
            let out = refine_small(a.opts.refine, init, &bx, &by, par)?;
            stage("refine", t);
            out
        }
    } else {
        let t = Instant::now();
        pb.set_message("descriptors");
        let (dx, dy) = compute_descriptors(&bx, &by, &dopts)?;
        let f = bx.project(dx.as_ref(), k_init);
        let g = by.project(dy.as_ref(), k_init);
        stage("descriptors", t);
        let t = Instant::now();
        pb.set_message(format!("estimate ({:?}, k = {k_init})", a.opts.method));
        let p = Params::with_method(match a.opts.method {
            MethodArg::Ergb16 => Method::Ergb16,
            _ => Method::Adjoint,
        });
        let (c12, c21, rep) = coupled_solve::estimate_pair(
            f.as_ref(),
            g.as_ref(),
            &bx.eigenvalues[..k_init],
            &by.eigenvalues[..k_init],
            &p,
        )
        .context("map estimation")?;
        if !rep.converged {
            eprintln!(
                "warning: the {:?} solve stopped at relative residual {:.2e} after {} \
                 iterations, above its tolerance (summary.json \"init\".\"solver\"); \
                 the map is its best iterate",
                rep.method, rep.relative_residual, rep.iterations
            );
        }
        let d = adjoint::adjoint_diagnostics(
            &c12,
            &c21,
            &bx.eigenvalues[..k_init],
            &by.eigenvalues[..k_init],
        )?;
        init_report = json!({ "solver": rep, "adjoint_diagnostics": d });
        stage("estimate", t);
        let t = Instant::now();
        pb.set_message(format!("refine ({:?})", a.opts.refine));
        let out = if zoom {
            let mut zo = ZoomOutOptions::to_size(k_final, 1);
            if a.opts.zoomout_samples > 0 {
                zo = zo.with_samples(tgt, src, a.opts.zoomout_samples)?;
            }
            zo.par = par;
            let z = zoomout_refine(&c12, &bx, &by, &zo)?;
            (z.map, Some(z.point_map))
        } else {
            refine_small(a.opts.refine, c12, &bx, &by, par)?
        };
        stage("refine", t);
        out
    };
    let t = Instant::now();
    pb.set_message(format!("pointwise recovery ({:?})", a.opts.recovery));
    let t_yx = match (a.opts.recovery, tm) {
        (RecoveryArg::BasisChange, _) if !zoom => {
            let cp = pointwise::ChangeOfBasisParams {
                par,
                ..Default::default()
            };
            pointwise::recover_from_fmap(&c, &bx, &by, &cp)
                .context("basis-change recovery")?
                .map
        }
        (_, Some(tm)) => tm,
        (_, None) => fmap_to_pointwise(&c, &bx, &by, Recovery::Spectral, par)?,
    };
    stage("pointwise", t);
    let c_xy = c;

    // The other direction: T' : TGT → SRC from the area adjoint C_{X,Y}ᵀ
    // (≈ C_{X,Y}⁻¹ for near-isometries, paper §4), then C_{Y,X} = pull-back of T'.
    let t = Instant::now();
    pb.set_message("reverse map and diagnostics");
    let (ky, kx) = (c_xy.k_to(), c_xy.k_from());
    let c_adj = FunctionalMap::new(c_xy.c.transpose().to_owned());
    let t_xy = fmap_to_pointwise(&c_adj, &by, &bx, Recovery::Spectral, par)?;
    let c_yx = pointwise_to_fmap(&t_xy, &by, ky, &bx, kx, par)?;
    let diag =
        adjoint::adjoint_diagnostics(&c_xy, &c_yx, &bx.eigenvalues[..kx], &by.eigenvalues[..ky])?;
    let coverage = eval::coverage(&t_yx, &bx.mass)?;
    let surjectivity = eval::surjectivity(&t_yx);
    let round_trip = eval::round_trip_fraction(&t_yx, &t_xy)?;
    // Orientation of the final map, independent of how it was made.
    let orient = fmap_core::map_orientation::map_orientation(
        src,
        tgt,
        &t_yx,
        &fmap_core::map_orientation::OrientationOptions::default(),
    )
    .context("orientation check of the final map")?;
    if orient.reversed > 0.2 {
        eprintln!(
            "warning: the map reverses orientation on {:.0} % of SRC (local check, \
             summary.json \"orientation\"): likely a left-right flip; check the \
             picture, or add a few --landmarks",
            100.0 * orient.reversed
        );
    }
    stage("diagnostics", t);

    let t = Instant::now();
    pb.set_message("writing outputs");
    // Every output is staged and renamed into place only at the end (see
    // `output::OutputSet`): a failure leaves nothing new behind.
    let mut set = output::OutputSet::new();
    set.dir(&a.out)?;
    output::write_maps(&mut set, &a.out, &t_yx)?;
    output::write_matrix(
        &mut set,
        &a.out.join("C_tgt_to_src.txt"),
        &c_xy.c,
        "C_{X,Y}: L2(TGT) -> L2(SRC), k_SRC x k_TGT, induced by T: SRC -> TGT",
    )?;
    output::write_matrix(
        &mut set,
        &a.out.join("C_src_to_tgt.txt"),
        &c_yx.c,
        "C_{Y,X}: L2(SRC) -> L2(TGT), k_TGT x k_SRC, induced by T': TGT -> SRC",
    )?;
    output::write_vertex_map_reverse(&mut set, &a.out, &t_xy)?;
    let mut pictures = Vec::new();
    if !a.opts.no_pictures {
        pb.set_message("pictures");
        let up = match a.opts.up {
            UpArg::Y => viz::render::UpAxis::Y,
            UpArg::Z => viz::render::UpAxis::Z,
        };
        pictures =
            output::write_correspondence_pictures(&mut set, &a.out, src, tgt, &t_yx.target, up)?;
    }
    stage("write", t);

    let mut eval_json = serde_json::Value::Null;
    if let Some(gt) = &gt {
        let t = Instant::now();
        pb.set_message("evaluating against the ground truth");
        let input = EvalInput {
            mesh_x: tgt,
            mesh_y: src,
            map: &t_yx,
            gt,
            sym_gt: None,
            back_map: Some(&t_xy),
        };
        let r = evaluate(
            &input,
            &tgt_shape,
            eval_params(a.opts.gt.samples, n_src, par),
            Some(bx.mass.iter().sum()),
        )?;
        output::write_curve(&mut set, &a.out.join("accuracy.svg"), &r.curve, "adjmap")?;
        eval_json = serde_json::to_value(&r)?;
        stage("eval", t);
    }
    pb.finish_and_clear();
    let seconds = clock.elapsed().as_secs_f64();
    let summary = json!({
        "src": a.src.display().to_string(),
        "tgt": a.tgt.display().to_string(),
        "direction": "T: SRC -> TGT (map.map line i = T(i)); X = TGT, Y = SRC",
        "n_src": n_src, "n_tgt": n_tgt,
        "settings": {
            "method": value_name(a.opts.method),
            "refine": value_name(a.opts.refine),
            "recovery": value_name(a.opts.recovery),
            "k_init": k_init, "k_final": k_final, "k_basis": k_basis,
            "zoomout_samples": a.opts.zoomout_samples, "landmarks": landmarks.len(),
            "laplacian": { "src": src_shape.laplacian_name(), "tgt": tgt_shape.laplacian_name() },
            "cloud_smoothing": value_name(a.opts.cloud_smoothing),
            "threads": cli.threads,
        },
        "basis": {
            "tgt": common::basis_json(&rep_x),
            "src": common::basis_json(&rep_y),
        },
        "init": init_report,
        "diagnostics": {
            "adjoint_vs_inverse": diag,
            "coverage": coverage,
            "surjectivity": surjectivity,
            "round_trip": round_trip,
            "orientation": {
                "preserved_fraction": orient.preserved,
                "reversed_fraction": orient.reversed,
                "torn_fraction": orient.torn,
                "mean_signed_conformality": orient.mean_conformality,
                "patches": orient.patches.len(),
                "about": "local check of T: SRC -> TGT on geodesic patches of radius 0.05 sqrt(area(SRC)): fraction of patches whose fitted 2x2 Jacobian preserves (reverses) orientation, or whose image is torn apart",
            },
        },
        "evaluation": eval_json,
        "pictures": pictures,
        "stage_seconds": stages,
        "seconds": seconds,
    });
    output::write_json(&mut set, &a.out.join("summary.json"), &summary)?;
    set.commit()?;
    let mut line = json!({ "coverage": coverage, "seconds": seconds, "out": a.out.display().to_string(),
        "bijectivity": surjectivity, "round_trip": round_trip,
        "area_preservation_gap": diag.area_preservation, "conformality_gap": diag.conformality,
        "reversed_fraction": orient.reversed,
        "pictures": pictures });
    if !eval_json.is_null() {
        line["mean_geodesic_error"] = eval_json["mean_geodesic_error"].clone();
        line["auc"] = eval_json["auc"].clone();
    }
    Ok(line)
}

/// The command-line spelling of a value (`paper-adjoint`, `basis-change`).
fn value_name(v: impl clap::ValueEnum) -> String {
    v.to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default()
}

/// Eigenpairs needed per shape: ZoomOut needs `k_final`; the flip check
/// of the pipeline methods `2·k_init`; the raw estimators only `k_init`.
fn basis_size(a: &MatchArgs) -> usize {
    if a.opts.refine == RefineArg::Zoomout {
        a.opts.k_final
    } else if a.opts.method.is_pipeline() {
        2 * a.opts.k_init
    } else {
        a.opts.k_init
    }
    .max(a.opts.k_init)
}

/// The k options as given, for messages.
fn k_option_text(a: &MatchArgs) -> String {
    if a.opts.refine == RefineArg::Zoomout {
        format!("--k-final {}", a.opts.k_final)
    } else if a.opts.method.is_pipeline() {
        format!("--k-init {} (2·k_init for the flip check)", a.opts.k_init)
    } else {
        format!("--k-init {}", a.opts.k_init)
    }
}

/// Usage limits of the k options (independent of the meshes): `1 ≤ k_init
/// ≤ MAX_K_INIT` (the dense-solve limit of the fits), `k_init ≤ k_final ≤
/// MAX_K`.
pub(crate) fn check_k_options(o: &MatchOpts) -> Result<()> {
    let (max, why) = if o.method == MethodArg::Adjoint {
        (
            MAX_K_INIT_ADJOINT,
            "--method adjoint solves 2·k_init² unknowns densely, six times",
        )
    } else {
        (MAX_K_INIT, "the cost of the initial fit grows like k_init⁴")
    };
    if o.k_init == 0 || o.k_init > max {
        usage!("--k-init {}: must be in 1..={max} ({why})", o.k_init);
    }
    if o.k_final < o.k_init || o.k_final > MAX_K {
        usage!(
            "--k-final {}: must be in --k-init..={MAX_K} ({}..={MAX_K})",
            o.k_final,
            o.k_init
        );
    }
    Ok(())
}

/// ICP or no refinement of a `k_init` map `C_{X,Y}`; returns the map and,
/// for ICP, its pointwise map `T : Y → X`.
fn refine_small(
    refine: RefineArg,
    c: FunctionalMap,
    bx: &spectral_basis::LbBasis,
    by: &spectral_basis::LbBasis,
    par: faer::Par,
) -> Result<(FunctionalMap, Option<PointMap>)> {
    Ok(match refine {
        RefineArg::Icp => {
            let mut o = IcpOptions::default();
            o.par = par;
            let r = icp_refine(&c, bx, by, &o)?;
            (r.map, Some(r.point_map))
        }
        RefineArg::None | RefineArg::Zoomout => (c, None),
    })
}

/// The evaluation of `input.map : SRC → TGT` (`mesh_x` = TGT): exact
/// polyhedral geodesics on a TGT mesh; on a TGT point cloud the graph
/// geodesics of its k-NN graph (approximate: `fmap_core::geodesic::KnnGraph`)
/// in units of `√area` with the area of the point-cloud Laplacian's mass
/// (the proxy triangulation's overlapping triangles overstate it):
/// `cloud_area` if the caller has it (the sum of TGT's basis masses), else
/// computed here.
///
/// # Errors
/// The evaluation's.
pub fn evaluate(
    input: &EvalInput<'_>,
    tgt: &common::LoadedShape,
    params: EvalParams,
    cloud_area: Option<f64>,
) -> Result<eval::EvalReport> {
    Ok(match tgt.kind {
        common::ShapeKind::Mesh => eval::evaluate(input, &params)?,
        common::ShapeKind::PointCloud => {
            let t0 = Instant::now();
            let points = &tgt.mesh.positions;
            let graph = fmap_core::geodesic::KnnGraph::new(
                points,
                fmap_core::geodesic::KNN_GRAPH_NEIGHBORS,
            )?;
            let area = match cloud_area {
                Some(a) => a,
                None => dec_operators::point_cloud_laplacian(
                    points,
                    &dec_operators::PointCloudLaplacianOptions::default(),
                )?
                .1
                .iter()
                .sum(),
            };
            let params = params.with_area_x(Some(area));
            let mut r = eval::evaluate_with(input, &graph, &params)?;
            r.seconds = t0.elapsed().as_secs_f64();
            r
        }
    })
}

/// Evaluation parameters: `samples` farthest-point samples of SRC (0 or
/// ≥ n_src: all).
pub fn eval_params(samples: usize, n_src: usize, par: faer::Par) -> EvalParams {
    let p = EvalParams::default().with_par(par);
    if samples == 0 || samples >= n_src {
        p
    } else {
        p.with_sampling(EvalSampling::Fps {
            n_samples: samples,
            metric: Metric::Euclidean,
        })
    }
}
