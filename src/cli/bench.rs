//! `evplan bench`: solvers over generated ensembles or the public TSPTW
//! instances; CSV, charts and a summary table (DESIGN §8).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

mod generated;

use super::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};
use crate::bench::chart::{self, ChartSpec, Series};
use crate::bench::runner::meta::Meta;
use crate::bench::runner::tsptw_run::{self, TsptwConfig, TsptwRecord};
use crate::bench::runner::{self, EXPERIMENTS, SolverSpec};
use crate::bench::tsptw::peer::Peer;
use crate::solve::{Patience, StopRule, registry};

/// Options of `evplan bench`.
#[derive(Debug, clap::Args)]
#[command(after_help = experiments_help())]
pub struct BenchArgs {
    /// Trip sizes (number of events, separators included).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "5,10,15,20,30,45,60,90,120"
    )]
    pub sizes: Vec<usize>,
    /// Trips per size.
    #[arg(long, default_value_t = 100)]
    pub trips: usize,
    /// Days per trip (0: random, like the paper's ensembles).
    #[arg(long, default_value_t = 0)]
    pub days: usize,
    /// Solvers, comma-separated, each `name` or `name:key=value:...` (e.g. `tabu:tenure=n/6`);
    /// every solver also takes `time=S`, `iterations=N` (its own budget), `early=on|off` (stop
    /// when converged) and `max_n=N` (skip bigger trips). Default: every solver.
    #[arg(long, value_delimiter = ',')]
    pub solvers: Vec<String>,
    /// A named experiment: its solver list, followed by any --solvers (e.g. a reference); see below.
    #[arg(long)]
    pub experiment: Option<String>,
    /// Stop every solver after this many iterations (deterministic).
    #[arg(long)]
    pub iterations: Option<u64>,
    /// Stop every solver after this many seconds (default 15 when --iterations is not given).
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Stop every solver when it has converged, as `evplan solve` does, instead of running its
    /// whole budget (the paper's setup, the default here); a solver's own `early=on|off`
    /// overrides this.
    #[arg(long)]
    pub early_stop: bool,
    /// Count --time-limit in CPU seconds of the solving thread, not wall seconds, for
    /// benchmarks on a busy machine (with --tsptw the PyVRP peer is stopped on CPU time
    /// too); the MIP and `exact` keep wall-time deadlines inside.
    #[arg(long)]
    pub cpu_time: bool,
    /// Base seed of the trips and solvers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder for the CSV files and charts.
    #[arg(long, default_value = "bench-out")]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Leave wall times out of the CSV (the output is then the same for any thread count).
    #[arg(long)]
    pub no_timings: bool,
    /// Do not draw charts.
    #[arg(long)]
    pub no_charts: bool,
    /// Run the TSPTW instances of this folder (e.g. ../shared/benchmarks/tsptw) instead of generated trips.
    #[arg(long)]
    pub tsptw: Option<PathBuf>,
    /// With --tsptw: the sets, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "dumas")]
    pub sets: Vec<String>,
    /// With --tsptw: only instances with at least this many nodes (depot included).
    #[arg(long)]
    pub min_nodes: Option<usize>,
    /// With --tsptw: only instances with at most this many nodes (depot included).
    #[arg(long)]
    pub max_nodes: Option<usize>,
    /// With --tsptw: only the first K instances of each class (n20w40, ...).
    #[arg(long)]
    pub per_class: Option<usize>,
    /// With --tsptw: the Python interpreter with PyVRP for the side-by-side peer run
    /// (default `$EVPLAN_PYVRP_PYTHON`, else `.tools/pyvrp/bin/python`); used when found.
    #[arg(long)]
    pub peer_python: Option<PathBuf>,
    /// With --tsptw: the peer's driver script (default `scripts/pyvrp-tsptw.py`).
    #[arg(long)]
    pub peer_script: Option<PathBuf>,
    /// With --tsptw: do not run the peer even when one is found.
    #[arg(long)]
    pub no_peer: bool,
    /// Run only part K of N of the trips (every N-th trip of each size, from the K-th),
    /// e.g. `--shard 2/4`; join the parts' folders with --merge.
    #[arg(long)]
    pub shard: Option<runner::Shard>,
    /// Go on with the unfinished run in --out (same command, same solver code — see
    /// meta.toml's `code` — possibly a later commit), skipping its
    /// finished trips; without it an earlier run in --out is replaced.
    #[arg(long, conflicts_with = "resume_if_same")]
    pub resume: bool,
    /// Like --resume when --out holds a run of the same command and code, else start
    /// afresh (saying why); what `make experiments` uses.
    #[arg(long)]
    pub resume_if_same: bool,
    /// Score the qualities against the best known of the same trips in these result folders
    /// too (comma-separated, e.g. the longer runs of the same ensemble), not only against
    /// this run's own; they must be made from the same code (meta.toml `code`). Recorded in
    /// meta.toml as `reference`.
    #[arg(long, value_delimiter = ',')]
    pub reference: Vec<PathBuf>,
    /// Join these shard folders (comma-separated) into --out instead of running.
    #[arg(long, value_delimiter = ',')]
    pub merge: Vec<PathBuf>,
    /// Fill the tables of this markdown file from the result folders its markers name
    /// (`<!-- table DIR COLUMN -->` … `<!-- /table -->`) instead of running.
    #[arg(long)]
    pub fill_tables: Option<PathBuf>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The list of experiments for `--help`.
