//! Iterated local search (`--solver ils`), after PyVRP's: a granular local
//! search on penalised time warp, a ruin-and-recreate perturbation, and
//! late-acceptance hill climbing (docs/heuristics.md, "Iterated local search").
//!
//! - Start: the BFD plan ([`Ils::improve`] takes any start), made locally optimal.
//! - Iteration: remove a random flexible stop and up to
//!   [`IlsParams::max_perturb`] − 1 of its granular neighbours, put each back
//!   at its cheapest place (any candidate location of its event), then run
//!   the local search ([`local::descend`]) to a local optimum. Charging is
//!   re-planned by the greedy planner when the kept charge flags leave the
//!   range short. The start is descended once from every stop.
//! - Penalty: time warp costs `lambda` per minute in the search; `lambda`
//!   starts at the cost of ten minutes of driving and adapts so that about
//!   [`IlsParams::target_feasible`] of the local optima are on time (×1.25
//!   when too few are, ×0.85 when too many).
//! - Acceptance: late acceptance (Burke & Bykov 2017) with a history of
//!   [`IlsParams::history`] costs; a candidate is accepted when it beats the
//!   current plan or the one from `history` iterations ago. After
//!   [`IlsParams::restart_after`] iterations without a new best, the search
//!   restarts from the best plan.
//! - The best plan is the best by [`crate::solve::better`] (feasible first,
//!   then f) among the local optima, confirmed by the evaluator.

mod bound;
pub mod granular;
pub mod local;
mod sums;

use rand::Rng;
use rand::seq::{IndexedRandom, SliceRandom};

use super::moves::replan;
use super::{Context, ProgressEvent, Solution, Solver, Tracker, bfd};
use crate::eval::{KM_EPS, Stop, Summary, evaluate};
use crate::instance::Instance;
use local::{LsStats, descend, penalised};
pub use sums::Sums;

/// Parameters of the iterated local search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IlsParams {
    /// Neighbours per event in the granular neighbourhood (default 8).
    pub neighbours: usize,
    /// Most stops removed by one perturbation (default 8; at least 1).
    pub max_perturb: usize,
    /// Late-acceptance history length (default 300).
    pub history: usize,
    /// Share of local optima on time the penalty aims at (default 0.65).
    pub target_feasible: f64,
    /// Restart from the best plan after this many iterations without a new one (default 20,000).
    pub restart_after: u64,
}

impl Default for IlsParams {
    fn default() -> Self {
        IlsParams {
            neighbours: 8,
            max_perturb: 8,
            history: 300,
            target_feasible: 0.65,
            restart_after: 20_000,
        }
    }
}

/// The iterated local search solver.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Ils {
    /// Its parameters.
    pub params: IlsParams,
}

