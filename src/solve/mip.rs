//! The exact solver (DESIGN §6, `--solver mip`): the paper's model as a MIP,
//! built with good_lp and solved by HiGHS. The formulation is in
//! `docs/mip.md`; in short:
//!
//! - nodes: the start, every (event, candidate) location, the end; a binary
//!   per surviving drive; "exactly one candidate" per event by flow;
//! - the *earliest* schedule of docs/model.md exactly: arrival after the
//!   drive (big-M per drive), the stay begins at `max(arrival + walk, open)`
//!   (a binary chooses the term of the max where charging could profit from
//!   waiting), windows, separators and their order, walking time when
//!   charging;
//! - range: reserve on every arrival, gain ≤ rate × plugged time and ≤
//!   k_max − k, propagated along the drives (big-M per drive);
//! - the objective f of DESIGN §5, with the same N_D and N_T as every solver.
//!
//! Before building, [`prep`] removes the drives that windows, the order of
//! fixed events and separators, or the range rule out, tightens every bound
//! and fixes the forced drives; an infeasible trip is often proven there,
//! with diagnostics that name the events. The plan returned is always the
//! route the MIP chose, re-scheduled by the evaluator.
//!
//! HiGHS runs on one thread by default, and this thread's HiGHS scheduler is
//! reset before and after each solve (NOTES-crates.md §4), so any thread
//! count is safe.
// The model builder walks several per-event arrays in step; index loops read
// clearer there than zipped iterators.
#![allow(clippy::needless_range_loop, clippy::collapsible_if)]

mod cuts;
mod diagnose;
mod ffi;
mod fixing;
mod layout;
mod model;
mod money;
mod prep;
mod prune;
mod rows;
mod run;
mod warm;

use std::collections::HashSet;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use super::{Context, ProgressEvent, Solution, Solver, bfd};
use crate::eval::{Cost, Stop, evaluate};
use crate::instance::Instance;

/// How HiGHS is run.
#[derive(Debug, Clone, PartialEq)]
pub struct MipOptions {
    /// Wall-time limit for the whole call (preprocessing, building, solving).
    pub time_limit: Option<Duration>,
    /// Branch-and-bound node limit (deterministic, for tests).
    pub node_limit: Option<u64>,
    /// HiGHS threads (1: the same every time, see the module docs).
    pub threads: u32,
    /// Relative gap at which HiGHS stops and calls the plan optimal.
    pub rel_gap: f64,
    /// HiGHS's random seed.
    pub seed: u64,
    /// Raw HiGHS options (name, value as text), set after the others; a
    /// value that parses as a whole number, a number or `true`/`false` is
    /// passed as one. For experiments (`benches/mip.rs --highs k=v`).
    pub highs: Vec<(String, String)>,
}

impl Default for MipOptions {
    fn default() -> Self {
        MipOptions {
            time_limit: None,
            node_limit: None,
            threads: 1,
            rel_gap: 1e-6,
            seed: 0,
            highs: Vec::new(),
        }
    }
}

impl MipOptions {
    /// Options from a solver context: its time left, its iteration limit as
    /// the node limit, its seed.
    /// With an early stop, HiGHS stops at the gap [`super::hybrid::EARLY_GAP`].
    pub fn from_context(ctx: &Context) -> MipOptions {
        let exact = MipOptions::default().rel_gap;
        MipOptions {
            time_limit: ctx.time_left(),
            node_limit: ctx.stop.max_iterations,
            seed: ctx.seed,
            rel_gap: if ctx.stop.early.is_some() {
                super::hybrid::EARLY_GAP.max(exact)
            } else {
                exact
            },
            ..MipOptions::default()
        }
    }
}

/// How a MIP solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MipStatus {
    /// A plan proven optimal (within the relative gap).
    Optimal,
    /// A plan, not proven optimal: a limit or a cancel stopped HiGHS.
    Feasible,
    /// No plan exists (proven).
    Infeasible,
    /// A limit or a cancel stopped HiGHS before it found any plan.
    NoSolution,
}

impl MipStatus {
    /// The status as the statistics print it.
    pub fn as_str(self) -> &'static str {
        match self {
            MipStatus::Optimal => "optimal",
            MipStatus::Feasible => "feasible at limit",
            MipStatus::Infeasible => "infeasible",
            MipStatus::NoSolution => "no solution at limit",
        }
    }
}

/// The size of the model HiGHS received.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModelSize {
    /// Columns.
    pub variables: usize,
    /// Integer (binary) columns.
    pub binaries: usize,
    /// Rows.
    pub constraints: usize,
    /// Drives kept after preprocessing.
    pub arcs: usize,
    /// Drives considered before preprocessing.
    pub arcs_considered: usize,
    /// Drives fixed to be used.
    pub arcs_forced: usize,
    /// Subtour cuts added at the root (included in `constraints`).
    pub cuts: usize,
    /// Binaries fixed by reduced cost against the warm start (still counted as variables).
    pub fixed: usize,
}

