//! Best-Fit-Decreasing (DESIGN §6): the time-fixed events (fixed events and
//! separators) in their forced order form the skeleton; the flexible events,
//! longest first, are each inserted at the position and candidate that give
//! the lowest penalised cost; the greedy charging planner re-plans charging
//! after every insertion. It is the start of TS and ALNS and the reference
//! plan of the normalisers.
//!
//! When the result is infeasible (a greedy early insertion can leave no room
//! for a later one), a deterministic *relocate descent* follows: each event
//! in turn is taken out and put back at its best position and candidate,
//! kept when the penalised cost drops, until a sweep changes nothing or the
//! plan is feasible; then charging sessions are moved, and two events near
//! the first late stop are relocated together; if that fails too, the
//! whole insertion is run again with the tightest windows first. A feasible
//! BFD plan is returned untouched.
//!
//! Every candidate position is judged by the exact incremental evaluation
//! of [`fast`] (the forward pass resumed just before the change and stopped
//! where the clock agrees again), and charging is re-planned with its copy of
//! the greedy planner, so BFD is about O(n² · stops per day) rather than
//! O(n³) and plans 2,000 events in seconds (docs/benchmarks.md, "Scale").

pub mod fast;

use super::{Context, ProgressEvent, Solution, Solver, better};
use crate::eval::{Cost, Stop, evaluate};
use crate::instance::{Instance, Kind};
use fast::{Cache, plan_charging};

/// The BFD solver.
#[derive(Debug, Default, Clone, Copy)]
pub struct Bfd;

impl Solver for Bfd {
    fn name(&self) -> String {
        "bfd".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.report(inst, ctx, bfd_route(inst))
    }

    /// The BFD plan, or `start` when that is better.
    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        let route = bfd_route(inst);
        let kept = if better(&evaluate(inst, &start), &evaluate(inst, &route)) {
            start
        } else {
            route
        };
        self.report(inst, ctx, kept)
    }
}

impl Bfd {
    /// Reports `route` as the one plan found and returns it.
    fn report(&self, inst: &Instance, ctx: &mut Context, route: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let cost = evaluate(inst, &route);
        ctx.progress.report(ProgressEvent::NewBest {
            iteration: 1,
            objective: cost.objective,
            feasible: cost.feasible(),
            elapsed_s: ctx.elapsed_s(),
            route: Some(route.clone()),
        });
        ctx.progress.report(ProgressEvent::Finished);
        Solution {
            route,
            cost,
            optimal: false,
            bound: None,
            iterations: 1,
            solver: self.name(),
            stats: vec![],
        }
    }
}

/// At most this many relocate sweeps repair an infeasible BFD plan.
pub const REPAIR_SWEEPS: usize = 20;

/// Two penalised costs of insertions closer than this (relative) are
/// compared by `evaluate`.
const TIE_REL: f64 = 1e-9;

/// Inserts `ev` at the best position and candidate of `route` (charge flags
/// of the other stops kept, none at the new stop); returns the cost.
pub fn best_insertion(inst: &Instance, route: &mut Vec<Stop>, ev: usize) -> Cost {
    best_insertion_at(inst, route, ev).0
}

/// [`best_insertion`], also returning the position used.
pub fn best_insertion_at(inst: &Instance, route: &mut Vec<Stop>, ev: usize) -> (Cost, usize) {
    let cache = Cache::new(inst, route);
    let pos = insert_best(inst, route, &cache, ev);
    (evaluate(inst, route), pos)
}

/// The penalised cost of `route` with `s` inserted at `pos`, by `evaluate`.
fn exact_with(inst: &Instance, route: &mut Vec<Stop>, pos: usize, s: Stop) -> f64 {
    route.insert(pos, s);
    let c = evaluate(inst, route).penalised();
    route.remove(pos);
    c
}

/// Inserts `ev` at the position and candidate of least penalised cost (the
/// first one on ties), judged with `cache` (built for `route`); returns the
/// position.
fn insert_best(inst: &Instance, route: &mut Vec<Stop>, cache: &Cache, ev: usize) -> usize {
    // (penalised cost, exact?, position, stop)
    let mut best: Option<(f64, bool, usize, Stop)> = None;
    let floor = fast::objective_floor(inst);
    for &loc in &inst.events[ev].cands {
        let s = Stop::new(ev, loc);
        for pos in 0..=route.len() {
            if let Some((b, ..)) = best {
                // Later positions only start later: none can win once this one cannot.
                if cache.insertion_floor(inst, pos, ev, floor) > b + TIE_REL * b.abs().max(1.0) {
                    break;
                }
            }
            let c = cache.eval_with(inst, route, pos, &[s], pos).penalised();
            let Some((b, exact, bpos, bs)) = best else {
                best = Some((c, false, pos, s));
                continue;
            };
            let band = TIE_REL * b.abs().max(1.0);
            if c < b - band {
                best = Some((c, false, pos, s));
            } else if c < b + band {
                // Too close to tell by the incremental sums: as `evaluate` says.
                let b = if exact {
                    b
                } else {
                    exact_with(inst, route, bpos, bs)
                };
                let c = exact_with(inst, route, pos, s);
                best = Some(if c < b {
                    (c, true, pos, s)
                } else {
                    (b, true, bpos, bs)
                });
            }
        }
    }
    let (pos, s) = best.map_or(
        (route.len(), Stop::new(ev, inst.events[ev].cands[0])),
        |b| (b.2, b.3),
    );
    route.insert(pos, s);
    pos
}

