//! `adjmap eval MAP --src SRC --tgt TGT --gt… [--plot curve.svg]`: the
//! evaluation protocol (mean geodesic error in units of √area(TGT), accuracy
//! curve, coverage, bijectivity) on any map `SRC → TGT`; on a TGT point
//! cloud with graph geodesics of its k-NN graph (approximate).

use anyhow::{bail, Result};
use fmap_core::eval::{EvalInput, GroundTruth};
use serde_json::json;
use std::process::ExitCode;

use crate::args::{Cli, EvalArgs};
use crate::{common, output};
use adjmap_pipeline::{eval_params, evaluate};
use adjmap_pipeline::{CloudSmoothing, LaplacianOption};

/// Runs `adjmap eval`.
pub fn run(cli: &Cli, a: &EvalArgs) -> Result<ExitCode> {
    let clock = std::time::Instant::now();
    if let Some(p) = &a.plot {
        output::check_extension("--plot", p, output::CURVE_EXTENSIONS)?;
    }
    if a.gt.gt.is_none() && a.gt.gt_vts.is_none() && !a.gt.gt_identity {
        crate::limits::usage!(
            "no ground truth: pass --gt MAPFILE, --gt-vts SRC.vts TGT.vts or --gt-identity"
        );
    }
    // point clouds as given (as by default in `adjmap match`, so that both
    // evaluate a map with the same graph geodesics)
    let load = |p| common::load_shape(p, LaplacianOption::Auto, CloudSmoothing::None, cli.quiet);
    let src_shape = load(&a.src)?;
    let tgt_shape = load(&a.tgt)?;
    let (src, tgt) = (&src_shape.mesh, &tgt_shape.mesh);
    let (n_src, n_tgt) = (src.n_vertices(), tgt.n_vertices());
    let map = common::read_point_map(&a.map, n_src, n_tgt)?;
    let Some(gt) = common::ground_truth(&a.gt, n_src, n_tgt)? else {
        bail!("no ground truth: pass --gt MAPFILE or --gt-vts SRC.vts TGT.vts");
    };
    let sym = match (&a.sym_vts, &a.gt.gt_vts) {
        (Some(sp), Some(v)) => {
            let (s, t) = common::read_vts_pair(&v[0], sp, n_src, n_tgt, "symmetric ground truth")?;
            Some(GroundTruth::from_index_lists(&s, &t)?)
        }
        (Some(_), None) => {
            crate::limits::usage!("--sym-vts needs --gt-vts SRC.vts TGT.vts (same template order)")
        }
        (None, _) => None,
    };
    let pb = common::spinner(
        cli,
        match tgt_shape.kind {
            common::ShapeKind::Mesh => "evaluating (exact geodesics on TGT)",
            common::ShapeKind::PointCloud => {
                "evaluating (k-NN graph geodesics on the TGT point cloud)"
            }
        },
    );
    let input = EvalInput {
        mesh_x: tgt,
        mesh_y: src,
        map: &map,
        gt: &gt,
        sym_gt: sym.as_ref(),
        back_map: None,
    };
    let r = evaluate(
        &input,
        tgt_shape.kind,
        eval_params(a.gt.samples, n_src, common::par(cli)),
        None,
    )?;
    pb.finish_and_clear();
    if let Some(p) = &a.plot {
        let label = a
            .map
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut set = output::OutputSet::new();
        output::write_curve(&mut set, p, &r.curve, &label)?;
        set.commit()?;
    }
    let seconds = clock.elapsed().as_secs_f64();
    if cli.json {
        let mut v = serde_json::to_value(&r)?;
        v["seconds"] = json!(seconds);
        outln!("{v}");
    } else {
        outln!("evaluated {} ground-truth pairs", r.n_evaluated);
        outln!(
            "{}",
            common::mean_error_text(
                r.mean_geodesic_error,
                r.mean_geodesic_error_upper,
                r.n_bounded,
                r.n_evaluated,
                r.exact_cutoff
            )
        );
        outln!(
            "AUC {:.4}, coverage {:.4}, bijectivity {:.4}, smoothness {:.4}",
            r.auc,
            r.coverage,
            r.bijectivity,
            r.smoothness
        );
        if let (Some(ms), Some(mt), Some(f)) = (
            r.mean_symmetric_error,
            r.mean_symmetry_tolerant_error,
            r.flipped,
        ) {
            outln!(
                "symmetric ground truth: error {ms:.4}, symmetry-tolerant error {mt:.4}, flipped: {}",
                if f { "yes" } else { "no" }
            );
        }
        if let Some(p) = &a.plot {
            outln!("accuracy curve: {}", p.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
