//! One MIP solve from start to end: preprocess, build, warm start, hand to
//! HiGHS (through good_lp, then the `highs` model for what good_lp does not
//! expose), read status, incumbent, bound and gap, rebuild the route.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use good_lp::{Expression, ProblemVariables, SolverModel, Variable, variable};
use highs::{HighsModelStatus, HighsSolutionStatus};

use super::model::{self, Model, Sense, Tag};
use super::prep::{self, Prep};
use super::{
    MipOptions, MipOutcome, MipStatus, ModelSize, Restriction, WarmStart, cuts, diagnose, ffi, warm,
};
use crate::eval::{Stop, evaluate};
use crate::instance::Instance;
use crate::solve::Progress;

/// Rows above which no IIS is attempted (it solves LPs repeatedly).
const IIS_MAX_ROWS: usize = 20_000;

/// Absolute gap at which HiGHS stops (f is of order 1).
const ABS_GAP: f64 = 1e-9;

/// Runs one solve; `t0` is the caller's clock at the call, for progress.
pub(crate) fn run(
    inst: &Instance,
    restrict: Option<&Restriction>,
    warm_route: Option<&[Stop]>,
    opts: &MipOptions,
    progress: &dyn Progress,
    cancel: &AtomicBool,
    t0: f64,
) -> MipOutcome {
    let started = Instant::now();
    let fallback = warm_route.map(|r| (r.to_vec(), evaluate(inst, r)));
    let mut out = MipOutcome {
        status: MipStatus::NoSolution,
        route: fallback.as_ref().map(|f| f.0.clone()),
        cost: fallback.as_ref().map(|f| f.1),
        mip_objective: None,
        bound: None,
        gap: None,
        nodes: 0,
        size: None,
        warm_start: WarmStart::None,
        diagnostics: Vec::new(),
        build_s: 0.0,
        cuts_s: 0.0,
        solve_s: 0.0,
    };
    let p = match prep::prepare(inst, restrict) {
        Ok(p) => p,
        Err(d) => {
            out.status = MipStatus::Infeasible;
            out.diagnostics = d;
            out.build_s = started.elapsed().as_secs_f64();
            return out;
        }
    };
    let m = model::build(inst, &p);
    out.size = Some(ModelSize {
        variables: m.cols.len(),
        binaries: m.binaries(),
        constraints: m.rows.len(),
        arcs: p.arcs.len(),
        arcs_considered: p.pairs,
        arcs_forced: p.arcs.iter().filter(|a| a.forced).count(),
        cuts: 0,
        fixed: 0,
    });
    let start_point = match &fallback {
        Some((r, c)) if c.feasible() => match warm::point(inst, &p, &m, r) {
            Ok(x) => match m.violations(&x, 1e-6).into_iter().next() {
                None => {
                    out.warm_start = WarmStart::Accepted;
                    out.status = MipStatus::Feasible;
                    Some(x)
                }
                Some(v) => {
                    out.warm_start = WarmStart::Rejected(format!("violates {v}"));
                    None
                }
            },
            Err(e) => {
                out.warm_start = WarmStart::Rejected(e);
                None
            }
        },
        Some(_) => {
            out.warm_start = WarmStart::Rejected("the plan is not feasible".into());
            None
        }
        None => None,
    };
    out.build_s = started.elapsed().as_secs_f64();
    let left = opts.time_limit.map(|l| l.saturating_sub(started.elapsed()));
    if cancel.load(Ordering::Relaxed) || left.is_some_and(|l| l.is_zero()) {
        return out;
    }
    let watch = ffi::Watch::new(progress, cancel, m.offset, t0 + out.build_s);
    // Without a time limit the cut rounds alone bound the loop (deterministic runs).
    let cut_deadline = left.map(|l| Instant::now() + l / 4);
    let mut m = m;
    let cuts_started = Instant::now();
    let upper = start_point.as_ref().map(|x| m.objective(x) - m.offset);
    let (added, fixed) = cuts::add_subtour_cuts(
        &mut m,
        &p,
        &watch,
        cut_deadline,
        upper,
        start_point.as_deref(),
    );
    out.cuts_s = cuts_started.elapsed().as_secs_f64();
    if let Some(z) = &mut out.size {
        z.constraints = m.rows.len();
        z.cuts = added;
        z.fixed = fixed;
    }
    let mut start_point = start_point;
    let mut rounds = 0;
    loop {
        let left = opts.time_limit.map(|l| l.saturating_sub(started.elapsed()));
        if cancel.load(Ordering::Relaxed) || left.is_some_and(|l| l.is_zero()) {
            return out;
        }
        // The node limit is for the whole call, over all rounds.
        let mut round = opts.clone();
        if let Some(n) = opts.node_limit {
            let rest = n.saturating_sub(out.nodes);
            if rounds > 0 && rest == 0 {
                return out;
            }
            round.node_limit = Some(rest.max(1));
        }
        let Some(x) = solve_round(
            inst,
            &p,
            &m,
            &round,
            left,
            start_point.take(),
            &watch,
            fallback.as_ref(),
            &mut out,
        ) else {
            return out;
        };
        if !inst.curved() && !inst.prices_matter() {
            return out;
        }
        // With charging curves the model's gains are an upper bound, and
        // with prices it may charge less than the whole stay (which the
        // evaluator does not): the incumbent is proven only when the
        // evaluator reaches its value.
        // A partial solve (ALNS's exact repair) keeps its one round: the
        // better of the incumbent's flags and the greedy planner's.
        let limit = if restrict.is_some_and(Restriction::partial) {
            0
        } else {
            CURVE_ROUNDS
        };
        match curve_round(inst, &p, &mut m, &x, &mut out) {
            Some(()) if rounds < limit => rounds += 1,
            _ => return out,
        }
    }
}

