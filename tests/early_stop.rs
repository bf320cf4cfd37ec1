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

#[test]
fn patience_grows_with_the_iteration_of_the_last_improvement() {
    // With a patience of at least 40 iterations and as many again as the
    // best took to find, a longer least patience never stops sooner.
    let (_, inst) = prepared(30, 5);
    let short = auto(&inst, 200_000, Some(QUICK), 1);
    let long = auto(
        &inst,
        200_000,
        Some(Patience {
            min_iterations: 400,
            ..QUICK
        }),
        1,
    );
    assert!(long.iterations > short.iterations);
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
