//! The subcommands' bodies. Errors are printed here, at the binary's edge.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use super::progress::StderrProgress;
use super::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK, SolveArgs, text};
use crate::bench::generate::{City, GenParams, generate as generate_trip};
use crate::io;
use crate::model::Trip;
use crate::solve::{self, NoProgress, Patience, Progress, Request, StopRule, registry};
use crate::travel::{self, engine::EngineError};

/// Loads a trip, printing its warnings; on error prints every problem.
pub(super) fn load(path: &Path) -> Result<Trip, i32> {
    match io::load(path) {
        Ok(loaded) => {
            for w in &loaded.warnings {
                eprintln!("warning: {w}");
            }
            Ok(loaded.trip)
        }
        Err(e) => {
            eprintln!("error: {e}");
            Err(EXIT_BAD_INPUT)
        }
    }
}

/// Loads a trip and fetches its routing engine's matrix (through the
/// cache), so that it can be compiled; notes and errors go to standard error.
pub(super) fn load_resolved(path: &Path) -> Result<Trip, i32> {
    let trip = load(path)?;
    match travel::resolve(&trip) {
        Ok(r) => {
            for n in &r.notes {
                eprintln!("note: {n}");
            }
            Ok(r.trip)
        }
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            Err(EXIT_BAD_INPUT)
        }
    }
}

/// `evplan check TRIP`. An engine that cannot be reached (and whose
/// answers are not all cached) is a warning: the file itself is fine.
pub fn check(path: &Path) -> i32 {
    let trip = match load(path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let trip = match travel::resolve(&trip) {
        Ok(r) => {
            for n in &r.notes {
                eprintln!("note: {n}");
            }
            r.trip
        }
        Err(e @ (EngineError::Connect { .. } | EngineError::Timeout { .. })) => {
            eprintln!(
                "warning: {}: {e}; planning needs the engine (or its cached answers)",
                path.display()
            );
            println!(
                "{}: ok as a file; the travel matrix is not checked",
                path.display()
            );
            return EXIT_OK;
        }
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            return EXIT_BAD_INPUT;
        }
    };
    match solve::prepare(&trip) {
        Ok(inst) => {
            let chargers = inst.locs.iter().filter(|l| l.charge.is_some()).count();
            println!(
                "{}: ok — {} events over {} day(s), {} locations ({} with a charger), {} stations",
                path.display(),
                inst.n(),
                inst.days,
                inst.locs.len(),
                chargers,
                trip.stations.len()
            );
            println!(
                "normalisers: N_D = {:.2} km, N_T = {:.1} min (lower bounds {:.2} km, {:.1} min)",
                inst.norm.distance_km,
                inst.norm.day_minutes,
                inst.bounds.distance_km,
                inst.bounds.day_minutes
            );
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {}: {e}", path.display());
            EXIT_BAD_INPUT
        }
    }
}

/// The stop rule of `evplan solve` and the other front ends: the limits
/// given, and the early stop unless `no_early_stop`.
pub fn stop_rule(
    iterations: Option<u64>,
    time_limit: Option<f64>,
    no_early_stop: bool,
) -> StopRule {
    StopRule {
        max_iterations: iterations,
        time_limit: time_limit.map(Duration::from_secs_f64),
        max_stale: None,
        early: (!no_early_stop).then(Patience::default),
        cpu_time: false,
    }
}