/// The relocate descent that repairs an infeasible plan (see the module docs).
fn repair(inst: &Instance, route: &mut Vec<Stop>, cache: &mut Cache) {
    let mut cost = plan_charging(inst, route, cache);
    for _ in 0..REPAIR_SWEEPS {
        if cost.feasible() {
            return;
        }
        let mut improved = false;
        for ev in 0..inst.n() {
            let Some(i) = route.iter().position(|s| s.ev as usize == ev) else {
                continue;
            };
            let kept = route.remove(i);
            cache.build(inst, route);
            let pos = insert_best(inst, route, cache, ev);
            let next = plan_charging(inst, route, cache);
            if next.penalised() < cost.penalised() - 1e-9 {
                cost = next;
                improved = true;
            } else {
                route.remove(pos);
                route.insert(i, kept);
                cost = plan_charging(inst, route, cache);
            }
        }
        if !improved {
            return;
        }
    }
}

/// The BFD route with charging planned. If the paper's order (longest
/// first) leaves the plan infeasible even after the repair, the flexible
/// events are inserted again tightest window first, and the less penalised
/// plan is returned.
pub fn bfd_route(inst: &Instance) -> Vec<Stop> {
    let mut flexible: Vec<usize> = (0..inst.n())
        .filter(|&i| inst.windows[i].kind == Kind::Flexible)
        .collect();
    flexible.sort_by_key(|&i| (std::cmp::Reverse(inst.windows[i].dur), i));
    // A repair cannot make a trip on time that provably cannot be; on the
    // largest trips its descent would take minutes (docs/benchmarks.md, "Scale").
    let repairable = !super::diagnose::proven_late(inst);
    let route = insert_all(inst, &flexible, repairable);
    let cost = evaluate(inst, &route);
    if cost.feasible() {
        return route;
    }
    flexible.sort_by_key(|&i| {
        let w = &inst.windows[i];
        (w.close.saturating_sub(w.open), std::cmp::Reverse(w.dur), i)
    });
    let other = insert_all(inst, &flexible, repairable);
    if evaluate(inst, &other).penalised() < cost.penalised() {
        other
    } else {
        route
    }
}

/// The skeleton, then the flexible events in the given order, each at its
/// best position; repaired when infeasible.
fn insert_all(inst: &Instance, flexible: &[usize], repairable: bool) -> Vec<Stop> {
    let mut route: Vec<Stop> = Vec::with_capacity(inst.n());
    let mut cache = Cache::default();
    // The skeleton, each event at its best candidate given what came before.
    for &i in &inst.skeleton {
        if inst.events[i].cands.len() > 1 {
            cache.build(inst, &route);
        }
        let mut best: Option<(f64, usize)> = None;
        for &loc in &inst.events[i].cands {
            let s = Stop::new(i, loc);
            // Appending: the incremental pass is the forward pass itself.
            let c = if inst.events[i].cands.len() > 1 {
                let n = route.len();
                cache.eval_with(inst, &route, n, &[s], n).penalised()
            } else {
                0.0
            };
            if best.is_none_or(|(b, _)| c < b) {
                best = Some((c, loc));
            }
        }
        if let Some((_, loc)) = best {
            route.push(Stop::new(i, loc));
        }
    }
    plan_charging(inst, &mut route, &mut cache);
    for &ev in flexible {
        insert_best(inst, &mut route, &cache, ev);
        plan_charging(inst, &mut route, &mut cache);
    }
    if !cache.cost.feasible() && repairable {
        repair(inst, &mut route, &mut cache);
        if !evaluate(inst, &route).feasible() {
            cache.build(inst, &route);
            move_charges(inst, &mut route, &mut cache);
        }
        if !evaluate(inst, &route).feasible() {
            relocate_pairs(inst, &mut route, &mut cache);
        }
    }
    route
}

