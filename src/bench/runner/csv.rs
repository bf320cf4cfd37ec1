//! The benchmark's CSV files: one row per run (`runs.csv`) and one per
//! size × solver (`summary.csv`). Numbers use a fixed number of decimals so
//! that equal runs give equal bytes; a missing value is an empty field.

use std::fmt::Write as _;
use std::path::Path;

use super::{RunRecord, Stats};

/// Header of `runs.csv`.
pub const RUNS_HEADER: &str = "size,trip,trip_seed,solver,status,objective,bound,iterations,wall_s,\
verify_violations,best,best_proven,quality,offset,quality_lb,error";

/// Header of `summary.csv`.
pub const SUMMARY_HEADER: &str = "size,solver,runs,feasible_share,optimal_share,errors,verify_failures,\
mean_quality,median_quality,min_quality,mean_quality_lb,median_quality_lb,best_share,best_proven_share,mean_wall_s,median_wall_s,max_wall_s,mean_iterations";

/// A field, quoted when it holds a comma, a quote or a line break.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number with `dec` decimals; empty when NaN or absent.
pub fn num(v: Option<f64>, dec: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.dec$}"),
        _ => String::new(),
    }
}

/// The text of `runs.csv`.
pub fn runs_csv(runs: &[RunRecord]) -> String {
    let mut s = format!("{RUNS_HEADER}\n");
    for r in runs {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.size,
            r.trip,
            r.trip_seed,
            field(&r.solver),
            r.status,
            num(Some(r.objective), 9),
            num(r.bound, 9),
            r.iterations,
            num(r.wall_s, 4),
            r.verify_violations,
            num(r.best, 9),
            r.best_proven,
            num(r.quality, 6),
            num(Some(r.offset), 9),
            num(r.quality_lb, 6),
            field(r.error.as_deref().unwrap_or("")),
        );
    }
    s
}

/// The text of `summary.csv`.
pub fn summary_csv(stats: &[Stats]) -> String {
    let mut s = format!("{SUMMARY_HEADER}\n");
    for t in stats {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            t.size,
            field(&t.solver),
            t.runs,
            num(Some(t.feasible_share), 4),
            num(Some(t.optimal_share), 4),
            t.errors,
            t.verify_failures,
            num(Some(t.mean_quality), 6),
            num(Some(t.median_quality), 6),
            num(Some(t.min_quality), 6),
            num(Some(t.mean_quality_lb), 6),
            num(Some(t.median_quality_lb), 6),
            num(Some(t.best_share), 4),
            num(Some(t.best_proven_share), 4),
            num(t.mean_wall_s, 4),
            num(t.median_wall_s, 4),
            num(t.max_wall_s, 4),
            num(Some(t.mean_iterations), 1),
        );
    }
    s
}

/// Writes `runs.csv` to `path`.
pub fn write_runs_csv(path: &Path, runs: &[RunRecord]) -> std::io::Result<()> {
    std::fs::write(path, runs_csv(runs))
}

/// Writes `summary.csv` to `path`.
pub fn write_summary_csv(path: &Path, stats: &[Stats]) -> std::io::Result<()> {
    std::fs::write(path, summary_csv(stats))
}
