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

use adjmap_pipeline::{eval_params, LandmarkRestart, MatchOptions, Method, OptionValue, Refine};
use anyhow::Result;
use fmap_core::eval::EvalInput;
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;

use crate::args::{Cli, MatchArgs, MatchOpts, ProgressArg, UpArg};
use crate::common;
use crate::limits::{usage, MAX_K, MAX_K_INIT, MAX_K_INIT_ADJOINT};
use crate::output;
use crate::progress::{self, cli_stage, MatchProgress, ProgressMode};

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
        let count = |k: &str| line[k].as_u64().unwrap_or(0) as usize;
        outln!(
            "{}, AUC {:.3}",
            common::mean_error_text(
                num("mean_geodesic_error"),
                num("mean_geodesic_error_upper"),
                count("n_bounded"),
                count("n_evaluated"),
                num("exact_cutoff")
            ),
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
    let mut stages = Stages::default();
    // Limits that do not depend on the input: usage errors before any work.
    check_k_options(&a.opts)?;
    if a.out.exists() && !a.out.is_dir() {
        usage!(
            "-o {}: exists and is not a directory; --out names the output directory",
            a.out.display()
        );
    }
    let progress = MatchProgress::start(progress_mode(cli));
    // The display ends however the command does (`?` included).
    let _finish = FinishOnDrop(&progress);
    let t = Instant::now();
    let inp = load_inputs(cli, a)?;
    stages.done("load", t);
    let mut opts = match_options(&a.opts, &inp.landmarks, common::par(cli));
    let k_basis = opts.basis_size();
    check_basis_size(a, &inp, k_basis)?;
    progress.plan(progress::match_plan(&progress::PlanInput {
        n_src: inp.src.mesh.n_vertices(),
        n_tgt: inp.tgt.mesh.n_vertices(),
        k_basis,
        threads: cli.threads,
        pipeline: opts.method.is_pipeline(),
        zoomout: opts.refine == Refine::Zoomout,
        landmark_restart: !opts.landmarks.is_empty()
            && opts.landmark_restart != LandmarkRestart::Never,
        pictures: !a.opts.no_pictures,
        eval_samples: inp.gt.as_ref().map(|_| a.opts.gt.samples),
    }));
    let t = Instant::now();
    let ((bx, rep_x), (by, rep_y)) = both_bases(cli, a, &inp, k_basis)?;
    stages.done("basis", t);
    if rep_x.from_cache || rep_y.from_cache {
        progress.exclude(cli_stage::BASIS);
    }

    opts.stages = progress.hook();
    let r = adjmap_pipeline::match_shapes(&inp.src.mesh, &by, &inp.tgt.mesh, &bx, &opts)?;
    for (name, secs) in &r.stage_seconds {
        stages.0.insert((*name).into(), json!(secs));
    }
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }

    progress.enter(cli_stage::WRITE);
    let t = Instant::now();
    // Every output is staged and renamed into place only at the end (see
    // `output::OutputSet`): a failure leaves nothing new behind.
    let mut set = output::OutputSet::new();
    let pictures = write_outputs(&mut set, a, &inp, &r)?;
    stages.done("write", t);
    let mut eval_json = serde_json::Value::Null;
    if let Some(gt) = &inp.gt {
        progress.enter(cli_stage::EVAL);
        let t = Instant::now();
        let area = bx.mass.iter().sum();
        eval_json = evaluate_map(&mut set, a, &inp, &r, gt, area, opts.par)?;
        stages.done("eval", t);
    }
    drop(_finish);
    progress.done();
    let seconds = clock.elapsed().as_secs_f64();
    let mut summary = json!({
        "src": a.src.display().to_string(),
        "tgt": a.tgt.display().to_string(),
        "direction": "T: SRC -> TGT (map.map line i = T(i)); X = TGT, Y = SRC",
        "n_src": inp.src.mesh.n_vertices(), "n_tgt": inp.tgt.mesh.n_vertices(),
        "settings": {
            "method": a.opts.method.name(),
            "refine": a.opts.refine.name(),
            "recovery": a.opts.recovery.name(),
            "k_init": r.k_init, "k_final": r.k_final, "k_basis": k_basis,
            "zoomout_samples": a.opts.zoomout_samples, "landmarks": inp.landmarks.len(),
            "landmark_restart": a.opts.landmark_restart.name(),
            "laplacian": { "src": inp.src.laplacian_name(), "tgt": inp.tgt.laplacian_name() },
            "cloud_smoothing": a.opts.cloud_smoothing.name(),
            "threads": cli.threads,
        },
        "basis": { "tgt": common::basis_json(&rep_x), "src": common::basis_json(&rep_y) },
        "init": serde_json::to_value(&r.init)?,
        "diagnostics": serde_json::to_value(&r.diagnostics)?,
        "landmark_restart": serde_json::to_value(r.landmark_restart)?,
        "evaluation": eval_json,
        "pictures": pictures,
        "stage_seconds": stages.0,
        "seconds": seconds,
    });
    summary["diagnostics"]["orientation"]["about"] = json!(ORIENTATION_ABOUT);
    output::write_json(&mut set, &a.out.join("summary.json"), &summary)?;
    set.commit()?;
    let d = &r.diagnostics;
    let mut line = json!({ "coverage": d.coverage, "seconds": seconds, "out": a.out.display().to_string(),
        "bijectivity": d.surjectivity, "round_trip": d.round_trip,
        "area_preservation_gap": d.adjoint_vs_inverse.area_preservation,
        "conformality_gap": d.adjoint_vs_inverse.conformality,
        "reversed_fraction": d.orientation.reversed,
        "pictures": pictures });
    if !eval_json.is_null() {
        for k in [
            "mean_geodesic_error",
            "mean_geodesic_error_upper",
            "n_bounded",
            "n_evaluated",
            "exact_cutoff",
            "auc",
        ] {
            line[k] = eval_json[k].clone();
        }
    }
    Ok(line)
}

