//! The exact-solver benchmark of docs/benchmarks.md ("Exact"): generated
//! trips of N events (`GenParams::new(n, 0, 9000 + 100·n + seed)`, the MIP
//! benchmark's trips), each solved by `--solver exact` and by `--solver
//! mip` (both from BFD), one after the other on the same trip, under the
//! same limit. Every plan is checked by the independent verifier.
//!
//! ```text
//! cargo bench --bench exact -- [--sizes 30,45] [--trips 10] [--time 15]
//!     [--solvers exact,mip] [--budget wall|cpu]
//! ```
//!
//! `--budget cpu`: the limit counts CPU seconds of this process (a watcher
//! thread cancels the solve; the wall limit is then 6× as a backstop).
//! Prints one line per run to stderr and a Markdown table to stdout.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::{Parser, ValueEnum};
use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, to_plan};
use evplan::solve::{Context, NoProgress, StopRule, prepare, registry};

/// The exact-solver benchmark.
#[derive(Parser)]
struct Opts {
    /// Event counts N.
    #[arg(long, value_delimiter = ',', default_value = "30,45")]
    sizes: Vec<usize>,
    /// Trips per size (seeds 0..trips).
    #[arg(long, default_value_t = 10)]
    trips: u64,
    /// The limit per run, seconds.
    #[arg(long, default_value_t = 15.0)]
    time: f64,
    /// Solvers compared, by registry name.
    #[arg(long, value_delimiter = ',', default_value = "exact,mip")]
    solvers: Vec<String>,
    /// What the limit counts.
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
    runs: usize,
    wall_opt: Vec<f64>,
    cpu_opt: Vec<f64>,
    gaps: Vec<f64>,
    cpu: Vec<f64>,
    verify_failures: usize,
}

fn main() {
    let o = Opts::parse();
    let cpu_budget = o.budget == Budget::Cpu;
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "Exact benchmark: limit {} s ({}), {} trips per size; load at start: {}",
        o.time,
        if cpu_budget { "CPU" } else { "wall" },
        o.trips,
        load.trim()
    );
    println!();
    println!(
        "| N | solver | proven optimal | median wall s to proof | median CPU s to proof | gap at limit (median / max) | median CPU s per run |"
    );
    println!("|---|---|---|---|---|---|---|");
    for &n in &o.sizes {
        let mut rows: Vec<Row> = o.solvers.iter().map(|_| Row::default()).collect();
        for seed in 0..o.trips {
            let trip = generate(&GenParams::new(n, 0, 9000 + 100 * n as u64 + seed));
            let Ok(inst) = prepare(&trip) else {
                eprintln!("N={n} seed={seed}: does not compile");
                continue;
            };
            for (name, row) in o.solvers.iter().zip(&mut rows) {
                let Ok(solver) = registry::build(name) else {
                    eprintln!("unknown solver {name}");
                    return;
                };
                let (started, cpu0) = (Instant::now(), cpu_s());
                let wall = if cpu_budget { 6.0 * o.time } else { o.time };
                let mut ctx = Context::new(
                    StopRule::time(Duration::from_secs_f64(wall)),
                    1,
                    &NoProgress,
                );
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
                let s = solver.solve(&inst, &mut ctx);
                let (w, c) = (started.elapsed().as_secs_f64(), cpu_s() - cpu0);
                done.store(true, Ordering::Relaxed);
                if let Some(h) = watcher {
                    let _ = h.join();
                }
                row.runs += 1;
                row.cpu.push(c);
                let meta = PlanMeta {
                    solver: name.clone(),
                    optimal: s.optimal,
                    bound: s.bound,
                    seed: 1,
                    iterations: s.iterations,
                    wall_s: w,
                };
                let report = evplan::verify::verify(&trip, &to_plan(&inst, &s.route, &meta));
                if s.cost.feasible() && !report.is_ok() {
                    row.verify_failures += 1;
                    eprintln!("VERIFY FAILURE N={n} seed={seed} {name}: {report}");
                }
                let gap = s
                    .bound
                    .map(|b| (s.cost.objective - b).max(0.0) / s.cost.objective.abs().max(1e-12));
                if s.optimal {
                    row.proven += 1;
                    row.wall_opt.push(w);
                    row.cpu_opt.push(c);
                } else {
                    row.gaps.push(100.0 * gap.unwrap_or(f64::INFINITY));
                }
                let st = |k: &str| {
                    s.stats
                        .iter()
                        .find(|(key, _)| key == k)
                        .map_or("-", |(_, v)| v.as_str())
                };
                let st2 = |a: &str, b: &str| if st(a) == "-" { st(b) } else { st(a) };
                eprintln!(
                    "N={n} seed={seed} {name} optimal={} wall={w:.2} cpu={c:.2} f={:.6} bound={} gap={} \
                     cg_bound={} cg_lp={} warm_master={} cg_rounds={} cg_converged={} cuts={} cg_columns={} listed={} \
                     cg_secs=[{}] cg_note={} kept={} mip={} mip_s=[build {} cuts {} solve {}]",
                    s.optimal,
                    s.cost.objective,
                    s.bound.map_or("-".into(), |b| format!("{b:.6}")),
                    gap.map_or("-".into(), |g| format!("{:.3}%", 100.0 * g)),
                    st("cg_bound"),
                    st("cg_lp"),
                    st("cg_warm_master"),
                    st("cg_rounds"),
                    st("cg_converged"),
                    st("cg_cuts"),
                    st("cg_columns"),
                    st("cg_enumerated"),
                    st("cg_secs"),
                    st("cg_note"),
                    st("mip_nodes_kept"),
                    st("mip_status"),
                    st2("mip_build_s", "build_s"),
                    st2("mip_cuts_s", "cuts_s"),
                    st2("mip_solve_s", "solve_s"),
                );
            }
        }
        for (name, row) in o.solvers.iter().zip(&mut rows) {
            let gaps = if row.gaps.is_empty() {
                "–".to_string()
            } else {
                let max = row.gaps.iter().copied().reduce(f64::max);
                format!(
                    "{} / {}",
                    show(median(&mut row.gaps.clone()), " %"),
                    show(max, " %")
                )
            };
            println!(
                "| {n} | {name} | {}/{} | {} | {} | {gaps} | {} |",
                row.proven,
                row.runs,
                show(median(&mut row.wall_opt), ""),
                show(median(&mut row.cpu_opt), ""),
                show(median(&mut row.cpu), ""),
            );
            if row.verify_failures > 0 {
                println!("VERIFY FAILURES at N={n} {name}: {}", row.verify_failures);
            }
        }
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!();
    println!("load at end: {}", load.trim());
}
