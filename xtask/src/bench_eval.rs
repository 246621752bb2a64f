//! `cargo xtask bench-eval`: time the exact-geodesic evaluation
//! (`fmap_core::eval::evaluate`) of good and bad maps on one pair and print
//! one JSON object on stdout.
//!
//! ```text
//! cargo xtask bench-eval --data DIR [--src tr_reg_002 --tgt tr_reg_003]
//!     [--map MAP] [--samples 1000] [--threads 1]
//! ```
//! `--data` is a FAUST_r-style folder (`DIR/NAME.off`, `DIR/corres/NAME.vts`
//! and `NAME.sym.vts`, 1-based). The map direction is `T : SRC → TGT`
//! (evaluation on the target). Evaluated maps: `default` (the file given by
//! `--map`, e.g. `map.map` of `adjmap match SRC TGT`; omitted without it),
//! `random` (uniform seeded vertex images), `ground_truth` (each source
//! vertex goes to the ground-truth image of its nearest ground-truth
//! point: a good map) and `flipped` (the same with the symmetric ground
//! truth: a left–right mirrored map). Every map is evaluated
//! against the ground truth (and with `--sym` the symmetric one) at
//! `--samples` Euclidean farthest-point samples of the source, as `adjmap
//! match --gt-vts` does; `--all-exact` reproduces the evaluation before
//! the bounded-cost cutoff (every error exact).

use anyhow::{Context, Result};
use clap::Parser;
use faer::Par;
use fmap_core::eval::{evaluate, EvalInput, EvalParams, EvalSampling, GroundTruth};
use fmap_core::geodesic::Metric;
use fmap_core::PointMap;
use rand::{Rng, SeedableRng};
use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(about = "time the exact-geodesic evaluation of good and bad maps, print JSON")]
struct Args {
    /// FAUST_r-style folder with NAME.off and corres/NAME(.sym).vts.
    #[arg(long)]
    data: PathBuf,
    /// Source shape name (Y).
    #[arg(long, default_value = "tr_reg_002")]
    src: String,
    /// Target shape name (X).
    #[arg(long, default_value = "tr_reg_003")]
    tgt: String,
    /// A map file SRC → TGT to evaluate as `default` (any format adjmap reads).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Farthest-point samples of the source.
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Worker threads (1 = sequential).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Also evaluate against the symmetric ground truth (a second pass;
    /// `adjmap match --gt-vts` does not).
    #[arg(long)]
    sym: bool,
    /// Every error exact (the evaluation before the bounded-cost cutoff).
    #[arg(long)]
    all_exact: bool,
}

/// Entry point; `args[0]` is the command name.
pub fn run(args: Vec<String>) -> Result<ExitCode> {
    let a = Args::parse_from(args);
    let mesh = |name: &str| {
        let p = a.data.join(format!("{name}.off"));
        mesh_io::read_mesh(&p).with_context(|| p.display().to_string())
    };
    let vts = |name: &str, n: usize| {
        let p = a.data.join("corres").join(format!("{name}.vts"));
        mesh_io::read_vts(&p, Some(n)).with_context(|| p.display().to_string())
    };
    let (src, tgt) = (mesh(&a.src)?, mesh(&a.tgt)?);
    let (n_y, n_x) = (src.n_vertices(), tgt.n_vertices());
    let (y_idx, x_idx) = (vts(&a.src, n_y)?, vts(&a.tgt, n_x)?);
    let x_sym = vts(&format!("{}.sym", a.tgt), n_x)?;
    let gt = GroundTruth::from_index_lists(&y_idx, &x_idx)?;
    let sym_gt = GroundTruth::from_index_lists(&y_idx, &x_sym)?;

    let mut maps: Vec<(&str, Vec<u32>)> = Vec::new();
    if let Some(p) = &a.map {
        let m = mesh_io::read_map_file(p)
            .map(|m| m.target)
            .or_else(|_| mesh_io::read_vertex_map(p, Some(n_x)))
            .with_context(|| p.display().to_string())?;
        anyhow::ensure!(
            m.len() == n_y,
            "{}: {} entries, source has {n_y}",
            p.display(),
            m.len()
        );
        maps.push(("default", m));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    maps.push((
        "random",
        (0..n_y).map(|_| rng.random_range(0..n_x as u32)).collect(),
    ));
    let gt_points: Vec<[f64; 3]> = y_idx.iter().map(|&y| src.positions[y as usize]).collect();
    let nn = mesh_gen::nearest::NearestPoints::new(&gt_points);
    maps.push((
        "ground_truth",
        src.positions
            .iter()
            .map(|&p| x_idx[nn.nearest(p) as usize])
            .collect(),
    ));
    maps.push((
        "flipped",
        src.positions
            .iter()
            .map(|&p| x_sym[nn.nearest(p) as usize])
            .collect(),
    ));

    let par = if a.threads > 1 {
        Par::rayon(a.threads)
    } else {
        Par::Seq
    };
    let mut params = EvalParams::default()
        .with_par(par)
        .with_sampling(EvalSampling::Fps {
            n_samples: a.samples,
            metric: Metric::Euclidean,
        });
    if a.all_exact {
        params = params.with_exact_cutoff(f64::INFINITY);
    }
    let mut out = serde_json::Map::new();
    for (name, target) in maps {
        let map = PointMap::new(target, n_x);
        let input = EvalInput {
            mesh_x: &tgt,
            mesh_y: &src,
            map: &map,
            gt: &gt,
            sym_gt: a.sym.then_some(&sym_gt),
            back_map: None,
        };
        let r = evaluate(&input, &params)?;
        out.insert(name.into(), serde_json::to_value(&r)?);
    }
    let obj = json!({
        "command": "bench-eval",
        "src": a.src, "tgt": a.tgt, "n_src": n_y, "n_tgt": n_x,
        "samples": a.samples, "threads": a.threads, "sym": a.sym, "all_exact": a.all_exact,
        "load_average": std::fs::read_to_string("/proc/loadavg").ok(),
        "maps": out,
    });
    crate::print_stdout_line(&serde_json::to_string(&obj)?)?;
    Ok(ExitCode::SUCCESS)
}
