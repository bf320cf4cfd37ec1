//! The hybrid solver `auto`, the default (DESIGN §6).
//!
//! Two policies:
//!
//! - [`Policy::Paper`], the baseline: the paper's rule by the number of
//!   events N — the MIP for N < 15, TS for 15 ≤ N < 45, ACO beyond, and
//!   ALNS instead of ACO when ACO's budget is too short (less than
//!   [`HybridParams::aco_s_per_event`] seconds per event, or fewer than
//!   [`HybridParams::aco_min_iterations`] iterations).
//! - [`Policy::Anytime`], the default: BFD at once; then ALNS for
//!   [`HybridParams::alns_share`] of the budget (large moves find feasible
//!   plans and the right days); then TS from the best plan for the rest
//!   (small moves polish); for N ≤ [`HybridParams::mip_max_events`] (N < 15
//!   when the budget is iterations only, since then only a node limit bounds
//!   the MIP), the proof phase — `mip`, or `exact` from
//!   [`EXACT_PROOF_FROM`] events — warm-started from the best plan gets
//!   [`HybridParams::mip_share`] of the budget at the end and reports a
//!   proven bound and gap. Measured against the paper's
//!   rule in docs/heuristics.md.
//!
//! The budget is the context's stop rule; without a time or iteration limit
//! it is [`DEFAULT_BUDGET`] (15 s, the paper's limit for an in-car answer).
//! A time budget is split by wall time, an iteration budget by iterations
//! (so the same seed and iteration limit give the same plan). Phases report
//! `Phase` events; their progress is forwarded with the hybrid's clock and
//! iteration count, and only improvements are reported as a new best.
//!
//! With an early stop (the stop rule's `early`, the default of `evplan
//! solve`), the anytime policy stops when it is done (docs/heuristics.md,
//! "Stopping early"): the heuristic phases run in rounds of growing length
//! ([`ROUND_SHARES`]), each phase its whole share of a round, and a round
//! after the first that improves nothing ends them; the MIP then stops at a
//! proven optimum, when the gap to its bound is below [`EARLY_GAP`], or
//! (with a time limit) when neither its incumbent nor its bound has
//! improved for the [`super::Patience`] ([`phase::Watchdog`]); and the
//! budget stays the hard cap.

mod phase;

use std::sync::Arc;
use std::time::Duration;

use super::{Context, ProgressEvent, Solution, Solver, StopRule, better, bfd, registry};
use crate::eval::{Stop, evaluate};
use crate::instance::Instance;

use phase::{Relay, Watchdog};

/// The paper's rule: the MIP below this many events.
pub const PAPER_MIP_BELOW: usize = 15;

/// The default budget (the paper's 15 s).
pub const DEFAULT_BUDGET: Duration = Duration::from_secs(15);

/// With an early stop, the MIP stops when its gap to the proven bound is
/// at most this (relative): 0.01 %, well within the 0.05 % the early stop
/// may cost.
pub const EARLY_GAP: f64 = crate::io::plan::OPTIMAL_GAP;

/// With an early stop, the heuristic phases run in rounds: round k gets
/// this share of their budget (time or iterations). After two short rounds
/// each round is as long as all before it together, so the wait for an
/// improvement grows with the time the run has taken; they sum to 1, so a
/// run that keeps improving uses the whole budget.
pub const ROUND_SHARES: [f64; 5] = [1.0 / 16.0, 1.0 / 16.0, 1.0 / 8.0, 1.0 / 4.0, 1.0 / 2.0];

/// How the hybrid chooses its methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Policy {
    /// The paper's rule by N.
    Paper,
    /// BFD, ALNS, TS, then the MIP on small trips.
    #[default]
    Anytime,
}

/// Parameters of the hybrid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridParams {
    /// Which policy.
    pub policy: Policy,
    /// Paper rule: ACO needs at least this many seconds per event, else ALNS.
    pub aco_s_per_event: f64,
    /// Paper rule: ACO needs at least this many iterations, else ALNS.
    pub aco_min_iterations: u64,
    /// Anytime: share of the heuristic budget for ALNS (the rest is split
    /// evenly among the other phases of [`HybridParams::polish`]).
    pub alns_share: f64,
    /// Anytime: the heuristic phases after ALNS, in order.
    pub polish: Polish,
    /// Anytime: the proof phase runs on trips of at most this many events
    /// (with a time limit; 60: at 30, 45 and 60 events `exact` in the
    /// second half of 15 s ended as good as or better than the heuristics
    /// alone on 28 of 30 bench trips, with a bound, docs/decisions.md).
    pub mip_max_events: usize,
    /// Anytime: share of the whole budget the MIP gets.
    pub mip_share: f64,
}

