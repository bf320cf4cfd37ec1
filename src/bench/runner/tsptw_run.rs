//! `evplan bench --tsptw DIR`: solvers on the public TSPTW instances (read
//! by [`crate::bench::tsptw`]), the gap of each tour to `best_known.csv`,
//! summarised per set, size and solver.
//!
//! Every plan is checked by the verifier, and its tour length is recomputed
//! from the instance's matrix and the plan's visit order; the plan's driven
//! distance must equal it (the record keeps both). The gap of a feasible
//! plan is `length / best_known − 1`.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::csv::{field, num};
use super::stats;
use super::{BenchError, SolverSpec, run_one};
use crate::bench::tsptw::peer::{Peer, PeerTour};
use crate::bench::tsptw::{
    BestKnown, Tsptw, customer_id, instance_files, node_of, read_best_known,
};
use crate::eval::{PlanMeta, Stop, to_plan};
use crate::solve::{self, StopRule};

/// The header of `tsptw_summary.csv`.
pub const TSPTW_SUMMARY_HEADER: &str = "set,nodes,solver,instances,feasible_share,mean_gap_pct,median_gap_pct,at_best_share,mean_wall_s,verify_failures";

/// The four sets, in the order of the README.
pub const SETS: &[&str] = &["dumas", "gendreau", "ohlmann_thomas", "dasilva_urrutia"];

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct TsptwConfig {
    /// The benchmark folder (holding `best_known.csv` and one folder per set).
    pub dir: PathBuf,
    /// The sets to run (names of [`SETS`]).
    pub sets: Vec<String>,
    /// Only instances with at least this many nodes (depot included).
    pub min_nodes: Option<usize>,
    /// Only instances with at most this many nodes (depot included).
    pub max_nodes: Option<usize>,
    /// Only the first this many instances of each class (`n20w40`, ...).
    pub per_class: Option<usize>,
    /// The solvers.
    pub solvers: Vec<SolverSpec>,
    /// Every solver's stop rule.
    pub stop: StopRule,
    /// Solver seed.
    pub seed: u64,
    /// Rayon threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Keep wall times (`false`: blanks).
    pub timings: bool,
    /// A peer solver run after evplan's on every instance, with the same time limit.
    pub peer: Option<Peer>,
}

impl TsptwConfig {
    /// The run's settings in words, for `meta.toml`.
    pub fn words(&self) -> String {
        let solvers: Vec<&str> = self.solvers.iter().map(|s| s.label.as_str()).collect();
        format!(
            "tsptw {}, sets [{}], nodes {:?}..={:?}, per class {:?}, solvers [{}], stop {:?}, seed {}, timings {}, peer {}",
            self.dir.display(),
            self.sets.join(", "),
            self.min_nodes,
            self.max_nodes,
            self.per_class,
            solvers.join(", "),
            self.stop,
            self.seed,
            self.timings,
            self.peer.as_ref().map_or("none", |p| p.label.as_str()),
        )
    }
}

/// One solver on one instance.
#[derive(Debug, Clone, PartialEq)]
pub struct TsptwRecord {
    /// The set.
    pub set: String,
    /// The instance name.
    pub instance: String,
    /// Nodes, depot included.
    pub nodes: usize,
    /// The solver label.
    pub solver: String,
    /// The plan's status (`feasible`, `optimal`, `infeasible`) or `error`.
    pub status: String,
    /// The plan's driven distance, evplan's D.
    pub distance: f64,
    /// The tour length recomputed from the matrix and the visit order.
    pub tour_length: f64,
    /// The best known value.
    pub best_known: f64,
    /// `tour_length / best_known − 1` for a feasible plan.
    pub gap: Option<f64>,
    /// Verifier violations of a feasible plan.
    pub verify_violations: usize,
    /// Iterations.
    pub iterations: u64,
    /// Wall seconds.
    pub wall_s: Option<f64>,
    /// What went wrong, if anything.
    pub error: Option<String>,
}

