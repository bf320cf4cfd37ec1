//! `evplan bench` on generated ensembles: the run (resumable, one shard or
//! all), the merge of shard folders, and the files of a finished run.

use std::fmt::Write as _;
use std::path::Path;

use super::{BenchArgs, bar, write};
use crate::bench::chart::{self, ChartSpec, Series};
use crate::bench::runner::curves::{self, CurvePoint};
use crate::bench::runner::journal::{Journal, RUNS_JOURNAL, TRACES_JOURNAL, done_trips};
use crate::bench::runner::meta::Meta;
use crate::bench::runner::tables;
use crate::bench::runner::{self, BenchConfig, Outcome, SolverSpec, Stats, TripBests};
use crate::cli::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};
use crate::solve::StopRule;

/// Points per quality-per-iteration curve.
const CURVE_POINTS: usize = 100;

/// Runs the generated ensembles into `--out`, resuming with `--resume`.
pub(super) fn bench_generated(args: &BenchArgs, solvers: Vec<SolverSpec>, stop: StopRule) -> i32 {
    let config = BenchConfig {
        sizes: args.sizes.clone(),
        trips: args.trips,
        days: args.days,
        solvers,
        stop,
        seed: args.seed,
        threads: args.threads,
        timings: !args.no_timings,
        shard: args.shard,
    };
    let mut meta = Meta::now(runner::config_words(&config));
    meta.shard = config.shard.map(|s| s.to_string());
    let Some(reference) = reference(args, &meta) else {
        return EXIT_BAD_INPUT;
    };
    let earlier = match start(&args.out, &meta, args.resume, args.resume_if_same) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let journal = match Journal::open(&args.out) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_FAILED;
        }
    };
    let done = done_trips(&earlier.runs);
    let pb = bar(runner::job_count(&config), args.quiet);
    pb.set_message("trips");
    pb.inc(done.len() as u64);
    let lost = std::sync::Mutex::new(None);
    let outcome = runner::run_traced(&config, &done, &|runs, traces| {
        if let Err(e) = journal.append(runs, traces)
            && let Ok(mut l) = lost.lock()
        {
            l.get_or_insert(e.to_string());
        }
        pb.inc(1);
    });
    pb.finish_and_clear();
    let mut all = match outcome {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    if let Ok(Some(e)) = lost.into_inner() {
        eprintln!("error: the journal was not fully written ({e}); the results below are whole");
    }
    all.runs.extend(earlier.runs);
    all.traces.extend(earlier.traces);
    runner::order(&mut all);
    finish(args, &meta, all, &reference)
}

/// The best knowns of the `--reference` folders (empty without), or `None`
/// after saying why they cannot be used.
fn reference(args: &BenchArgs, meta: &Meta) -> Option<TripBests> {
    if args.reference.is_empty() {
        return Some(TripBests::new());
    }
    runner::reference_bests(&args.reference, meta)
        .inspect_err(|e| eprintln!("error: --reference: {e}"))
        .ok()
}

/// Prepares the output folder: with `resume`, checks that its run is the
/// same command on the same code (the same [`Meta::code`], possibly at a
/// later commit) and returns what it has done, keeping its `meta.toml` with
/// the commit added to `resumed`; with `resume_if_same` the same, but a
/// folder that does not qualify starts afresh; else removes an earlier
/// run's journals and writes `meta.toml`.
fn start(dir: &Path, meta: &Meta, resume: bool, resume_if_same: bool) -> Result<Outcome, String> {
    if resume || resume_if_same {
        match same_run(dir, meta) {
            Ok(mut old) => {
                if meta.dirty || old.dirty {
                    eprintln!(
                        "warning: the code has uncommitted changes; a resumed run may mix two versions"
                    );
                }
                let done = runner::resume(dir).map_err(|e| e.to_string())?;
                old.resumed.push(format!("{} {}", meta.date, meta.commit));
                old.dirty |= meta.dirty;
                old.write(dir)?;
                return Ok(done);
            }
            Err(why) if resume => {
                return Err(format!(
                    "--resume: {why}; run without --resume to start afresh"
                ));
            }
            Err(why) => eprintln!("note: starting afresh: {why}"),
        }
    }
    for name in [RUNS_JOURNAL, TRACES_JOURNAL] {
        let p = dir.join(name);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        }
    }
    meta.write(dir)?;
    Ok(Outcome::default())
}

