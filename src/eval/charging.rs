//! The greedy charging planner of DESIGN §6: for a fixed visit order, pick
//! where to charge.
//!
//! 1. Make the route safe: while the range falls short somewhere, charge at
//!    the stop before the first shortfall with the most range gained per
//!    minute lost (walking both ways, +1 min so that a private charger does
//!    not divide by zero).
//! 2. Only when w_c > 0: try further stops in the same ranking, each only if
//!    it could add at least 10 % of the capacity, and keep those that lower
//!    the penalised cost. With w_c = 0 only the minimum is scheduled.
//! 3. Drop every stop whose removal does not make the cost worse (the ε per
//!    session breaks ties).

use super::{Cost, KM_EPS, Stop, Visit, evaluate, simulate};
use crate::instance::{Instance, Secs};

/// An extra stop must be able to add this share of the capacity (DESIGN §6).
pub const MIN_EXTRA_SHARE: f64 = 0.10;

/// What the planner needs of one stop's schedule without charging there:
/// seconds from arrival to departure and the range on arrival.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Seen {
    pub stay_s: Secs,
    pub range_km: f64,
}

impl From<&Visit> for Seen {
    fn from(v: &Visit) -> Seen {
        Seen {
            stay_s: v.depart - v.arrive,
            range_km: v.range_km,
        }
    }
}

/// Range a stop could gain and the seconds it costs, from a schedule without
/// charging there.
fn estimate(inst: &Instance, s: &Stop, v: Seen) -> (f64, f64) {
    let l = s.loc as usize;
    let walk = inst.walk_s[l];
    let gain = inst.gain(l, v.range_km.max(inst.kmin), v.stay_s + 2 * walk);
    (gain, (2 * walk + 60) as f64)
}

/// Step 1's choice: among the stops before `upto` not yet tried, the one
/// that gains the most range per second lost.
pub(crate) fn best_before(
    inst: &Instance,
    route: &[Stop],
    tried: &[bool],
    upto: usize,
    seen: impl Fn(usize) -> Seen,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for j in 0..upto.min(route.len()) {
        let s = &route[j];
        if s.charge || tried[j] || !inst.can_charge(s.loc as usize) {
            continue;
        }
        let (gain, lost) = estimate(inst, s, seen(j));
        let ratio = gain / lost;
        if gain > KM_EPS && best.is_none_or(|(_, r)| ratio > r) {
            best = Some((j, ratio));
        }
    }
    best.map(|b| b.0)
}

/// Step 2's candidates, best first: stops not charging that could add at
/// least [`MIN_EXTRA_SHARE`] of the capacity.
pub(crate) fn extra_ranking(
    inst: &Instance,
    route: &[Stop],
    seen: impl Fn(usize) -> Seen,
) -> Vec<usize> {
    let mut ranked: Vec<(usize, f64)> = route
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.charge && inst.can_charge(s.loc as usize))
        .filter_map(|(j, s)| {
            let (gain, lost) = estimate(inst, s, seen(j));
            (gain >= MIN_EXTRA_SHARE * inst.kmax).then_some((j, gain / lost))
        })
        .collect();
    ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    ranked.into_iter().map(|r| r.0).collect()
}

/// What the greedy planner needs to judge charge flags on one route: the
/// plain evaluator here, BFD's incremental cache in `solve::bfd::fast`.
/// The rules themselves live once, in [`greedy`].
pub(crate) trait Judge {
    /// Evaluates `route` as it is (all flags off) and remembers its schedule.
    fn start(&mut self, inst: &Instance, route: &[Stop]) -> Cost;
    /// The schedule of stop `j` of the route last accepted.
    fn seen(&self, j: usize) -> Seen;
    /// The first stop at or after `from` that arrives short of the reserve
    /// (`route.len()` when none).
    fn first_short(&self, from: usize, n: usize) -> usize;
    /// The cost of `route` (whose flag at `j` was just flipped); `other`
    /// is the cost it is compared with (a judge may confirm close calls).
    fn judge(&mut self, inst: &Instance, route: &[Stop], j: usize, other: f64) -> Cost;
    /// The exact cost of `route`.
    fn exact(&mut self, inst: &Instance, route: &[Stop]) -> Cost {
        evaluate(inst, route)
    }
    /// Keeps the flip at `j` (of cost `cost`); `fresh` asks for the
    /// schedule to be updated too (step 1 reads it again).
    fn accept(
        &mut self,
        inst: &Instance,
        route: &[Stop],
        j: usize,
        cost: Cost,
        fresh: bool,
    ) -> Cost;
}

