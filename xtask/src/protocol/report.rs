//! `report.json` / `report.md` / accuracy-curve plots of a protocol run.
//!
//! The schema is documented in `docs/REPORT_SCHEMA.md`. Aggregates over
//! pairs give every pair equal weight: the mean geodesic error is the mean of
//! the per-pair means, the curve the mean of the per-pair curves, and the AUC
//! the area under that mean curve on `[0, 0.25]`, normalised to `[0, 1]`.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;
use viz::plot::{LinePlot, Series};

/// The result of one method on one pair.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairResult {
    /// Source shape name (the map goes source → target).
    pub source: String,
    /// Target shape name (errors are measured on it).
    pub target: String,
    /// Mean geodesic error / √area(target).
    pub mean_geodesic_error: f64,
    /// Normalised area under the accuracy curve on [0, 0.25].
    pub auc: f64,
    /// Fraction of the target's area hit by the map.
    pub coverage: f64,
    /// Wall-clock seconds for this method on this pair (basis excluded).
    pub seconds: f64,
    /// Accuracy curve `[threshold, fraction]`.
    pub curve: Vec<[f64; 2]>,
    /// Mean error against the symmetric ground truth, when available.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symmetric_error: Option<f64>,
    /// Whether the map looks like a left–right flip.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flipped: Option<bool>,
    /// The estimator's own convergence on this pair (methods that solve an
    /// optimisation problem: `standard`, `ergb16`, `adjoint`, …).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverInfo>,
}

/// How an estimator's solve ended on one pair.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct SolverInfo {
    /// Iterations (CG steps, ERGB16 iterations; 0 for a direct solve).
    pub iterations: usize,
    /// The solver's relative optimality measure at exit (ERGB16: relative
    /// Riemannian gradient on O(k) × O(k); others: relative residual).
    pub residual: f64,
    /// Whether the solver met its stated tolerance.
    pub converged: bool,
}

/// One method (with one refinement) over all pairs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MethodReport {
    /// `standard`, `ergb16`, `adjoint`, `zoomout`, `nn`, `rmc15`, `basis-change`, …
    pub name: String,
    /// `none`, `icp` or `zoomout`.
    pub refine: String,
    /// Mean over pairs of the per-pair mean geodesic error (√area units).
    pub mean_geodesic_error: f64,
    /// Area under the mean accuracy curve on [0, 0.25], in [0, 1].
    pub auc: f64,
    /// Mean coverage (0–1).
    pub coverage: f64,
    /// Mean seconds per pair.
    pub seconds_per_pair: f64,
    /// Mean accuracy curve `[threshold, fraction]`.
    pub curve: Vec<[f64; 2]>,
    /// Fraction of pairs flagged as flipped (when a symmetric ground truth exists).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flip_rate: Option<f64>,
    /// Pairs whose mean geodesic error exceeds [`FAILURE_THRESHOLD`].
    #[serde(default)]
    pub failures: usize,
    /// Pairs flagged as flipped against the symmetric ground truth (when
    /// the dataset has one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flips: Option<usize>,
    /// Pairs on which the estimator did not meet its tolerance (`None`
    /// for methods without solver diagnostics). A claim against a baseline
    /// with unconverged pairs says so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unconverged: Option<usize>,
    /// Per-pair results.
    pub pairs: Vec<PairResult>,
}

/// A whole protocol run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Report {
    /// Protocol (`bench-faust`, …).
    pub protocol: String,
    /// Dataset name (folder name or `fixtures/...`).
    pub dataset: String,
    /// What layout was detected.
    pub dataset_description: String,
    /// Number of pairs evaluated.
    pub n_pairs: usize,
    /// Settings used (free-form JSON object).
    pub settings: serde_json::Value,
    /// Per-method results.
    pub methods: Vec<MethodReport>,
    /// Seconds per stage summed over pairs (`basis`, `descriptors`, …).
    pub stage_seconds: std::collections::BTreeMap<String, f64>,
    /// Peak resident memory of the process in bytes (VmHWM), if known.
    pub peak_memory_bytes: Option<u64>,
    /// Where the report came from (absent in reports written before it
    /// existed; `reproduce` refuses those).
    #[serde(default)]
    pub provenance: Option<super::provenance::Provenance>,
    /// Extra protocol-specific numbers (e.g. `spheres_exact_pairs`).
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

/// Mean geodesic error (√area units) above which a pair counts as a
/// failure in [`MethodReport::failures`]: 0.1, the threshold of the
/// unseen-shapes targets (a flip or a partial symmetry confusion scores
/// 0.2–0.5, a good map 0.01–0.05 on FAUST-like data).
pub const FAILURE_THRESHOLD: f64 = 0.1;

/// Recomputes a method's aggregates from its per-pair results.
pub fn aggregate(name: &str, refine: &str, pairs: Vec<PairResult>) -> MethodReport {
    let n = pairs.len().max(1) as f64;
    let mean = |f: &dyn Fn(&PairResult) -> f64| pairs.iter().map(f).sum::<f64>() / n;
    let npts = pairs.first().map(|p| p.curve.len()).unwrap_or(0);
    let curve: Vec<[f64; 2]> = (0..npts)
        .map(|t| {
            let th = pairs[0].curve[t][0];
            [
                th,
                pairs
                    .iter()
                    .map(|p| p.curve.get(t).map_or(0.0, |c| c[1]))
                    .sum::<f64>()
                    / n,
            ]
        })
        .collect();
    let auc = curve_auc(&curve);
    let flags: Vec<bool> = pairs.iter().filter_map(|p| p.flipped).collect();
    MethodReport {
        name: name.to_string(),
        refine: refine.to_string(),
        mean_geodesic_error: mean(&|p| p.mean_geodesic_error),
        auc,
        coverage: mean(&|p| p.coverage),
        seconds_per_pair: mean(&|p| p.seconds),
        curve,
        flip_rate: (!flags.is_empty())
            .then(|| flags.iter().filter(|&&f| f).count() as f64 / flags.len() as f64),
        failures: pairs
            .iter()
            .filter(|p| p.mean_geodesic_error.is_nan() || p.mean_geodesic_error > FAILURE_THRESHOLD)
            .count(),
        flips: (!flags.is_empty()).then(|| flags.iter().filter(|&&f| f).count()),
        unconverged: pairs.iter().any(|p| p.solver.is_some()).then(|| {
            pairs
                .iter()
                .filter(|p| p.solver.is_some_and(|s| !s.converged))
                .count()
        }),
        pairs,
    }
}