/// Rounds of "exclude the incumbent and solve again" with charging curves.
const CURVE_ROUNDS: usize = 40;

/// One HiGHS solve of `m`: sets `out`'s status, bound, gap and plan; the
/// solution's columns when it has an incumbent.
#[allow(clippy::too_many_arguments)]
fn solve_round(
    inst: &Instance,
    p: &Prep,
    m: &Model,
    opts: &MipOptions,
    left: Option<Duration>,
    start_point: Option<Vec<f64>>,
    watch: &ffi::Watch,
    fallback: Option<&(Vec<Stop>, crate::eval::Cost)>,
    out: &mut MipOutcome,
) -> Option<Vec<f64>> {
    let mut hm = match to_highs(m) {
        Ok(hm) => hm,
        Err(e) => {
            out.diagnostics
                .push(format!("HiGHS could not take the model: {e}"));
            return None;
        }
    };
    set_options(&mut hm, opts, left);
    for (k, v) in &opts.highs {
        if let Err(e) = set_raw(&mut hm, k, v) {
            out.diagnostics.push(e);
        }
    }
    if let Some(x) = &start_point {
        if hm.try_set_solution(Some(x), None, None, None).is_err() {
            out.warm_start = WarmStart::Rejected("HiGHS refused it".into());
        }
    }
    let solve_started = Instant::now();
    let solved = ffi::solve(hm, watch);
    out.solve_s += solve_started.elapsed().as_secs_f64();
    let mut solved = match solved {
        Ok(s) => s,
        Err(e) => {
            out.diagnostics.push(format!("HiGHS failed: {e:?}"));
            return None;
        }
    };
    out.nodes += ffi::node_count(&solved);
    let has_plan = solved.primal_solution_status() == HighsSolutionStatus::Feasible;
    // Rounds after the first (charging curves) excluded plans worth at least the best found.
    let excluded = m.rows.iter().any(|r| r.tag == Tag::NoGood);
    let had_plan = excluded && out.cost.is_some_and(|c| c.feasible());
    out.status = match solved.status() {
        HighsModelStatus::Optimal if has_plan => MipStatus::Optimal,
        HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible if had_plan => {
            // Only after excluding plans (charging curves): the best found is optimal.
            MipStatus::Optimal
        }
        HighsModelStatus::Infeasible | HighsModelStatus::UnboundedOrInfeasible => {
            MipStatus::Infeasible
        }
        _ if has_plan => MipStatus::Feasible,
        HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::ReachedInterrupt
        | HighsModelStatus::ReachedMemoryLimit
            if had_plan =>
        {
            MipStatus::Feasible
        }
        HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::ReachedInterrupt
        | HighsModelStatus::ReachedMemoryLimit => MipStatus::NoSolution,
        s => {
            out.diagnostics
                .push(format!("HiGHS ended with status {s:?}"));
            MipStatus::NoSolution
        }
    };
    let best_true = out
        .cost
        .filter(|c| excluded && c.feasible())
        .map(|c| c.objective);
    if let Ok(b) = solved.double_info_value(c"mip_dual_bound")
        && b.is_finite()
    {
        // Plans excluded in earlier rounds are worth at least the best found.
        let b = b + m.offset;
        out.bound = Some(best_true.map_or(b, |t| b.min(t)));
    } else if out.status == MipStatus::Optimal && !has_plan {
        out.bound = best_true;
    }
    if out.status == MipStatus::Infeasible {
        out.bound = None;
        out.diagnostics =
            infeasible_diagnostics(inst, p, m, &mut solved, fallback.map(|f| &f.0[..]));
        return None;
    }
    if !has_plan {
        return None;
    }
    let x = solved.get_solution().columns().to_vec();
    out.mip_objective = Some(solved.objective_value() + m.offset);
    out.gap = Some(solved.mip_gap()).filter(|g| g.is_finite());
    adopt(inst, p, m, &x, out);
    Some(x)
}

