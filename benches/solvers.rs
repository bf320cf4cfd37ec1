//! Speed and quality of the heuristic solvers on generated trips
//! (docs/heuristics.md records the numbers).
//!
//! ```text
//! cargo bench --bench solvers -- speed   [--sizes 30,120] [--trips 5]
//! cargo bench --bench solvers -- quality [--sizes 120] [--trips 10] [--time 1.0] [--reference 10.0]
//!                                        [--solvers bfd,tabu,alns,aco,auto,paper]
//!                                        (variants: auto-mipN, alns-nomip, alns-noexact, alns-slotsN)
//! cargo bench --bench solvers -- tsptw   [--dir ../shared/benchmarks/tsptw] [--time 1.0] [--filter n20]
//! ```
//!
//! `speed` runs each solver for a fixed number of iterations and prints
//! iterations per second. `quality` runs each solver with a time limit on
//! generated trips and prints the mean quality f(best known)/f(plan), where
//! the best known plan is the best of all runs plus a longer reference run
//! of every heuristic (`--reference` seconds). `tsptw` solves the Dumas
//! TSPTW instances and prints the gap to the best known tour length, per
//! instance and per size class. `inspect` prints each solver's plan on
//! generated trips. With `EVPLAN_STATS` set, `inspect` and `tsptw` also
//! print each run's statistics.
//!
//! Every feasible plan of every mode is checked by the independent verifier
//! (`verify::verify` on its plan JSON, what `evplan verify` runs); the last
//! line is the tally of plans checked and rejected, which must be 0.

use std::cell::Cell;
use std::time::{Duration, Instant};

use clap::{Parser, ValueEnum};
use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, to_plan};
use evplan::instance::Instance;
use evplan::model::Trip;
use evplan::solve::{self, Context, NoProgress, StopRule};

thread_local! {
    /// Plans checked by the verifier, and how many it rejected.
    static VERIFIED: Cell<(u64, u64)> = const { Cell::new((0, 0)) };
}

/// Checks a solver's plan with the independent verifier (`evplan verify`);
/// a feasible plan with any violation is counted as a failure and printed.
/// Infeasible plans are counted by the callers as infeasible.
fn check(trip: &Trip, inst: &Instance, sol: &solve::Solution, label: &str) {
    if !sol.cost.feasible() {
        return;
    }
    let meta = PlanMeta {
        solver: sol.solver.clone(),
        optimal: sol.optimal,
        bound: sol.bound,
        seed: 0,
        iterations: sol.iterations,
        wall_s: 0.0,
    };
    let plan = to_plan(inst, &sol.route, &meta);
    let report = evplan::verify::verify(trip, &plan);
    let failed = !report.is_ok();
    if failed {
        eprintln!("VERIFY FAILURE {label} ({}): {report}", sol.solver);
    }
    VERIFIED.with(|v| {
        let (n, f) = v.get();
        v.set((n + 1, f + u64::from(failed)));
    });
}

/// Prints the verifier's tally.
fn print_verified() {
    let (n, f) = VERIFIED.with(Cell::get);
    println!("verifier: {n} feasible plans checked, {f} rejected");
}

/// Speed and quality of the heuristic solvers (docs/heuristics.md).
#[derive(Parser)]
struct Opts {
    /// What to run.
    #[arg(value_enum, default_value_t = Mode::Speed)]
    mode: Mode,
    /// Event counts N of the generated trips.
    #[arg(long, value_delimiter = ',', default_value = "30,120")]
    sizes: Vec<usize>,
    /// Trips per size (seeds 0..trips).
    #[arg(long, default_value_t = 5)]
    trips: u64,
    /// Seconds per solver run (quality, inspect, tsptw).
    #[arg(long, default_value_t = 1.0)]
    time: f64,
    /// Seconds of each heuristic's reference run (quality).
    #[arg(long, default_value_t = 10.0)]
    reference: f64,
    /// The solvers to compare.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "bfd,tabu,alns,aco,auto,paper"
    )]
    solvers: Vec<String>,
    /// The Dumas TSPTW instances (tsptw).
    #[arg(long, default_value = "../shared/benchmarks/tsptw")]
    dir: String,
    /// Only instance files whose name contains this (tsptw).
    #[arg(long, default_value = "")]
    filter: String,
    /// Passed by `cargo bench`; ignored.
    #[arg(long, hide = true)]
    bench: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum Mode {
    Speed,
    Quality,
    Inspect,
    Tsptw,
}

