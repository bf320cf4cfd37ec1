//! Schedule evaluation of a visit order (docs/model.md): times, waits,
//! ranges, days, violations, the components of f and f itself; the greedy
//! charging planner (DESIGN §6); the [`Report`] a plan is shown from.
//!
//! [`evaluate`] is the inner loop of every heuristic: one forward pass, no
//! allocation. The true objective [`Cost::objective`] is kept apart from the
//! penalised cost the search uses ([`Cost::penalised`], STYLE habit 7).

pub(crate) mod charging;
mod report;
mod schedule;
mod segment;

pub use charging::plan_charging;
pub use report::{PlanMeta, Report, StopReport, Violation, to_plan};
pub(crate) use schedule::Pass;
pub use schedule::{Visit, evaluate, simulate};
pub use segment::{Clamp, Scalar, Seg, Summary};

use crate::instance::Instance;

/// One stop of a route: which event, at which location, charging or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Stop {
    /// Event index into [`Instance::events`].
    pub ev: u32,
    /// Location index into [`Instance::locs`] (one of the event's candidates).
    pub loc: u32,
    /// Charge here (only where the location has a charger).
    pub charge: bool,
}

impl Stop {
    /// A stop without charging.
    pub fn new(ev: usize, loc: usize) -> Stop {
        Stop {
            ev: ev as u32,
            loc: loc as u32,
            charge: false,
        }
    }
}

/// Penalty per minute of time warp in [`Cost::penalised`].
pub const PENALTY_PER_LATE_MIN: f64 = 1.0;
/// Penalty per km below the reserve.
pub const PENALTY_PER_SHORT_KM: f64 = 1.0;
/// Penalty per broken rule (order of fixed events or separators, charging without a charger).
pub const PENALTY_PER_BREAK: f64 = 100.0;

/// Tolerance for range comparisons, km.
pub const KM_EPS: f64 = 1e-9;

/// The evaluation of one route.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cost {
    /// D: driven km.
    pub distance_km: f64,
    /// T: Σ over days of (closing arrival − reference start), seconds.
    pub day_s: i64,
    /// K: range on arrival at the end, km.
    pub end_range_km: f64,
    /// S: charging sessions.
    pub charges: u32,
    /// M: what the charging sessions cost, currency units.
    pub money: f64,
    /// Total lateness, seconds (time warp).
    pub late_s: i64,
    /// Total shortfall below the reserve, km.
    pub short_km: f64,
    /// Broken rules: order of fixed events or separators, charging without a charger, wrong location.
    pub breaks: u32,
    /// f of DESIGN §5.
    pub objective: f64,
}

impl Cost {
    /// True when no constraint is violated.
    pub fn feasible(&self) -> bool {
        self.late_s == 0 && self.short_km <= KM_EPS && self.breaks == 0
    }

    /// f plus penalties for violations: what the search minimises.
    pub fn penalised(&self) -> f64 {
        self.objective
            + PENALTY_PER_LATE_MIN * self.late_s as f64 / 60.0
            + PENALTY_PER_SHORT_KM * self.short_km
            + PENALTY_PER_BREAK * f64::from(self.breaks)
    }

    /// T in minutes.
    pub fn day_minutes(&self) -> f64 {
        self.day_s as f64 / 60.0
    }
}

/// f of DESIGN §5 from the components of `c` (its `objective` is not read),
/// with the money term w_m·M/N_M of docs/normalisers.md.
pub fn objective(inst: &Instance, c: &Cost) -> f64 {
    let w = &inst.weights;
    let money = if w.cost > 0.0 {
        w.cost * c.money / inst.norm.money
    } else {
        0.0
    };
    w.distance * c.distance_km / inst.norm.distance_km
        + w.time * (c.day_s as f64 / 60.0) / inst.norm.day_minutes
        + w.charge * (inst.kmax - c.end_range_km) / (inst.kmax - inst.kmin)
        + w.epsilon * f64::from(c.charges)
        + money
}

#[cfg(test)]
mod tests;
