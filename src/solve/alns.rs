//! Adaptive large neighbourhood search (DESIGN §6, the paper's ALNS), built
//! as separate parts (STYLE habit 10): destroy and repair operators (one per
//! file), a roulette-wheel selection updated by an [`Outcome`], an
//! acceptance rule and the context's stop rule.
//!
//! - Start: the BFD plan ([`Alns::improve`] takes any start).
//! - Destroy: remove a share of the *removable* events (flexible events and
//!   typed events of any kind), the degree of destruction ([`Dod`]): fixed
//!   (default 0.5, the paper's), increasing over the run, or random per
//!   iteration. Operators: random, worst (largest saving), related (Shaw).
//!   The other stops keep their order, so the fixed order is never broken.
//! - Repair: random (the paper's: each at a random position and candidate,
//!   on time or not), random-cheapest (random order, each at its cheapest
//!   slot), constructive (cheapest insertion), exact (the MIP on at most
//!   three removed events, see [`exact_repair`]). Then charging is confirmed
//!   by the evaluator and re-planned by the greedy planner when the range
//!   falls short or the plan is a new best.
//! - Presets: [`AlnsParams::default`] repairs with random-cheapest,
//!   constructive and exact; [`AlnsParams::paper`] with the paper's random,
//!   constructive and exact.
//! - Selection: one roulette wheel for destroy and one for repair; scores
//!   33 (new best), 9 (better), 13 (accepted), 0 (rejected), decay 0.8.
//! - Acceptance: simulated annealing on the penalised cost ([`accept`]).
//! - Statistics per operator: times used and outcomes, final weight.

pub mod accept;
pub mod cheapest_random_repair;
pub mod exact_repair;
pub mod greedy_repair;
pub mod random_removal;
pub mod random_repair;
pub mod related_removal;
pub mod select;
pub mod worst_removal;

use rand::Rng;

use self::accept::Annealing;
use self::exact_repair::ExactLimits;
use self::select::{Outcome, Roulette};
use super::moves::{Search, replan, settle};
use super::{Context, ProgressEvent, Solution, Solver, bfd};
use super::{Tracker, better};
use crate::eval::Stop;
use crate::instance::{Instance, Kind};

/// Degree of destruction: the share of removable events removed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dod {
    /// Always this share (the paper's default: 0.5).
    Fixed(f64),
    /// From `from` to `to`, linearly over the run's progress estimate.
    Increasing {
        /// Share at the start.
        from: f64,
        /// Share at the end.
        to: f64,
    },
    /// Uniform in [`lo`, `hi`], drawn per iteration.
    Random {
        /// Smallest share.
        lo: f64,
        /// Largest share.
        hi: f64,
    },
}

impl Default for Dod {
    fn default() -> Self {
        Dod::Fixed(0.5)
    }
}

impl Dod {
    /// Events to remove out of `removable`, at progress `estimate`.
    pub fn count(
        &self,
        removable: usize,
        estimate: f64,
        rng: &mut rand_chacha::ChaCha8Rng,
    ) -> usize {
        let share = match *self {
            Dod::Fixed(s) => s,
            Dod::Increasing { from, to } => from + (to - from) * estimate.clamp(0.0, 1.0),
            Dod::Random { lo, hi } => lo + (hi - lo).max(0.0) * rng.random::<f64>(),
        };
        ((share.clamp(0.0, 1.0) * removable as f64).round() as usize)
            .clamp(removable.min(1), removable)
    }
}

/// The destroy operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Destroy {
    /// Uniformly random events.
    Random,
    /// The events whose removal saves the most.
    Worst,
    /// Events close to each other in space and time.
    Related,
}

/// The repair operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Repair {
    /// The paper's: random order, each at a random position and candidate.
    Random,
    /// Random order, each at its cheapest slot.
    RandomCheapest,
    /// Cheapest insertion.
    Constructive,
    /// The MIP on small removed sets.
    Exact,
}

/// Parameters of ALNS; the default operator lists and weights live here.
#[derive(Debug, Clone, PartialEq)]
pub struct AlnsParams {
    /// Degree of destruction.
    pub dod: Dod,
    /// Destroy operators with their initial weights.
    pub destroy: Vec<(Destroy, f64)>,
    /// Repair operators with their initial weights.
    pub repair: Vec<(Repair, f64)>,
    /// Scores for best, better, accepted, rejected.
    pub scores: [f64; 4],
    /// Share of its weight an operator keeps per use.
    pub decay: f64,
    /// Acceptance.
    pub accept: Annealing,
    /// Limits of the exact repair.
    pub exact: ExactLimits,
}

impl Default for AlnsParams {
    fn default() -> Self {
        AlnsParams {
            dod: Dod::default(),
            destroy: vec![
                (Destroy::Random, 1.0),
                (Destroy::Worst, 1.0),
                (Destroy::Related, 1.0),
            ],
            repair: vec![
                (Repair::RandomCheapest, 1.0),
                (Repair::Constructive, 1.0),
                (Repair::Exact, 1.0),
            ],
            scores: [33.0, 9.0, 13.0, 0.0],
            decay: 0.8,
            accept: Annealing::default(),
            exact: ExactLimits::default(),
        }
    }
}

impl AlnsParams {
    /// The paper's operators: its random repair (random positions) instead
    /// of randomised cheapest insertion; the rest as [`AlnsParams::default`].
    pub fn paper() -> AlnsParams {
        AlnsParams {
            repair: vec![
                (Repair::Random, 1.0),
                (Repair::Constructive, 1.0),
                (Repair::Exact, 1.0),
            ],
            ..AlnsParams::default()
        }
    }
}

/// The ALNS solver.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Alns {
    /// Its parameters.
    pub params: AlnsParams,
}