/// The greedy rule of the module docs on top of any [`Judge`].
pub(crate) fn greedy<J: Judge>(inst: &Instance, route: &mut [Stop], judge: &mut J) -> Cost {
    for s in route.iter_mut() {
        s.charge = false;
    }
    let n = route.len();
    let mut cost = judge.start(inst, route);
    let mut tried = vec![false; n];
    // A flag set at j changes nothing before j, and j is before the first
    // shortfall: the search for the next one starts at j.
    let mut scan_from = 0;

    while cost.short_km > KM_EPS {
        let upto = judge.first_short(scan_from, n).min(n);
        let Some(j) = best_before(inst, route, &tried, upto, |j| judge.seen(j)) else {
            break;
        };
        tried[j] = true;
        route[j].charge = true;
        let mut next = judge.judge(inst, route, j, cost.penalised());
        // The shortfall test is confirmed exactly when it is close.
        if (next.short_km - (cost.short_km - KM_EPS)).abs() <= 1e-6 {
            next = judge.exact(inst, route);
        }
        if next.short_km < cost.short_km - KM_EPS && next.penalised() < cost.penalised() {
            cost = judge.accept(inst, route, j, next, true);
            scan_from = j;
        } else {
            route[j].charge = false;
        }
    }

    if inst.weights.charge > 0.0 {
        for j in extra_ranking(inst, route, |j| judge.seen(j)) {
            route[j].charge = true;
            let next = judge.judge(inst, route, j, cost.penalised() - 1e-12);
            if next.penalised() < cost.penalised() - 1e-12 {
                cost = judge.accept(inst, route, j, next, false);
            } else {
                route[j].charge = false;
            }
        }
    }

    for j in 0..n {
        if route[j].charge {
            route[j].charge = false;
            let next = judge.judge(inst, route, j, cost.penalised());
            if next.penalised() <= cost.penalised() {
                cost = judge.accept(inst, route, j, next, false);
            } else {
                route[j].charge = true;
            }
        }
    }
    cost
}

/// The plain judge: every flag by a full evaluation.
struct Plain<'a> {
    scratch: &'a mut Vec<Visit>,
}

impl Judge for Plain<'_> {
    fn start(&mut self, inst: &Instance, route: &[Stop]) -> Cost {
        simulate(inst, route, self.scratch)
    }

    fn seen(&self, j: usize) -> Seen {
        (&self.scratch[j]).into()
    }

    fn first_short(&self, from: usize, n: usize) -> usize {
        from + self.scratch[from..n.min(self.scratch.len())]
            .iter()
            .position(|v| v.short_km > KM_EPS)
            .unwrap_or(n - from)
    }

    fn judge(&mut self, inst: &Instance, route: &[Stop], _: usize, _: f64) -> Cost {
        evaluate(inst, route)
    }

    fn accept(&mut self, inst: &Instance, route: &[Stop], _: usize, c: Cost, fresh: bool) -> Cost {
        if fresh {
            simulate(inst, route, self.scratch)
        } else {
            c
        }
    }
}

/// Sets the charge flags of `route` by the greedy rule and returns its cost.
/// `scratch` is reused between calls to avoid allocation.
pub fn plan_charging(inst: &Instance, route: &mut [Stop], scratch: &mut Vec<Visit>) -> Cost {
    greedy(inst, route, &mut Plain { scratch })
}
