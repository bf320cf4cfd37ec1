//! The early stop of `auto` (docs/heuristics.md, "Stopping early"), tested
//! with iteration budgets only: without a time limit the patience counts
//! iterations, so every run here is deterministic.

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, to_plan};
use evplan::instance::Instance;
use evplan::solve::{self, Context, NoProgress, Patience, Solution, StopRule};

fn prepared(events: usize, seed: u64) -> (evplan::model::Trip, Instance) {
    let trip = generate(&GenParams::new(events, 0, seed));
    let inst = solve::prepare(&trip).expect("a generated trip compiles");
    (trip, inst)
}

fn auto(inst: &Instance, iterations: u64, early: Option<Patience>, seed: u64) -> Solution {
    let stop = StopRule {
        early,
        ..StopRule::iterations(iterations)
    };
    let mut ctx = Context::new(stop, seed, &NoProgress);
    solve::by_name("auto")
        .expect("auto is registered")
        .solve(inst, &mut ctx)
}

/// A short patience, so that the tests stall quickly.
const QUICK: Patience = Patience {
    factor: 1.0,
    min_s: 0.0,
    min_iterations: 40,
};

#[test]
fn without_the_early_stop_auto_runs_its_whole_iteration_budget() {
    let (_, inst) = prepared(30, 5);
    let full = auto(&inst, 3_000, None, 1);
    assert_eq!(full.iterations, 3_000);
}

#[test]
fn with_it_auto_stops_when_a_round_of_phases_improves_nothing() {
    for (events, seed) in [(30, 5), (45, 9)] {
        let (trip, inst) = prepared(events, seed);
        let early = auto(&inst, 200_000, Some(QUICK), 1);
        assert!(
            early.iterations < 200_000,
            "N = {events}: stopped at the budget ({} iterations)",
            early.iterations
        );
        // Each phase line of the statistics is one turn; every heuristic had one.
        let turns: Vec<&str> = early
            .stats
            .iter()
            .filter(|(k, _)| k.starts_with("phase "))
            .map(|(k, _)| k.as_str())
            .collect();
        assert!(turns.contains(&"phase alns"), "{turns:?}");
        assert!(turns.contains(&"phase tabu"), "{turns:?}");
        // The last round improved nothing.
        let last_round: Vec<&(String, String)> = early
            .stats
            .iter()
            .filter(|(k, _)| k.starts_with("phase "))
            .rev()
            .take(2)
            .collect();
        assert!(
            last_round.iter().all(|(_, v)| !v.contains("improved")),
            "{last_round:?}"
        );
        // The plan passes the independent verifier.
        let meta = PlanMeta {
            solver: early.solver.clone(),
            optimal: early.optimal,
            bound: early.bound,
            seed: 1,
            iterations: early.iterations,
            wall_s: 0.0,
        };
        let plan = to_plan(&inst, &early.route, &meta);
        if plan.status != "infeasible" {
            let report = evplan::verify::verify(&trip, &plan);
            assert!(report.is_ok(), "N = {events}: {report}");
        }
    }
}

#[test]
fn the_early_stop_is_deterministic_and_no_worse_than_its_start() {
    let (_, inst) = prepared(30, 12);
    let a = auto(&inst, 100_000, Some(QUICK), 3);
    let b = auto(&inst, 100_000, Some(QUICK), 3);
    assert_eq!(a.route, b.route);
    assert_eq!(a.iterations, b.iterations);
    let bfd = evplan::eval::evaluate(&inst, &solve::bfd::bfd_route(&inst));
    assert!(!solve::better(&bfd, &a.cost));
}

/// The iterations of each phase line of a hybrid's statistics, in order.
fn phase_iterations(sol: &Solution) -> Vec<(String, u64)> {
    sol.stats
        .iter()
        .filter(|(k, _)| k.starts_with("phase "))
        .map(|(k, v)| {
            let its = v
                .split(", ")
                .find_map(|p| p.strip_suffix(" iterations"))
                .and_then(|n| n.parse().ok())
                .expect("a phase line counts its iterations");
            (k.clone(), its)
        })
        .collect()
}

#[test]
fn the_rounds_grow_and_every_phase_runs_its_whole_share() {
    // N = 30: no MIP, ALNS 60 % and TS 40 % of each round.
    let (_, inst) = prepared(30, 5);
    let budget = 64_000u64;
    let early = auto(&inst, budget, Some(QUICK), 1);
    let phases = phase_iterations(&early);
    assert!(phases.len() >= 4, "at least two rounds: {phases:?}");
    for (k, (name, its)) in phases.iter().enumerate() {
        let round = solve::hybrid::ROUND_SHARES[k / 2];
        let share = if name == "phase alns" { 0.6 } else { 0.4 };
        assert_eq!(
            *its,
            (budget as f64 * share * round).round() as u64,
            "{name} of round {}: {phases:?}",
            k / 2
        );
    }
    // The shares sum to the whole budget: a run that keeps improving uses it all.
    let total: f64 = solve::hybrid::ROUND_SHARES.iter().sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn on_a_small_trip_the_mip_closes_the_gap_and_auto_says_so() {
    let (_, inst) = prepared(8, 3);
    let sol = auto(&inst, 100_000, Some(Patience::default()), 1);
    let bound = sol.bound.expect("a proven bound");
    let gap = sol.cost.objective - bound;
    assert!(
        gap <= solve::hybrid::EARLY_GAP * sol.cost.objective,
        "gap {gap}: {:?}",
        sol.stats
    );
    assert!(sol.iterations < 100_000, "stopped before the budget");
}

#[test]
fn a_plan_within_the_gap_tolerance_of_its_bound_is_reported_optimal_and_says_so() {
    let (trip, inst) = prepared(8, 3);
    let route = solve::bfd::bfd_route(&inst);
    let f = evplan::eval::evaluate(&inst, &route).objective;
    let plan_with = |bound: Option<f64>, optimal: bool| {
        let meta = PlanMeta {
            solver: "mip".into(),
            optimal,
            bound,
            seed: 1,
            iterations: 1,
            wall_s: 0.0,
        };
        to_plan(&inst, &route, &meta)
    };
    // Within 0.01 %: optimal, with its gap, and the text says how.
    let near = plan_with(Some(f * (1.0 - 5e-5)), false);
    assert_eq!(near.status, "optimal");
    let gap = near.gap.expect("a gap");
    assert!((gap - 5e-5).abs() < 1e-9, "{gap}");
    assert_eq!(near.status_text(), "optimal (gap ≤ 0.01 %)");
    assert!(evplan::verify::verify(&trip, &near).is_ok());
    // Beyond it: feasible.
    let far = plan_with(Some(f * (1.0 - 1e-3)), false);
    assert_eq!(far.status, "feasible");
    assert_eq!(far.status_text(), "feasible");
    // Proven (the solver's own tolerance): plain "optimal".
    let proven = plan_with(Some(f), true);
    assert_eq!(proven.status_text(), "optimal");
    // No bound: no gap.
    assert_eq!(plan_with(None, false).gap, None);
    // A plan file written before `gap` existed still reads.
    let mut json = serde_json::to_value(&near).expect("json");
    json.as_object_mut().expect("an object").remove("gap");
    let old: evplan::io::plan::PlanJson = serde_json::from_value(json).expect("reads");
    assert_eq!(old.gap, None);
    assert_eq!(old.status_text(), "optimal");
}
