//! Confirming a move exactly: the evaluator with the kept charge flags, the
//! greedy charging planner when they leave the range short; and the check
//! that a route keeps the fixed order.

use crate::eval::{Cost, KM_EPS, Stop, Visit, evaluate, plan_charging};
use crate::instance::Instance;
use crate::solve::better;

/// The exact cost of `route` with its charge flags; when they leave the
/// range short, also with charging re-planned by the greedy planner, and
/// `route` keeps whichever is cheaper (penalised).
pub fn settle(inst: &Instance, route: &mut Vec<Stop>, scratch: &mut Vec<Visit>) -> Cost {
    let kept = evaluate(inst, route);
    if kept.short_km <= KM_EPS {
        return kept;
    }
    replan(inst, route, kept, scratch)
}

/// Re-plans the charging of `route` by the greedy planner and keeps the
/// result when it is cheaper than `cost` (the route's cost as it is).
pub fn replan(
    inst: &Instance,
    route: &mut Vec<Stop>,
    cost: Cost,
    scratch: &mut Vec<Visit>,
) -> Cost {
    let mut alt = route.clone();
    let planned = plan_charging(inst, &mut alt, scratch);
    if better(&planned, &cost) {
        *route = alt;
        planned
    } else {
        cost
    }
}

/// True when the stops of `route` keep the fixed order: the skeleton
/// events (fixed ones and separators) appear in the instance's forced order.
pub fn keeps_order(inst: &Instance, route: &[Stop]) -> bool {
    let mut rank = vec![usize::MAX; inst.n()];
    for (r, &e) in inst.skeleton.iter().enumerate() {
        rank[e] = r;
    }
    let seen: Vec<usize> = route
        .iter()
        .map(|s| rank[s.ev as usize])
        .filter(|&r| r != usize::MAX)
        .collect();
    seen.windows(2).all(|w| w[0] < w[1])
}
