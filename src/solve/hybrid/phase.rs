//! The hybrid's bookkeeping: the best plan across phases, the statistics,
//! and the [`Relay`] that forwards a phase's progress on the hybrid's clock.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use crate::eval::{Cost, Stop};
use crate::instance::Instance;
use crate::solve::{Context, Patience, Progress, ProgressEvent, Solution, better, shown};

/// The state of a hybrid run.
pub struct Run<'i, 'c, 'p> {
    /// The instance.
    pub inst: &'i Instance,
    /// The hybrid's own context.
    pub ctx: &'c mut Context<'p>,
    /// The best plan so far.
    pub best: Vec<Stop>,
    /// Its cost.
    pub cost: Cost,
    /// Iterations of all phases.
    pub iterations: u64,
    /// True when a phase proved the best plan optimal.
    pub optimal: bool,
    /// The best proven lower bound.
    pub bound: Option<f64>,
    /// Seconds into the run at which the best plan was found.
    pub best_at_s: f64,
    found_by: String,
    stats: Vec<(String, String)>,
    phase_started: f64,
}

impl<'i, 'c, 'p> Run<'i, 'c, 'p> {
    /// Starts from a plan (BFD, or the start it was given: `found_by`)
    /// and reports it.
    pub fn new(
        inst: &'i Instance,
        ctx: &'c mut Context<'p>,
        best: Vec<Stop>,
        cost: Cost,
        found_by: &str,
    ) -> Run<'i, 'c, 'p> {
        ctx.mark_best();
        ctx.progress.report(ProgressEvent::NewBest {
            iteration: 0,
            objective: shown(&cost),
            feasible: cost.feasible(),
            elapsed_s: ctx.elapsed_s(),
            route: Some(best.clone()),
        });
        Run {
            inst,
            ctx,
            best,
            cost,
            iterations: 0,
            optimal: false,
            bound: None,
            best_at_s: 0.0,
            found_by: found_by.into(),
            stats: Vec::new(),
            phase_started: 0.0,
        }
    }

    /// Reports a new phase.
    pub fn phase(&mut self, name: &str) {
        self.phase_started = self.ctx.elapsed_s();
        self.ctx.progress.report(ProgressEvent::Phase {
            name: name.to_string(),
        });
    }

    /// True when a proven bound is within `gap` (relative) of the best plan.
    pub fn gap_within(&self, gap: f64) -> bool {
        self.cost.feasible()
            && self.bound.is_some_and(|b| {
                self.cost.objective - b <= gap * self.cost.objective.abs().max(1e-9)
            })
    }

    /// Takes a phase's result: its plan when better, its bound, its
    /// statistics; true when the plan was better.
    pub fn take(&mut self, name: &str, sol: Solution) -> bool {
        self.iterations += sol.iterations;
        let improved = better(&sol.cost, &self.cost);
        if improved {
            self.best = sol.route;
            self.cost = sol.cost;
            self.found_by = name.to_string();
        }
        if let Some(b) = sol.bound {
            self.bound = Some(self.bound.map_or(b, |old: f64| old.max(b)));
        }
        // A proven optimum is the best plan (the MIP never returns a worse one).
        if sol.optimal && (improved || (sol.cost.objective - self.cost.objective).abs() <= 1e-9) {
            self.optimal = true;
        }
        let secs = self.ctx.elapsed_s() - self.phase_started;
        self.stats.push((
            format!("phase {name}"),
            format!(
                "{secs:.3} s, {} iterations, f {:.6}{}",
                sol.iterations,
                shown(&self.cost),
                if improved { ", improved" } else { "" }
            ),
        ));
        for (k, v) in sol.stats {
            self.stats.push((format!("{name} {k}"), v));
        }
        improved
    }

    /// The hybrid's solution; reports `Finished`.
    pub fn finish(self, name: String) -> Solution {
        self.ctx.progress.report(ProgressEvent::Finished);
        let cost = crate::eval::evaluate(self.inst, &self.best);
        Solution {
            route: self.best,
            cost,
            optimal: self.optimal,
            bound: self.bound,
            iterations: self.iterations.max(1),
            solver: format!("{name}/{}", self.found_by),
            stats: self.stats,
        }
    }
}