/// What happened to the warm start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WarmStart {
    /// None was given.
    None,
    /// Passed to HiGHS as the first incumbent.
    Accepted,
    /// Not usable, and why (an infeasible plan, a drive the preprocessing cut).
    Rejected(String),
}

/// Everything a MIP solve reports.
#[derive(Debug, Clone, PartialEq)]
pub struct MipOutcome {
    /// How it ended.
    pub status: MipStatus,
    /// The best plan (the MIP's, rebuilt by the evaluator; else the warm start).
    pub route: Option<Vec<Stop>>,
    /// Its evaluation.
    pub cost: Option<Cost>,
    /// HiGHS's objective of its incumbent (f, with the constant added back).
    pub mip_objective: Option<f64>,
    /// Proven lower bound on f.
    pub bound: Option<f64>,
    /// Relative gap between incumbent and bound.
    pub gap: Option<f64>,
    /// Branch-and-bound nodes.
    pub nodes: u64,
    /// Model size (`None` when the preprocessing proved infeasibility).
    pub size: Option<ModelSize>,
    /// The warm start's fate.
    pub warm_start: WarmStart,
    /// Why the trip is infeasible, or what went wrong.
    pub diagnostics: Vec<String>,
    /// Seconds spent preprocessing and building.
    pub build_s: f64,
    /// Seconds spent in the root cut loop.
    pub cuts_s: f64,
    /// Seconds HiGHS ran.
    pub solve_s: f64,
}

impl MipOutcome {
    /// The statistics as name and value (for [`Solution::stats`]); each
    /// diagnostic is one `diagnostic` entry.
    pub fn stats(&self) -> Vec<(String, String)> {
        let mut s: Vec<(String, String)> = vec![("status".into(), self.status.as_str().into())];
        let mut put = |k: &str, v: String| s.push((k.to_string(), v));
        if let Some(z) = self.size {
            put("variables", z.variables.to_string());
            put("binaries", z.binaries.to_string());
            put("constraints", z.constraints.to_string());
            put(
                "arcs",
                format!(
                    "{} of {} ({} forced)",
                    z.arcs, z.arcs_considered, z.arcs_forced
                ),
            );
            put("cuts", z.cuts.to_string());
            put("fixed", z.fixed.to_string());
        }
        put("nodes", self.nodes.to_string());
        if let Some(v) = self.mip_objective {
            put("mip_objective", format!("{v:.9}"));
        }
        if let Some(v) = self.bound {
            put("bound", format!("{v:.9}"));
        }
        if let Some(v) = self.gap {
            put("gap", format!("{v:.3e}"));
        }
        let warm = match &self.warm_start {
            WarmStart::None => "none".to_string(),
            WarmStart::Accepted => "accepted".to_string(),
            WarmStart::Rejected(why) => format!("rejected: {why}"),
        };
        put("warm_start", warm);
        put("build_s", format!("{:.3}", self.build_s));
        put("cuts_s", format!("{:.3}", self.cuts_s));
        put("solve_s", format!("{:.3}", self.solve_s));
        for d in &self.diagnostics {
            put("diagnostic", d.clone());
        }
        s
    }
}

/// A drive between two flexible (event, location) nodes of one segment.
pub type Drive = ((usize, usize), (usize, usize));

/// A restriction of the model for a partial solve: fixed locations and a
/// chain of events whose relative order is fixed; or, for a whole solve,
/// the flexible nodes that may be used per segment.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Restriction {
    /// Per event, the only location allowed.
    pub loc: Vec<Option<usize>>,
    /// Events that keep this relative order.
    pub chain: Vec<usize>,
    /// Per segment (between skeleton events), the flexible (event,
    /// location) nodes allowed; `None`: all.
    pub nodes: Option<Vec<Vec<(usize, usize)>>>,
    /// Per segment, drives between two flexible nodes left out.
    pub banned: Vec<HashSet<Drive>>,
}

impl Restriction {
    /// A partial solve (ALNS's repair), not a whole trip within nodes.
    pub(crate) fn partial(&self) -> bool {
        self.nodes.is_none()
    }
}

