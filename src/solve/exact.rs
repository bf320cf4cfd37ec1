//! The exact solver `--solver exact` (docs/mip.md, "Day routes"): a
//! set-partitioning model over *segment routes* (the week cut by fixed
//! events and separators), whose LP is solved by column generation with
//! labelling over time windows and charging (elementary, or ng-routes),
//! at the root and in a branch-and-price tree (`branch.rs`). Its
//! Lagrangian bound is a lower bound on f that does not split events
//! between days. The plan comes from the warm start, the integer master
//! over the generated routes, whole LP solutions in the tree, then the
//! paper's MIP (`mip`) with the time left, warm-started from the best plan;
//! the bound reported is the better of the two. Every plan is re-scored by
//! the evaluator.
// Index loops over per-node arrays in step read clearer than zips here.
#![allow(clippy::needless_range_loop, clippy::collapsible_if)]

mod branch;
mod cg;
mod column;
mod cuts;
mod enumerate;
mod master;
mod options;
mod pricing;
mod segments;

use std::collections::HashSet;
use std::time::Instant;

pub use branch::solve as branch_and_price;
pub use cg::{CgOptions, CgOutcome, Hot, root};

use super::mip::{Drive, MipOptions, MipStatus, solve_exact, solve_exact_within};
use super::tabu::Tabu;
use super::{Context, Patience, ProgressEvent, Solution, Solver, StopRule, bfd};
use crate::eval::{Cost, Stop, evaluate};
use crate::instance::Instance;

/// Relative gap at which a plan counts as proven (the MIP's).
const PROVEN_GAP: f64 = 1e-6;

/// Seconds left below which the MIP is not started (its preprocessing and
/// root cuts would overrun the limit).
const MIN_MIP_S: f64 = 0.5;

/// Whether a plan costing `cand` replaces the best one (`best`): only a
/// feasible plan does (an integer master over too few routes may score a
/// plan that leaves events out below every true one), when the best is
/// infeasible or dearer.
pub(crate) fn replaces(cand: &Cost, best: &Cost) -> bool {
    cand.feasible() && (!best.feasible() || cand.objective < best.objective)
}

/// True when `bound` proves `objective` optimal.
pub fn proves(objective: f64, bound: f64) -> bool {
    objective - bound <= PROVEN_GAP * objective.abs().max(1e-9)
}

/// Elementary pricing up to this many events (see [`Exact::elementary_max_events`]).
pub const ELEMENTARY_MAX_EVENTS: usize = 64;

/// The exact solver: column generation at the root and in a tree, then the MIP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact {
    /// Limits of the column generation (its deadline is set per solve; its
    /// `threads` 0: one per core).
    pub cg: CgOptions,
    /// Share of the time limit the root's column generation may use.
    pub cg_share: f64,
    /// Share of the time limit the root and the branch-and-price tree may
    /// use together (the MIP gets the rest).
    pub tree_share: f64,
    /// Share of the time limit tabu search improves the warm start first.
    pub tabu_share: f64,
    /// Tabu iterations on the warm start without a time limit.
    pub tabu_iterations: u64,
    /// Pricing is elementary (`cg.ng`) up to this many events and uses
    /// ng-routes of `cg.ng_fallback` events beyond (docs/benchmarks.md,
    /// "Branch-and-price": with unreachable events and the completion bound,
    /// elementary pricing at 45 and 60 events gave a bound on more trips and
    /// a smaller median gap than ng-8; not measured beyond 60).
    pub elementary_max_events: usize,
}

impl Default for Exact {
    fn default() -> Self {
        Exact {
            cg: CgOptions {
                threads: 0,
                ..CgOptions::default()
            },
            cg_share: 0.6,
            tree_share: 0.95,
            tabu_share: 0.1,
            tabu_iterations: 200,
            elementary_max_events: ELEMENTARY_MAX_EVENTS,
        }
    }
}

