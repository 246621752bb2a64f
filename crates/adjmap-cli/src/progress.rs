//! The progress display of `adjmap match`: the stage, a bar of the whole
//! run and an estimate of the time left.
//!
//! The estimate is a **cost model**, not a measurement of the current
//! stage's inner loop: [`match_plan`] predicts each stage's seconds from the
//! vertex counts, `k` and the options (power laws through two `adjmap
//! match` runs of FAUST tr_reg_000 → tr_reg_001 subdivided to 172k and
//! 992k vertices, 2 threads; checked on held-out pairs and sizes from 28k
//! to 992k in docs/BENCHMARKS.md "Progress and ETA"), and [`EtaModel`]
//! rescales the stages still to come by how much slower or faster the
//! finished ones ran than predicted (another machine, other threads, a
//! loaded node; the full-resolution searches by the searches already done,
//! since their cost also depends on the map). The display never touches a
//! result.
//!
//! `--progress bar` (the default on a terminal) draws one line that is
//! redrawn; `--progress log` prints one line per stage start, for job logs
//! (Slurm, Kubernetes); `--progress off`, `--quiet` and `--json` print
//! nothing.

use fmap_core::progress::stage;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Stage names of the `adjmap match` command around the library's
/// ([`fmap_core::progress::stage`]).
pub mod cli_stage {
    /// Reading and checking both inputs.
    pub const LOAD: &str = "load";
    /// Both eigenbases (cache or solve).
    pub const BASIS: &str = "basis";
    /// Maps, matrices, pictures staged for the atomic commit.
    pub const WRITE: &str = "write";
    /// Exact-geodesic evaluation against the ground truth.
    pub const EVAL: &str = "eval";
}

/// What [`match_plan`] needs to know about one run.
#[derive(Clone, Copy, Debug)]
pub struct PlanInput {
    /// Vertices (points) of SRC.
    pub n_src: usize,
    /// Vertices (points) of TGT.
    pub n_tgt: usize,
    /// Eigenpairs per basis.
    pub k_basis: usize,
    /// Worker threads.
    pub threads: usize,
    /// One of the pipeline methods (`adjoint`, `standard`) rather than a raw
    /// estimator.
    pub pipeline: bool,
    /// ZoomOut refinement (else ICP or none).
    pub zoomout: bool,
    /// Landmarks are given and the landmark restart may run
    /// (`--landmark-restart auto|always`, with ZoomOut).
    pub landmark_restart: bool,
    /// Pictures are rendered.
    pub pictures: bool,
    /// Evaluation samples when a ground truth is given.
    pub eval_samples: Option<usize>,
}