/// Forwards a phase's progress: drops its start and finish, shifts its
/// clock and iterations to the hybrid's, turns its progress estimate into
/// the whole run's (against the hybrid's budget), reports only real
/// improvements.
pub struct Relay<'p> {
    inner: &'p dyn Progress,
    t0: f64,
    it0: u64,
    budget: (Option<f64>, Option<u64>),
    best: Mutex<(bool, f64)>,
    improved_at: Mutex<Option<f64>>,
}

impl<'p> Relay<'p> {
    /// A relay for a phase starting at `t0` seconds and `it0` iterations
    /// into the run, with the best plan so far.
    pub fn new(inner: &'p dyn Progress, t0: f64, it0: u64, best: &Cost) -> Relay<'p> {
        Relay {
            inner,
            t0,
            it0,
            budget: (None, None),
            best: Mutex::new((best.feasible(), shown(best))),
            improved_at: Mutex::new(None),
        }
    }

    /// Reports progress against the whole run's budget (seconds,
    /// iterations) instead of the phase's own.
    pub fn within_budget(mut self, seconds: Option<f64>, iterations: Option<u64>) -> Relay<'p> {
        self.budget = (seconds, iterations);
        self
    }

    /// The run's progress in [0, 1] at these run seconds and iterations
    /// (the phase's `own` estimate when the run has no budget).
    fn estimate(&self, elapsed_s: f64, iteration: u64, own: f64) -> f64 {
        let by_time = self.budget.0.filter(|t| *t > 0.0).map(|t| elapsed_s / t);
        let by_iterations = self.budget.1.map(|i| iteration as f64 / i.max(1) as f64);
        match (by_time, by_iterations) {
            (None, None) => own,
            (t, i) => t.unwrap_or(0.0).max(i.unwrap_or(0.0)).clamp(0.0, 1.0),
        }
    }

    /// Seconds into the run of the phase's last improvement, if any.
    pub fn improved_at(&self) -> Option<f64> {
        self.improved_at.lock().ok().and_then(|t| *t)
    }
}

impl Progress for Relay<'_> {
    fn report(&self, event: ProgressEvent) {
        match event {
            ProgressEvent::Started { .. }
            | ProgressEvent::Finished
            | ProgressEvent::Phase { .. } => {}
            ProgressEvent::Iteration {
                iteration,
                best,
                elapsed_s,
                estimate,
            } => {
                let known = self.best.lock().map_or(best, |b| b.1.min(best));
                let (iteration, elapsed_s) = (self.it0 + iteration, self.t0 + elapsed_s);
                self.inner.report(ProgressEvent::Iteration {
                    iteration,
                    best: known,
                    elapsed_s,
                    estimate: self.estimate(elapsed_s, iteration, estimate),
                });
            }
            ProgressEvent::NewBest {
                iteration,
                objective,
                feasible,
                elapsed_s,
                route,
            } => {
                let new = match self.best.lock() {
                    Ok(mut b) => {
                        let improves =
                            (feasible && !b.0) || (feasible == b.0 && objective < b.1 - 1e-12);
                        if improves {
                            *b = (feasible, objective);
                        }
                        improves
                    }
                    Err(_) => false,
                };
                if new {
                    if let Ok(mut t) = self.improved_at.lock() {
                        *t = Some(self.t0 + elapsed_s);
                    }
                    self.inner.report(ProgressEvent::NewBest {
                        iteration: self.it0 + iteration,
                        objective,
                        feasible,
                        elapsed_s: self.t0 + elapsed_s,
                        route,
                    });
                }
            }
            ProgressEvent::Bound { bound, elapsed_s } => {
                self.inner.report(ProgressEvent::Bound {
                    bound,
                    elapsed_s: self.t0 + elapsed_s,
                });
            }
        }
    }
}

