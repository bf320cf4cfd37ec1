//! The MIP benchmark of docs/benchmarks.md ("MIP") and docs/mip.md:
//! generated trips of N events (`GenParams::new(n, 0, 9000 + 100·n + seed)`,
//! seeds `0..trips`), each solved as `--solver mip` does (BFD warm start,
//! then HiGHS) under a wall-time limit, with a fixed HiGHS thread count.
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-release cargo bench --bench mip -- \
//!     [--sizes 5,10,15,20,25,30,40] [--trips 10] [--time 15] [--threads 1] [--warm bfd|tabu:3]
//!     [--seeds 1,4,9] [--highs name=value,...] [--budget wall|cpu]
//! ```
//!
//! `--budget cpu` makes the limit one of CPU seconds of this process (a
//! watcher thread cancels the solve; the wall limit is then 6× as a
//! backstop): on a machine shared with other jobs this measures what the
//! solver does with the limit on a core of its own. Only for one HiGHS
//! thread (more threads would spend the budget faster than the wall clock).
//!
//! Prints one line per trip to stderr (status, times, model size, the
//! statistics) and a Markdown table per size to stdout. Every plan is checked
//! by the independent verifier. `--warm tabu:S` starts from S seconds of tabu
//! search instead of BFD (the S seconds count against the limit).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::{Parser, ValueEnum};
use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, evaluate, to_plan};
use evplan::solve::mip::{MipOptions, MipStatus, solve_exact};
use evplan::solve::{Context, NoProgress, Solver, StopRule, bfd, prepare};

