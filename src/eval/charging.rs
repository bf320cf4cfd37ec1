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
    let plugged = (v.stay_s + 2 * walk) as f64;
    let gain = (inst.kmax - v.range_km.max(inst.kmin))
        .min(inst.rate[l] * plugged)
        .max(0.0);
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

/// Sets the charge flags of `route` by the greedy rule and returns its cost.
/// `scratch` is reused between calls to avoid allocation.
pub fn plan_charging(inst: &Instance, route: &mut [Stop], scratch: &mut Vec<Visit>) -> Cost {
    for s in route.iter_mut() {
        s.charge = false;
    }
    let mut cost = simulate(inst, route, scratch);
    let mut tried = vec![false; route.len()];

    while cost.short_km > KM_EPS {
        let first_short = scratch
            .iter()
            .position(|v| v.short_km > KM_EPS)
            .unwrap_or(route.len());
        let Some(j) = best_before(inst, route, &tried, first_short, |j| (&scratch[j]).into())
        else {
            break;
        };
        tried[j] = true;
        route[j].charge = true;
        let next = evaluate(inst, route);
        if next.short_km < cost.short_km - KM_EPS && next.penalised() < cost.penalised() {
            cost = simulate(inst, route, scratch);
        } else {
            route[j].charge = false;
        }
    }

    if inst.weights.charge > 0.0 {
        for j in extra_ranking(inst, route, |j| (&scratch[j]).into()) {
            route[j].charge = true;
            let next = evaluate(inst, route);
            if next.penalised() < cost.penalised() - 1e-12 {
                cost = next;
            } else {
                route[j].charge = false;
            }
        }
    }

    for j in 0..route.len() {
        if route[j].charge {
            route[j].charge = false;
            let next = evaluate(inst, route);
            if next.penalised() <= cost.penalised() {
                cost = next;
            } else {
                route[j].charge = true;
            }
        }
    }
    cost
}