/// The class of an instance name: `n20w40.003` → `n20w40`.
pub fn class_of(name: &str) -> &str {
    name.split('.').next().unwrap_or(name)
}

/// The instances a configuration selects: (set, file, best known).
pub fn select(config: &TsptwConfig) -> Result<Vec<(String, PathBuf, BestKnown)>, BenchError> {
    let table = read_best_known(&config.dir.join("best_known.csv"))
        .map_err(|e| BenchError::Config(e.to_string()))?;
    let known: HashMap<(&str, &str), &BestKnown> = table
        .iter()
        .map(|b| ((b.set.as_str(), b.instance.as_str()), b))
        .collect();
    let mut out = Vec::new();
    for set in &config.sets {
        if !SETS.contains(&set.as_str()) {
            return Err(BenchError::Config(format!(
                "unknown TSPTW set {set:?}; choose from {}",
                SETS.join(", ")
            )));
        }
        let mut per_class: HashMap<String, usize> = HashMap::new();
        for file in
            instance_files(&config.dir, set).map_err(|e| BenchError::Config(e.to_string()))?
        {
            let name = file
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_default();
            let Some(b) = known.get(&(set.as_str(), name.as_str())) else {
                continue;
            };
            if config.max_nodes.is_some_and(|m| b.nodes > m)
                || config.min_nodes.is_some_and(|m| b.nodes < m)
            {
                continue;
            }
            let count = per_class.entry(class_of(&name).to_string()).or_default();
            if config.per_class.is_some_and(|k| *count >= k) {
                continue;
            }
            *count += 1;
            out.push((set.clone(), file, (*b).clone()));
        }
    }
    Ok(out)
}

/// Runs every solver on one instance.
fn run_instance(
    config: &TsptwConfig,
    set: &str,
    file: &Path,
    best: &BestKnown,
) -> Vec<TsptwRecord> {
    let base = |solver: &SolverSpec| TsptwRecord {
        set: set.to_string(),
        instance: best.instance.clone(),
        nodes: best.nodes,
        solver: solver.label.clone(),
        status: "error".into(),
        distance: f64::NAN,
        tour_length: f64::NAN,
        best_known: best.best_known,
        gap: None,
        verify_violations: 0,
        iterations: 0,
        wall_s: None,
        error: None,
    };
    let failed = |why: String| -> Vec<TsptwRecord> {
        config
            .solvers
            .iter()
            .map(|s| TsptwRecord {
                error: Some(why.clone()),
                ..base(s)
            })
            .collect()
    };
    let tsptw = match Tsptw::read(file) {
        Ok(t) => t,
        Err(e) => return failed(e.to_string()),
    };
    let trip = tsptw.to_trip();
    let inst = match solve::prepare(&trip) {
        Ok(i) => i,
        Err(e) => return failed(format!("trip does not compile: {e}")),
    };
    let mut records: Vec<TsptwRecord> = config
        .solvers
        .iter()
        .map(|spec| {
            match run_one(
                &trip,
                &inst,
                spec,
                spec.stop(config.stop).unwrap_or(config.stop),
                config.seed,
            ) {
                Ok((r, plan)) => {
                    let order: Option<Vec<usize>> =
                        plan.stops.iter().map(|s| node_of(&s.event)).collect();
                    let tour_length = order.map_or(f64::NAN, |o| tsptw.tour_length(&o));
                    let feasible = r.feasible();
                    TsptwRecord {
                        status: r.status.clone(),
                        distance: plan.components.distance_km,
                        tour_length,
                        gap: feasible.then(|| tour_length / best.best_known - 1.0),
                        verify_violations: r.verify_violations,
                        iterations: r.iterations,
                        wall_s: r.wall_s.filter(|_| config.timings),
                        ..base(spec)
                    }
                }
                Err(e) => TsptwRecord {
                    error: Some(e.to_string()),
                    ..base(spec)
                },
            }
        })
        .collect();
    if let (Some(peer), Some(limit)) = (&config.peer, config.stop.time_limit) {
        let record = TsptwRecord {
            solver: peer.label.clone(),
            ..base(&config.solvers[0])
        };
        records.push(
            match peer.run(file, limit.as_secs_f64(), config.seed, config.stop.cpu_time) {
                Ok(tour) => score_peer(&trip, &inst, &tsptw, &tour, config, record),
                Err(e) => TsptwRecord {
                    error: Some(e),
                    ..record
                },
            },
        );
    }
    records
}