/// What `summary.json` says the orientation check is.
const ORIENTATION_ABOUT: &str = "local check of T: SRC -> TGT on geodesic patches of radius 0.05 sqrt(area(SRC)): fraction of patches whose fitted 2x2 Jacobian preserves (reverses) orientation, or whose image is torn apart";

/// The progress display `--progress`, `--quiet` and `--json` ask for.
fn progress_mode(cli: &Cli) -> ProgressMode {
    if cli.quiet || cli.json {
        return ProgressMode::Off;
    }
    match cli.progress {
        ProgressArg::Bar => ProgressMode::Bar,
        ProgressArg::Log => ProgressMode::Log,
        ProgressArg::Off => ProgressMode::Off,
    }
}

/// Ends a [`MatchProgress`] when dropped.
struct FinishOnDrop<'a>(&'a MatchProgress);

impl Drop for FinishOnDrop<'_> {
    fn drop(&mut self) {
        self.0.finish();
    }
}

/// Seconds per stage, for `summary.json`.
#[derive(Default)]
struct Stages(serde_json::Map<String, serde_json::Value>);

impl Stages {
    fn done(&mut self, name: &str, t: Instant) {
        self.0.insert(name.into(), json!(t.elapsed().as_secs_f64()));
    }
}

/// The inputs of one `adjmap match`, loaded and checked.
struct Inputs {
    src: common::LoadedShape,
    tgt: common::LoadedShape,
    gt: Option<fmap_core::eval::GroundTruth>,
    /// `(src, tgt)` vertex pairs.
    landmarks: Vec<(u32, u32)>,
}

fn load_inputs(cli: &Cli, a: &MatchArgs) -> Result<Inputs> {
    let load = |p| common::load_shape(p, a.opts.laplacian, a.opts.cloud_smoothing, cli.quiet);
    let src = load(&a.src)?;
    let tgt = load(&a.tgt)?;
    let (n_src, n_tgt) = (src.mesh.n_vertices(), tgt.mesh.n_vertices());
    let gt = common::ground_truth(&a.opts.gt, n_src, n_tgt)?;
    let landmarks = match &a.opts.landmarks {
        Some(p) => common::read_landmarks(p, n_src, n_tgt)?,
        None => Vec::new(),
    };
    Ok(Inputs {
        src,
        tgt,
        gt,
        landmarks,
    })
}

/// k against the meshes: refused (not silently cut) like `adjmap basis`.
fn check_basis_size(a: &MatchArgs, inp: &Inputs, k_basis: usize) -> Result<()> {
    for (path, shape) in [(&a.src, &inp.src), (&a.tgt, &inp.tgt)] {
        let n = shape.mesh.n_vertices();
        if k_basis > n {
            anyhow::bail!(
                "{}: {} needs {k_basis} eigenpairs but the mesh has only {n} vertices; lower {}",
                path.display(),
                k_option_text(a),
                if a.opts.refine == Refine::Zoomout {
                    "--k-final"
                } else {
                    "--k-init"
                }
            );
        }
    }
    Ok(())
}