/// Predicted seconds per stage of `adjmap match`, in run order, on the
/// reference machine of the module docs (2 cores). Cost: O(1).
///
/// Power laws `c · (n / 10⁵)^p` through two `adjmap --progress log match`
/// runs of subdivided FAUST pairs (172k and 992k vertices per shape,
/// default options, 2 threads; docs/BENCHMARKS.md "Progress and ETA"),
/// with `n` the vertices of one shape for a basis (`c = 4.5`, `p = 1.1`,
/// sequential per shape, both at once with 2 threads or more) and of both
/// shapes for the library stages: descriptors and orientation operators
/// `0.31 · N^1.54`, samples `0.078 · N` (these two refitted through the
/// same pair at ee6cdbd, after the orientation operators and the
/// farthest-point sampling got faster: 2.1 and 31 s, 0.27 and ≈ 1 s;
/// report `docs/reports/scale/progress-eta-ee6cdbd.jsonl`), ZoomOut with its full-resolution
/// search `3.3 · N^1.04`, the reverse map and diagnostics `2.8 · N^1.11`;
/// the fits and checks ≈ 0.15 s, pictures `0.5 · N`, the evaluation of a
/// good map `1.4e-3 · n_TGT^1.5` s per sample (a bad map's costs more).
/// `k` scales the bases, ZoomOut and the diagnostics linearly (`k/100`).
/// One thread: ×1.7 for everything but the bases.
pub fn match_plan(p: &PlanInput) -> Vec<(&'static str, f64)> {
    let law = |c: f64, n: f64, e: f64| c * (n / 1e5).powf(e);
    let n = (p.n_src + p.n_tgt) as f64;
    let kf = p.k_basis as f64 / 100.0;
    let basis_one = |n: usize| 0.05 + law(4.5, n as f64, 1.1) * kf;
    let basis = if p.threads > 1 {
        basis_one(p.n_src).max(basis_one(p.n_tgt))
    } else {
        basis_one(p.n_src) + basis_one(p.n_tgt)
    };
    let par = if p.threads > 1 { 1.0 } else { 1.7 };
    let full_search = par * (0.3 + law(3.3, n, 1.04) * kf);
    let mut plan = vec![(cli_stage::LOAD, 1.0e-6 * n), (cli_stage::BASIS, basis)];
    if p.pipeline {
        plan.push((stage::DESCRIPTORS, par * law(0.31, n, 1.54)));
        plan.push((stage::SAMPLING, par * law(0.078, n, 1.0)));
        plan.push((stage::FIT, 0.06));
        plan.push((stage::CHECK, par * 0.08));
    } else {
        plan.push((stage::DESCRIPTORS, par * law(0.5, n, 1.0)));
        plan.push((stage::FIT, 0.5));
    }
    plan.push((
        if p.zoomout {
            stage::ZOOMOUT
        } else {
            stage::REFINE
        },
        full_search,
    ));
    if p.landmark_restart && p.zoomout {
        // The decision's reverse search and, when it restarts, eleven
        // full-resolution searches at k = 40..50: 0.53 s on one thread for
        // two 5k shapes (docs/BENCHMARKS.md "Landmarks on non-isometric
        // pairs"); whether it restarts depends on the pair, so this stage
        // never sets the speed factor (`UNCALIBRATED_STAGES`).
        plan.push((stage::LANDMARK_RESTART, par * law(3.4, n, 1.04)));
    }
    plan.push((stage::DIAGNOSTICS, par * law(2.8, n, 1.11) * kf));
    let pictures = if p.pictures {
        0.3 + law(0.5, n, 1.0)
    } else {
        0.0
    };
    plan.push((cli_stage::WRITE, 0.01 + 2.0e-7 * n + pictures));
    if let Some(s) = p.eval_samples {
        let per_sample = law(1.4e-3, p.n_tgt as f64, 1.5);
        plan.push((cli_stage::EVAL, par * per_sample * s as f64));
    }
    plan
}

/// Stages shorter than this (predicted) do not set the speed factor:
/// their times are mostly overhead.
const MIN_CALIBRATION_SECONDS: f64 = 0.5;

/// The stages whose cost is dominated by a full-resolution
/// nearest-neighbour search (ZoomOut's last step, ICP, the reverse map).
const SEARCH_STAGES: [&str; 3] = [stage::ZOOMOUT, stage::REFINE, stage::DIAGNOSTICS];

/// Stages whose time depends on a decision made during the run, so they
/// never set the speed factor (the landmark restart runs on non-isometric
/// pairs only).
const UNCALIBRATED_STAGES: [&str; 1] = [stage::LANDMARK_RESTART];

/// Bounds of the speed factor (actual / predicted seconds).
const SPEED_FACTOR_RANGE: (f64, f64) = (0.1, 10.0);

