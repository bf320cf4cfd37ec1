//! Quality per iteration (the paper's Figs 1, 2 and 4): each run's new
//! bests as a trace (`traces.csv`: iteration, seconds, f), and from the
//! traces the mean `q_lb` of every solver after k iterations (`curves.csv`),
//! per size and over all sizes.
//!
//! At iteration k a run's plan is the best of its trace found at an
//! iteration ≤ k; a run without a feasible plan by then does not count at
//! that k (the `runs` column says how many do). q_lb is against the trip's
//! best known f of the whole run, as in `runs.csv`.

use std::fmt::Write as _;
use std::sync::Mutex;

use super::RunRecord;
use super::csv::{field, num};
use super::stats::quality;
use crate::solve::{Progress, ProgressEvent};

/// Header of `traces.csv`.
pub const TRACES_HEADER: &str = "size,trip,solver,iteration,elapsed_s,objective";

/// Header of `curves.csv`.
pub const CURVES_HEADER: &str = "iteration,solver,size,mean_quality_lb,runs";

/// One new best of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct TracePoint {
    /// Trip size.
    pub size: usize,
    /// Trip index within its size.
    pub trip: usize,
    /// Solver label.
    pub solver: String,
    /// The iteration it was found at.
    pub iteration: u64,
    /// Seconds since the start (`None` when timings are off).
    pub elapsed_s: Option<f64>,
    /// Its f.
    pub objective: f64,
}

/// One point of a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// After this many iterations.
    pub iteration: u64,
    /// Solver label.
    pub solver: String,
    /// Trip size; `None` for all sizes together.
    pub size: Option<usize>,
    /// Mean q_lb of the runs with a plan by then.
    pub mean_quality_lb: f64,
    /// How many runs had a plan by then.
    pub runs: usize,
}

/// Collects a run's feasible new bests (iteration, seconds, f).
#[derive(Debug, Default)]
pub struct Recorder {
    points: Mutex<Vec<(u64, f64, f64)>>,
}

impl Recorder {
    /// The points, in the order they came, as trace points of one run.
    pub fn into_trace(
        self,
        size: usize,
        trip: usize,
        solver: &str,
        timings: bool,
    ) -> Vec<TracePoint> {
        self.points
            .into_inner()
            .unwrap_or_default()
            .into_iter()
            .map(|(iteration, elapsed_s, objective)| TracePoint {
                size,
                trip,
                solver: solver.to_string(),
                iteration,
                elapsed_s: timings.then_some(elapsed_s),
                objective,
            })
            .collect()
    }
}

impl Progress for Recorder {
    fn report(&self, event: ProgressEvent) {
        if let ProgressEvent::NewBest {
            iteration,
            objective,
            feasible: true,
            elapsed_s,
            ..
        } = event
            && let Ok(mut p) = self.points.lock()
        {
            p.push((iteration, elapsed_s, objective));
        }
    }
}

/// The text of `traces.csv`.
pub fn traces_csv(points: &[TracePoint]) -> String {
    let mut s = format!("{TRACES_HEADER}\n");
    for p in points {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            p.size,
            p.trip,
            field(&p.solver),
            p.iteration,
            num(p.elapsed_s, 4),
            num(Some(p.objective), 9)
        );
    }
    s
}

/// The text of `curves.csv`.
pub fn curves_csv(points: &[CurvePoint]) -> String {
    let mut s = format!("{CURVES_HEADER}\n");
    for p in points {
        let size = p.size.map_or("all".to_string(), |n| n.to_string());
        let _ = writeln!(
            s,
            "{},{},{size},{},{}",
            p.iteration,
            field(&p.solver),
            num(Some(p.mean_quality_lb), 6),
            p.runs
        );
    }
    s
}