/// The record of a peer's tour, scored by evplan: the tour becomes a route,
/// its plan is evaluated and verified like a solver's.
fn score_peer(
    trip: &crate::model::Trip,
    inst: &crate::instance::Instance,
    tsptw: &Tsptw,
    tour: &PeerTour,
    config: &TsptwConfig,
    record: TsptwRecord,
) -> TsptwRecord {
    let index: HashMap<&str, usize> = inst
        .events
        .iter()
        .enumerate()
        .map(|(k, e)| (e.id.as_str(), k))
        .collect();
    let mut seen = vec![false; inst.n()];
    let mut route = Vec::with_capacity(tour.order.len());
    for &node in &tour.order {
        let ev = index.get(customer_id(node).as_str()).copied();
        match ev.filter(|&k| !seen[k]) {
            Some(k) => {
                seen[k] = true;
                route.push(Stop::new(k, inst.events[k].cands[0]));
            }
            None => {
                return TsptwRecord {
                    error: Some(format!("peer tour: node {} unknown or repeated", node + 1)),
                    ..record
                };
            }
        }
    }
    if route.len() != inst.n() {
        return TsptwRecord {
            error: Some(format!(
                "peer tour visits {} of {} customers",
                route.len(),
                inst.n()
            )),
            ..record
        };
    }
    let meta = PlanMeta {
        solver: record.solver.clone(),
        optimal: false,
        bound: None,
        seed: config.seed,
        iterations: 0,
        wall_s: tour.wall_s,
    };
    let plan = to_plan(inst, &route, &meta);
    let feasible = plan.status != "infeasible";
    let tour_length = tsptw.tour_length(&tour.order);
    TsptwRecord {
        status: plan.status.clone(),
        distance: plan.components.distance_km,
        tour_length,
        gap: feasible.then(|| tour_length / record.best_known - 1.0),
        verify_violations: if feasible {
            crate::verify::verify(trip, &plan).violations.len()
        } else {
            0
        },
        wall_s: Some(tour.wall_s).filter(|_| config.timings),
        ..record
    }
}

/// Runs the TSPTW benchmark; `tick` is called once per finished instance.
pub fn run_tsptw(
    config: &TsptwConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<TsptwRecord>, BenchError> {
    for s in &config.solvers {
        s.build()?;
    }
    let chosen = select(config)?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = config.threads {
        builder = builder.num_threads(t.max(1));
    }
    let pool = builder
        .build()
        .map_err(|e| BenchError::Threads(e.to_string()))?;
    let per: Vec<Vec<TsptwRecord>> = pool.install(|| {
        chosen
            .par_iter()
            .map(|(set, file, best)| {
                let r = run_instance(config, set, file, best);
                tick();
                r
            })
            .collect()
    });
    Ok(per.into_iter().flatten().collect())
}

/// The text of `tsptw_runs.csv`.
pub fn tsptw_runs_csv(records: &[TsptwRecord]) -> String {
    let mut s = String::from(
        "set,instance,nodes,solver,status,distance,tour_length,best_known,gap_pct,verify_violations,iterations,wall_s,error\n",
    );
    for r in records {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.set,
            r.instance,
            r.nodes,
            field(&r.solver),
            r.status,
            num(Some(r.distance), 3),
            num(Some(r.tour_length), 3),
            num(Some(r.best_known), 3),
            num(r.gap.map(|g| 100.0 * g), 3),
            r.verify_violations,
            r.iterations,
            num(r.wall_s, 4),
            field(r.error.as_deref().unwrap_or("")),
        );
    }
    s
}