/// The description of the run in `dir` when it is the run `meta` describes
/// (same configuration, shard and code), else why not.
fn same_run(dir: &Path, meta: &Meta) -> Result<Meta, String> {
    let Some(old) = Meta::read(dir)? else {
        return Err(format!(
            "{} holds no run to go on with (no meta.toml)",
            dir.display()
        ));
    };
    let path = dir.join("meta.toml");
    if old.code.is_empty() {
        return Err(format!(
            "{}, field `code`: missing (made before meta.toml recorded the code)",
            path.display()
        ));
    }
    let differs = old.code_differs(meta);
    if !differs.is_empty() {
        return Err(format!(
            "{}, field `code`: the run there was made from other code (commit {}; {} differ)",
            path.display(),
            old.commit,
            differs.join(", ")
        ));
    }
    for (what, was, now) in [
        ("config", &old.config, &meta.config),
        (
            "shard",
            &old.shard.clone().unwrap_or_default(),
            &meta.shard.clone().unwrap_or_default(),
        ),
    ] {
        if was != now {
            return Err(format!(
                "{}, field `{what}`: the run there was `{was}`, this one is `{now}`",
                path.display()
            ));
        }
    }
    Ok(old)
}

/// `evplan bench --merge A,B,... --out D`.
pub(super) fn merge(args: &BenchArgs) -> i32 {
    let (mut meta, all) = match runner::merge(&args.merge) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    meta.shard = None;
    meta.command = std::env::args().collect::<Vec<_>>().join(" ");
    let Some(reference) = reference(args, &meta) else {
        return EXIT_BAD_INPUT;
    };
    if let Err(e) = meta.write(&args.out) {
        eprintln!("error: {e}");
        return EXIT_FAILED;
    }
    finish(args, &meta, all, &reference)
}

/// Writes the files of a whole run (runs, traces, curves, summary, charts),
/// scored against `reference` too (recorded in meta.toml), and prints the
/// summary table.
fn finish(args: &BenchArgs, meta: &Meta, mut all: Outcome, reference: &TripBests) -> i32 {
    if !reference.is_empty() {
        // Else every trip is scored already (`runner::order`).
        runner::score_against(&mut all.runs, reference);
    }
    if let Err(e) = record_reference(&args.out, &args.reference) {
        eprintln!("error: {e}");
        return EXIT_FAILED;
    }
    let all = &all;
    let mut sizes: Vec<usize> = all.runs.iter().map(|r| r.size).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let mut labels: Vec<String> = Vec::new();
    for r in &all.runs {
        if !labels.contains(&r.solver) {
            labels.push(r.solver.clone());
        }
    }
    let stats = runner::summarise(&all.runs, &sizes, &labels);
    let curves = curves::curves(&all.runs, &all.traces, CURVE_POINTS);
    let out = &args.out;
    let mut ok = write(out.join("runs.csv"), &runner::runs_csv(&all.runs));
    ok &= write(out.join("summary.csv"), &runner::summary_csv(&stats));
    ok &= write(out.join("traces.csv"), &curves::traces_csv(&all.traces));
    ok &= write(out.join("curves.csv"), &curves::curves_csv(&curves));
    if !args.no_charts {
        let title = args
            .experiment
            .clone()
            .unwrap_or_else(|| "evplan bench".into());
        let charts = chart::write_bench_charts(out, &title, &stats).and_then(|mut files| {
            files.extend(chart::write_chart(
                &out.join("curves"),
                &ChartSpec {
                    title: format!("{title}: mean q_lb per iteration, all sizes"),
                    x_label: "iteration".into(),
                    y_label: "mean q_lb %".into(),
                    log_y: false,
                },
                &curve_series(&curves),
            )?);
            Ok(files)
        });
        match charts {
            Ok(files) => files
                .iter()
                .for_each(|f| eprintln!("wrote {}", f.display())),
            Err(e) => {
                eprintln!("error: {e}");
                ok = false;
            }
        }
    }
    if meta.dirty {
        eprintln!(
            "note: made from commit {} with uncommitted changes (meta.toml: dirty = true)",
            meta.commit
        );
    }
    print!("{}", table(&stats));
    let failures: usize = stats.iter().map(|s| s.verify_failures).sum();
    if failures > 0 {
        eprintln!(
            "error: {failures} verifier violation(s) in plans marked feasible (see runs.csv)"
        );
    }
    if ok && failures == 0 {
        EXIT_OK
    } else {
        EXIT_FAILED
    }
}