impl Default for HybridParams {
    fn default() -> Self {
        HybridParams {
            policy: Policy::Anytime,
            aco_s_per_event: 0.05,
            aco_min_iterations: 200,
            alns_share: 0.6,
            polish: Polish::default(),
            mip_max_events: 60,
            mip_share: 0.5,
        }
    }
}

/// The hybrid solver.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Hybrid {
    /// Its parameters.
    pub params: HybridParams,
}

/// A budget: wall time or iterations (or both).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Budget {
    time: Option<Duration>,
    iterations: Option<u64>,
    cpu_time: bool,
}

impl Budget {
    fn of(stop: &StopRule) -> Budget {
        match (stop.time_limit, stop.max_iterations) {
            (None, None) => Budget {
                time: Some(DEFAULT_BUDGET),
                iterations: None,
                cpu_time: stop.cpu_time,
            },
            (t, i) => Budget {
                time: t,
                iterations: i,
                cpu_time: stop.cpu_time,
            },
        }
    }

    /// A share of the budget as a stop rule (at least one iteration).
    fn share(&self, share: f64, stale: Option<u64>) -> StopRule {
        StopRule {
            max_iterations: self
                .iterations
                .map(|i| ((i as f64 * share).round() as u64).max(1)),
            time_limit: self.time.map(|t| t.mul_f64(share.clamp(0.0, 1.0))),
            max_stale: stale,
            early: None,
            cpu_time: self.cpu_time,
        }
    }
}

impl Budget {
    /// True when the run has used the whole budget.
    fn spent(&self, run: &phase::Run) -> bool {
        self.time
            .is_some_and(|t| run.ctx.elapsed_s() >= t.as_secs_f64())
            || self.iterations.is_some_and(|i| run.iterations >= i)
    }

    /// Caps a phase's stop rule at what is left of the budget.
    fn cap(&self, run: &phase::Run, stop: &mut StopRule) {
        if let Some(t) = self.time {
            let left = t.saturating_sub(Duration::from_secs_f64(run.ctx.elapsed_s()));
            stop.time_limit = Some(stop.time_limit.map_or(left, |l| l.min(left)));
        }
        if let Some(i) = self.iterations {
            let left = i.saturating_sub(run.iterations).max(1);
            stop.max_iterations = Some(stop.max_iterations.map_or(left, |m| m.min(left)));
        }
    }
}

/// The methods the hybrid can run in a phase, by their registry names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Method {
    Tabu,
    Alns,
    Aco,
    Ils,
    Mip,
    Exact,
}

impl Method {
    fn name(self) -> &'static str {
        match self {
            Method::Tabu => "tabu",
            Method::Alns => "alns",
            Method::Aco => "aco",
            Method::Ils => "ils",
            Method::Mip => "mip",
            Method::Exact => "exact",
        }
    }

    /// A proof phase (runs last, may take all the time left).
    fn proves(self) -> bool {
        matches!(self, Method::Mip | Method::Exact)
    }
}

/// Anytime: the proof phase runs `exact` from this many events on, `mip`
/// below (docs/benchmarks.md, "Exact": at 20 events `exact` proved 9 of 10
/// trips within 15 s, `mip` 7, though `mip` was faster where it proved).
pub const EXACT_PROOF_FROM: usize = 20;

/// The anytime policy's heuristic phases after ALNS.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Polish {
    /// Tabu search.
    #[default]
    Tabu,
    /// The iterated local search.
    Ils,
    /// The iterated local search, then tabu search.
    IlsTabu,
    /// No ALNS phase: the iterated local search takes the whole heuristic budget.
    IlsOnly,
}