/// The text of `tsptw_summary.csv`: per set × nodes × solver, the share
/// feasible, mean and median gap (%) over the feasible plans, the share at
/// the best known value, the mean wall time and the verifier failures.
pub fn tsptw_summary_csv(records: &[TsptwRecord]) -> String {
    let mut s = format!("{TSPTW_SUMMARY_HEADER}\n");
    let mut keys: Vec<(String, usize, String)> = Vec::new();
    for r in records {
        let k = (r.set.clone(), r.nodes, r.solver.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    // By set (in the README's order) and size; solvers keep their order.
    let set_rank = |s: &str| SETS.iter().position(|x| *x == s).unwrap_or(SETS.len());
    keys.sort_by_key(|k| (set_rank(&k.0), k.1));
    for (set, nodes, solver) in keys {
        let g: Vec<&TsptwRecord> = records
            .iter()
            .filter(|r| r.set == set && r.nodes == nodes && r.solver == solver)
            .collect();
        let n = g.len() as f64;
        let mut gaps: Vec<f64> = g.iter().filter_map(|r| r.gap).map(|x| 100.0 * x).collect();
        gaps.sort_by(f64::total_cmp);
        let mean = (!gaps.is_empty()).then(|| stats::mean(&gaps));
        let median = (!gaps.is_empty()).then(|| stats::median(&gaps));
        let at_best = g
            .iter()
            .filter(|r| r.gap.is_some_and(|x| x <= 1e-9))
            .count() as f64
            / n;
        let walls: Option<Vec<f64>> = g.iter().map(|r| r.wall_s).collect();
        let _ = writeln!(
            s,
            "{set},{nodes},{},{},{},{},{},{},{},{}",
            field(&solver),
            g.len(),
            num(Some(gaps.len() as f64 / n), 4),
            num(mean, 3),
            num(median, 3),
            num(Some(at_best), 4),
            num(walls.map(|w| w.iter().sum::<f64>() / n), 4),
            g.iter().map(|r| r.verify_violations).sum::<usize>(),
        );
    }
    s
}

/// Per set × solver, a text table: instances, feasible, mean and median gap
/// (%) over the feasible plans, at the best known, verifier failures, mean
/// wall seconds. The solvers (and a peer) of one set stand side by side.
pub fn tsptw_set_table(records: &[TsptwRecord]) -> String {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in records {
        let k = (r.set.clone(), r.solver.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let set_rank = |s: &str| SETS.iter().position(|x| *x == s).unwrap_or(SETS.len());
    keys.sort_by_key(|k| set_rank(&k.0));
    let mut s = format!(
        "{:<16} {:<24} {:>5} {:>9} {:>9} {:>9} {:>8} {:>6} {:>7}\n",
        "set", "solver", "inst", "feasible", "mean gap%", "med gap%", "at best", "verify", "wall s"
    );
    for (set, solver) in keys {
        let g: Vec<&TsptwRecord> = records
            .iter()
            .filter(|r| r.set == set && r.solver == solver)
            .collect();
        let mut gaps: Vec<f64> = g.iter().filter_map(|r| r.gap).map(|x| 100.0 * x).collect();
        gaps.sort_by(f64::total_cmp);
        let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
        let mean = (!gaps.is_empty()).then(|| stats::mean(&gaps));
        let median = (!gaps.is_empty()).then(|| stats::median(&gaps));
        let at_best = gaps.iter().filter(|&&x| x <= 1e-7).count();
        let walls: Vec<f64> = g.iter().filter_map(|r| r.wall_s).collect();
        let wall = (!walls.is_empty()).then(|| walls.iter().sum::<f64>() / walls.len() as f64);
        let _ = writeln!(
            s,
            "{:<16} {:<24} {:>5} {:>9} {:>9} {:>9} {:>8} {:>6} {:>7}",
            set,
            solver,
            g.len(),
            format!("{}/{}", gaps.len(), g.len()),
            show(mean),
            show(median),
            at_best,
            g.iter().map(|r| r.verify_violations).sum::<usize>(),
            show(wall),
        );
    }
    s
}