/// Solves the whole trip like [`solve_exact`] with only the flexible
/// (event, location) nodes of `nodes[s]` allowed in segment s and without
/// the drives `banned[s]` between two of them (what no plan better than the
/// warm start uses may be left out; the warm start's own must be kept).
pub fn solve_exact_within(
    inst: &Instance,
    warm: Option<&[Stop]>,
    nodes: Vec<Vec<(usize, usize)>>,
    banned: Vec<HashSet<Drive>>,
    opts: &MipOptions,
    ctx: &Context,
) -> MipOutcome {
    let r = Restriction {
        loc: vec![None; inst.n()],
        chain: Vec::new(),
        nodes: Some(nodes),
        banned,
    };
    run::run(
        inst,
        Some(&r),
        warm,
        opts,
        ctx.progress,
        &ctx.cancel,
        ctx.elapsed_s(),
    )
}

/// Solves the trip exactly, warm-started from `warm` (any plan; used when
/// feasible), reporting to `ctx.progress` and stopping on `ctx.cancel`.
pub fn solve_exact(
    inst: &Instance,
    warm: Option<&[Stop]>,
    opts: &MipOptions,
    ctx: &Context,
) -> MipOutcome {
    run::run(
        inst,
        None,
        warm,
        opts,
        ctx.progress,
        &ctx.cancel,
        ctx.elapsed_s(),
    )
}

/// The exact repair of ALNS (DESIGN §6): `kept` is the route without the
/// removed events; their order and locations stay, the events in `removed`
/// are placed (position and candidate) and charging is re-planned for all,
/// optimally within the options' limits. `warm` is any complete plan to
/// start from (e.g. a cheapest insertion).
pub fn repair(
    inst: &Instance,
    kept: &[Stop],
    removed: &[usize],
    warm: Option<&[Stop]>,
    opts: &MipOptions,
    cancel: &AtomicBool,
) -> MipOutcome {
    let mut r = Restriction {
        loc: vec![None; inst.n()],
        chain: Vec::with_capacity(kept.len()),
        nodes: None,
        banned: Vec::new(),
    };
    for s in kept.iter().filter(|s| !removed.contains(&(s.ev as usize))) {
        if let Some(l) = r.loc.get_mut(s.ev as usize) {
            *l = Some(s.loc as usize);
            r.chain.push(s.ev as usize);
        }
    }
    run::run(inst, Some(&r), warm, opts, &super::NoProgress, cancel, 0.0)
}

/// Checks a plan against the model: `Ok` with the model's objective for its
/// earliest schedule when the model admits it, else what rejects it. Every
/// plan the evaluator finds feasible must pass, with the evaluator's f (a
/// self-test of the formulation).
pub fn check_plan(inst: &Instance, route: &[Stop]) -> Result<f64, Vec<String>> {
    let p = prep::prepare(inst, None)?;
    let m = model::build(inst, &p);
    let x = warm::point(inst, &p, &m, route).map_err(|e| vec![e])?;
    let bad = m.violations(&x, 1e-6);
    if bad.is_empty() {
        Ok(m.objective(&x))
    } else {
        Err(bad)
    }
}

/// The MIP solver: BFD (or the plan given to [`Solver::improve`]) as the
/// warm start, then HiGHS within the context's stop rule.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mip;

impl Solver for Mip {
    fn name(&self) -> String {
        "mip".into()
    }

    fn solve(&self, inst: &Instance, ctx: &mut Context) -> Solution {
        self.improve(inst, ctx, bfd::bfd_route(inst))
    }

    fn improve(&self, inst: &Instance, ctx: &mut Context, warm: Vec<Stop>) -> Solution {
        ctx.progress.report(ProgressEvent::Started {
            solver: self.name(),
        });
        let warm_cost = evaluate(inst, &warm);
        if warm_cost.feasible() {
            let elapsed_s = ctx.elapsed_s();
            let objective = warm_cost.objective;
            ctx.progress.report(ProgressEvent::NewBest {
                iteration: 0,
                objective,
                feasible: true,
                elapsed_s,
                route: Some(warm.clone()),
            });
        }
        ctx.progress
            .report(ProgressEvent::Phase { name: "mip".into() });
        let out = solve_exact(inst, Some(&warm), &MipOptions::from_context(ctx), ctx);
        ctx.progress.report(ProgressEvent::Finished);
        let (route, cost) = match (&out.route, out.cost) {
            (Some(r), Some(c)) => (r.clone(), c),
            _ => (warm, warm_cost),
        };
        let feasible_bound = matches!(out.status, MipStatus::Optimal | MipStatus::Feasible);
        Solution {
            route,
            cost,
            // Stopped at a looser gap (an early stop), the plan is not proven optimal.
            optimal: out.status == MipStatus::Optimal
                && (ctx.stop.early.is_none()
                    || out.gap.is_none_or(|g| g <= MipOptions::default().rel_gap)),
            bound: out.bound.filter(|_| feasible_bound),
            iterations: out.nodes,
            solver: self.name(),
            stats: out.stats(),
        }
    }
}