/// `(TGT's basis, SRC's basis)`, both at once when threads allow: each
/// solve is sequential (bitwise deterministic), so the bases do not depend
/// on it.
fn both_bases(
    cli: &Cli,
    a: &MatchArgs,
    inp: &Inputs,
    k: usize,
) -> Result<(
    (spectral_basis::LbBasis, spectral_basis::ConvergenceReport),
    (spectral_basis::LbBasis, spectral_basis::ConvergenceReport),
)> {
    let basis_tgt = || common::basis(cli, &inp.tgt, &a.tgt, k);
    let basis_src = || common::basis(cli, &inp.src, &a.src, k);
    let (rx, ry) = if cli.threads > 1 {
        rayon::join(basis_tgt, basis_src)
    } else {
        let rx = basis_tgt()?;
        (Ok(rx), basis_src())
    };
    Ok((rx?, ry?))
}

/// Stages the maps, both functional maps and the pictures into `set`;
/// returns the pictures' file names.
fn write_outputs(
    set: &mut output::OutputSet,
    a: &MatchArgs,
    inp: &Inputs,
    r: &adjmap_pipeline::Correspondence,
) -> Result<Vec<&'static str>> {
    set.dir(&a.out)?;
    output::write_maps(set, &a.out, &r.src_to_tgt)?;
    output::write_matrix(
        set,
        &a.out.join("C_tgt_to_src.txt"),
        &r.c_xy.c,
        "C_{X,Y}: L2(TGT) -> L2(SRC), k_SRC x k_TGT, induced by T: SRC -> TGT",
    )?;
    output::write_matrix(
        set,
        &a.out.join("C_src_to_tgt.txt"),
        &r.c_yx.c,
        "C_{Y,X}: L2(SRC) -> L2(TGT), k_TGT x k_SRC, induced by T': TGT -> SRC",
    )?;
    output::write_vertex_map_reverse(set, &a.out, &r.tgt_to_src)?;
    if a.opts.no_pictures {
        return Ok(Vec::new());
    }
    let up = match a.opts.up {
        UpArg::Y => viz::render::UpAxis::Y,
        UpArg::Z => viz::render::UpAxis::Z,
    };
    let (src, tgt) = (&inp.src.mesh, &inp.tgt.mesh);
    output::write_correspondence_pictures(set, &a.out, src, tgt, &r.src_to_tgt.target, up)
}

/// Evaluates `T : SRC → TGT` against `gt` (exact geodesics, or the k-NN
/// graph of a TGT cloud with `tgt_area`), stages `accuracy.svg`, and
/// returns the report as JSON.
fn evaluate_map(
    set: &mut output::OutputSet,
    a: &MatchArgs,
    inp: &Inputs,
    r: &adjmap_pipeline::Correspondence,
    gt: &fmap_core::eval::GroundTruth,
    tgt_area: f64,
    par: faer::Par,
) -> Result<serde_json::Value> {
    let input = EvalInput {
        mesh_x: &inp.tgt.mesh,
        mesh_y: &inp.src.mesh,
        map: &r.src_to_tgt,
        gt,
        sym_gt: None,
        back_map: Some(&r.tgt_to_src),
    };
    let n_src = inp.src.mesh.n_vertices();
    let e = adjmap_pipeline::evaluate(
        &input,
        inp.tgt.kind,
        eval_params(a.opts.gt.samples, n_src, par),
        Some(tgt_area),
    )?;
    output::write_curve(set, &a.out.join("accuracy.svg"), &e.curve, "adjmap")?;
    Ok(serde_json::to_value(&e)?)
}

/// The k options as given, for messages.
fn k_option_text(a: &MatchArgs) -> String {
    if a.opts.refine == Refine::Zoomout {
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
    let (max, why) = if o.method == Method::Adjoint {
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

/// The library options of `adjmap match`'s options; `landmarks` as read
/// (`(src, tgt)` vertex pairs).
pub(crate) fn match_options(
    o: &MatchOpts,
    landmarks: &[(u32, u32)],
    par: faer::Par,
) -> MatchOptions {
    let mut m = MatchOptions::default();
    m.method = o.method;
    m.refine = o.refine;
    m.recovery = o.recovery;
    m.k_init = o.k_init;
    m.k_final = o.k_final;
    m.zoomout_samples = (o.zoomout_samples > 0).then_some(o.zoomout_samples);
    m.landmarks = landmarks.to_vec();
    m.landmark_restart = o.landmark_restart;
    m.par = par;
    m
}
