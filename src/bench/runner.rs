//! `evplan bench` (DESIGN §5, §8): solvers over ensembles of generated
//! trips, every plan checked by the independent verifier, quality against
//! the best known plan of each trip, and the summary per size × solver.
//!
//! - Trip `i` of size `n` is generated with seed
//!   [`trip_seed`]`(seed, n, i)` = `seed·10⁶ + n·10³ + i` and a random number
//!   of days (unless [`BenchConfig::days`] is set), so any trip of a run can
//!   be regenerated with `evplan generate --events n --seed …`. Each solver
//!   runs on it with the same seed.
//! - Best known f(b) of a trip: the lowest objective of the feasible plans
//!   of all solvers in the run. A proven MIP optimum is among them and, up to
//!   HiGHS's gap tolerance, the lowest; the record says whether the best is
//!   proven. Quality q = f(b) / f(p) for a feasible plan p, 1 when both are 0;
//!   an infeasible plan has no quality (it counts in the feasible share).
//!   Because f keeps the lower-bound offsets (DESIGN §5), q is compressed
//!   towards 1; `quality_lb` = (f(b) − o) / (f(p) − o) with the offset o of
//!   [`offset`] is the paper's quality and is reported beside it.
//! - Trips run in parallel (rayon, over trips; the solvers of one trip run
//!   one after the other on its thread). Everything but the wall times is
//!   independent of the thread count; [`BenchConfig::timings`] = false
//!   blanks the wall times for a byte-identical CSV.
//! - A plan whose status is `feasible` or `optimal` must pass
//!   [`crate::verify::verify`]; the number of violations is kept per run and
//!   summed per size × solver (there should be none).

mod csv;
pub mod curves;
pub mod journal;
pub mod meta;
mod presets;
mod shard;
mod spec;
mod stats;
pub mod tables;
pub mod tsptw_run;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use rayon::prelude::*;

pub use csv::{runs_csv, summary_csv, write_runs_csv, write_summary_csv};
pub use presets::{EXPERIMENTS, experiment};
pub use shard::{MergeError, Outcome, Shard, config_words, merge, order, reference_bests, resume};
pub use spec::{RUN_PARAMS, SolverSpec, SpecError};
pub use stats::{Stats, quality, summarise};

use crate::bench::generate::{GenParams, generate};
use crate::instance::Instance;
use crate::io::plan::PlanJson;
use crate::model::Trip;
use crate::solve::{self, NoProgress, Progress, Request, StopRule, pipeline};
use curves::{Recorder, TracePoint};

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchConfig {
    /// Trip sizes (number of events, separators included).
    pub sizes: Vec<usize>,
    /// Trips per size (at most [`MAX_TRIPS`]).
    pub trips: usize,
    /// Days per trip; 0 lets the generator pick at random.
    pub days: usize,
    /// The solvers, in column order.
    pub solvers: Vec<SolverSpec>,
    /// Every solver's stop rule.
    pub stop: StopRule,
    /// Base seed of the trips and solvers.
    pub seed: u64,
    /// Rayon threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Keep wall times; `false` writes them as blanks (deterministic output).
    pub timings: bool,
    /// Run only this share of the trips (`None`: all).
    pub shard: Option<Shard>,
}

/// The most trips per size (keeps [`trip_seed`] one-to-one).
pub const MAX_TRIPS: usize = 1000;

/// The largest trip size (keeps [`trip_seed`] one-to-one).
pub const MAX_SIZE: usize = 999;

/// Why a benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A bad solver specification.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// A bad configuration value.
    #[error("{0}")]
    Config(String),
    /// The rayon thread pool could not be built.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
}