/// `evplan solve TRIP ...`.
pub fn solve(args: &SolveArgs) -> i32 {
    let trip = match load_resolved(&args.trip) {
        Ok(t) => t,
        Err(code) => return code,
    };
    if let Err(e) = registry::build(&args.solver) {
        eprintln!("error: --solver {}: {e}", args.solver);
        return EXIT_BAD_INPUT;
    }
    if let Some(t) = args.time_limit
        && !(t.is_finite() && t > 0.0)
    {
        eprintln!("error: --time-limit must be a positive number of seconds, not {t}");
        return EXIT_BAD_INPUT;
    }
    let request = Request::new(
        args.solver.clone(),
        stop_rule(args.iterations, args.time_limit, args.no_early_stop),
        args.seed,
    );
    let live = !args.quiet && std::io::stderr().is_terminal();
    let stderr_progress = StderrProgress::new();
    let progress: &dyn Progress = if live { &stderr_progress } else { &NoProgress };
    let planned = solve::plan(&trip, &request, progress, Arc::new(AtomicBool::new(false)));
    if live {
        stderr_progress.clear();
    }
    let planned = match planned {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {}: {e}", args.trip.display());
            return EXIT_BAD_INPUT;
        }
    };
    let plan = &planned.plan;
    let json = match serde_json::to_string_pretty(plan) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("error: cannot write the plan JSON: {e}");
            return EXIT_FAILED;
        }
    };
    if let Some(out) = &args.output
        && let Err(e) = std::fs::write(out, format!("{json}\n"))
    {
        eprintln!("error: cannot write {}: {e}", out.display());
        return EXIT_BAD_INPUT;
    }
    if args.json {
        println!("{json}");
    } else {
        print!(
            "{}",
            text::plan(&planned.instance, &planned.solution.route, plan)
        );
        if args.verbose {
            for (k, v) in &planned.solution.stats {
                println!("  {k}: {v}");
            }
        }
    }
    if plan.status == "infeasible" {
        EXIT_FAILED
    } else {
        EXIT_OK
    }
}

/// `evplan verify TRIP PLAN.json`.
pub fn verify(trip_path: &Path, plan_path: &Path) -> i32 {
    let trip = match load_resolved(trip_path) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let json = match std::fs::read_to_string(plan_path) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", plan_path.display());
            return EXIT_BAD_INPUT;
        }
    };
    match crate::verify::verify_json(&trip, &json) {
        Ok(report) => {
            println!("{}: {report}", plan_path.display());
            if report.is_ok() { EXIT_OK } else { EXIT_FAILED }
        }
        Err(e) => {
            eprintln!("error: {}: {e}", plan_path.display());
            EXIT_BAD_INPUT
        }
    }
}

/// `evplan generate ...`.
pub fn generate(
    events: usize,
    days: usize,
    seed: u64,
    city: Option<&str>,
    out: Option<&Path>,
) -> i32 {
    let mut params = GenParams::new(events, days, seed);
    if let Some(name) = city {
        match name.parse::<City>() {
            Ok(c) => params.city = Some(c),
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_BAD_INPUT;
            }
        }
    }
    let trip = generate_trip(&params);
    match out {
        Some(path) => match io::save(&trip, path) {
            Ok(()) => {
                eprintln!("wrote {} ({} events)", path.display(), trip.events.len());
                EXIT_OK
            }
            Err(e) => {
                eprintln!("error: {e}");
                EXIT_BAD_INPUT
            }
        },
        None => {
            print!("{}", io::to_toml(&trip));
            EXIT_OK
        }
    }
}

/// `evplan [TRIP]`: the terminal planner.
pub fn planner(trip: Option<PathBuf>) -> i32 {
    if !std::io::stdout().is_terminal() {
        eprintln!("error: the planner needs a terminal; use `evplan solve TRIP` for plain output");
        return EXIT_BAD_INPUT;
    }
    match crate::tui::run(trip, None) {
        Ok(()) => EXIT_OK,
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_FAILED
        }
    }
}

/// `evplan replay SCRIPT`: the planner headless, screens written as text.
pub fn replay(script: &Path, trip: Option<&Path>, size: &str, out: &Path) -> i32 {
    let parsed = size
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u16>().ok()?, h.trim().parse::<u16>().ok()?)));
    let Some((w, h)) = parsed.filter(|&(w, h)| w >= 20 && h >= 8) else {
        eprintln!("error: --size must be COLUMNSxROWS, at least 20x8, not {size:?}");
        return EXIT_BAD_INPUT;
    };
    match crate::tui::replay::run_script(script, trip, (w, h), out) {
        Ok(outcome) => {
            println!(
                "{} steps, {} screen(s) in {}",
                outcome.steps,
                outcome.snapshots.len(),
                out.display()
            );
            for f in &outcome.failures {
                println!("  failed: {f}");
            }
            if outcome.ok() { EXIT_OK } else { EXIT_FAILED }
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_BAD_INPUT
        }
    }
}