/// After a solve with charging curves: keeps the better of the incumbent's
/// route with its flags and with the greedy planner's flags; when the
/// evaluator does not reach the model's value, excludes that route with
/// those flags (a no-good row) and asks for another round (`Some`).
fn curve_round(
    inst: &Instance,
    p: &Prep,
    m: &mut Model,
    x: &[f64],
    out: &mut MipOutcome,
) -> Option<()> {
    let route = warm::route(inst, p, m, x)?;
    let mut planned = route.clone();
    let greedy = crate::eval::plan_charging(inst, &mut planned, &mut Vec::new());
    let best = out.cost.filter(|c| c.feasible()).map(|c| c.objective);
    if greedy.feasible() && best.is_none_or(|b| greedy.objective < b - 1e-12) {
        out.route = Some(planned);
        out.cost = Some(greedy);
    }
    let model_f = out.mip_objective?;
    let best = out.cost.filter(|c| c.feasible()).map(|c| c.objective);
    let proven_tol = |f: f64| f <= model_f + 1e-7 * model_f.abs().max(1.0);
    if best.is_some_and(proven_tol) {
        // The relaxation's value is reached: the plan found is as good as its bound.
        if out.status == MipStatus::Optimal {
            out.bound = Some(out.bound.map_or(model_f, |b| b.min(model_f)));
        }
        return None;
    }
    if out.status != MipStatus::Optimal {
        return None;
    }
    // Not proven: the route with these flags is worth less in truth.
    out.status = if best.is_some() {
        MipStatus::Feasible
    } else {
        MipStatus::NoSolution
    };
    out.bound = Some(best.map_or(model_f, |b| b.min(model_f)));
    no_good(m, p, x);
    Some(())
}

/// A row that removes exactly this route (its drives) with these charge
/// flags at the nodes it visits.
fn no_good(m: &mut Model, p: &Prep, x: &[f64]) {
    let mut lin = model::Lin::default();
    let mut count = 0.0;
    let mut visited = vec![false; p.nodes.len()];
    for (a, arc) in p.arcs.iter().enumerate() {
        if x[m.idx.x[a]] > 0.5 {
            lin = lin.col(m.idx.x[a], 1.0);
            count += 1.0;
            visited[arc.to] = true;
        }
    }
    for (v, seen) in visited.iter().enumerate() {
        if let (true, Some(r)) = (*seen, m.idx.r[v]) {
            if x[r] > 0.5 {
                lin = lin.col(r, 1.0);
                count += 1.0;
            } else {
                lin = lin.col(r, -1.0);
            }
        }
    }
    m.row(lin, Sense::Le, count - 1.0, Tag::NoGood);
}

/// Takes the MIP's route when the evaluator agrees it is feasible (and no
/// worse than the warm start).
fn adopt(inst: &Instance, p: &Prep, m: &Model, x: &[f64], out: &mut MipOutcome) {
    let Some(route) = warm::route(inst, p, m, x) else {
        out.diagnostics
            .push("the MIP's solution does not form a route".into());
        out.status = if out.route.is_some() {
            MipStatus::Feasible
        } else {
            MipStatus::NoSolution
        };
        return;
    };
    let cost = evaluate(inst, &route);
    if !cost.feasible() && (inst.curved() || inst.prices_matter()) {
        // Expected with charging curves: `curve_round` re-plans and decides.
        return;
    }
    if !cost.feasible() {
        out.diagnostics
            .push("the evaluator rejects the MIP's plan (numerical tolerance)".into());
        out.status = if out.cost.is_some_and(|c| c.feasible()) {
            MipStatus::Feasible
        } else {
            MipStatus::NoSolution
        };
        return;
    }
    let better = out
        .cost
        .is_none_or(|c| !c.feasible() || cost.objective <= c.objective + 1e-12);
    if better {
        out.route = Some(route);
        out.cost = Some(cost);
    }
}

