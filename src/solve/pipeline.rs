//! The one planning pipeline: trip → compiled instance (normalisers set) →
//! solver → report → plan JSON with the diagnostics of an infeasible trip.
//! The CLI, the planner (its worker and exports) and the bench runner all
//! plan through here, so a plan looks the same wherever it was made.
//!
//! The trip must be complete: anything looked up outside (a routing
//! engine's matrix) is resolved into the trip before [`plan`], so that the
//! compiled instance is plain data (DESIGN, dependencies).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::registry::{self, ParamError};
use super::{Context, Progress, Solution, Solver, StopRule, diagnose, prepare};
use crate::eval::{PlanMeta, Report, Stop, to_plan};
use crate::instance::{CompileError, Instance, Weights};
use crate::io::plan::PlanJson;
use crate::model::Trip;

/// What to plan with.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The solver as written: `name` or `name:key=value:...` (see [`registry`]).
    pub solver: String,
    /// When to stop (its `early` field: stop when converged).
    pub stop: StopRule,
    /// The seed.
    pub seed: u64,
    /// A plan of the same instance to start from (a re-plan after a slider
    /// nudge); ignored when it does not fit the instance.
    pub warm: Option<Vec<Stop>>,
}

impl Request {
    /// A request for this solver, stop rule and seed, without a warm start.
    pub fn new(solver: impl Into<String>, stop: StopRule, seed: u64) -> Request {
        Request {
            solver: solver.into(),
            stop,
            seed,
            warm: None,
        }
    }
}

/// A planned trip: everything the CLI prints, the planner shows and the
/// bench scores.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// The compiled instance, normalisers set.
    pub instance: Arc<Instance>,
    /// What the solver returned.
    pub solution: Solution,
    /// The plan evaluated in full.
    pub report: Report,
    /// The plan JSON (DESIGN §7), with the diagnostics of an infeasible trip.
    pub plan: PlanJson,
    /// Wall seconds of the solve.
    pub wall_s: f64,
    /// True when it was cancelled before its stop rule.
    pub cancelled: bool,
}

/// Why a trip could not be planned.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The trip does not compile.
    #[error("cannot plan this trip: {0}")]
    Compile(#[from] CompileError),
    /// The solver is unknown or its parameters are bad.
    #[error("{0}")]
    Solver(#[from] ParamError),
}

/// Compiles the trip and plans it (see the module docs).
pub fn plan(
    trip: &Trip,
    req: &Request,
    progress: &dyn Progress,
    cancel: Arc<AtomicBool>,
) -> Result<Planned, PlanError> {
    let solver = registry::build(&req.solver)?;
    let inst = prepare(trip)?;
    Ok(plan_instance(
        Arc::new(inst),
        solver.as_ref(),
        req,
        progress,
        cancel,
    ))
}

/// Plans an instance made by [`prepare`] (or a copy of one with other
/// weights, for a re-plan that keeps the normalisers) with a built solver.
pub fn plan_instance(
    instance: Arc<Instance>,
    solver: &dyn Solver,
    req: &Request,
    progress: &dyn Progress,
    cancel: Arc<AtomicBool>,
) -> Planned {
    let mut ctx = Context::new(req.stop, req.seed, progress).with_cancel(Arc::clone(&cancel));
    let started = Instant::now();
    let solution = match req.warm.as_ref().filter(|w| fits(&instance, w)) {
        Some(warm) => solver.improve(&instance, &mut ctx, warm.clone()),
        None => solver.solve(&instance, &mut ctx),
    };
    let wall_s = started.elapsed().as_secs_f64();
    let cancelled = cancel.load(Ordering::Relaxed);
    let report = Report::new(&instance, &solution.route);
    let meta = PlanMeta {
        solver: solution.solver.clone(),
        optimal: solution.optimal,
        bound: solution.bound,
        seed: req.seed,
        iterations: solution.iterations,
        wall_s,
    };
    let mut plan = to_plan(&instance, &solution.route, &meta);
    if plan.status == "infeasible" {
        for reason in diagnose::diagnose(&instance) {
            if !plan.diagnostics.contains(&reason) {
                plan.diagnostics.insert(0, reason);
            }
        }
    }
    Planned {
        instance,
        solution,
        report,
        plan,
        wall_s,
        cancelled,
    }
}

/// The instance of a trip that differs from `inst`'s only in its weights
/// (the preferences' distance, time, charge, ε and cost): `inst` with the new
/// weights and its normalisers kept, so a slider nudge needs no compile.
pub fn reweighted(inst: &Instance, trip: &Trip) -> Instance {
    let (distance, time, charge) = trip.preferences.normalised_weights();
    let mut out = inst.clone();
    out.weights = Weights {
        distance,
        time,
        charge,
        epsilon: trip.preferences.epsilon,
        cost: trip.preferences.cost,
    };
    out
}

/// True when `route` visits every event of the instance once, each at one
/// of its candidates, charging only where there is a charger.
pub fn fits(inst: &Instance, route: &[Stop]) -> bool {
    let mut seen = vec![false; inst.n()];
    route.len() == inst.n()
        && route.iter().all(|s| {
            let ev = s.ev as usize;
            let ok = ev < inst.n()
                && !seen[ev]
                && inst.events[ev].cands.contains(&(s.loc as usize))
                && (!s.charge || inst.locs[s.loc as usize].charge.is_some());
            if ok {
                seen[ev] = true;
            }
            ok
        })
}