/// The early stop of the MIP phase (time-limited runs): forwards HiGHS's
/// progress and sets the phase's own cancel flag when the outer run is
/// cancelled or when neither the MIP's incumbent nor its proven bound has
/// improved for the [`Patience`] — at least as long as the run had taken
/// when the MIP started, and as long again as its last improvement took.
/// (A MIP whose bound still rises is still closing the gap.)
pub struct Watchdog<'p> {
    inner: &'p dyn Progress,
    outer: Arc<AtomicBool>,
    /// The flag the MIP obeys.
    pub stop: Arc<AtomicBool>,
    patience: Patience,
    least_s: f64,
    best_at_s: Mutex<f64>,
}

impl<'p> Watchdog<'p> {
    /// A watchdog for a MIP phase that starts `run_s` seconds into the run.
    pub fn new(
        inner: &'p dyn Progress,
        outer: Arc<AtomicBool>,
        patience: Patience,
        run_s: f64,
    ) -> Watchdog<'p> {
        Watchdog {
            inner,
            outer,
            stop: Arc::new(AtomicBool::new(false)),
            patience,
            least_s: patience.min_s.max(run_s),
            best_at_s: Mutex::new(0.0),
        }
    }

    fn check(&self, event: &ProgressEvent) {
        if self.outer.load(Ordering::Relaxed) {
            self.stop.store(true, Ordering::Relaxed);
        }
        let Ok(mut at) = self.best_at_s.lock() else {
            return;
        };
        match *event {
            ProgressEvent::NewBest { elapsed_s, .. } | ProgressEvent::Bound { elapsed_s, .. } => {
                *at = elapsed_s
            }
            ProgressEvent::Iteration { elapsed_s, .. }
                if self.patience.exhausted(*at, elapsed_s - *at, self.least_s) =>
            {
                self.stop.store(true, Ordering::Relaxed);
            }
            _ => {}
        }
    }
}

impl Progress for Watchdog<'_> {
    fn report(&self, event: ProgressEvent) {
        self.check(&event);
        self.inner.report(event);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::ProgressEvent;

    /// Keeps the estimates it is sent.
    #[derive(Default)]
    struct Estimates(Mutex<Vec<f64>>);

    impl Progress for Estimates {
        fn report(&self, event: ProgressEvent) {
            if let ProgressEvent::Iteration { estimate, .. } = event
                && let Ok(mut e) = self.0.lock()
            {
                e.push(estimate);
            }
        }
    }

    fn tick(relay: &Relay, iteration: u64, elapsed_s: f64, estimate: f64) {
        relay.report(ProgressEvent::Iteration {
            iteration,
            best: 1.0,
            elapsed_s,
            estimate,
        });
    }

    #[test]
    fn a_phase_reports_the_whole_runs_progress_not_its_own() {
        let sink = Estimates::default();
        let cost = Cost::default();
        // A phase starting 6 s and 100 iterations into a 15 s run: half
        // through itself at 1.5 s, the run is 50 % through.
        let relay = Relay::new(&sink, 6.0, 100, &cost).within_budget(Some(15.0), None);
        tick(&relay, 10, 1.5, 0.5);
        // By iterations: 300 + 100 of 1000.
        let relay = Relay::new(&sink, 0.0, 100, &cost).within_budget(None, Some(1000));
        tick(&relay, 300, 9.0, 0.9);
        // Without a budget the phase's own estimate stays.
        let relay = Relay::new(&sink, 0.0, 0, &cost);
        tick(&relay, 1, 1.0, 0.25);
        let got = sink.0.lock().map(|e| e.clone()).unwrap_or_default();
        assert_eq!(got.len(), 3);
        assert!((got[0] - 0.5).abs() < 1e-12, "{got:?}");
        assert!((got[1] - 0.4).abs() < 1e-12, "{got:?}");
        assert!((got[2] - 0.25).abs() < 1e-12, "{got:?}");
    }
}