impl Polish {
    /// Its written form: `tabu`, `ils`, `ils+tabu`, `ils-only`.
    pub fn name(self) -> &'static str {
        match self {
            Polish::Tabu => "tabu",
            Polish::Ils => "ils",
            Polish::IlsTabu => "ils+tabu",
            Polish::IlsOnly => "ils-only",
        }
    }

    /// The sequence of this written form.
    pub fn parse(text: &str) -> Option<Polish> {
        [Polish::Tabu, Polish::Ils, Polish::IlsTabu, Polish::IlsOnly]
            .into_iter()
            .find(|p| p.name() == text)
    }

    /// The heuristic phases with their shares of the heuristic budget.
    fn phases(self, alns_share: f64) -> Vec<(Method, f64)> {
        let after: &[Method] = match self {
            Polish::Tabu => &[Method::Tabu],
            Polish::Ils => &[Method::Ils],
            Polish::IlsTabu => &[Method::Ils, Method::Tabu],
            Polish::IlsOnly => return vec![(Method::Ils, 1.0)],
        };
        let rest = (1.0 - alns_share) / after.len() as f64;
        std::iter::once((Method::Alns, alns_share))
            .chain(after.iter().map(|&m| (m, rest)))
            .collect()
    }
}

impl Solver for Hybrid {
    fn name(&self) -> String {
        "auto".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.run(inst, ctx, None)
    }

    /// Starts from the better of `start` and the BFD plan.
    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        self.run(inst, ctx, Some(start))
    }
}

impl Hybrid {
    fn run(&self, inst: &Instance, ctx: &mut Context, start: Option<Vec<Stop>>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let budget = Budget::of(&ctx.stop);
        let early = ctx.stop.early;
        let route = bfd::bfd_route(inst);
        let cost = evaluate(inst, &route);
        let (route, cost, from) = match start {
            Some(s) if s != route => {
                let c = evaluate(inst, &s);
                if better(&c, &cost) {
                    (s, c, "start")
                } else {
                    (route, cost, "bfd")
                }
            }
            _ => (route, cost, "bfd"),
        };
        let mut run = phase::Run::new(inst, ctx, route, cost, from);
        run.phase("bfd");
        let plan = match self.params.policy {
            Policy::Paper => self.paper_plan(inst.n(), &budget),
            Policy::Anytime => self.anytime_plan(inst.n(), &budget),
        };
        if early.is_some() && self.params.policy == Policy::Anytime {
            self.run_early(&mut run, &plan);
            return run.finish(self.name());
        }
        for (k, (method, stop)) in plan.iter().enumerate() {
            if run.ctx.cancelled() || run.optimal {
                break;
            }
            // The last phase takes whatever time is left.
            let mut stop = *stop;
            if k + 1 == plan.len()
                && let Some(left) = run.ctx.time_left()
            {
                stop.time_limit = Some(left);
            }
            run.phase(method.name());
            run_phase(&mut run, *method, stop, k as u64 + 1);
        }
        run.finish(self.name())
    }

    /// The anytime plan with an early stop: the heuristic phases in rounds
    /// of growing length ([`ROUND_SHARES`] of their budget, each phase
    /// running its whole share of the round), until a round after the first
    /// improves nothing; then the MIP (small trips) with all the time left,
    /// until it proves the optimum, its gap is at most [`EARLY_GAP`], or it
    /// has stalled ([`phase::Watchdog`]). The budget is the hard cap.
    fn run_early(&self, run: &mut phase::Run, plan: &[(Method, StopRule)]) {
        let early = run.ctx.stop.early;
        let (heuristics, exact): (Vec<_>, Vec<_>) = plan.iter().partition(|(m, _)| !m.proves());
        let mut phase_no = 0u64;
        let budget = Budget::of(&run.ctx.stop);
        let done = |run: &phase::Run| {
            run.ctx.cancelled() || run.optimal || run.gap_within(EARLY_GAP) || budget.spent(run)
        };
        for (round, share) in ROUND_SHARES.iter().enumerate() {
            let mut improved = false;
            for (method, stop) in &heuristics {
                if done(run) {
                    return;
                }
                phase_no += 1;
                // A heuristic phase is not stopped by stalling: its schedule
                // (ALNS's cooling, its destroy degree) spans its whole share.
                let mut stop = scaled(stop, *share);
                budget.cap(run, &mut stop);
                run.phase(method.name());
                improved |= run_phase(run, *method, stop, phase_no);
            }
            if round > 0 && !improved {
                break;
            }
        }
        for (method, stop) in &exact {
            if done(run) {
                return;
            }
            phase_no += 1;
            let mut stop = *stop;
            stop.early = early;
            // The MIP may use all the time the heuristics left.
            if let Some(t) = budget.time {
                stop.time_limit = Some(t);
            }
            budget.cap(run, &mut stop);
            run.phase(method.name());
            run_phase(run, *method, stop, phase_no);
        }
    }
}

