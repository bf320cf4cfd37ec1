//! Ant colony optimisation (DESIGN §6, the paper's ACO).
//!
//! - Nodes: the start and every (event, candidate) pair; pheromone τ on
//!   every ordered pair of nodes.
//! - Each ant builds a visit order from the start: the next node is drawn
//!   with probability ∝ τ^α · η^β among the unvisited events' candidates
//!   that are on time and still let the car reach the next fixed event or
//!   separator on time (the next one in the forced order is always among
//!   them, so the fixed order holds by construction); when none is, the next
//!   fixed event or separator is taken. η = 1 / (w_d · km / N_D + w_t ·
//!   (drive + wait) minutes / N_T + δ): the inverse of the combined
//!   distance/time cost of the step, with δ = [`ETA_FLOOR`]. With a
//!   candidate list ([`AcoParams::candidates`] = k) only the k cheapest
//!   flexible steps are drawn from (and the next fixed event).
//! - Charging of each ant's order is planned by the greedy planner.
//! - Goodness g(s) = 1 / (f(s) − o), f the penalised cost and o the part of
//!   f that the lower bounds fix (w_d·LB_D/N_D + w_t·LB_T/N_T; the paper's
//!   objective has no such part), or 1 / f(s) ([`AcoParams::net`] off).
//! - Reinforcement ([`Deposit`]): the paper's Ant System with elitist
//!   reinforcement (every ant deposits g(s), the best plan so far g(best)
//!   once more); the iteration's best and the best so far; or MAX–MIN
//!   (the iteration's best, every [`MMAS_BEST_EVERY`]th iteration the best
//!   so far, τ within [τ_min, τ_max], τ₀ = τ_max). Evaporation τ ← (1 − ρ) τ
//!   first, on every pair.
//! - Presets: [`AcoParams::paper`] (Ant System with elitist reinforcement,
//!   α = 1, β = 2, ρ = 0.01, 10 ants, no local search) and
//!   [`AcoParams::default`] (what measured best at the paper's budget, see
//!   docs/heuristics.md).
//! - Local search (not in the paper, on by default): a best-improvement
//!   descent with the tabu search's moves on each iteration's best ant, at
//!   most [`AcoParams::local_search`] steps, before it reinforces.

mod build;
mod pheromone;

use self::pheromone::Trails;
use super::moves::{Search, block, insert, settle, swap};
use super::{Context, ProgressEvent, Solution, Solver, bfd};
use super::{Tracker, better};
use crate::eval::{Cost, Stop, plan_charging};
use crate::instance::Instance;

/// δ in η: keeps zero-cost steps (same location) from dominating infinitely.
pub const ETA_FLOOR: f64 = 1e-3;

/// MAX–MIN: the best plan so far reinforces every this many iterations
/// (the iteration's best the others).
pub const MMAS_BEST_EVERY: u64 = 5;

/// Descent steps on each iteration's best ant in [`AcoParams::default`].
pub const DEFAULT_DESCENT: usize = 10;

/// How the ants reinforce the trails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deposit {
    /// Ant System with elitist reinforcement (the paper's): every ant of
    /// the iteration, and the best plan so far once more.
    Elitist,
    /// The iteration's best ant and the best plan so far.
    Best,
    /// MAX–MIN ant system: one plan per iteration, τ kept within bounds.
    MaxMin,
}

/// Parameters of the ant colony.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcoParams {
    /// Weight of the pheromone, α.
    pub alpha: f64,
    /// Weight of the heuristic, β.
    pub beta: f64,
    /// Evaporation rate, ρ.
    pub rho: f64,
    /// Ants per iteration.
    pub ants: usize,
    /// Descent steps on each iteration's best ant (0: none).
    pub local_search: usize,
    /// The reinforcement rule.
    pub deposit: Deposit,
    /// g(s) = 1 / (f(s) − o) (the paper's objective) instead of 1 / f(s).
    pub net: bool,
    /// Flexible steps an ant draws from: the k cheapest (0: all).
    pub candidates: usize,
}

impl AcoParams {
    /// The paper's ACO: Ant System with elitist reinforcement, α = 1,
    /// β = 2, ρ = 0.01, 10 ants, no candidate list, no local search.
    pub fn paper() -> AcoParams {
        AcoParams {
            alpha: 1.0,
            beta: 2.0,
            rho: 0.01,
            ants: 10,
            local_search: 0,
            deposit: Deposit::Elitist,
            net: true,
            candidates: 0,
        }
    }
}

impl Default for AcoParams {
    /// What measured best at the paper's 300 iterations (docs/heuristics.md):
    /// the paper's α, β, ρ and colony; the iteration's best and the best so
    /// far reinforce; 10 descent steps on each iteration's best ant.
    fn default() -> Self {
        AcoParams {
            deposit: Deposit::Best,
            local_search: DEFAULT_DESCENT,
            ..AcoParams::paper()
        }
    }
}

/// The ant colony solver.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Aco {
    /// Its parameters.
    pub params: AcoParams,
}