/// Time left in a planned run. Times are seconds since the run started,
/// passed in by the caller (so the model is a pure function of them).
#[derive(Clone, Debug)]
pub struct EtaModel {
    plan: Vec<(&'static str, f64)>,
    /// Index of the running stage and when it started.
    current: usize,
    current_start: f64,
    /// Actual seconds of the finished stages (`None`: excluded from the
    /// speed factor, e.g. a basis read from the cache).
    finished: Vec<Option<f64>>,
    /// Stages named in [`EtaModel::exclude`].
    excluded: Vec<&'static str>,
}

impl EtaModel {
    /// A run following `plan` (from [`match_plan`]), at its first stage at
    /// time 0.
    pub fn new(plan: Vec<(&'static str, f64)>) -> Self {
        Self {
            plan,
            current: 0,
            current_start: 0.0,
            finished: Vec::new(),
            excluded: UNCALIBRATED_STAGES.to_vec(),
        }
    }

    /// Stage `name` starts at time `t`: every planned stage before it is
    /// finished (a skipped stage took 0 s). An unknown name, or one
    /// already passed, leaves the model as it is.
    pub fn enter(&mut self, name: &str, t: f64) {
        let Some(off) = self.plan[self.current..]
            .iter()
            .position(|(s, _)| *s == name)
        else {
            return;
        };
        let target = self.current + off;
        while self.current < target {
            // the running stage ends now; the skipped ones took no time
            let took = t - self.current_start;
            let name = self.plan[self.current].0;
            let keep = !self.excluded.contains(&name);
            self.finished.push(keep.then_some(took.max(0.0)));
            self.current += 1;
            self.current_start = t;
        }
    }

    /// Leaves stage `name` out of the speed factor (it took a time the
    /// model does not describe, e.g. a basis read from the cache). Call
    /// before or after the stage finished.
    pub fn exclude(&mut self, name: &'static str) {
        self.excluded.push(name);
        for (i, f) in self.finished.iter_mut().enumerate() {
            if self.plan[i].0 == name {
                *f = None;
            }
        }
    }

    /// Actual over predicted seconds of the finished stages that calibrate
    /// (clamped to [`SPEED_FACTOR_RANGE`]); 1 before any.
    pub fn speed_factor(&self) -> f64 {
        self.ratio(|_| true)
    }

    /// The factor for stage `name`: as [`EtaModel::speed_factor`], but a
    /// stage of [`SEARCH_STAGES`] takes the ratio of the finished search
    /// stages when there is one (their cost depends on the map itself, the
    /// same way for all of them: a poor map makes the clustered search
    /// visit more clusters).
    pub fn factor_for(&self, name: &str) -> f64 {
        let search = |n: &str| SEARCH_STAGES.contains(&n);
        if search(name) && self.calibrating().any(|(n, _, _)| search(n)) {
            self.ratio(search)
        } else {
            self.speed_factor()
        }
    }

    /// `(name, actual, predicted)` of the finished stages that calibrate.
    fn calibrating(&self) -> impl Iterator<Item = (&'static str, f64, f64)> + '_ {
        self.finished.iter().enumerate().filter_map(|(i, f)| {
            let (name, pred) = self.plan[i];
            f.filter(|_| pred >= MIN_CALIBRATION_SECONDS)
                .map(|a| (name, a, pred))
        })
    }

    fn ratio(&self, of: impl Fn(&str) -> bool) -> f64 {
        let (act, pred) = self
            .calibrating()
            .filter(|(n, _, _)| of(n))
            .fold((0.0, 0.0), |(a, p), (_, x, y)| (a + x, p + y));
        if pred > 0.0 {
            (act / pred).clamp(SPEED_FACTOR_RANGE.0, SPEED_FACTOR_RANGE.1)
        } else {
            1.0
        }
    }

    /// Seconds left at time `t`: the rest of the running stage (never
    /// below 0) and the stages to come, each rescaled by
    /// [`EtaModel::factor_for`].
    pub fn remaining(&self, t: f64) -> f64 {
        let Some(&(name, cur)) = self.plan.get(self.current) else {
            return 0.0;
        };
        let in_stage = (self.factor_for(name) * cur - (t - self.current_start)).max(0.0);
        let rest: f64 = self.plan[self.current + 1..]
            .iter()
            .map(|&(n, p)| self.factor_for(n) * p)
            .sum();
        in_stage + rest
    }

    /// `(1-based index, count, name)` of the running stage.
    pub fn position(&self) -> (usize, usize, &'static str) {
        let i = self.current.min(self.plan.len().saturating_sub(1));
        (i + 1, self.plan.len(), self.plan.get(i).map_or("", |s| s.0))
    }
}

/// `m:ss` (or `h:mm:ss`).
fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

/// One status line: `[3/9] zoomout · 0:52 elapsed · ~2:41 left`.
fn status(m: &EtaModel, t: f64) -> String {
    let (i, n, name) = m.position();
    format!(
        "[{i}/{n}] {name} · {} elapsed · ~{} left",
        clock(t),
        clock(m.remaining(t))
    )
}

/// How progress is shown (`--progress`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgressMode {
    /// A redrawn bar on stderr.
    Bar,
    /// One line per stage start on stderr.
    Log,
    /// Nothing.
    Off,
}

/// The live display of one `adjmap match`. Cheap to clone (shared state).
#[derive(Clone)]
pub struct MatchProgress {
    mode: ProgressMode,
    start: Instant,
    model: Arc<Mutex<Option<EtaModel>>>,
    bar: ProgressBar,
    stop: Arc<AtomicBool>,
}

/// Permille resolution of the bar.
const BAR_LEN: u64 = 1000;

impl MatchProgress {
    /// Starts the display (the `load` stage, before the plan is known).
    /// `Bar` falls back to `Off` when stderr is not a terminal.
    pub fn start(mode: ProgressMode) -> Self {
        let mode = if mode == ProgressMode::Bar && !std::io::stderr().is_terminal() {
            ProgressMode::Off
        } else {
            mode
        };
        let bar = if mode == ProgressMode::Bar {
            let pb = ProgressBar::new(BAR_LEN);
            pb.set_style(
                ProgressStyle::with_template("{spinner} [{bar:24}] {msg}")
                    .expect("static template")
                    .progress_chars("=> "),
            );
            pb.set_message("[1/?] load");
            pb
        } else {
            ProgressBar::hidden()
        };
        let me = Self {
            mode,
            start: Instant::now(),
            model: Arc::new(Mutex::new(None)),
            bar,
            stop: Arc::new(AtomicBool::new(false)),
        };
        if mode == ProgressMode::Bar {
            let ticker = me.clone();
            std::thread::spawn(move || {
                while !ticker.stop.load(Ordering::Relaxed) {
                    ticker.redraw();
                    std::thread::sleep(Duration::from_millis(200));
                }
            });
        }
        me
    }

    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn redraw(&self) {
        let t = self.now();
        let guard = self.model.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(m) = guard.as_ref() {
            let left = m.remaining(t);
            let frac = if t + left > 0.0 { t / (t + left) } else { 0.0 };
            self.bar.set_position((frac * BAR_LEN as f64) as u64);
            self.bar.set_message(status(m, t));
        }
        self.bar.tick();
    }