impl Solver for Exact {
    fn name(&self) -> String {
        "exact".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.improve(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, warm: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let stop = match ctx.time_left() {
            // The warm start only bounds the tree: its search stops once
            // it has stalled (docs/mip.md, "Solver"), whatever the run's
            // own early stop, and the time it leaves goes to the tree.
            Some(l) => StopRule {
                early: Some(Patience::default()),
                ..StopRule::time(l.mul_f64(self.tabu_share.clamp(0.0, 1.0)))
            },
            None => StopRule::iterations(self.tabu_iterations),
        };
        let mut tctx =
            Context::new(stop, ctx.seed, &super::NoProgress).with_cancel(ctx.cancel.clone());
        let polished = Tabu::default().improve(inst, &mut tctx, warm.clone());
        let mut best = (warm.clone(), evaluate(inst, &warm));
        if polished.cost.feasible()
            && (!best.1.feasible() || polished.cost.objective < best.1.objective)
        {
            best = (polished.route, polished.cost);
        }
        let warm = best.0.clone();
        let new_best = |ctx: &Context, route: &[Stop], objective: f64| {
            ctx.progress.report(ProgressEvent::NewBest {
                iteration: 0,
                objective,
                feasible: true,
                elapsed_s: ctx.elapsed_s(),
                route: Some(route.to_vec()),
            });
        };
        if best.1.feasible() {
            new_best(ctx, &best.0, best.1.objective);
        }
        ctx.progress.report(ProgressEvent::Phase {
            name: "exact: column generation".into(),
        });
        let mut opts = self.cg;
        if opts.threads == 0 {
            opts.threads = std::thread::available_parallelism().map_or(1, usize::from);
        }
        if inst.n() > self.elementary_max_events && opts.ng_fallback > 0 {
            opts.ng = opts.ng.min(opts.ng_fallback);
        }
        let share = |x: f64| {
            ctx.time_left()
                .map(|l| Instant::now() + l.mul_f64(x.clamp(0.0, 1.0)))
        };
        opts.deadline = share(self.cg_share);
        opts.tree_deadline = share(self.tree_share.max(self.cg_share));
        let upper = best.1.feasible().then_some(best.1.objective);
        let cg = branch::solve(inst, &warm, upper, &opts, &ctx.cancel);
        if let Some((route, cost)) = &cg.plan {
            if replaces(cost, &best.1) {
                best = (route.clone(), *cost);
                new_best(ctx, route, cost.objective);
            }
        }
        let mut stats = cg_stats(&cg);
        let mut bound = cg.bound;
        if let Some(b) = bound {
            ctx.progress.report(ProgressEvent::Bound {
                bound: b,
                elapsed_s: ctx.elapsed_s(),
            });
        }
        let proven = |bound: Option<f64>, best: &(Vec<Stop>, crate::eval::Cost)| {
            best.1.feasible() && bound.is_some_and(|b| proves(best.1.objective, b))
        };
        let mut iterations = cg.rounds as u64;
        let mut optimal = proven(bound, &best);
        let time_left = ctx.time_left().is_none_or(|l| l.as_secs_f64() > MIN_MIP_S);
        if !optimal && !ctx.cancelled() && time_left {
            ctx.progress.report(ProgressEvent::Phase {
                name: "exact: mip".into(),
            });
            let mopts = MipOptions::from_context(ctx);
            let out = match &cg.allowed {
                Some(nodes) => {
                    let (nodes, banned) = with_route(inst, nodes.clone(), &cg.banned, &best.0);
                    let arcs: usize = banned.iter().map(HashSet::len).sum();
                    let kept = format!("{}; {arcs} drives left out", kept_share(inst, &nodes));
                    stats.push(("mip_nodes_kept".into(), kept));
                    solve_exact_within(inst, Some(&best.0), nodes, banned, &mopts, ctx)
                }
                None => solve_exact(inst, Some(&best.0), &mopts, ctx),
            };
            if let (Some(r), Some(c)) = (&out.route, out.cost) {
                if replaces(&c, &best.1) {
                    best = (r.clone(), c);
                }
            }
            if matches!(out.status, MipStatus::Optimal | MipStatus::Feasible) {
                bound = match (bound, out.bound) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                };
            }
            optimal = (out.status == MipStatus::Optimal && ctx.stop.early.is_none())
                || proven(bound, &best);
            iterations += out.nodes;
            stats.extend(
                out.stats()
                    .into_iter()
                    .map(|(k, v)| (format!("mip_{k}"), v)),
            );
        }
        ctx.progress.report(ProgressEvent::Finished);
        let bound = bound
            .filter(|_| best.1.feasible())
            .map(|b| b.min(best.1.objective));
        stats.insert(
            0,
            (
                "status".into(),
                if optimal {
                    "optimal"
                } else {
                    "feasible at limit"
                }
                .into(),
            ),
        );
        if let Some(b) = bound {
            stats.push(("bound".into(), format!("{b:.9}")));
        }
        Solution {
            route: best.0,
            cost: best.1,
            optimal: optimal && best.1.feasible(),
            bound,
            iterations,
            solver: self.name(),
            stats,
        }
    }
}

