//! The solvers behind one interface (DESIGN §6): every solver takes the same
//! compiled [`Instance`], a [`Context`] (stop rule, seeded rng, progress
//! sink, cancel flag) and returns a [`Solution`].
//!
//! Solvers never print; they report through [`Progress`] (STYLE habit 12).
//! The solvers are listed once, in [`registry`]; [`pipeline::plan`] is the
//! one way from a trip to a checked plan JSON that the CLI, the planner and
//! the bench share.

pub mod aco;
pub mod alns;
pub mod bfd;
mod context;
pub mod diagnose;
pub mod exact;
pub mod hybrid;
pub mod ils;
pub mod mip;
pub mod moves;
pub mod pipeline;
pub mod registry;
pub mod tabu;

pub use context::{
    Context, HEARTBEAT_S, NoProgress, Patience, Progress, ProgressEvent, StopRule, Tracker, better,
    shown,
};
pub use pipeline::{PlanError, Planned, Request, plan};
pub use registry::by_name;

use crate::eval::{Cost, Stop};
use crate::instance::{self, CompileError, Instance, Normalisers};
use crate::model::Trip;

/// What a solver returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The visit order with locations and charge flags.
    pub route: Vec<Stop>,
    /// Its evaluation.
    pub cost: Cost,
    /// True when the solver proved this plan optimal.
    pub optimal: bool,
    /// A proven lower bound on f, if any.
    pub bound: Option<f64>,
    /// Iterations run.
    pub iterations: u64,
    /// Solver name as shown in the plan, e.g. `"bfd"`, `"auto/tabu"`.
    pub solver: String,
    /// Solver-specific statistics, as name and value.
    pub stats: Vec<(String, String)>,
}

/// A solver.
pub trait Solver {
    /// Short name (`"bfd"`, `"tabu"`, ...).
    fn name(&self) -> String;
    /// Solves the instance within the context's stop rule (the crate's
    /// solvers start from the BFD plan).
    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution;
    /// Searches from `start`, a complete route of this instance, within the
    /// context's stop rule (a warm start: the hybrid's phases, a re-plan).
    /// Every solver of the crate does; the default ignores `start`.
    fn improve(&self, inst: &Instance, ctx: &mut Context, start: Vec<Stop>) -> Solution {
        let _ = start;
        self.solve(inst, ctx)
    }
}

/// The smallest normaliser, as a share of the lower bound: keeps one term
/// from swamping f when BFD is already close to the bound (docs/normalisers.md).
pub const NORMALISER_FLOOR_SHARE: f64 = 0.10;

/// Compiles a trip and sets the normalisers of DESIGN §5 from its BFD plan:
/// N = value(BFD) − lower bound, at least 1 km or 1 min and at least 10 % of
/// the lower bound; N_M = what BFD's charging costs (the lower bound on money
/// is 0), at least 10 % of [`Instance::money_scale`] (docs/normalisers.md).
/// Deterministic, the same for every solver.
pub fn prepare(trip: &Trip) -> Result<Instance, CompileError> {
    let mut inst = instance::compile(trip)?;
    let route = bfd::bfd_route(&inst);
    let cost = crate::eval::evaluate(&inst, &route);
    inst.norm = Normalisers {
        distance_km: (cost.distance_km - inst.bounds.distance_km)
            .max(1.0)
            .max(NORMALISER_FLOOR_SHARE * inst.bounds.distance_km),
        day_minutes: (cost.day_minutes() - inst.bounds.day_minutes)
            .max(1.0)
            .max(NORMALISER_FLOOR_SHARE * inst.bounds.day_minutes),
        money: cost.money.max(NORMALISER_FLOOR_SHARE * inst.money_scale()),
    };
    Ok(inst)
}