fn instance(n: usize, seed: u64) -> (Trip, Instance) {
    let trip = generate(&GenParams::new(n, 0, seed));
    let inst = solve::prepare(&trip).expect("generated trips compile");
    (trip, inst)
}

fn run(name: &str, inst: &Instance, stop: StopRule, seed: u64) -> (solve::Solution, f64) {
    let solver: Box<dyn solve::Solver> = if let Some(k) = name.strip_prefix("auto-mip") {
        let mip_max_events = k.parse().unwrap_or(0);
        Box::new(solve::hybrid::Hybrid {
            params: solve::hybrid::HybridParams {
                mip_max_events,
                ..Default::default()
            },
        })
    } else if name == "alns-nomip" {
        let mut params = solve::alns::AlnsParams::default();
        params.exact.mip_below = 0;
        Box::new(solve::alns::Alns { params })
    } else if name == "alns-noexact" {
        let mut params = solve::alns::AlnsParams::default();
        params.repair.retain(|r| r.0 != solve::alns::Repair::Exact);
        Box::new(solve::alns::Alns { params })
    } else if let Some(k) = name.strip_prefix("alns-slots") {
        let mut params = solve::alns::AlnsParams::default();
        params.exact.slots = k.parse().expect("alns-slotsN");
        Box::new(solve::alns::Alns { params })
    } else if name == "paper" {
        Box::new(solve::hybrid::Hybrid {
            params: solve::hybrid::HybridParams {
                policy: solve::hybrid::Policy::Paper,
                ..Default::default()
            },
        })
    } else {
        solve::by_name(name).expect("a known solver")
    };
    let mut ctx = Context::new(stop, seed, &NoProgress);
    let t = Instant::now();
    let sol = solver.solve(inst, &mut ctx);
    (sol, t.elapsed().as_secs_f64())
}

fn speed(o: &Opts) {
    println!("| solver | N | iterations/s | s/iteration |");
    println!("|---|---|---|---|");
    for &n in &o.sizes {
        for name in o
            .solvers
            .iter()
            .filter(|s| !matches!(s.as_str(), "bfd" | "auto" | "paper" | "mip"))
        {
            let (mut iters, mut secs) = (0u64, 0.0);
            for seed in 0..o.trips {
                let (trip, inst) = instance(n, seed);
                let stop = StopRule {
                    max_iterations: Some(100_000),
                    time_limit: Some(Duration::from_secs_f64(o.time)),
                    max_stale: None,
                    early: None,
                    cpu_time: false,
                };
                let (sol, s) = run(name, &inst, stop, seed);
                check(&trip, &inst, &sol, &format!("{name} N={n} seed={seed}"));
                iters += sol.iterations;
                secs += s;
            }
            println!(
                "| {name} | {n} | {:.0} | {:.2e} |",
                iters as f64 / secs,
                secs / iters.max(1) as f64
            );
        }
    }
}