/// Trapezoidal area under a curve, normalised by its threshold span.
pub fn curve_auc(curve: &[[f64; 2]]) -> f64 {
    if curve.len() < 2 {
        return curve.first().map_or(0.0, |c| c[1]);
    }
    let span = curve[curve.len() - 1][0] - curve[0][0];
    let area: f64 = curve
        .windows(2)
        .map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]))
        .sum();
    if span > 0.0 {
        area / span
    } else {
        0.0
    }
}

/// Peak resident set size (VmHWM from `/proc/self/status`), in bytes.
pub fn peak_memory_bytes() -> Option<u64> {
    proc_status_bytes("VmHWM:")
}

/// A `kB` field of `/proc/self/status` (`key` with its colon, e.g.
/// `"VmRSS:"`), in bytes; `None` off Linux or if absent.
pub fn proc_status_bytes(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line[key.len()..].split_whitespace().next()?.parse().ok()?;
    Some(kb * 1024)
}

/// [`mesh_io::write_bytes_atomic`] (the workspace's one atomic writer) with
/// the file named in the error; not a writer of its own.
fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    mesh_io::write_bytes_atomic(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// Writes `report.json`, `report.md`, `curves.svg` and `curves.png` into `out`.
pub fn write_report(report: &Report, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    write_file(
        &out.join("report.json"),
        serde_json::to_string_pretty(report)?.as_bytes(),
    )?;
    write_file(&out.join("report.md"), markdown(report).as_bytes())?;
    let plot = LinePlot {
        title: format!(
            "{} on {} ({} pairs)",
            report.protocol, report.dataset, report.n_pairs
        ),
        x_label: "geodesic error (√area units)".into(),
        y_label: "fraction of correspondences".into(),
        x_range: Some((0.0, 0.25)),
        y_range: Some((0.0, 1.0)),
        series: report
            .methods
            .iter()
            .map(|m| Series {
                name: format!("{} + {}", m.name, m.refine),
                points: m.curve.iter().map(|c| (c[0], c[1])).collect(),
                markers: false,
            })
            .collect(),
    };
    write_file(&out.join("curves.svg"), plot.to_svg(720, 480).as_bytes())?;
    plot.to_image(720, 480)
        .save_png(&out.join("curves.png"))
        .with_context(|| format!("writing {}", out.join("curves.png").display()))?;
    Ok(())
}

/// The markdown table of a report.
pub fn markdown(r: &Report) -> String {
    let mut s = format!(
        "# {} — {}\n\n{}; {} pairs.\n\n| method | refine | mean geodesic error | AUC | coverage | s/pair | pairs > 0.1 | flips |\n|---|---|---|---|---|---|---|---|\n",
        r.protocol, r.dataset, r.dataset_description, r.n_pairs
    );
    for m in &r.methods {
        s += &format!(
            "| {} | {} | {:.4} | {:.3} | {:.1} % | {:.3} | {} / {} | {} |\n",
            m.name,
            m.refine,
            m.mean_geodesic_error,
            m.auc,
            100.0 * m.coverage,
            m.seconds_per_pair,
            m.failures,
            m.pairs.len(),
            m.flips.map_or("–".into(), |f| format!("{f}"))
        );
    }
    if !r.extra.is_empty() {
        s += "\n| extra | value |\n|---|---|\n";
        for (k, v) in &r.extra {
            s += &format!("| {k} | {v} |\n");
        }
    }
    s += "\nCurves: `curves.svg`, `curves.png`. Machine-readable: `report.json`.\n";
    s
}

/// Merges shard reports of one protocol (same methods) into one report.
pub fn merge(reports: Vec<Report>) -> Result<Report> {
    let mut it = reports.into_iter();
    let mut base = it.next().context("no reports to merge")?;
    let mut per_method: Vec<Vec<PairResult>> =
        base.methods.iter().map(|m| m.pairs.clone()).collect();
    for r in it {
        anyhow::ensure!(
            r.protocol == base.protocol,
            "mixing protocols {} and {}",
            base.protocol,
            r.protocol
        );
        for (k, v) in r.stage_seconds {
            *base.stage_seconds.entry(k).or_default() += v;
        }
        base.peak_memory_bytes = base.peak_memory_bytes.max(r.peak_memory_bytes);
        for m in r.methods {
            let idx = base
                .methods
                .iter()
                .position(|b| b.name == m.name && b.refine == m.refine)
                .with_context(|| {
                    format!("method {}+{} missing in the first shard", m.name, m.refine)
                })?;
            per_method[idx].extend(m.pairs);
        }
    }
    for (m, pairs) in base.methods.iter_mut().zip(per_method) {
        *m = aggregate(&m.name, &m.refine, pairs);
    }
    base.n_pairs = base.methods.first().map_or(0, |m| m.pairs.len());
    Ok(base)
}