/// A phase's stop rule shrunk to `share` of it (at least one iteration).
fn scaled(stop: &StopRule, share: f64) -> StopRule {
    StopRule {
        max_iterations: stop
            .max_iterations
            .map(|i| ((i as f64 * share).round() as u64).max(1)),
        time_limit: stop.time_limit.map(|t| t.mul_f64(share)),
        max_stale: stop.max_stale,
        early: None,
        cpu_time: stop.cpu_time,
    }
}

impl Hybrid {
    /// The paper's rule as a list of phases.
    fn paper_plan(&self, n: usize, budget: &Budget) -> Vec<(Method, StopRule)> {
        let all = budget.share(1.0, None);
        let method = if n < PAPER_MIP_BELOW {
            Method::Mip
        } else if n < 45 {
            Method::Tabu
        } else {
            let short_time = budget
                .time
                .is_some_and(|t| t.as_secs_f64() < self.params.aco_s_per_event * n as f64);
            let short_iters = budget
                .iterations
                .is_some_and(|i| i < self.params.aco_min_iterations);
            if short_time || short_iters {
                Method::Alns
            } else {
                Method::Aco
            }
        };
        vec![(method, all)]
    }

    /// The anytime policy as a list of phases.
    fn anytime_plan(&self, n: usize, budget: &Budget) -> Vec<(Method, StopRule)> {
        let p = &self.params;
        // Without a time limit only a node limit bounds the MIP, and HiGHS's
        // root alone can take a minute at 20 events: only the paper's sizes.
        let most = if budget.time.is_some() {
            p.mip_max_events
        } else {
            p.mip_max_events.min(PAPER_MIP_BELOW - 1)
        };
        let mip = n <= most;
        let heuristic = if mip { 1.0 - p.mip_share } else { 1.0 };
        let mut plan: Vec<(Method, StopRule)> = p
            .polish
            .phases(p.alns_share)
            .into_iter()
            .map(|(m, share)| (m, budget.share(heuristic * share, None)))
            .collect();
        if mip {
            let method = if n >= EXACT_PROOF_FROM {
                Method::Exact
            } else {
                Method::Mip
            };
            plan.push((method, budget.share(p.mip_share, None)));
        }
        plan
    }
}

/// Runs one method from the run's best plan and takes its result; true
/// when it improved the best plan.
fn run_phase(run: &mut phase::Run, method: Method, stop: StopRule, phase_no: u64) -> bool {
    let inst = run.inst;
    let start: Vec<Stop> = run.best.clone();
    let budget = Budget::of(&run.ctx.stop);
    let relay = Relay::new(
        run.ctx.progress,
        run.ctx.elapsed_s(),
        run.iterations,
        &run.cost,
    )
    .within_budget(budget.time.map(|t| t.as_secs_f64()), budget.iterations);
    let seed = run
        .ctx
        .seed
        .wrapping_add(phase_no.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let Some(solver) = registry::by_name(method.name()) else {
        return false;
    };
    // With an early stop and a time limit, the MIP stops when its incumbent
    // has stalled (HiGHS obeys only its cancel flag).
    let watchdog = match stop.early {
        Some(p) if method.proves() && stop.time_limit.is_some() => Some(Watchdog::new(
            &relay,
            Arc::clone(&run.ctx.cancel),
            p,
            run.ctx.elapsed_s(),
        )),
        _ => None,
    };
    let (progress, cancel): (&dyn super::Progress, _) = match &watchdog {
        Some(w) => (w, Arc::clone(&w.stop)),
        None => (&relay, Arc::clone(&run.ctx.cancel)),
    };
    let mut ctx = Context::new(stop, seed, progress)
        .with_cancel(cancel)
        .within(run.ctx.elapsed_s(), run.iterations, run.best_at_s);
    let sol = solver.improve(inst, &mut ctx, start);
    if let Some(t) = relay.improved_at() {
        run.best_at_s = t;
    }
    run.take(method.name(), sol)
}