/// One solver run on one trip.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Trip size (events).
    pub size: usize,
    /// Index of the trip within its size.
    pub trip: usize,
    /// The generator seed of the trip.
    pub trip_seed: u64,
    /// The solver specification's label.
    pub solver: String,
    /// The plan's status: `optimal`, `feasible`, `infeasible`, or `error`.
    pub status: String,
    /// f of the plan (NaN on error).
    pub objective: f64,
    /// A proven lower bound, if the solver gave one.
    pub bound: Option<f64>,
    /// Iterations the solver reported.
    pub iterations: u64,
    /// Wall seconds of the solve (`None` when timings are off).
    pub wall_s: Option<f64>,
    /// Verifier violations of a plan marked feasible or optimal.
    pub verify_violations: usize,
    /// The best known f of the trip (`None`: no feasible plan at all).
    pub best: Option<f64>,
    /// Whether the best known is a proven optimum.
    pub best_proven: bool,
    /// q = f(best) / f(plan) for a feasible plan.
    pub quality: Option<f64>,
    /// The lower-bound offset of f: w_d·LB_D/N_D + w_t·LB_T/N_T (see [`offset`]).
    pub offset: f64,
    /// The paper's quality, with the offsets subtracted: (f(best) − offset) / (f(plan) − offset).
    pub quality_lb: Option<f64>,
    /// What went wrong, for status `error`.
    pub error: Option<String>,
}

impl RunRecord {
    /// True when the plan is feasible (status `feasible` or `optimal`).
    pub fn feasible(&self) -> bool {
        self.status == "feasible" || self.status == "optimal"
    }
}

/// The generator seed of trip `index` of size `size`: `seed·10⁶ + size·10³ + index`.
pub fn trip_seed(seed: u64, size: usize, index: usize) -> u64 {
    seed.wrapping_mul(1_000_000)
        .wrapping_add(size as u64 * 1000 + index as u64)
}

/// Solves a compiled trip with one solver, checks the plan with the
/// verifier and describes the run (size, trip and quality are left for the
/// caller); returns the plan too.
pub fn run_one(
    trip: &Trip,
    inst: &Instance,
    spec: &SolverSpec,
    stop: StopRule,
    seed: u64,
) -> Result<(RunRecord, PlanJson), SpecError> {
    run_one_reporting(trip, inst, spec, stop, seed, &NoProgress)
}

/// [`run_one`] with the solver's progress reported to `progress`.
pub fn run_one_reporting(
    trip: &Trip,
    inst: &Instance,
    spec: &SolverSpec,
    stop: StopRule,
    seed: u64,
    progress: &dyn Progress,
) -> Result<(RunRecord, PlanJson), SpecError> {
    let solver = spec.build()?;
    let request = Request::new(spec.name.clone(), stop, seed);
    let planned = pipeline::plan_instance(
        Arc::new(inst.clone()),
        solver.as_ref(),
        &request,
        progress,
        Arc::new(AtomicBool::new(false)),
    );
    let plan = planned.plan;
    let verify_violations = if plan.status == "infeasible" {
        0
    } else {
        crate::verify::verify(trip, &plan).violations.len()
    };
    let record = RunRecord {
        size: inst.n(),
        trip: 0,
        trip_seed: 0,
        solver: spec.label.clone(),
        status: plan.status.clone(),
        objective: plan.objective,
        bound: planned.solution.bound,
        iterations: planned.solution.iterations,
        wall_s: Some(planned.wall_s),
        verify_violations,
        best: None,
        best_proven: false,
        quality: None,
        offset: offset(inst),
        quality_lb: None,
        error: None,
    };
    Ok((record, plan))
}

/// The part of f that the lower bounds fix: w_d·LB_D/N_D + w_t·LB_T/N_T.
/// The paper's objective subtracts these offsets (DESIGN §5 drops them), so
/// the quality of f − offset is the one comparable with the paper's numbers.
pub fn offset(inst: &Instance) -> f64 {
    inst.weights.distance * inst.bounds.distance_km / inst.norm.distance_km
        + inst.weights.time * inst.bounds.day_minutes / inst.norm.day_minutes
}

/// Sets best known and quality of the runs of one trip (see the module docs).
pub fn score(runs: &mut [RunRecord]) {
    let (best, proven) = trip_best(runs.iter()).map_or((None, false), |(b, p)| (Some(b), p));
    set_best(runs.iter_mut(), best, proven);
}

/// The best known of each trip, by (size, trip seed): the lowest feasible
/// objective among these runs, and whether a run proved it optimal.
pub type TripBests = BTreeMap<(usize, u64), (f64, bool)>;