impl Solver for Aco {
    fn name(&self) -> String {
        "aco".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.search(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        self.search(inst, ctx, start)
    }
}

/// The part of f that the lower bounds fix: w_d·LB_D/N_D + w_t·LB_T/N_T.
fn fixed_part(inst: &Instance) -> f64 {
    inst.weights.distance * inst.bounds.distance_km / inst.norm.distance_km
        + inst.weights.time * inst.bounds.day_minutes / inst.norm.day_minutes
}

impl Aco {
    /// Runs the colony; `start` (e.g. the BFD plan) is the first best plan
    /// and sets τ₀.
    fn search(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let p = self.params;
        let offset = if p.net { fixed_part(inst) } else { 0.0 };
        let goodness = |c: &Cost| {
            let f = c.penalised();
            1.0 / (f - offset).max(1e-9 * f.abs().max(1.0))
        };
        let mut rng = ctx.rng.clone();
        let mut scratch = Vec::new();
        let mut route = start;
        let cost = settle(inst, &mut route, &mut scratch);
        let mut tracker = Tracker::new(ctx, route, cost);
        let graph = build::Graph::new(inst);
        let max_min = p.deposit == Deposit::MaxMin;
        let bounds = Trails::max_min(goodness(&cost), p.rho, inst.n());
        let mut trails = Trails::new(
            graph.nodes,
            if max_min { bounds.1 } else { goodness(&cost) },
        );
        if max_min {
            trails.bound(bounds);
        }
        let (mut it, mut stale, mut improved_by_descent) = (0u64, 0u64, 0u64);
        let mut ant = build::Ant::new(inst, &graph);
        let mut walks: Vec<(Vec<Stop>, Cost)> = Vec::with_capacity(p.ants.max(1));
        while !ctx.should_stop(it, stale) {
            it += 1;
            walks.clear();
            let mut best_k = 0;
            for k in 0..p.ants.max(1) {
                let mut r = ant.walk(&trails.tau, &p, &mut rng);
                let c = plan_charging(inst, &mut r, &mut scratch);
                if k > 0 && better(&c, &walks[best_k].1) {
                    best_k = k;
                }
                walks.push((r, c));
            }
            let (mut r, mut c) = walks.swap_remove(best_k);
            if p.local_search > 0 {
                let before = c;
                c = descend(inst, &mut r, c, p.local_search, &mut scratch);
                improved_by_descent += u64::from(better(&c, &before));
            }
            trails.evaporate(p.rho);
            let improved = tracker.offer(ctx, it, &r, &c);
            stale = if improved { 0 } else { stale + 1 };
            let g_best = goodness(&tracker.cost);
            match p.deposit {
                Deposit::Elitist => {
                    for (w, wc) in &walks {
                        trails.deposit(&graph, w, goodness(wc));
                    }
                    trails.deposit(&graph, &r, goodness(&c));
                    trails.deposit(&graph, &tracker.route, g_best);
                }
                Deposit::Best => {
                    trails.deposit(&graph, &r, goodness(&c));
                    trails.deposit(&graph, &tracker.route, g_best);
                }
                Deposit::MaxMin => {
                    if improved {
                        trails.bound(Trails::max_min(g_best, p.rho, inst.n()));
                    }
                    if it % MMAS_BEST_EVERY == 0 {
                        trails.deposit(&graph, &tracker.route, g_best);
                    } else {
                        trails.deposit(&graph, &r, goodness(&c));
                    }
                    trails.clamp();
                }
            }
            tracker.heartbeat(ctx, it, stale);
        }
        let stats = vec![
            ("ants".to_string(), p.ants.to_string()),
            ("nodes".to_string(), graph.nodes.to_string()),
            (
                "improved_by_descent".to_string(),
                improved_by_descent.to_string(),
            ),
            ("best_at".to_string(), tracker.found_at.to_string()),
        ];
        tracker.finish(inst, ctx, self.name(), it, stats)
    }
}

/// Best-improvement descent with the insert, block and swap moves, at most
/// `steps` moves; returns the cost of the (possibly) improved `route`.
pub fn descend(
    inst: &Instance,
    route: &mut Vec<Stop>,
    mut cost: Cost,
    steps: usize,
    scratch: &mut Vec<crate::eval::Visit>,
) -> Cost {
    let mut s = Search::new(inst, route.clone());
    for _ in 0..steps {
        let mut best: Option<(f64, super::moves::Move)> = None;
        let mut offer = |m, v: f64| {
            if best.is_none_or(|(b, _)| v < b) {
                best = Some((v, m));
            }
        };
        insert::scan(&s, &mut offer);
        block::scan(&s, &mut offer);
        swap::scan(&s, &mut offer);
        let Some((v, m)) = best else { break };
        if v >= cost.penalised() - 1e-12 {
            break;
        }
        let mut r = s.apply(&m);
        let c = settle(inst, &mut r, scratch);
        if !better(&c, &cost) {
            break;
        }
        cost = c;
        s.replace(r);
    }
    *route = s.route().to_vec();
    cost
}
