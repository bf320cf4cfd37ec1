//! The incumbent: the best plan so far and the progress reports around it,
//! shared by every solver (STYLE habit 12).

use std::time::Instant;

use super::{Context, ProgressEvent};
use crate::eval::{Cost, Stop, evaluate};
use crate::instance::Instance;
use crate::solve::Solution;

/// Seconds between two heartbeats.
pub const HEARTBEAT_S: f64 = 0.1;

/// True when `a` is a better plan than `b`: feasible beats infeasible, then
/// the lower penalised cost (f for feasible plans).
pub fn better(a: &Cost, b: &Cost) -> bool {
    match (a.feasible(), b.feasible()) {
        (true, false) => true,
        (false, true) => false,
        _ => a.penalised() < b.penalised() - 1e-12,
    }
}

/// The value shown for a cost: f when feasible, the penalised cost otherwise.
pub fn shown(c: &Cost) -> f64 {
    if c.feasible() {
        c.objective
    } else {
        c.penalised()
    }
}

/// The incumbent of a run and its reporting.
#[derive(Debug, Clone)]
pub struct Tracker {
    /// The best route so far.
    pub route: Vec<Stop>,
    /// Its cost.
    pub cost: Cost,
    /// Iteration it was found at.
    pub found_at: u64,
    last_beat: Option<Instant>,
}

impl Tracker {
    /// Starts from a plan and reports it as the first best.
    pub fn new(ctx: &Context, route: Vec<Stop>, cost: Cost) -> Tracker {
        let t = Tracker {
            route,
            cost,
            found_at: 0,
            last_beat: None,
        };
        t.report(ctx, 0);
        t
    }

    fn report(&self, ctx: &Context, iteration: u64) {
        ctx.progress.report(ProgressEvent::NewBest {
            iteration,
            objective: shown(&self.cost),
            feasible: self.cost.feasible(),
            elapsed_s: ctx.elapsed_s(),
            route: Some(self.route.clone()),
        });
    }

    /// Takes the plan when it is better; true when it was.
    pub fn offer(&mut self, ctx: &Context, iteration: u64, route: &[Stop], cost: &Cost) -> bool {
        if !better(cost, &self.cost) {
            return false;
        }
        self.route.clear();
        self.route.extend_from_slice(route);
        self.cost = *cost;
        self.found_at = iteration;
        ctx.mark_best();
        self.report(ctx, iteration);
        true
    }

    /// Reports a heartbeat when [`HEARTBEAT_S`] has passed since the last.
    pub fn heartbeat(&mut self, ctx: &Context, iteration: u64, stale: u64) {
        let now = Instant::now();
        if self
            .last_beat
            .is_some_and(|t| (now - t).as_secs_f64() < HEARTBEAT_S)
        {
            return;
        }
        self.last_beat = Some(now);
        ctx.progress.report(ProgressEvent::Iteration {
            iteration,
            best: shown(&self.cost),
            elapsed_s: ctx.elapsed_s(),
            estimate: ctx.estimate(iteration, stale),
        });
    }

    /// The solution (re-evaluated by the evaluator); reports `Finished`.
    pub fn finish(
        self,
        inst: &Instance,
        ctx: &Context,
        solver: String,
        iterations: u64,
        stats: Vec<(String, String)>,
    ) -> Solution {
        let cost = evaluate(inst, &self.route);
        ctx.progress.report(ProgressEvent::Finished);
        Solution {
            route: self.route,
            cost,
            optimal: false,
            bound: None,
            iterations,
            solver,
            stats,
        }
    }
}