/// Stops before the first late stop whose event [`relocate_pairs`] moves.
pub const PAIR_BEFORE: usize = 8;
/// Stops around the first late stop whose event it moves as the second.
pub const PAIR_AROUND: usize = 15;
/// At most this many rounds of [`relocate_pairs`] (each tries up to
/// 2 · 8 · 30 pairs; a bound on the time a hopeless large trip costs).
pub const PAIR_SWEEPS: usize = 4;

/// The repair step after [`move_charges`]: when the route is still late
/// somewhere, two events near the first late stop (one of the
/// [`PAIR_BEFORE`] stops before it, one within [`PAIR_AROUND`] of it) are
/// taken out together and put back at their best positions, in both orders;
/// the best result is kept when the penalised cost drops, for at most
/// [`PAIR_SWEEPS`] rounds. One event moved at a time (the relocate descent) cannot free a
/// time window whose only other slot the second event holds.
fn relocate_pairs(inst: &Instance, route: &mut Vec<Stop>, cache: &mut Cache) {
    let movable = |s: &Stop| {
        let ev = s.ev as usize;
        inst.windows[ev].kind == Kind::Flexible
    };
    let mut visits = Vec::with_capacity(route.len() + 1);
    for _ in 0..PAIR_SWEEPS {
        let cost = crate::eval::simulate(inst, route, &mut visits);
        let Some(late) = visits.iter().position(|v| v.late_s > 0) else {
            return;
        };
        let mut best: Option<(f64, Vec<Stop>)> = None;
        let firsts = late.saturating_sub(PAIR_BEFORE)..late.min(route.len());
        let seconds = late.saturating_sub(PAIR_AROUND)..(late + PAIR_AROUND).min(route.len());
        for i in firsts.clone().filter(|&i| movable(&route[i])) {
            // A pair both of whose stops are among the firsts is tried once.
            let seen = |j: usize| j < i && firsts.contains(&j);
            for j in seconds
                .clone()
                .filter(|&j| j != i && !seen(j) && movable(&route[j]))
            {
                let (e1, e2) = (route[i].ev as usize, route[j].ev as usize);
                for (a, b) in [(e1, e2), (e2, e1)] {
                    let mut trial: Vec<Stop> = route
                        .iter()
                        .copied()
                        .filter(|s| s.ev as usize != e1 && s.ev as usize != e2)
                        .collect();
                    cache.build(inst, &trial);
                    insert_best(inst, &mut trial, cache, a);
                    cache.build(inst, &trial);
                    insert_best(inst, &mut trial, cache, b);
                    let c = plan_charging(inst, &mut trial, cache).penalised();
                    if c < cost.penalised() - 1e-9 && best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                        best = Some((c, trial));
                    }
                }
            }
        }
        let Some((_, better)) = best else { return };
        *route = better;
    }
}

/// A charge is moved at most this many stops away in [`move_charges`].
pub const CHARGE_MOVE_SPAN: usize = 30;

/// The last repair step: move a charging session from one stop to another
/// (at most [`CHARGE_MOVE_SPAN`] stops away), kept when the penalised cost
/// drops, until nothing moves. The greedy planner ranks stops by range per
/// minute and may charge just before a fixed event, whose walk then makes
/// it late; moving that session to a stop with slack fixes it, which no
/// relocation of events can. Leaves `cache` built for `route`.
fn move_charges(inst: &Instance, route: &mut [Stop], cache: &mut Cache) {
    let n = route.len();
    let mut head: Vec<Stop> = Vec::with_capacity(CHARGE_MOVE_SPAN + 1);
    for _ in 0..REPAIR_SWEEPS {
        let cost = cache.cost;
        if cost.feasible() {
            return;
        }
        let mut best: Option<(f64, usize, usize)> = None;
        for j in (0..n).filter(|&j| route[j].charge) {
            let lo = j.saturating_sub(CHARGE_MOVE_SPAN);
            let hi = (j + CHARGE_MOVE_SPAN).min(n - 1);
            for k in lo..=hi {
                if route[k].charge || !inst.can_charge(route[k].loc as usize) {
                    continue;
                }
                let (a, b) = (j.min(k), j.max(k));
                head.clear();
                head.extend_from_slice(&route[a..=b]);
                head[j - a].charge = false;
                head[k - a].charge = true;
                let c = cache.eval_with(inst, route, a, &head, b + 1).penalised();
                if c < cost.penalised() - 1e-9 && best.is_none_or(|(bc, ..)| c < bc) {
                    best = Some((c, j, k));
                }
            }
        }
        let Some((_, j, k)) = best else { return };
        route[j].charge = false;
        route[k].charge = true;
        let exact = evaluate(inst, route);
        if exact.penalised() >= cost.penalised() - 1e-9 {
            route[j].charge = true;
            route[k].charge = false;
            return;
        }
        cache.build(inst, route);
    }
}
