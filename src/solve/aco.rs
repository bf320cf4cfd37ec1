//! Ant colony optimisation (DESIGN §6, the paper's ACO; Ant System with
//! elitist reinforcement).
//!
//! - Nodes: the start and every (event, candidate) pair; pheromone τ on
//!   every ordered pair of nodes, τ₀ = g(BFD plan).
//! - Each ant builds a visit order from the start: the next node is drawn
//!   with probability ∝ τ^α · η^β among the unvisited events' candidates
//!   that are on time and still let the car reach the next fixed event or
//!   separator on time (the next one in the forced order is always among
//!   them, so the fixed order holds by construction); when none is, the next
//!   fixed event or separator is taken. η = 1 / (w_d · km / N_D + w_t ·
//!   (drive + wait) minutes / N_T + δ): the inverse of the combined
//!   distance/time cost of the step, with δ = [`ETA_FLOOR`].
//! - Charging of each ant's order is planned by the greedy planner.
//! - Pheromone: evaporation τ ← (1 − ρ) τ on every pair, then reinforcement
//!   by g(s) = 1 / f(s) on the pairs of the iteration's best and of the best
//!   plan so far (f: the penalised cost).
//! - Defaults α = 1, β = 2, ρ = 0.01, 10 ants: the paper's best.
//! - Optional (off by default, not in the paper): a best-improvement descent
//!   with the tabu search's moves on each iteration's best ant.

mod build;

use super::moves::{Search, block, insert, settle, swap};
use super::{Context, ProgressEvent, Solution, Solver, bfd};
use super::{Tracker, better};
use crate::eval::{Stop, plan_charging};
use crate::instance::Instance;

/// δ in η: keeps zero-cost steps (same location) from dominating infinitely.
pub const ETA_FLOOR: f64 = 1e-3;

/// Parameters of the ant colony.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcoParams {
    /// Weight of the pheromone, α (default 1).
    pub alpha: f64,
    /// Weight of the heuristic, β (default 2).
    pub beta: f64,
    /// Evaporation rate, ρ (default 0.01).
    pub rho: f64,
    /// Ants per iteration (default 10).
    pub ants: usize,
    /// Descent steps on each iteration's best ant (default 0: none).
    pub local_search: usize,
}

impl Default for AcoParams {
    fn default() -> Self {
        AcoParams {
            alpha: 1.0,
            beta: 2.0,
            rho: 0.01,
            ants: 10,
            local_search: 0,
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

/// g(s) = 1 / f(s) on the penalised cost.
fn goodness(penalised: f64) -> f64 {
    1.0 / penalised.max(1e-9)
}

impl Aco {
    /// Runs the colony; `start` (e.g. the BFD plan) is the first best plan
    /// and sets τ₀.
    fn search(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let p = self.params;
        let mut rng = ctx.rng.clone();
        let mut scratch = Vec::new();
        let mut route = start;
        let cost = settle(inst, &mut route, &mut scratch);
        let mut tracker = Tracker::new(ctx, route, cost);
        let graph = build::Graph::new(inst);
        let mut tau = vec![goodness(cost.penalised()); graph.nodes * graph.nodes];
        let (mut it, mut stale, mut improved_by_descent) = (0u64, 0u64, 0u64);
        let mut ant = build::Ant::new(inst, &graph);
        while !ctx.should_stop(it, stale) {
            it += 1;
            let mut iter_best: Option<(Vec<Stop>, crate::eval::Cost)> = None;
            for _ in 0..p.ants.max(1) {
                let mut r = ant.walk(&tau, &p, &mut rng);
                let c = plan_charging(inst, &mut r, &mut scratch);

                if iter_best.as_ref().is_none_or(|(_, b)| better(&c, b)) {
                    iter_best = Some((r, c));
                }
            }
            let Some((mut r, mut c)) = iter_best else {
                break;
            };
            if p.local_search > 0 {
                let before = c;
                c = descend(inst, &mut r, c, p.local_search, &mut scratch);
                improved_by_descent += u64::from(better(&c, &before));
            }
            for t in tau.iter_mut() {
                *t *= 1.0 - p.rho;
            }
            graph.deposit(&mut tau, &r, goodness(c.penalised()));
            if tracker.offer(ctx, it, &r, &c) {
                stale = 0;
            } else {
                stale += 1;
            }
            graph.deposit(&mut tau, &tracker.route, goodness(tracker.cost.penalised()));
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
    mut cost: crate::eval::Cost,
    steps: usize,
    scratch: &mut Vec<crate::eval::Visit>,
) -> crate::eval::Cost {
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