impl Solver for Alns {
    fn name(&self) -> String {
        "alns".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.search(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        self.search(inst, ctx, start)
    }
}

/// Uses and outcomes of one operator.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    outcomes: [u64; 4],
}

impl Alns {
    /// Runs ALNS from `start` until the context's stop rule.
    fn search(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let p = &self.params;
        let mut rng = ctx.rng.clone();
        let mut scratch = Vec::new();
        let mut route = start;
        let mut cost = settle(inst, &mut route, &mut scratch);
        let mut tracker = Tracker::new(ctx, route.clone(), cost);
        let mut current = Search::new(inst, route);
        let init = |ops: &[f64]| Roulette::new(ops, p.scores, p.decay);
        let mut destroy_wheel = init(&p.destroy.iter().map(|o| o.1).collect::<Vec<_>>());
        let mut repair_wheel = init(&p.repair.iter().map(|o| o.1).collect::<Vec<_>>());
        let mut destroy_tally = vec![Tally::default(); p.destroy.len()];
        let mut repair_tally = vec![Tally::default(); p.repair.len()];
        let mut repair_time = vec![0.0; p.repair.len()];
        let mut cache = exact_repair::Cache::default();
        let t0 = p.accept.start_temperature(cost.penalised());
        let (mut it, mut stale, mut mip_used) = (0u64, 0u64, 0u64);
        let removable = |s: &Search| -> Vec<usize> {
            (0..s.len())
                .filter(|&i| {
                    let ev = s.route()[i].ev as usize;
                    inst.windows[ev].kind == Kind::Flexible || inst.events[ev].cands.len() > 1
                })
                .collect()
        };
        while !ctx.should_stop(it, stale) && !p.destroy.is_empty() && !p.repair.is_empty() {
            it += 1;
            let estimate = ctx.estimate(it, stale);
            let (d, r) = (destroy_wheel.pick(&mut rng), repair_wheel.pick(&mut rng));
            let pool = removable(&current);
            if pool.is_empty() {
                break;
            }
            let count = p.dod.count(pool.len(), estimate, &mut rng);
            let mut picked = match p.destroy[d].0 {
                Destroy::Random => random_removal::choose(&current, &pool, count, &mut rng),
                Destroy::Worst => worst_removal::choose(&current, &pool, count, &mut rng),
                Destroy::Related => related_removal::choose(&current, &pool, count, &mut rng),
            };
            picked.sort_unstable();
            let mut removed: Vec<usize> = picked
                .iter()
                .map(|&i| current.route()[i].ev as usize)
                .collect();
            let partial: Vec<Stop> = (0..current.len())
                .filter(|i| picked.binary_search(i).is_err())
                .map(|i| current.route()[i])
                .collect();
            let mut s = Search::new(inst, partial);
            let t_rep = std::time::Instant::now();
            match p.repair[r].0 {
                Repair::Random => random_repair::repair(&mut s, &mut removed, &mut rng),
                Repair::RandomCheapest => {
                    cheapest_random_repair::repair(&mut s, &mut removed, &mut rng)
                }
                Repair::Constructive => greedy_repair::repair(&mut s, &mut removed),
                Repair::Exact => {
                    if exact_repair::repair(&mut s, &mut removed, &p.exact, ctx, &mut cache)
                        == exact_repair::ExactResult::Mip
                    {
                        mip_used += 1;
                    }
                }
            }
            repair_time[r] += t_rep.elapsed().as_secs_f64();
            let mut candidate = s.route().to_vec();
            let mut c = settle(inst, &mut candidate, &mut scratch);
            if better(&c, &tracker.cost) {
                c = replan(inst, &mut candidate, c, &mut scratch);
            }
            let temperature = p.accept.temperature(t0, estimate);
            let outcome = if tracker.offer(ctx, it, &candidate, &c) {
                Outcome::Best
            } else if c.penalised() < cost.penalised() - 1e-12 {
                Outcome::Better
            } else if p
                .accept
                .accept(cost.penalised(), c.penalised(), temperature, &mut rng)
            {
                Outcome::Accepted
            } else {
                Outcome::Rejected
            };
            if outcome != Outcome::Rejected {
                cost = c;
                current.replace(candidate);
            }
            stale = if outcome == Outcome::Best {
                0
            } else {
                stale + 1
            };
            destroy_wheel.update(d, outcome);
            repair_wheel.update(r, outcome);
            destroy_tally[d].outcomes[outcome.index()] += 1;
            repair_tally[r].outcomes[outcome.index()] += 1;
            tracker.heartbeat(ctx, it, stale);
        }
        let mut stats = Vec::new();
        let line = |t: &Tally, w: f64| {
            let [b, bt, a, rj] = t.outcomes;
            format!(
                "used {} best {b} better {bt} accepted {a} rejected {rj} weight {w:.3}",
                b + bt + a + rj
            )
        };
        for (k, (op, _)) in p.destroy.iter().enumerate() {
            stats.push((
                format!("destroy {op:?}"),
                line(&destroy_tally[k], destroy_wheel.weights[k]),
            ));
        }
        for (k, (op, _)) in p.repair.iter().enumerate() {
            stats.push((
                format!("repair {op:?}"),
                line(&repair_tally[k], repair_wheel.weights[k]),
            ));
        }
        stats.push(("exact repairs by the MIP".into(), mip_used.to_string()));
        stats.push((
            "exact repairs from the cache".into(),
            cache.hits.to_string(),
        ));
        stats.push(("repair seconds".into(), format!("{repair_time:.3?}")));
        stats.push(("best_at".into(), tracker.found_at.to_string()));
        tracker.finish(inst, ctx, self.name(), it, stats)
    }
}

#[cfg(test)]
mod tests;
