//! Property tests (issue 7): random generated trips — N ≤ 40, separators,
//! typed events, tight batteries, impossible deadlines — × every solver with
//! a small iteration budget. Every feasible plan passes the independent
//! verifier, the evaluator, the plan and the verifier agree on the
//! objective, infeasible plans say why, and on tiny trips no solver beats
//! the MIP's proven optimum.
//!
//! Deterministic: fixed proptest seed (ChaCha), no persistence, solvers
//! stopped by iterations only. The default run is small; the thousands-of-trips
//! run is `#[ignore]`d and run by `scripts/nightly.sh`.

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, evaluate, to_plan};
use evplan::model::Trip;
use evplan::model::validate::validate;
use evplan::solve::{self, Context, NoProgress, StopRule};
use evplan::verify::verify;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// Iterations for each heuristic (MIP: branch-and-bound nodes).
const BUDGET: u64 = 60;
/// The MIP runs on trips up to this many events in the mixed property.
const MIP_MAX_EVENTS: usize = 8;

/// How the generated trip is made harder.
#[derive(Debug, Clone, Copy)]
enum Twist {
    /// As generated.
    None,
    /// Little range left and a small battery: charging matters.
    TightBattery,
    /// An end deadline one hour after the start: usually infeasible.
    Deadline,
}

/// The trip for these parameters, or `None` if the twist made it invalid.
fn make(
    events: usize,
    days: usize,
    seed: u64,
    fixed: f64,
    typed: f64,
    twist: Twist,
) -> Option<Trip> {
    if std::env::var_os("EVPLAN_PROPERTY_TRACE").is_some() {
        // A crash in native code ends the process before proptest can report
        // the case; this line names it.
        eprintln!(
            "case: events {events} days {days} seed {seed} fixed {fixed:?} typed {typed:?} {twist:?}"
        );
    }
    let mut p = GenParams::new(events, days.min(events.div_ceil(2)), seed);
    p.fixed_share = fixed;
    p.typed_share = typed;
    let mut trip = generate(&p);
    match twist {
        Twist::None => {}
        Twist::TightBattery => {
            let v = &mut trip.vehicle;
            v.max_range_km = v.max_range_km.min(v.reserve_km + 60.0);
            v.range_km = v.reserve_km + 5.0;
        }
        Twist::Deadline => {
            let end = trip.end.get_or_insert(evplan::model::End {
                place: None,
                latest: None,
            });
            end.latest = Some(trip.start.at + chrono::TimeDelta::hours(1));
        }
    }
    validate(&trip)
        .iter()
        .all(|i| !i.is_error())
        .then_some(trip)
}

fn twist() -> impl Strategy<Value = Twist> {
    prop_oneof![
        3 => Just(Twist::None),
        2 => Just(Twist::TightBattery),
        1 => Just(Twist::Deadline),
    ]
}

fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 200,
        ..Config::default()
    }
}