/// `f` of each of `items`, side by side: one thread each (the first on
/// this one), the results in the order of `items`. A panic in one is
/// raised again here.
pub(crate) fn side_by_side<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let Some((first, rest)) = items.split_first() else {
        return Vec::new();
    };
    if rest.is_empty() {
        return vec![f(first)];
    }
    std::thread::scope(|sc| {
        let f = &f;
        let others: Vec<_> = rest.iter().map(|x| sc.spawn(move || f(x))).collect();
        let mut out = vec![f(first)];
        for h in others {
            out.push(h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        }
        out
    })
}

/// The restriction of the MIP: per segment, the flexible nodes allowed and
/// the drives between them left out, with the nodes and drives `route`
/// uses put back, so that it stays a plan of the restricted MIP.
fn with_route(
    inst: &Instance,
    mut nodes: Vec<Vec<(usize, usize)>>,
    banned: &[Vec<Drive>],
    route: &[Stop],
) -> (Vec<Vec<(usize, usize)>>, Vec<Banned>) {
    let mut out: Vec<Banned> = banned.iter().map(|v| v.iter().copied().collect()).collect();
    let (mut s, mut prev) = (0, None);
    for st in route {
        let (e, l) = (st.ev as usize, st.loc as usize);
        if inst.skeleton.contains(&e) {
            (s, prev) = (s + 1, None);
            continue;
        }
        if let Some(v) = nodes.get_mut(s) {
            if !v.contains(&(e, l)) {
                v.push((e, l));
            }
        }
        if let (Some(p), Some(b)) = (prev, out.get_mut(s)) {
            b.remove(&(p, (e, l)));
        }
        prev = Some((e, l));
    }
    (nodes, out)
}

/// Drives between two flexible nodes of one segment.
type Banned = HashSet<Drive>;

/// "kept / all" flexible (event, location, segment) nodes.
fn kept_share(inst: &Instance, nodes: &[Vec<(usize, usize)>]) -> String {
    let flex = inst
        .windows
        .iter()
        .enumerate()
        .filter(|(e, _)| !inst.skeleton.contains(e))
        .map(|(e, _)| inst.events[e].cands.len())
        .sum::<usize>();
    let kept: usize = nodes.iter().map(Vec::len).sum();
    format!("{kept} of {}", flex * nodes.len())
}

/// The column generation's statistics.
fn cg_stats(cg: &CgOutcome) -> Vec<(String, String)> {
    let mut s = vec![
        ("cg_rounds".to_string(), cg.rounds.to_string()),
        ("cg_columns".to_string(), cg.columns.to_string()),
        ("cg_labels".to_string(), cg.labels.to_string()),
        ("cg_converged".to_string(), cg.converged.to_string()),
        ("cg_enumerated".to_string(), cg.enumerated.to_string()),
        ("cg_cuts".to_string(), cg.cuts.to_string()),
        (
            "bp_nodes".to_string(),
            format!(
                "{} solved, {} open, {} listed",
                cg.tree.0, cg.tree.1, cg.listed_parts
            ),
        ),
        (
            "cg_secs".to_string(),
            format!(
                "lp {:.2} pricing {:.2} listing {:.2} integer {:.2}",
                cg.secs[0], cg.secs[1], cg.secs[2], cg.secs[3]
            ),
        ),
    ];
    if let Some(b) = cg.bound {
        s.push(("cg_bound".into(), format!("{b:.9}")));
    }
    if let Some(v) = cg.warm_master {
        s.push(("cg_warm_master".into(), format!("{v:.9}")));
    }
    if let Some(v) = cg.lp {
        s.push(("cg_lp".into(), format!("{v:.9}")));
    }
    if let Some(n) = &cg.note {
        s.push(("cg_note".into(), n.clone()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_feasible_plan_replaces_the_best() {
        let cost = |objective: f64, breaks: u32| Cost {
            objective,
            breaks,
            ..Cost::default()
        };
        let (good, worse, broken) = (cost(1.3, 0), cost(1.4, 0), cost(1.2, 1));
        assert!(replaces(&good, &worse));
        assert!(!replaces(&worse, &good));
        assert!(
            !replaces(&broken, &good),
            "an infeasible plan scoring lower"
        );
        assert!(
            replaces(&worse, &broken),
            "any feasible plan over an infeasible one"
        );
        assert!(!replaces(&broken, &cost(1.5, 2)));
    }
}