    /// The plan is known (after loading): the model starts, with `load`
    /// finished now.
    pub fn plan(&self, plan: Vec<(&'static str, f64)>) {
        let mut m = EtaModel::new(plan);
        m.enter(cli_stage::BASIS, self.now());
        self.lock_and(|slot| *slot = Some(m));
        self.announce();
    }

    fn lock_and(&self, f: impl FnOnce(&mut Option<EtaModel>)) {
        let mut guard = self.model.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut guard);
    }

    /// Stage `name` starts.
    pub fn enter(&self, name: &'static str) {
        let t = self.now();
        self.lock_and(|slot| {
            if let Some(m) = slot {
                m.enter(name, t);
            }
        });
        self.announce();
    }

    /// Leaves `name` out of the speed factor.
    pub fn exclude(&self, name: &'static str) {
        self.lock_and(|slot| {
            if let Some(m) = slot {
                m.exclude(name);
            }
        });
    }

    fn announce(&self) {
        match self.mode {
            ProgressMode::Log => {
                let t = self.now();
                let guard = self.model.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(m) = guard.as_ref() {
                    eprintln!("adjmap match: {}", status(m, t));
                }
            }
            ProgressMode::Bar => self.redraw(),
            ProgressMode::Off => {}
        }
    }

    /// A hook for the library pipeline ([`adjmap_pipeline::MatchOptions::stages`]).
    pub fn hook(&self) -> fmap_core::progress::StageHook {
        let me = self.clone();
        fmap_core::progress::StageHook::new(move |s| me.enter(s))
    }

    /// Ends the display (clears the bar); call on every exit path.
    pub fn finish(&self) {
        self.stop.store(true, Ordering::Relaxed);
        self.bar.finish_and_clear();
    }