fn quality(o: &Opts) {
    for &n in &o.sizes {
        let mut sum_q = vec![0.0; o.solvers.len()];
        let mut feasible = vec![0u64; o.solvers.len()];
        let mut wall = vec![0.0; o.solvers.len()];
        for seed in 0..o.trips {
            let (trip, inst) = instance(n, 1000 + seed);
            let budget = StopRule::time(Duration::from_secs_f64(o.time));
            let results: Vec<_> = o
                .solvers
                .iter()
                .map(|s| run(s, &inst, budget, seed))
                .collect();
            for (name, (sol, _)) in o.solvers.iter().zip(&results) {
                check(
                    &trip,
                    &inst,
                    sol,
                    &format!("{name} N={n} seed={}", 1000 + seed),
                );
            }
            let mut best = results
                .iter()
                .filter(|(s, _)| s.cost.feasible())
                .map(|(s, _)| s.cost.objective)
                .fold(f64::INFINITY, f64::min);
            for name in ["tabu", "alns"]
                .into_iter()
                .filter(|n| solve::by_name(n).is_some())
            {
                let (r, _) = run(
                    name,
                    &inst,
                    StopRule::time(Duration::from_secs_f64(o.reference)),
                    seed + 77,
                );
                check(&trip, &inst, &r, &format!("reference {name} N={n}"));
                if r.cost.feasible() {
                    best = best.min(r.cost.objective);
                }
            }
            for (k, (sol, s)) in results.iter().enumerate() {
                wall[k] += s;
                if sol.cost.feasible() {
                    feasible[k] += 1;
                    sum_q[k] += best / sol.cost.objective;
                }
            }
        }
        println!(
            "N = {n}, {} trips, {} s each (infeasible plans count as quality 0)",
            o.trips, o.time
        );
        println!("| solver | mean quality | feasible | mean wall s |");
        println!("|---|---|---|---|");
        for (k, name) in o.solvers.iter().enumerate() {
            let t = o.trips as f64;
            println!(
                "| {name} | {:.4} | {}/{} | {:.2} |",
                sum_q[k] / t,
                feasible[k],
                o.trips,
                wall[k] / t
            );
        }
    }
}

/// The generator's reference schedule as a route.
fn reference_route(
    inst: &Instance,
    g: &evplan::bench::generate::Generated,
) -> Vec<evplan::eval::Stop> {
    g.reference
        .iter()
        .filter_map(|r| {
            let ev = inst.events.iter().position(|e| e.id == r.event)?;
            let loc = inst.events[ev].cands[r.candidate.unwrap_or(0)];
            Some(evplan::eval::Stop {
                ev: ev as u32,
                loc: loc as u32,
                charge: r.charge,
            })
        })
        .collect()
}

fn inspect(o: &Opts) {
    for &n in &o.sizes {
        for seed in 0..o.trips {
            let g = evplan::bench::generate::generate_detailed(&GenParams::new(n, 0, 1000 + seed));
            let inst = solve::prepare(&g.trip).expect("compiles");
            let r = reference_route(&inst, &g);
            let c = evplan::eval::evaluate(&inst, &r);
            println!(
                "N={n} seed={} days={} reference: f={:.4} late={} short={:.2} breaks={}",
                1000 + seed,
                inst.days,
                c.objective,
                c.late_s,
                c.short_km,
                c.breaks
            );
            for name in &o.solvers {
                let (sol, w) = run(
                    name,
                    &inst,
                    StopRule::time(Duration::from_secs_f64(o.time)),
                    seed,
                );
                let c = sol.cost;
                println!(
                    "  {name:6} f={:.4} late={} short={:.2} breaks={} iters={} wall={w:.2}",
                    c.objective, c.late_s, c.short_km, c.breaks, sol.iterations
                );
                if std::env::var("EVPLAN_STATS").is_ok() {
                    for (k, v) in &sol.stats {
                        println!("      {k}: {v}");
                    }
                }
                let rep = evplan::eval::Report::new(&inst, &sol.route);
                if std::env::var("EVPLAN_DUMP").is_ok() {
                    for (k, sr) in rep.stops.iter().enumerate() {
                        let e = &inst.events[sr.stop.ev as usize];
                        let rf = r.get(k).map(|x| {
                            (
                                inst.events[x.ev as usize].id.clone(),
                                inst.locs[x.loc as usize].id.clone(),
                                x.charge,
                            )
                        });
                        println!(
                            "      {k:3} {:20} {:24} {:?} a={} b={} late={} | ref {:?}",
                            e.id,
                            inst.locs[sr.stop.loc as usize].id,
                            inst.windows[sr.stop.ev as usize].kind,
                            sr.visit.arrive,
                            sr.visit.begin,
                            sr.visit.late_s,
                            rf
                        );
                    }
                }
                for v in &rep.violations {
                    println!("      {}", evplan::eval::Report::describe(&inst, v));
                }
            }
        }
    }
}

/// Per solver in one size class: infeasible plans, gaps of the feasible ones.
type ClassTally = (usize, Vec<f64>);