/// Trips in the large run: `EVPLAN_PROPERTY_CASES`, default 2,000.
fn large_cases() -> u32 {
    std::env::var("EVPLAN_PROPERTY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2_000)
}

/// One solver's objective on a trip, after every check; `None` when infeasible.
struct Outcome {
    objective: Option<f64>,
    optimal: bool,
}

/// Runs `name` on `trip` and checks its plan against the verifier.
fn run(trip: &Trip, name: &str, budget: u64, seed: u64) -> Result<Outcome, TestCaseError> {
    if std::env::var_os("EVPLAN_PROPERTY_TRACE").is_some() {
        eprintln!("  solver {name}, budget {budget}");
    }
    let inst = solve::prepare(trip).map_err(|e| TestCaseError::fail(format!("prepare: {e}")))?;
    let solver =
        solve::by_name(name).ok_or_else(|| TestCaseError::fail(format!("no solver {name}")))?;
    let mut ctx = Context::new(StopRule::iterations(budget), seed, &NoProgress);
    let sol = solver.solve(&inst, &mut ctx);
    let cost = evaluate(&inst, &sol.route);
    let meta = PlanMeta {
        solver: sol.solver.clone(),
        optimal: sol.optimal,
        bound: sol.bound,
        seed,
        iterations: sol.iterations,
        wall_s: 0.0,
    };
    let mut plan = to_plan(&inst, &sol.route, &meta);
    let tol = |x: f64| 1e-6 * x.abs().max(1.0);
    prop_assert!(
        (plan.objective - cost.objective).abs() <= tol(cost.objective),
        "{name}: plan f {} ≠ evaluator f {}",
        plan.objective,
        cost.objective
    );
    prop_assert!(
        (sol.cost.objective - cost.objective).abs() <= tol(cost.objective),
        "{name}: solver f {} ≠ evaluator f {}",
        sol.cost.objective,
        cost.objective
    );
    if plan.status == "infeasible" {
        prop_assert!(
            !cost.feasible(),
            "{name}: infeasible plan of a feasible route"
        );
        for reason in solve::diagnose::diagnose(&inst) {
            if !plan.diagnostics.contains(&reason) {
                plan.diagnostics.push(reason);
            }
        }
        prop_assert!(
            !plan.diagnostics.is_empty(),
            "{name}: infeasible without a reason"
        );
        return Ok(Outcome {
            objective: None,
            optimal: false,
        });
    }
    let report = verify(trip, &plan);
    prop_assert!(report.is_ok(), "{name}: {report}");
    prop_assert!(
        (report.recomputed.objective - plan.objective).abs() <= tol(plan.objective),
        "{name}: verifier f {} ≠ plan f {}",
        report.recomputed.objective,
        plan.objective
    );
    if let Some(b) = sol.bound {
        prop_assert!(
            b <= cost.objective + tol(cost.objective),
            "{name}: bound {b} above f {}",
            cost.objective
        );
    }
    Ok(Outcome {
        objective: Some(cost.objective),
        optimal: sol.optimal,
    })
}

/// Every solver on one trip.
fn every_solver(trip: &Trip, seed: u64) -> Result<(), TestCaseError> {
    for name in solve::registry::names() {
        if (name == "mip" || name == "exact") && trip.events.len() > MIP_MAX_EVENTS {
            continue;
        }
        run(trip, name, BUDGET, seed)?;
    }
    Ok(())
}

/// No solver's feasible plan is better than the MIP's proven optimum.
fn none_beats_the_mip(trip: &Trip, seed: u64) -> Result<(), TestCaseError> {
    let mip = run(trip, "mip", 100_000, seed)?;
    let Some(best) = mip.objective.filter(|_| mip.optimal) else {
        return Ok(());
    };
    for name in solve::registry::names().iter().filter(|n| **n != "mip") {
        if let Some(f) = run(trip, name, 200, seed)?.objective {
            prop_assert!(
                f >= best - 1e-6 * best.abs().max(1.0),
                "{name} found f = {f} below the MIP's proven optimum {best}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(8, 7))]

    #[test]
    fn every_solver_gives_verified_plans(
        events in 2usize..=40, days in 1usize..=4, seed in any::<u64>(),
        fixed in 0.0f64..=1.0, typed in 0.0f64..=1.0, twist in twist(),
    ) {
        let Some(trip) = make(events, days, seed, fixed, typed, twist) else {
            return Ok(());
        };
        every_solver(&trip, seed)?;
    }
}

proptest! {
    #![proptest_config(config(6, 11))]

    #[test]
    fn on_tiny_trips_no_solver_beats_the_mip(
        events in 2usize..=5, days in 1usize..=2, seed in any::<u64>(),
        fixed in 0.0f64..=1.0, typed in 0.0f64..=1.0, twist in twist(),
    ) {
        let Some(trip) = make(events, days, seed, fixed, typed, twist) else {
            return Ok(());
        };
        none_beats_the_mip(&trip, seed)?;
    }
}

proptest! {
    #![proptest_config(config(large_cases(), 2026))]

    /// The large run: thousands of trips (scripts/nightly.sh).
    #[test]
    #[ignore = "the large run: scripts/nightly.sh"]
    fn thousands_of_trips_every_solver_verified(
        events in 2usize..=40, days in 1usize..=4, seed in any::<u64>(),
        fixed in 0.0f64..=1.0, typed in 0.0f64..=1.0, twist in twist(),
    ) {
        let Some(trip) = make(events, days, seed, fixed, typed, twist) else {
            return Ok(());
        };
        every_solver(&trip, seed)?;
        if trip.events.len() <= 5 {
            none_beats_the_mip(&trip, seed)?;
        }
    }
}

/// Regression: the 2,000-trip run (proptest seed 2026, about case 1,670)
/// crashed in HiGHS's IIS call during the hybrid's MIP phase on this trip.
#[test]
fn regression_iis_crash_in_the_hybrids_mip_phase() {
    let trip = make(
        14,
        2,
        5_642_744_436_013_271_880,
        0.081_707_203_865_688_6,
        0.655_048_626_138_226_5,
        Twist::None,
    )
    .expect("a valid trip");
    every_solver(&trip, 5_642_744_436_013_271_880).unwrap();
}
