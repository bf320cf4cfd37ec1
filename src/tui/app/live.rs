//! Live plans (docs/tui.md, "Live plans"): the running job's instance
//! comes first, then each new best route in its progress; the newest is
//! turned into a [`Report`] and shown as the plan, marked as improving, at
//! most every [`LIVE_EVERY`] (the first at once).

use std::sync::Arc;
use std::time::{Duration, Instant};

use super::App;
use crate::eval::{Report, Stop};
use crate::instance::Instance;
use crate::model::Trip;
use crate::solve::Solution;
use crate::tui::worker::Solved;

/// Live plans are redrawn at most this often (about 10 per second).
pub const LIVE_EVERY: Duration = Duration::from_millis(100);

/// The running job's side of live plans.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Live {
    /// The trip the job plans.
    pub(super) trip: Option<Trip>,
    /// Its compiled instance, once the worker sent it.
    pub(super) inst: Option<Arc<Instance>>,
    /// The newest best route not shown yet.
    pub(super) pending: Option<Vec<Stop>>,
    /// When a live plan was last shown.
    pub(super) shown_at: Option<Instant>,
}

impl Live {
    /// True when the running job has shown a plan.
    pub fn shown(&self) -> bool {
        self.shown_at.is_some()
    }
}

impl App {
    /// Shows the newest best route as the plan, unless one was shown less
    /// than [`LIVE_EVERY`] ago (`now` ignores that).
    pub(super) fn flush_live(&mut self, now: bool) {
        let live = &mut self.planner.live;
        let due = now || live.shown_at.is_none_or(|t| t.elapsed() >= LIVE_EVERY);
        if !due || live.pending.is_none() || live.inst.is_none() {
            return;
        }
        let (Some(inst), Some(trip), Some(route)) =
            (live.inst.clone(), live.trip.clone(), live.pending.take())
        else {
            return;
        };
        live.shown_at = Some(Instant::now());
        let report = Report::new(&inst, &route);
        let r = &self.planner.readout;
        self.planner.plan = Some(Box::new(Solved {
            trip,
            solution: Solution {
                route,
                cost: report.cost,
                optimal: false,
                bound: r.bound,
                iterations: r.iteration,
                solver: r.solver.clone(),
                stats: Vec::new(),
            },
            inst,
            report,
            plan: None,
            wall_s: r.elapsed_s,
            cancelled: false,
            live: true,
        }));
    }
}

#[cfg(test)]
mod tests;