/// Diagnostics when HiGHS proved infeasibility that the simple checks missed.
fn infeasible_diagnostics(
    inst: &Instance,
    p: &Prep,
    m: &Model,
    solved: &mut highs::SolvedModel,
    heuristic: Option<&[Stop]>,
) -> Vec<String> {
    let mut d = vec![
        "no visit order meets every time window, the order of fixed events and separators and the range \
         (proven by the MIP)"
            .to_string(),
    ];
    if m.rows.len() <= IIS_MAX_ROWS {
        let mut named: Vec<String> = ffi::iis_rows(solved, m.rows.len())
            .into_iter()
            .filter_map(|r| m.rows.get(r))
            .filter_map(|r| describe(inst, p, r.tag))
            .collect();
        named.sort();
        named.dedup();
        if !named.is_empty() {
            d.push(format!("conflicting constraints: {}", named.join("; ")));
        }
    }
    if let Some(route) = heuristic {
        d.extend(diagnose::heuristic_violations(inst, route));
    }
    d
}

/// A row's meaning in the user's terms, where it names an event.
fn describe(inst: &Instance, p: &Prep, tag: Tag) -> Option<String> {
    let ev = |i: usize| {
        inst.events
            .get(i)
            .map_or("the end".to_string(), |e| e.name.clone())
    };
    let node = |v: usize| p.nodes[v].ev.map_or("the end".to_string(), ev);
    Some(match tag {
        Tag::Window(i) | Tag::Begin(i) => format!("the time window of {}", ev(i)),
        Tag::Night(i) => format!("the minimum night at {}", ev(i)),
        Tag::Drive(a) => format!(
            "the drive from {} to {}",
            from_name(inst, p, a),
            node(p.arcs[a].to)
        ),
        Tag::Range(a) => format!(
            "the range from {} to {}",
            from_name(inst, p, a),
            node(p.arcs[a].to)
        ),
        Tag::Order(i, j) => format!("{} before {}", ev(i), ev(j)),
        Tag::FlowIn(i) | Tag::FlowOut(i) => format!("visiting {}", ev(i)),
        Tag::GainRate(v) => format!("the charging power at {}", node(v)),
        Tag::GainCap(i) | Tag::GainOn(i) => format!("charging at {}", ev(i)),
        Tag::EndIn | Tag::Energy => "the range at the end".to_string(),
        _ => return None,
    })
}

fn from_name(inst: &Instance, p: &Prep, a: usize) -> String {
    p.nodes[p.arcs[a].from]
        .ev
        .map_or("the start".to_string(), |i| inst.events[i].name.clone())
}

/// The model through good_lp (NOTES-crates.md §1), as a `highs::Model`.
pub(crate) fn to_highs(m: &Model) -> Result<highs::Model, String> {
    let mut vars = ProblemVariables::new();
    let cols: Vec<Variable> = m
        .cols
        .iter()
        .map(|c| {
            let def = variable().min(c.lo).max(c.hi);
            vars.add(if c.integer { def.integer() } else { def })
        })
        .collect();
    let mut objective = Expression::with_capacity(m.cols.len());
    for (c, &v) in m.cols.iter().zip(&cols) {
        if c.cost != 0.0 {
            objective.add_mul(c.cost, v);
        }
    }
    let mut problem = vars.minimise(objective).using(good_lp::highs);
    for r in &m.rows {
        let mut e = Expression::with_capacity(r.terms.len());
        for &(j, a) in &r.terms {
            e.add_mul(a, cols[j]);
        }
        problem.add_constraint(match r.sense {
            Sense::Le => e.leq(r.rhs),
            Sense::Ge => e.geq(r.rhs),
            Sense::Eq => e.eq(r.rhs),
        });
    }
    problem.try_into_inner().map_err(|e| e.to_string())
}

/// Limits, threads, seed and gaps.
fn set_options(hm: &mut highs::Model, opts: &MipOptions, left: Option<Duration>) {
    if let Some(l) = left {
        hm.set_option("time_limit", l.as_secs_f64().max(1e-3));
    }
    if let Some(n) = opts.node_limit {
        hm.set_option("mip_max_nodes", i32::try_from(n).unwrap_or(i32::MAX));
    }
    hm.set_option("threads", i32::try_from(opts.threads.max(1)).unwrap_or(1));
    hm.set_option("random_seed", (opts.seed % (i32::MAX as u64)) as i32);
    hm.set_option("mip_rel_gap", opts.rel_gap.max(0.0));
    hm.set_option("mip_abs_gap", ABS_GAP);
}

/// One raw HiGHS option, typed by what its text parses as.
fn set_raw(hm: &mut highs::Model, k: &str, v: &str) -> Result<(), String> {
    let set = if let Ok(i) = v.parse::<i32>() {
        hm.try_set_option(k, i)
    } else if let Ok(f) = v.parse::<f64>() {
        hm.try_set_option(k, f)
    } else if let Ok(b) = v.parse::<bool>() {
        hm.try_set_option(k, b)
    } else {
        hm.try_set_option(k, v)
    };
    set.map_err(|e| format!("HiGHS option {k}={v}: {e:?}"))
}