    /// Says the run succeeded and how long it took (`log` mode).
    pub fn done(&self) {
        if self.mode == ProgressMode::Log {
            eprintln!("adjmap match: done in {}", clock(self.now()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan() -> Vec<(&'static str, f64)> {
        vec![("a", 10.0), ("b", 0.1), ("c", 20.0), ("d", 30.0)]
    }

    #[test]
    fn the_time_left_is_the_plan_before_anything_finished() {
        let m = EtaModel::new(plan());
        assert_eq!(m.speed_factor(), 1.0);
        assert!((m.remaining(0.0) - 60.1).abs() < 1e-12);
        // 4 s into the first stage: 6 s of it and the rest are left
        assert!((m.remaining(4.0) - 56.1).abs() < 1e-12);
        // running past its prediction does not make the time left negative
        assert!((m.remaining(15.0) - 50.1).abs() < 1e-12);
    }

    #[test]
    fn finished_stages_rescale_the_stages_to_come() {
        let mut m = EtaModel::new(plan());
        // "a" took 20 s instead of 10: everything runs twice as slow
        m.enter("b", 20.0);
        assert!((m.speed_factor() - 2.0).abs() < 1e-12);
        assert!((m.remaining(20.0) - 2.0 * 50.1).abs() < 1e-12);
        // "b" is too short to calibrate; "c" took 5 s for 20 predicted:
        // (20 + 5) / (10 + 20)
        m.enter("c", 20.05);
        m.enter("d", 25.05);
        let f = 25.0 / 30.0;
        assert!((m.speed_factor() - f).abs() < 1e-3, "{}", m.speed_factor());
        assert!((m.remaining(25.05) - f * 30.0).abs() < 0.1);
        assert_eq!(m.position(), (4, 4, "d"));
    }

    #[test]
    fn search_stages_take_the_ratio_of_the_finished_searches() {
        let plan = vec![
            ("basis", 10.0),
            (stage::ZOOMOUT, 10.0),
            (stage::DIAGNOSTICS, 10.0),
            ("write", 10.0),
        ];
        let mut m = EtaModel::new(plan);
        m.enter(stage::ZOOMOUT, 10.0); // basis as predicted
        m.enter(stage::DIAGNOSTICS, 40.0); // ZoomOut 3× slower
        assert!((m.speed_factor() - 2.0).abs() < 1e-12);
        assert!((m.factor_for(stage::DIAGNOSTICS) - 3.0).abs() < 1e-12);
        assert!((m.factor_for("write") - 2.0).abs() < 1e-12);
        // 30 s of the diagnostics (3 × 10) and 20 s of writing (2 × 10)
        assert!((m.remaining(40.0) - 50.0).abs() < 1e-12);
    }

    #[test]
    fn excluded_stages_and_unknown_names_do_not_move_the_model() {
        let mut m = EtaModel::new(plan());
        m.enter("c", 0.5); // "a" (a cache hit) took 0.5 s of 10
        m.exclude("a");
        assert_eq!(m.speed_factor(), 1.0);
        let before = m.remaining(1.0);
        m.enter("no such stage", 1.0);
        m.enter("a", 1.0); // already passed
        assert_eq!(m.remaining(1.0), before);
        assert_eq!(m.position(), (3, 4, "c"));
    }

    #[test]
    fn the_landmark_restart_never_sets_the_speed_factor() {
        // it took 1 s of a predicted 10 (no restart ran): no evidence of speed
        let mut m = EtaModel::new(vec![(stage::LANDMARK_RESTART, 10.0), ("b", 10.0)]);
        m.enter("b", 1.0);
        assert_eq!(m.speed_factor(), 1.0);
        assert_eq!(m.remaining(1.0), 10.0);
    }

    #[test]
    fn the_plan_follows_the_options() {
        let p = PlanInput {
            n_src: 100_000,
            n_tgt: 100_000,
            k_basis: 100,
            threads: 2,
            pipeline: true,
            zoomout: true,
            landmark_restart: false,
            pictures: false,
            eval_samples: None,
        };
        let names: Vec<_> = match_plan(&p).iter().map(|s| s.0).collect();
        assert_eq!(
            names,
            [
                "load",
                "basis",
                "descriptors",
                "sampling",
                "fit",
                "check",
                "zoomout",
                "diagnostics",
                "write"
            ]
        );
        let total = |p: &PlanInput| match_plan(p).iter().map(|s| s.1).sum::<f64>();
        let one = PlanInput { threads: 1, ..p };
        let big = PlanInput {
            n_src: 1_000_000,
            n_tgt: 1_000_000,
            ..p
        };
        assert!(total(&one) > 1.5 * total(&p));
        assert!(total(&big) > 9.0 * total(&p));
        let eval = PlanInput {
            eval_samples: Some(1000),
            ..p
        };
        assert_eq!(match_plan(&eval).last().map(|s| s.0), Some("eval"));
        let restart = PlanInput {
            landmark_restart: true,
            ..p
        };
        let names: Vec<_> = match_plan(&restart).iter().map(|s| s.0).collect();
        assert_eq!(names[6..8], ["zoomout", "landmark_restart"]);
        let icp = PlanInput {
            zoomout: false,
            ..restart
        };
        assert!(!match_plan(&icp).iter().any(|s| s.0 == "landmark_restart"));
    }

    #[test]
    fn clock_formats_minutes_and_hours() {
        assert_eq!(clock(0.4), "0:00");
        assert_eq!(clock(61.0), "1:01");
        assert_eq!(clock(3725.0), "1:02:05");
    }
}