/// The best known of each trip of these runs (see [`TripBests`]).
pub fn trip_bests(runs: &[RunRecord]) -> TripBests {
    trip_keys(runs)
        .into_iter()
        .filter_map(|k| {
            trip_best(runs.iter().filter(|r| (r.size, r.trip_seed) == k)).map(|b| (k, b))
        })
        .collect()
}

/// Scores every trip of `runs` against the better of its own best and the
/// best of the same trip (size and trip seed) in `others`, e.g. longer runs
/// of the same ensemble: the best known is proven when a run at it proved
/// optimality, in either.
pub fn score_against(runs: &mut [RunRecord], others: &TripBests) {
    let own = trip_bests(runs);
    for k in trip_keys(runs) {
        let best = match (own.get(&k), others.get(&k)) {
            (Some(&a), Some(&b)) => Some(better(a, b)),
            (a, b) => a.or(b).copied(),
        };
        let (best, proven) = best.map_or((None, false), |(b, p)| (Some(b), p));
        let trip = runs.iter_mut().filter(|r| (r.size, r.trip_seed) == k);
        set_best(trip, best, proven);
    }
}

/// The trips of some runs, by (size, trip seed), each once.
fn trip_keys(runs: &[RunRecord]) -> Vec<(usize, u64)> {
    let mut keys: Vec<(usize, u64)> = runs.iter().map(|r| (r.size, r.trip_seed)).collect();
    keys.sort_unstable();
    keys.dedup();
    keys
}

/// The better of two best knowns of one trip: the lower objective, proven
/// when a run at it proved optimality (either, when they are the same).
pub fn better(a: (f64, bool), b: (f64, bool)) -> (f64, bool) {
    if same(a.0, b.0) {
        (a.0.min(b.0), a.1 || b.1)
    } else if a.0 < b.0 {
        a
    } else {
        b
    }
}

/// Two objectives equal up to the solvers' tolerance.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// The lowest feasible objective of some runs of one trip and whether a run
/// proved it optimal.
fn trip_best<'a>(runs: impl Iterator<Item = &'a RunRecord> + Clone) -> Option<(f64, bool)> {
    let best = runs
        .clone()
        .filter(|r| r.feasible())
        .map(|r| r.objective)
        .fold(None, |b: Option<f64>, f| Some(b.map_or(f, |b| b.min(f))))?;
    let proven = runs
        .into_iter()
        .any(|r| r.status == "optimal" && r.objective <= best + 1e-9 * best.abs().max(1.0));
    Some((best, proven))
}

/// Sets the best known of one trip's runs and their qualities against it.
fn set_best<'a>(runs: impl Iterator<Item = &'a mut RunRecord>, best: Option<f64>, proven: bool) {
    for r in runs {
        r.best = best;
        r.best_proven = proven;
        r.quality = match best {
            Some(b) if r.feasible() => Some(quality(b, r.objective)),
            _ => None,
        };
        r.quality_lb = match best {
            Some(b) if r.feasible() => Some(quality(b - r.offset, r.objective - r.offset)),
            _ => None,
        };
    }
}

/// Checks a configuration and builds every solver once (to catch bad specs early).
fn check(config: &BenchConfig) -> Result<(), BenchError> {
    if config.sizes.is_empty() || config.solvers.is_empty() || config.trips == 0 {
        return Err(BenchError::Config(
            "need at least one size, one trip and one solver".into(),
        ));
    }
    if config.trips > MAX_TRIPS {
        return Err(BenchError::Config(format!(
            "at most {MAX_TRIPS} trips per size"
        )));
    }
    if let Some(&n) = config.sizes.iter().find(|&&n| n == 0 || n > MAX_SIZE) {
        return Err(BenchError::Config(format!(
            "size {n} is not between 1 and {MAX_SIZE}"
        )));
    }
    for s in &config.solvers {
        s.build()?;
    }
    Ok(())
}