fn experiments_help() -> String {
    let mut s = String::from("Experiments (--experiment):\n");
    for (name, what, specs) in EXPERIMENTS {
        let _ = writeln!(s, "  {name:<10} {what}\n             {}", specs.join(","));
    }
    s
}

/// A progress bar on standard error (hidden with --quiet or off a terminal).
pub(super) fn bar(len: usize, quiet: bool) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(
        Some(len as u64),
        if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg} (eta {eta})")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}

/// The solver specifications from the arguments: the experiment's list,
/// then the `--solvers` (e.g. a reference solver); every solver by default.
fn specs(args: &BenchArgs) -> Result<Vec<SolverSpec>, String> {
    let mut out = match &args.experiment {
        Some(e) => runner::experiment(e).map_err(|e| e.to_string())?,
        None => Vec::new(),
    };
    let names: Vec<String> = if args.solvers.is_empty() && out.is_empty() {
        registry::names().iter().map(|s| s.to_string()).collect()
    } else {
        args.solvers.clone()
    };
    for s in &names {
        out.push(s.parse::<SolverSpec>().map_err(|e| e.to_string())?);
    }
    Ok(out)
}

/// The stop rule from the arguments.
fn stop_rule(args: &BenchArgs) -> Result<StopRule, String> {
    if let Some(t) = args.time_limit
        && !(t.is_finite() && t > 0.0)
    {
        return Err(format!(
            "--time-limit must be a positive number of seconds, not {t}"
        ));
    }
    let time = match (args.time_limit, args.iterations) {
        (Some(t), _) => Some(Duration::from_secs_f64(t)),
        (None, Some(_)) => None,
        (None, None) => Some(Duration::from_secs(15)),
    };
    Ok(StopRule {
        max_iterations: args.iterations,
        time_limit: time,
        max_stale: None,
        early: args.early_stop.then(Patience::default),
        cpu_time: args.cpu_time,
    })
}

/// `evplan bench ...`.
pub fn bench(args: &BenchArgs) -> i32 {
    if let Some(doc) = &args.fill_tables {
        return generated::fill_tables(doc);
    }
    let (solvers, stop) = match (specs(args), stop_rule(args)) {
        (Ok(s), Ok(t)) => (s, t),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create {}: {e}", args.out.display());
        return EXIT_BAD_INPUT;
    }
    if !args.merge.is_empty() {
        return generated::merge(args);
    }
    match &args.tsptw {
        Some(dir) => bench_tsptw(args, dir.clone(), solvers, stop),
        None => generated::bench_generated(args, solvers, stop),
    }
}

/// Writes a text file, printing an error on failure.
pub(super) fn write(path: PathBuf, text: &str) -> bool {
    match std::fs::write(&path, text) {
        Ok(()) => {
            eprintln!("wrote {}", path.display());
            true
        }
        Err(e) => {
            eprintln!("error: cannot write {}: {e}", path.display());
            false
        }
    }
}