impl Solver for Ils {
    fn name(&self) -> String {
        "ils".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.search(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        self.search(inst, ctx, start)
    }
}

/// The time-warp penalty at the start, in minutes of driving per minute late.
const START_PENALTY: f64 = 10.0;

/// On trips of several days the repair's places are beside this many times
/// the granular neighbours (docs/heuristics.md: at N = 120 q_lb 99.28 →
/// 99.79 %; on one-day TSPTW sets twice the places cost more than they
/// found, Ohlmann-Thomas 0.213 → 0.311 % at 1 s).
const MULTI_DAY_REPAIR: usize = 2;

/// Penalty updates happen after this many local optima.
const PENALTY_WINDOW: u32 = 50;

/// The cost of one minute of driving in f: the start route's f per driven
/// minute (1 when it drives nothing).
fn minute_cost(inst: &Instance, route: &[Stop]) -> f64 {
    let c = evaluate(inst, route);
    let mut at = inst.start_loc;
    let mut secs = 0i64;
    for s in route {
        secs += inst.matrix.secs(at, s.loc as usize);
        at = s.loc as usize;
    }
    secs += inst.matrix.secs(at, inst.end_loc);
    if secs > 0 && c.objective > 0.0 {
        c.objective / (secs as f64 / 60.0)
    } else {
        1.0
    }
}

/// Takes out a random flexible stop and up to `most − 1` of its neighbours
/// and puts each back at its cheapest place under `lambda` among the places
/// next to its `near` neighbours, beside the skeleton and its old place (PyVRP's greedy
/// repair: O(k) places, not O(n)); the events moved and the stops next to
/// their new places.
fn perturb<R: Rng>(
    s: &mut Sums,
    neigh: &[Vec<u32>],
    near: &[Vec<u32>],
    most: usize,
    lambda: f64,
    rng: &mut R,
) -> Vec<u32> {
    let inst = s.inst();
    let Some(seed) = pick_movable(s.route(), neigh, rng) else {
        return Vec::new();
    };
    let count = rng.random_range(1..=most.max(1));
    let mut out: Vec<u32> = std::iter::once(seed)
        .chain(neigh[seed as usize].iter().copied())
        .take(count)
        .collect();
    out.shuffle(rng);
    let mut taken: Vec<(Stop, usize)> = Vec::with_capacity(out.len());
    for &e in &out {
        let p = s.pos(e as usize);
        if p < s.len() {
            taken.push((s.remove(p), p));
        }
    }
    let mut places: Vec<usize> = Vec::new();
    for (old, was) in taken {
        places.clear();
        places.push(was.min(s.len()));
        for &nb in &near[old.ev as usize] {
            let q = s.pos(nb as usize);
            if q < s.len() {
                places.extend([q, q + 1]);
            }
        }
        // Beside the skeleton (fixed events, day separators): the places
        // that move a stop to another day or across a fixed event.
        for (q, st) in s.route().iter().enumerate() {
            if neigh[st.ev as usize].is_empty() {
                places.extend([q, q + 1]);
            }
        }
        places.sort_unstable();
        places.dedup();
        let mut best: Option<(f64, usize, Stop, Summary)> = None;
        // Where f grows with the km only (`km_weight`), a place costs at
        // least f without the time warp plus the km it adds.
        let km_w = local::km_weight(s);
        let now = s.cat(s.prefix(0), s.suffix(0)).cost(inst);
        let base = penalised(&now, lambda) - lambda * now.late_s as f64 / 60.0;
        for &loc in &inst.events[old.ev as usize].cands {
            let stop = Stop {
                loc: loc as u32,
                charge: old.charge && old.loc == loc as u32,
                ..old
            };
            let node = Summary::stop(inst, &stop, 0.0);
            let bound = km_w.filter(|_| node.charges == 0);
            for &p in &places {
                if let (Some(w), Some(b)) = (bound, &best) {
                    let (a, z) = (s.loc(p as isize - 1), s.loc(p as isize));
                    let m = &inst.matrix;
                    let d = m.km(a, loc) + m.km(loc, z) - m.km(a, z);
                    if d >= 0.0 && base + w * d >= b.0 {
                        continue;
                    }
                }
                let whole = s.cat(&s.cat(s.prefix(p), &node), s.suffix(p));
                let v = penalised(&whole.cost(inst), lambda);
                if best.as_ref().is_none_or(|b| v < b.0) {
                    best = Some((v, p, stop, node));
                }
            }
        }
        if let Some((_, p, stop, node)) = best {
            s.insert(p, stop, node);
        }
    }
    let mut moved = out.clone();
    for &e in &out {
        let p = s.pos(e as usize);
        for q in [p.wrapping_sub(1), p + 1] {
            if let Some(st) = s.route().get(q)
                && !moved.contains(&st.ev)
            {
                moved.push(st.ev);
            }
        }
    }
    moved
}

/// A random stop of a flexible event (one with neighbours): a few random
/// draws, then a scan (skeleton-only routes give `None`).
fn pick_movable<R: Rng>(route: &[Stop], neigh: &[Vec<u32>], rng: &mut R) -> Option<u32> {
    if route.is_empty() {
        return None;
    }
    for _ in 0..16 {
        let e = route[rng.random_range(0..route.len())].ev;
        if !neigh[e as usize].is_empty() {
            return Some(e);
        }
    }
    let movable: Vec<u32> = route
        .iter()
        .map(|st| st.ev)
        .filter(|&e| !neigh[e as usize].is_empty())
        .collect();
    movable.choose(rng).copied()
}

impl Ils {
    /// Runs the search from `start` until the context's stop rule.
    fn search(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let p = self.params;
        let mut scratch = Vec::new();
        let mut route = start;
        let cost = super::moves::settle(inst, &mut route, &mut scratch);
        let mut tracker = Tracker::new(ctx, route.clone(), cost);
        let neigh = granular::neighbours(inst, &route, p.neighbours.max(1));
        // Over several days a stop's best place is often beside events
        // further away than its k nearest (in another day): the repair
        // looks beside twice as many there.
        let near = if inst.days > 1 {
            granular::neighbours(inst, &route, MULTI_DAY_REPAIR * p.neighbours.max(1))
        } else {
            neigh.clone()
        };
        let base = minute_cost(inst, &route);
        // Start strict (ten minutes of driving per minute late): from a
        // feasible start the search first shortens the plan on time; the
        // adaptation then loosens or tightens the penalty.
        let mut lambda = START_PENALTY * base;
        let mut stats = LsStats::default();
        let mut sums = Sums::new(inst, route);
        // One pass over every stop (with its cascades), not full passes to a
        // strict local optimum: from a poor start those took the whole budget.
        let all: Vec<u32> = {
            let mut a: Vec<u32> = sums.route().iter().map(|st| st.ev).collect();
            a.shuffle(&mut ctx.rng);
            a
        };
        descend(
            &mut sums,
            &neigh,
            lambda,
            &mut ctx.rng,
            &mut stats,
            Some(&all),
        );
        let (mut current, mut current_cost) = (sums.route().to_vec(), sums.cost());
        if current_cost.short_km > KM_EPS {
            current_cost = replan(inst, &mut current, current_cost, &mut scratch);
        }
        tracker.offer(ctx, 0, &current, &current_cost);
        let mut history: Vec<crate::eval::Cost> = Vec::with_capacity(p.history.max(1));
        let mut slot = 0usize;
        let (mut it, mut stale, mut since_best) = (0u64, 0u64, 0u64);
        let (mut on_time, mut judged_optima) = (0u32, 0u32);
        let (mut accepted, mut restarts, mut replans) = (0u64, 0u64, 0u64);
        while !ctx.should_stop(it, stale) {
            it += 1;
            if since_best >= p.restart_after {
                current = tracker.route.clone();
                current_cost = tracker.cost;
                history.clear();
                since_best = 0;
                restarts += 1;
            }
            if sums.route() != current.as_slice() {
                sums.replace(current.clone());
            }
            let moved = perturb(
                &mut sums,
                &neigh,
                &near,
                p.max_perturb,
                lambda,
                &mut ctx.rng,
            );
            descend(
                &mut sums,
                &neigh,
                lambda,
                &mut ctx.rng,
                &mut stats,
                Some(&moved),
            );
            let mut cand = sums.route().to_vec();
            let mut cost = sums.cost();
            if cost.short_km > KM_EPS {
                cost = replan(inst, &mut cand, cost, &mut scratch);
                replans += 1;
            }
            on_time += u32::from(cost.late_s == 0);
            judged_optima += 1;
            if judged_optima == PENALTY_WINDOW {
                let share = f64::from(on_time) / f64::from(judged_optima);
                if share < p.target_feasible - 0.05 {
                    lambda = (lambda * 1.25).min(base * 1e4);
                } else if share > p.target_feasible + 0.05 {
                    lambda = (lambda * 0.85).max(base * 1e-3);
                }
                (on_time, judged_optima) = (0, 0);
            }
            if tracker.offer(ctx, it, &cand, &cost) {
                stale = 0;
                since_best = 0;
            } else {
                stale += 1;
                since_best += 1;
            }
            let pc = penalised(&cost, lambda);
            let late = if history.len() < p.history.max(1) {
                None
            } else {
                Some(penalised(&history[slot], lambda))
            };
            let cur = penalised(&current_cost, lambda);
            if late.is_none_or(|l| pc < l) || pc < cur {
                current = cand;
                current_cost = cost;
                accepted += 1;
            }
            let cur = penalised(&current_cost, lambda);
            match late {
                None => history.push(current_cost),
                Some(l) => {
                    if cur < l {
                        history[slot] = current_cost;
                    }
                    slot = (slot + 1) % history.len();
                }
            }
            tracker.heartbeat(ctx, it, stale);
        }
        let out = vec![
            ("neighbours".to_string(), p.neighbours.to_string()),
            ("moves_judged".to_string(), stats.judged.to_string()),
            ("moves_applied".to_string(), stats.applied.to_string()),
            ("moves_skipped".to_string(), stats.skipped.to_string()),
            ("accepted".to_string(), accepted.to_string()),
            ("restarts".to_string(), restarts.to_string()),
            ("replans".to_string(), replans.to_string()),
            ("lambda_per_min".to_string(), format!("{lambda:.6}")),
            ("best_at".to_string(), tracker.found_at.to_string()),
        ];
        tracker.finish(inst, ctx, self.name(), it, out)
    }
}

#[cfg(test)]
mod tests;
