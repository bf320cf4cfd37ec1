//! The BFD plan of every sample trip and of 50 generated trips passes the
//! independent verifier (or is a clear infeasible with reasons).

use std::path::Path;

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, evaluate, to_plan};
use evplan::model::Trip;
use evplan::solve::{bfd::bfd_route, prepare};
use evplan::verify::verify;

fn meta() -> PlanMeta {
    PlanMeta {
        solver: "bfd".into(),
        optimal: false,
        bound: None,
        seed: 1,
        iterations: 1,
        wall_s: 0.0,
    }
}

/// Plans a trip with BFD and checks the plan; returns whether it was feasible.
fn check(trip: &Trip, what: &str) -> bool {
    let inst = prepare(trip).unwrap_or_else(|e| panic!("{what}: {e}"));
    let route = bfd_route(&inst);
    let plan = to_plan(&inst, &route, &meta());
    let cost = evaluate(&inst, &route);
    assert!((plan.objective - cost.objective).abs() <= 1e-9 * cost.objective.abs().max(1.0));
    if plan.status == "infeasible" {
        assert!(
            !plan.diagnostics.is_empty(),
            "{what}: infeasible without a reason"
        );
        return false;
    }
    let report = verify(trip, &plan);
    assert!(report.is_ok(), "{what}: {report}");
    assert!(
        (report.recomputed.objective - plan.objective).abs()
            <= 1e-6 * plan.objective.abs().max(1e-9)
    );
    true
}

#[test]
fn bfd_plans_of_the_sample_trips_verify() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sample-trips");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("sample-trips/ exists") {
        let path = entry.expect("readable").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let loaded = evplan::io::load(&path).unwrap_or_else(|e| panic!("{e}"));
            if matches!(loaded.trip.travel, Some(evplan::model::Travel::Engine(_))) {
                continue; // needs a routing engine; its `-matrix.toml` copy is planned instead
            }
            assert!(
                check(&loaded.trip, &path.display().to_string()),
                "{}: BFD plan infeasible",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 3, "at least three sample trips, found {n}");
}

#[test]
fn bfd_plans_of_fifty_generated_trips_verify() {
    let mut feasible = 0;
    for seed in 1..=50u64 {
        let events = [5, 10, 20, 40, 80, 120][seed as usize % 6];
        let days = 1 + (seed as usize % 5);
        let trip = generate(&GenParams::new(events, days, seed));
        if check(&trip, &format!("generated seed {seed}, {events} events")) {
            feasible += 1;
        }
    }
    // The generator makes trips with a known feasible schedule; BFD should find most.
    // Measured: 50 of 50 (docs/reliability.md); a margin of two.
    assert!(
        feasible >= 48,
        "only {feasible} of 50 generated trips got a feasible BFD plan"
    );
}

/// Generated trips of `events` events with these shares of fixed and typed events,
/// seeds 1..=`count`: random days for odd seeds, 1–5 days (tighter) for
/// even ones. Returns how many got a feasible BFD plan (every plan is
/// checked as above).
fn feasible_count(events: usize, fixed_share: f64, typed_share: f64, count: u64) -> usize {
    (1..=count)
        .filter(|&seed| {
            let days = if seed % 2 == 1 {
                0
            } else {
                1 + (seed as usize / 2) % 5
            };
            let mut p = GenParams::new(events, days, seed);
            p.fixed_share = fixed_share;
            p.typed_share = typed_share;
            let trip = generate(&p);
            check(&trip, &format!("generated seed {seed}, {events} events"))
        })
        .count()
}

/// Measured (docs/reliability.md): 300 of the 300 default trips (299 before
/// the charge-moving repair); 99 of 100 at 120 events with 90 % fixed and
/// half the flexible events typed (94 before). The bounds leave a margin of
/// a few trips, so a regression still fails.
#[test]
fn bfd_finds_a_feasible_plan_for_almost_every_generated_trip() {
    let mut total = 0;
    for events in [30, 60, 120] {
        total += feasible_count(events, 0.35, 0.3, 100);
    }
    assert!(
        total >= 298,
        "only {total} of 300 generated trips got a feasible BFD plan"
    );
    let tight = feasible_count(120, 0.9, 0.5, 100);
    eprintln!("feasible BFD plans: {total} of 300 default trips, {tight} of 100 tight ones");
    assert!(
        tight >= 96,
        "only {tight} of 100 trips with many fixed events got a feasible BFD plan"
    );
}