/// The curves of every solver, per size and over all sizes, at `points`
/// evenly spaced iterations up to the most any of its runs made (and at 0).
pub fn curves(runs: &[RunRecord], traces: &[TracePoint], points: usize) -> Vec<CurvePoint> {
    let mut solvers: Vec<&str> = Vec::new();
    let mut sizes: Vec<usize> = Vec::new();
    for r in runs {
        if !solvers.contains(&r.solver.as_str()) {
            solvers.push(&r.solver);
        }
        if !sizes.contains(&r.size) {
            sizes.push(r.size);
        }
    }
    sizes.sort_unstable();
    let mut out = Vec::new();
    for solver in solvers {
        let mine: Vec<&RunRecord> = runs.iter().filter(|r| r.solver == solver).collect();
        let most = mine.iter().map(|r| r.iterations).max().unwrap_or(0);
        let grid = grid(most, points.max(1));
        let trace_of = |r: &RunRecord| -> Vec<(u64, f64)> {
            traces
                .iter()
                .filter(|t| t.solver == solver && t.size == r.size && t.trip == r.trip)
                .map(|t| (t.iteration, t.objective))
                .collect()
        };
        let with: Vec<(&RunRecord, Vec<(u64, f64)>)> =
            mine.iter().map(|r| (*r, trace_of(r))).collect();
        for size in sizes.iter().copied().map(Some).chain([None]) {
            let group: Vec<&(&RunRecord, Vec<(u64, f64)>)> = with
                .iter()
                .filter(|(r, _)| size.is_none_or(|n| r.size == n))
                .collect();
            if group.is_empty() {
                continue;
            }
            for &k in &grid {
                let q: Vec<f64> = group
                    .iter()
                    .filter_map(|(r, t)| {
                        let best = r.best?;
                        let f = t
                            .iter()
                            .filter(|(i, _)| *i <= k)
                            .map(|p| p.1)
                            .fold(None, |b: Option<f64>, f| Some(b.map_or(f, |b| b.min(f))))?;
                        Some(quality(best - r.offset, f - r.offset))
                    })
                    .collect();
                if q.is_empty() {
                    continue;
                }
                out.push(CurvePoint {
                    iteration: k,
                    solver: solver.to_string(),
                    size,
                    mean_quality_lb: q.iter().sum::<f64>() / q.len() as f64,
                    runs: q.len(),
                });
            }
        }
    }
    out
}

/// 0 and `points` evenly spaced iterations up to `most` (no repeats).
fn grid(most: u64, points: usize) -> Vec<u64> {
    let mut g = vec![0];
    for k in 1..=points as u64 {
        let it = (most * k).div_ceil(points as u64);
        if g.last() != Some(&it) {
            g.push(it);
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(size: usize, trip: usize, best: f64, iterations: u64) -> RunRecord {
        RunRecord {
            size,
            trip,
            trip_seed: 0,
            solver: "s".into(),
            status: "feasible".into(),
            objective: best,
            bound: None,
            iterations,
            wall_s: None,
            verify_violations: 0,
            best: Some(best),
            best_proven: false,
            quality: Some(1.0),
            offset: 1.0,
            quality_lb: Some(1.0),
            error: None,
        }
    }

    fn point(size: usize, trip: usize, iteration: u64, objective: f64) -> TracePoint {
        TracePoint {
            size,
            trip,
            solver: "s".into(),
            iteration,
            elapsed_s: None,
            objective,
        }
    }

    #[test]
    fn a_curve_follows_the_best_so_far_and_counts_only_runs_with_a_plan() {
        // Trip 0: f 3 at 0, 2 at 5 (its best, offset 1: q_lb 0.5 then 1).
        // Trip 1: its first plan, its best, only at 10.
        let runs = [run(10, 0, 2.0, 10), run(10, 1, 4.0, 10)];
        let traces = [
            point(10, 0, 0, 3.0),
            point(10, 0, 5, 2.0),
            point(10, 1, 10, 4.0),
        ];
        let c = curves(&runs, &traces, 2);
        let at = |k: u64, size: Option<usize>| {
            c.iter()
                .find(|p| p.iteration == k && p.size == size)
                .map(|p| (p.mean_quality_lb, p.runs))
        };
        assert_eq!(at(0, Some(10)), Some((0.5, 1)));
        assert_eq!(at(5, Some(10)), Some((1.0, 1)));
        assert_eq!(at(10, Some(10)), Some((1.0, 2)));
        assert_eq!(at(10, None), Some((1.0, 2)));
    }

    #[test]
    fn the_grid_ends_at_the_most_iterations_without_repeats() {
        assert_eq!(grid(300, 3), vec![0, 100, 200, 300]);
        assert_eq!(grid(2, 4), vec![0, 1, 2]);
        assert_eq!(grid(0, 4), vec![0]);
    }
}