/// The Dumas TSPTW instances: feasible at the budget, gap to the best known.
fn tsptw(o: &Opts) {
    use evplan::bench::tsptw::{Tsptw, instance_files, read_best_known};
    use std::path::Path;
    let dir = Path::new(&o.dir);
    let best = read_best_known(&dir.join("best_known.csv")).expect("best_known.csv");
    let files = instance_files(dir, "dumas").expect("dumas folder");
    let solvers: Vec<&String> = o.solvers.iter().collect();
    println!(
        "| instance | best | {} |",
        solvers
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let mut gaps = vec![Vec::new(); solvers.len()];
    let mut infeasible = vec![0usize; solvers.len()];
    // Per size class (n20, n40, ...) and solver: infeasible count, gaps.
    let mut classes: Vec<(String, Vec<ClassTally>)> = Vec::new();
    for f in files
        .iter()
        .filter(|f| f.to_string_lossy().contains(&o.filter))
    {
        let t = Tsptw::read(f).expect("instance");
        let stem = f
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let bk = best
            .iter()
            .find(|b| b.instance == t.name || b.instance == stem)
            .map_or(f64::NAN, |b| b.best_known);
        let trip = t.to_trip();
        let inst = solve::prepare(&trip).expect("compiles");
        let mut cells = Vec::new();
        let class = stem.split('w').next().unwrap_or_default().to_string();
        if classes.last().is_none_or(|(c, _)| *c != class) {
            classes.push((class, vec![(0, Vec::new()); solvers.len()]));
        }
        for (k, name) in solvers.iter().enumerate() {
            let (sol, _) = run(
                name,
                &inst,
                StopRule::time(Duration::from_secs_f64(o.time)),
                1,
            );
            check(&trip, &inst, &sol, &format!("{name} {stem}"));
            if std::env::var("EVPLAN_STATS").is_ok() {
                eprintln!("{stem} {name}: {} iterations", sol.iterations);
                for (k, v) in &sol.stats {
                    eprintln!("    {k}: {v}");
                }
                for v in evplan::eval::Report::new(&inst, &sol.route).violations {
                    eprintln!("    {}", evplan::eval::Report::describe(&inst, &v));
                }
            }
            if sol.cost.feasible() {
                let gap = (sol.cost.distance_km - bk) / bk;
                gaps[k].push(gap);
                if let Some((_, c)) = classes.last_mut() {
                    c[k].1.push(gap);
                }
                cells.push(format!(
                    "{:.0} ({:+.2} %)",
                    sol.cost.distance_km,
                    100.0 * gap
                ));
            } else {
                infeasible[k] += 1;
                if let Some((_, c)) = classes.last_mut() {
                    c[k].0 += 1;
                }
                cells.push(format!("infeasible (late {} s)", sol.cost.late_s));
            }
        }
        println!("| {stem} | {bk} | {} |", cells.join(" | "));
    }
    // n20, n40, ..., n200 by size.
    classes.sort_by_key(|(c, _)| c.trim_start_matches('n').parse::<usize>().unwrap_or(0));
    println!();
    println!("| class | solver | feasible | mean gap | max gap |");
    println!("|---|---|---|---|---|");
    for (class, per) in &classes {
        for (k, name) in solvers.iter().enumerate() {
            let (bad, g) = &per[k];
            let mean = g.iter().sum::<f64>() / g.len().max(1) as f64;
            println!(
                "| {class} | {name} | {}/{} | {:.3} % | {:.3} % |",
                g.len(),
                g.len() + bad,
                100.0 * mean,
                100.0 * g.iter().copied().fold(0.0, f64::max)
            );
        }
    }
    for (k, name) in solvers.iter().enumerate() {
        let g = &gaps[k];
        let mean = g.iter().sum::<f64>() / g.len().max(1) as f64;
        println!(
            "{name}: {} feasible, {} infeasible, mean gap {:.3} %, max {:.3} %",
            g.len(),
            infeasible[k],
            100.0 * mean,
            100.0 * g.iter().copied().fold(0.0, f64::max)
        );
    }
}

fn main() {
    let o = Opts::parse();
    match o.mode {
        Mode::Quality => quality(&o),
        Mode::Inspect => inspect(&o),
        Mode::Tsptw => tsptw(&o),
        Mode::Speed => speed(&o),
    }
    print_verified();
}