/// The MIP benchmark (docs/benchmarks.md, "MIP").
#[derive(Parser)]
struct Opts {
    /// Event counts N of the generated trips.
    #[arg(long, value_delimiter = ',', default_value = "5,10,15,20,25,30,40")]
    sizes: Vec<usize>,
    /// Trips per size (seeds 0..trips).
    #[arg(long, default_value_t = 10)]
    trips: u64,
    /// Only these seeds (instead of 0..trips).
    #[arg(long, value_delimiter = ',')]
    seeds: Option<Vec<u64>>,
    /// The limit per trip, seconds (BFD, preprocessing, cuts and HiGHS).
    #[arg(long, default_value_t = 15.0)]
    time: f64,
    /// HiGHS threads.
    #[arg(long, default_value_t = 1)]
    threads: u32,
    /// The warm start: `bfd`, or `tabu:S` (S seconds of tabu search).
    #[arg(long, default_value = "bfd", value_parser = warm)]
    warm: Warm,
    /// Raw HiGHS options, `name=value,...`.
    #[arg(long, value_delimiter = ',', value_parser = key_value)]
    highs: Vec<(String, String)>,
    /// What the limit counts: wall-clock or CPU seconds of this process.
    #[arg(long, value_enum, default_value_t = Budget::Wall)]
    budget: Budget,
    /// Passed by `cargo bench`; ignored.
    #[arg(long, hide = true)]
    bench: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Budget {
    Wall,
    Cpu,
}

/// Seconds of tabu search for the warm start; `None`: BFD.
#[derive(Clone, Copy)]
struct Warm(Option<f64>);

/// `bfd` → BFD; `tabu` → 3 s of tabu; `tabu:S` → S s.
fn warm(s: &str) -> Result<Warm, String> {
    match s {
        "bfd" => Ok(Warm(None)),
        "tabu" => Ok(Warm(Some(3.0))),
        _ => s
            .strip_prefix("tabu:")
            .and_then(|t| t.parse().ok())
            .map(|t| Warm(Some(t)))
            .ok_or_else(|| format!("expected bfd, tabu or tabu:SECONDS, got {s:?}")),
    }
}

fn key_value(s: &str) -> Result<(String, String), String> {
    s.split_once('=')
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .ok_or_else(|| format!("expected name=value, got {s:?}"))
}

/// CPU seconds of this process so far (user + system, all threads).
fn cpu_s() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<f64> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // Fields 14 and 15 of stat (utime, stime) are 11 and 12 after the ")".
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

fn median(v: &mut [f64]) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

fn show(x: Option<f64>, unit: &str) -> String {
    x.map_or("–".to_string(), |x| format!("{x:.2}{unit}"))
}

#[derive(Default)]
struct Row {
    proven: usize,
    infeasible: usize,
    runs: usize,
    t_opt: Vec<f64>,
    cpu_opt: Vec<f64>,
    gaps: Vec<f64>,
    vars: Vec<f64>,
    bins: Vec<f64>,
    rows: Vec<f64>,
    verify_failures: usize,
}

fn main() {
    let o = Opts::parse();
    let cpu_budget = o.budget == Budget::Cpu;
    let uptime = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "MIP benchmark: limit {} s ({}), {} HiGHS thread(s), warm start {}, {} trips per size, HiGHS options {:?}; load at start: {}",
        o.time,
        if cpu_budget { "CPU" } else { "wall" },
        o.threads,
        o.warm
            .0
            .map_or("BFD".to_string(), |s| format!("tabu {s} s")),
        o.trips,
        o.highs,
        uptime.trim()
    );
    println!();
    println!(
        "| N | proven optimal | median s to proof | max s to proof | median CPU s | gap at limit (median / max) | variables | binaries | rows |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for &n in &o.sizes {
        let mut row = Row::default();
        let seeds = o.seeds.clone().unwrap_or_else(|| (0..o.trips).collect());
        for &seed in &seeds {
            let trip = generate(&GenParams::new(n, 0, 9000 + 100 * n as u64 + seed));
            let inst = match prepare(&trip) {
                Ok(i) => i,
                Err(e) => {
                    eprintln!("N={n} seed={seed}: the trip does not compile: {e:?}");
                    continue;
                }
            };
            let (started, cpu0) = (Instant::now(), cpu_s());
            let mut warm = bfd::bfd_route(&inst);
            if let Some(s) = o.warm.0 {
                let mut ctx =
                    Context::new(StopRule::time(Duration::from_secs_f64(s)), 1, &NoProgress);
                warm = evplan::solve::tabu::Tabu::default()
                    .improve(&inst, &mut ctx, warm)
                    .route;
            }
            let wall_limit = if cpu_budget { 6.0 * o.time } else { o.time };
            let left = Duration::from_secs_f64(wall_limit).saturating_sub(started.elapsed());
            let ctx = Context::new(StopRule::time(left), 1, &NoProgress);
            let done = Arc::new(AtomicBool::new(false));
            let watcher = cpu_budget.then(|| {
                let (cancel, done, limit) = (ctx.cancel.clone(), done.clone(), o.time);
                std::thread::spawn(move || {
                    while !done.load(Ordering::Relaxed) {
                        if cpu_s() - cpu0 > limit {
                            cancel.store(true, Ordering::Relaxed);
                            return;
                        }
                        std::thread::sleep(Duration::from_millis(20));
                    }
                })
            });
            let opts = MipOptions {
                threads: o.threads,
                highs: o.highs.clone(),
                ..MipOptions::from_context(&ctx)
            };
            let out = solve_exact(&inst, Some(&warm), &opts, &ctx);
            let (wall, cpu) = (started.elapsed().as_secs_f64(), cpu_s() - cpu0);
            done.store(true, Ordering::Relaxed);
            if let Some(w) = watcher {
                let _ = w.join();
            }
            row.runs += 1;
            let cost = out.cost.unwrap_or_else(|| evaluate(&inst, &warm));
            if let (true, Some(r)) = (cost.feasible(), &out.route) {
                let meta = PlanMeta {
                    solver: "mip".into(),
                    optimal: out.status == MipStatus::Optimal,
                    bound: out.bound,
                    seed: 0,
                    iterations: out.nodes,
                    wall_s: wall,
                };
                let report = evplan::verify::verify(&trip, &to_plan(&inst, r, &meta));
                if !report.is_ok() {
                    row.verify_failures += 1;
                    eprintln!("VERIFY FAILURE N={n} seed={seed}: {report}");
                }
            }
            if let Some(z) = out.size {
                row.vars.push(z.variables as f64);
                row.bins.push(z.binaries as f64);
                row.rows.push(z.constraints as f64);
            }
            let gap = out
                .bound
                .filter(|_| cost.feasible())
                .map(|b| (cost.objective - b).max(0.0) / cost.objective.abs().max(1e-12));
            match out.status {
                MipStatus::Optimal => {
                    row.proven += 1;
                    row.t_opt.push(wall);
                    row.cpu_opt.push(cpu);
                }
                MipStatus::Infeasible => row.infeasible += 1,
                _ => row.gaps.push(100.0 * gap.unwrap_or(f64::INFINITY)),
            }
            let z = out.size.unwrap_or_default();
            eprintln!(
                "N={n} seed={seed} {} wall={wall:.2} cpu={cpu:.2} build={:.3} cuts={:.3} solve={:.3} \
                 f={:.6} bound={} gap={} vars={} bins={} rows={} arcs={}/{} cuts_kept={} fixed={} nodes={} warm={:?}",
                out.status.as_str(),
                out.build_s,
                out.cuts_s,
                out.solve_s,
                cost.objective,
                out.bound.map_or("-".into(), |b| format!("{b:.6}")),
                gap.map_or("-".into(), |g| format!("{:.3}%", 100.0 * g)),
                z.variables,
                z.binaries,
                z.constraints,
                z.arcs,
                z.arcs_considered,
                z.cuts,
                z.fixed,
                out.nodes,
                out.warm_start,
            );
        }
        let gaps = if row.gaps.is_empty() {
            "–".to_string()
        } else {
            let max = row.gaps.iter().copied().reduce(f64::max);
            format!(
                "{} / {} ({} runs)",
                show(median(&mut row.gaps.clone()), " %"),
                show(max, " %"),
                row.gaps.len()
            )
        };
        let infeasible = if row.infeasible > 0 {
            format!(" (+{} proven infeasible)", row.infeasible)
        } else {
            String::new()
        };
        println!(
            "| {n} | {}/{}{infeasible} | {} | {} | {} | {gaps} | {} | {} | {} |",
            row.proven,
            row.runs,
            show(median(&mut row.t_opt.clone()), ""),
            show(row.t_opt.iter().copied().reduce(f64::max), ""),
            show(median(&mut row.cpu_opt), ""),
            show(median(&mut row.vars), "").trim_end_matches(".00"),
            show(median(&mut row.bins), "").trim_end_matches(".00"),
            show(median(&mut row.rows), "").trim_end_matches(".00"),
        );
        if row.verify_failures > 0 {
            println!("VERIFY FAILURES at N={n}: {}", row.verify_failures);
        }
    }
    let uptime = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!();
    println!("load at end: {}", uptime.trim());
}