/// Runs every solver on one generated trip.
fn run_trip(config: &BenchConfig, size: usize, index: usize) -> (Vec<RunRecord>, Vec<TracePoint>) {
    let seed = trip_seed(config.seed, size, index);
    let trip = generate(&GenParams::new(size, config.days, seed));
    let specs: Vec<&SolverSpec> = config
        .solvers
        .iter()
        .filter(|s| s.max_n().ok().flatten().is_none_or(|m| size <= m))
        .collect();
    let mut traces = Vec::new();
    let mut runs: Vec<RunRecord> = match solve::prepare(&trip) {
        Ok(inst) => specs
            .iter()
            .map(|spec| {
                let stop = spec.stop(config.stop).unwrap_or(config.stop);
                let recorder = Recorder::default();
                let run = run_one_reporting(&trip, &inst, spec, stop, seed, &recorder);
                traces.extend(recorder.into_trace(size, index, &spec.label, config.timings));
                match run {
                    Ok((r, _)) => r,
                    Err(e) => failed(spec, e.to_string()),
                }
            })
            .collect(),
        Err(e) => specs
            .iter()
            .map(|spec| failed(spec, format!("trip does not compile: {e}")))
            .collect(),
    };
    for r in &mut runs {
        r.size = size;
        r.trip = index;
        r.trip_seed = seed;
        if !config.timings {
            r.wall_s = None;
        }
    }
    score(&mut runs);
    (runs, traces)
}

/// The record of a run that could not happen.
fn failed(spec: &SolverSpec, error: String) -> RunRecord {
    RunRecord {
        size: 0,
        trip: 0,
        trip_seed: 0,
        solver: spec.label.clone(),
        status: "error".into(),
        objective: f64::NAN,
        bound: None,
        iterations: 0,
        wall_s: None,
        verify_violations: 0,
        best: None,
        best_proven: false,
        quality: None,
        offset: 0.0,
        quality_lb: None,
        error: Some(error),
    }
}

/// Runs the benchmark; `tick` is called once per finished trip (from any
/// thread). The runs come back ordered by size, trip, solver.
pub fn run(config: &BenchConfig, tick: &(dyn Fn() + Sync)) -> Result<Vec<RunRecord>, BenchError> {
    run_traced(config, &BTreeSet::new(), &|_, _| tick()).map(|o| o.runs)
}

/// Runs the trips of the benchmark that are not in `done` (size, index),
/// handing each finished trip's runs and traces to `on_trip` (from any
/// thread; e.g. to a [`journal::Journal`]); returns them all, ordered by
/// size, trip, solver.
pub fn run_traced(
    config: &BenchConfig,
    done: &BTreeSet<(usize, usize)>,
    on_trip: &(dyn Fn(&[RunRecord], &[TracePoint]) + Sync),
) -> Result<Outcome, BenchError> {
    check(config)?;
    let jobs: Vec<(usize, usize)> = jobs(config)
        .into_iter()
        .filter(|j| !done.contains(j))
        .collect();
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = config.threads {
        builder = builder.num_threads(t.max(1));
    }
    let pool = builder
        .build()
        .map_err(|e| BenchError::Threads(e.to_string()))?;
    let per_trip: Vec<(Vec<RunRecord>, Vec<TracePoint>)> = pool.install(|| {
        jobs.par_iter()
            .map(|&(n, i)| {
                let (runs, traces) = run_trip(config, n, i);
                on_trip(&runs, &traces);
                (runs, traces)
            })
            .collect()
    });
    let mut out = Outcome::default();
    for (runs, traces) in per_trip {
        out.runs.extend(runs);
        out.traces.extend(traces);
    }
    Ok(out)
}

/// The trips (size, index) a configuration runs, its shard only.
pub fn jobs(config: &BenchConfig) -> Vec<(usize, usize)> {
    config
        .sizes
        .iter()
        .flat_map(|&n| (0..config.trips).map(move |i| (n, i)))
        .filter(|&(_, i)| config.shard.is_none_or(|s| s.has(i)))
        .collect()
}

/// The number of trips a configuration runs (for a progress bar).
pub fn job_count(config: &BenchConfig) -> usize {
    jobs(config).len()
}