/// One series per solver: its curve over all sizes, in %.
fn curve_series(curves: &[CurvePoint]) -> Vec<Series> {
    let mut out: Vec<Series> = Vec::new();
    for p in curves.iter().filter(|p| p.size.is_none()) {
        let point = (p.iteration as f64, 100.0 * p.mean_quality_lb);
        match out.iter_mut().find(|s| s.label == p.solver) {
            Some(s) => s.points.push(point),
            None => out.push(Series {
                label: p.solver.clone(),
                points: vec![point],
            }),
        }
    }
    out
}

/// The summary as a text table.
fn table(stats: &[Stats]) -> String {
    let pct = |v: f64| {
        if v.is_finite() {
            format!("{:.1}", 100.0 * v)
        } else {
            "-".into()
        }
    };
    let q = |v: f64| {
        if v.is_finite() {
            format!("{:.3}", 100.0 * v)
        } else {
            "-".into()
        }
    };
    let mut s = format!(
        "{:>5}  {:<28} {:>5} {:>6} {:>6} {:>8} {:>8} {:>8} {:>9} {:>6}\n",
        "N", "solver", "runs", "feas%", "opt%", "mean q%", "med q%", "q_lb%", "mean s", "verify"
    );
    for t in stats {
        let _ = writeln!(
            s,
            "{:>5}  {:<28} {:>5} {:>6} {:>6} {:>8} {:>8} {:>8} {:>9} {:>6}",
            t.size,
            t.solver,
            t.runs,
            pct(t.feasible_share),
            pct(t.optimal_share),
            q(t.mean_quality),
            q(t.median_quality),
            q(t.mean_quality_lb),
            t.mean_wall_s.map_or("-".into(), |w| format!("{w:.3}")),
            t.verify_failures
        );
    }
    s
}

/// `evplan bench --fill-tables FILE`: rewrites the file's tables.
pub(super) fn fill_tables(doc: &Path) -> i32 {
    let text = match std::fs::read_to_string(doc) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {}: {e}", doc.display());
            return EXIT_BAD_INPUT;
        }
    };
    let filled = match tables::fill(doc, &text) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    note_other_code(&filled.folders);
    if filled.text == text {
        eprintln!("{}: the tables are up to date", doc.display());
        EXIT_OK
    } else if write(doc.to_path_buf(), &filled.text) {
        EXIT_OK
    } else {
        EXIT_FAILED
    }
}

/// Says which result folders were made from other code than this build's
/// (their numbers may not describe it) or record no code.
fn note_other_code(folders: &[std::path::PathBuf]) {
    let now = Meta::now(String::new());
    for dir in folders {
        match Meta::read(dir) {
            Ok(Some(m)) if m.code.is_empty() => eprintln!(
                "note: {} records no code (commit {}, before meta.toml had `code`)",
                dir.display(),
                m.commit
            ),
            Ok(Some(m)) => {
                let differs = m.code_differs(&now);
                if !differs.is_empty() {
                    eprintln!(
                        "note: {} was made from other code (commit {}; {} differ)",
                        dir.display(),
                        m.commit,
                        differs.join(", ")
                    );
                }
            }
            Ok(None) => eprintln!("note: {} has no meta.toml (code unknown)", dir.display()),
            Err(e) => eprintln!("note: {e}"),
        }
    }
}

/// Writes the `--reference` folders into the run's meta.toml (none: the
/// field goes).
fn record_reference(out: &Path, reference: &[std::path::PathBuf]) -> Result<(), String> {
    let Some(mut meta) = Meta::read(out)? else {
        return Ok(());
    };
    let names: Vec<String> = reference.iter().map(|p| p.display().to_string()).collect();
    if meta.reference != names {
        meta.reference = names;
        meta.write(out)?;
    }
    Ok(())
}