/// The TSPTW instances.
fn bench_tsptw(args: &BenchArgs, dir: PathBuf, solvers: Vec<SolverSpec>, stop: StopRule) -> i32 {
    let peer = if args.no_peer {
        None
    } else {
        match Peer::find(args.peer_python.as_deref(), args.peer_script.as_deref()) {
            Ok(p) if stop.time_limit.is_some() => {
                eprintln!(
                    "peer: {} ({}); instances run one at a time, evplan then the peer",
                    p.label,
                    p.python.display()
                );
                Some(p)
            }
            Ok(_) => {
                eprintln!("note: no peer run: the peer needs --time-limit");
                None
            }
            Err(why) => {
                eprintln!("note: no peer run: {why}");
                None
            }
        }
    };
    let threads = if peer.is_some() {
        Some(args.threads.unwrap_or(1))
    } else {
        args.threads
    };
    let config = TsptwConfig {
        peer,
        dir,
        sets: args.sets.clone(),
        min_nodes: args.min_nodes,
        max_nodes: args.max_nodes,
        per_class: args.per_class,
        solvers,
        stop,
        seed: args.seed,
        threads,
        timings: !args.no_timings,
    };
    let count = match tsptw_run::select(&config) {
        Ok(c) => c.len(),
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let pb = bar(count, args.quiet);
    pb.set_message("instances");
    let records = match tsptw_run::run_tsptw(&config, &|| pb.inc(1)) {
        Ok(r) => r,
        Err(e) => {
            pb.finish_and_clear();
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    pb.finish_and_clear();
    let summary = tsptw_run::tsptw_summary_csv(&records);
    let mut ok = match Meta::now(config.words()).write(&args.out) {
        Ok(()) => true,
        Err(e) => {
            eprintln!("error: {e}");
            false
        }
    };
    ok &= write(
        args.out.join("tsptw_runs.csv"),
        &tsptw_run::tsptw_runs_csv(&records),
    );
    ok &= write(args.out.join("tsptw_summary.csv"), &summary);
    if !args.no_charts {
        match chart::write_chart(
            &args.out.join("tsptw_gap"),
            &ChartSpec {
                title: "TSPTW: mean gap to best known".into(),
                x_label: "nodes (depot included)".into(),
                y_label: "mean gap % (feasible plans)".into(),
                log_y: false,
            },
            &gap_series(&records),
        ) {
            Ok(files) => files
                .iter()
                .for_each(|f| eprintln!("wrote {}", f.display())),
            Err(e) => eprintln!("note: no gap chart: {e}"),
        }
    }
    print!("{}", summary.replace(',', "\t"));
    print!("\n{}", tsptw_run::tsptw_set_table(&records));
    let failures: usize = records.iter().map(|r| r.verify_violations).sum();
    let mismatched = records
        .iter()
        .filter(|r| {
            r.gap.is_some() && (r.distance - r.tour_length).abs() > 1e-6 * r.tour_length.max(1.0)
        })
        .count();
    if failures > 0 || mismatched > 0 {
        eprintln!("error: {failures} verifier violation(s), {mismatched} distance ≠ tour length");
        ok = false;
    }
    if ok { EXIT_OK } else { EXIT_FAILED }
}

/// One series per set × solver: mean gap % over the feasible plans, per node count.
fn gap_series(records: &[TsptwRecord]) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    let mut keys: Vec<(String, String, usize)> = Vec::new();
    for r in records {
        let k = (r.set.clone(), r.solver.clone(), r.nodes);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (set, solver, nodes) in keys {
        let gaps: Vec<f64> = records
            .iter()
            .filter(|r| r.set == set && r.solver == solver && r.nodes == nodes)
            .filter_map(|r| r.gap)
            .collect();
        if gaps.is_empty() {
            continue;
        }
        let y = 100.0 * gaps.iter().sum::<f64>() / gaps.len() as f64;
        let label = format!("{set} {solver}");
        match out.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push((nodes as f64, y)),
            None => out.push(Series {
                label,
                points: vec![(nodes as f64, y)],
            }),
        }
    }
    for s in &mut out {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}
