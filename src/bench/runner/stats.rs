//! Quality and the summary per size × solver.

use super::RunRecord;

/// Quality q = f(best) / f(plan) (DESIGN §5): 1 when both are 0 (or the plan
/// is at least as good), never above 1.
pub fn quality(best: f64, plan: f64) -> f64 {
    if plan <= best || plan <= 0.0 {
        1.0
    } else {
        (best / plan).clamp(0.0, 1.0)
    }
}

/// The summary of one size × solver.
#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    /// Trip size (events).
    pub size: usize,
    /// Solver label.
    pub solver: String,
    /// Runs (trips).
    pub runs: usize,
    /// Share of runs with a feasible plan.
    pub feasible_share: f64,
    /// Share of runs proven optimal.
    pub optimal_share: f64,
    /// Runs that ended in an error.
    pub errors: usize,
    /// Verifier violations summed over the runs (should be 0).
    pub verify_failures: usize,
    /// Mean quality over the runs with a quality (NaN when none).
    pub mean_quality: f64,
    /// Median quality.
    pub median_quality: f64,
    /// Lowest quality.
    pub min_quality: f64,
    /// Mean of the paper's quality (offsets subtracted, see [`RunRecord::quality_lb`]).
    pub mean_quality_lb: f64,
    /// Median of the paper's quality.
    pub median_quality_lb: f64,
    /// Share of the runs with a quality that reached the best known (q ≥ 1 − 1e-9).
    pub best_share: f64,
    /// Share of the runs whose trip's best known is proven optimal (by a
    /// run of this folder or of a `--reference` folder).
    pub best_proven_share: f64,
    /// Mean wall seconds (`None` when timings are off).
    pub mean_wall_s: Option<f64>,
    /// Median wall seconds.
    pub median_wall_s: Option<f64>,
    /// Longest wall seconds.
    pub max_wall_s: Option<f64>,
    /// Mean iterations.
    pub mean_iterations: f64,
}

/// Mean of the values (NaN when empty).
pub(super) fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// Median of the values (NaN when empty).
pub(super) fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// Groups runs by (size, solver), in the order of `sizes` and `solvers`;
/// groups without runs are left out.
pub fn summarise(runs: &[RunRecord], sizes: &[usize], solvers: &[String]) -> Vec<Stats> {
    let mut out = Vec::new();
    for &size in sizes {
        for solver in solvers {
            let group: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| r.size == size && &r.solver == solver)
                .collect();
            if group.is_empty() {
                continue;
            }
            let n = group.len() as f64;
            let share =
                |f: &dyn Fn(&RunRecord) -> bool| group.iter().filter(|r| f(r)).count() as f64 / n;
            let q: Vec<f64> = group.iter().filter_map(|r| r.quality).collect();
            let q_lb: Vec<f64> = group.iter().filter_map(|r| r.quality_lb).collect();
            let walls: Option<Vec<f64>> = group.iter().map(|r| r.wall_s).collect();
            let iters: Vec<f64> = group.iter().map(|r| r.iterations as f64).collect();
            out.push(Stats {
                size,
                solver: solver.clone(),
                runs: group.len(),
                feasible_share: share(&|r| r.feasible()),
                optimal_share: share(&|r| r.status == "optimal"),
                errors: group.iter().filter(|r| r.status == "error").count(),
                verify_failures: group.iter().map(|r| r.verify_violations).sum(),
                mean_quality: mean(&q),
                median_quality: median(&q),
                min_quality: q.iter().copied().fold(f64::NAN, f64::min),
                mean_quality_lb: mean(&q_lb),
                median_quality_lb: median(&q_lb),
                best_share: if q.is_empty() {
                    f64::NAN
                } else {
                    q.iter().filter(|&&x| x >= 1.0 - 1e-9).count() as f64 / q.len() as f64
                },
                best_proven_share: share(&|r| r.best.is_some() && r.best_proven),
                mean_wall_s: walls.as_ref().map(|w| mean(w)),
                median_wall_s: walls.as_ref().map(|w| median(w)),
                max_wall_s: walls
                    .as_ref()
                    .map(|w| w.iter().copied().fold(0.0, f64::max)),
                mean_iterations: mean(&iters),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quality_handles_zero() {
        assert_eq!(quality(0.0, 0.0), 1.0);
        assert_eq!(quality(0.0, 2.0), 0.0);
        assert_eq!(quality(1.0, 2.0), 0.5);
        assert_eq!(quality(1.0, 1.0 - 1e-12), 1.0);
    }

    #[test]
    fn mean_and_median() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
        assert_eq!(mean(&[1.0, 2.0]), 1.5);
    }
}
