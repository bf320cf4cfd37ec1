//! The exact MIP solver (`--solver mip`): against exhaustive enumeration on
//! tiny trips, on generated and sample trips through the independent
//! verifier, the partial solve of ALNS's exact repair, limits, cancellation,
//! progress and infeasibility diagnostics. No test depends on wall time.
#![allow(clippy::manual_is_multiple_of, clippy::type_complexity)]

use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::Ordering;

use chrono::{NaiveDateTime, TimeDelta};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, Stop, evaluate, to_plan};
use evplan::instance::Instance;
use evplan::model::*;
use evplan::solve::mip::{Mip, MipOptions, MipStatus, check_plan, repair, solve_exact};
use evplan::solve::{
    Context, NoProgress, Progress, ProgressEvent, Solution, Solver, StopRule, bfd, prepare,
};
use evplan::verify::verify;

#[path = "common/tiny.rs"]
mod tiny_trips;
use tiny_trips::{day, enumerate, tiny};

fn stat<'a>(s: &'a Solution, key: &str) -> Option<&'a str> {
    s.stats
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

fn mip(inst: &Instance, stop: StopRule) -> Solution {
    let mut ctx = Context::new(stop, 1, &NoProgress);
    Mip.solve(inst, &mut ctx)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-3)
}

/// The model admits every plan the evaluator finds feasible, with the
/// evaluator's f (a self-test of the formulation).
fn assert_model_agrees<'a>(
    inst: &Instance,
    plans: impl Iterator<Item = &'a Vec<Stop>>,
    what: &str,
) {
    for r in plans {
        let model =
            check_plan(inst, r).unwrap_or_else(|e| panic!("{what}: model rejects {r:?}: {e:?}"));
        assert!(
            close(model, evaluate(inst, r).objective, 1e-7),
            "{what}: model f {model}"
        );
    }
}

/// The plan passes the independent verifier and its objective is the MIP's.
fn assert_verified(trip: &Trip, inst: &Instance, s: &Solution, what: &str) {
    let meta = PlanMeta {
        solver: "mip".into(),
        optimal: s.optimal,
        bound: s.bound,
        seed: 1,
        iterations: 1,
        wall_s: 0.0,
    };
    let plan = to_plan(inst, &s.route, &meta);
    let report = verify(trip, &plan);
    assert!(report.is_ok(), "{what}: {report}");
    // With curves the last round's incumbent may be worse than the best plan
    // of an earlier round, which is then proven by the last round's bound.
    if s.optimal && !inst.curved() && !inst.prices_matter() {
        let mip_obj: f64 = stat(s, "mip_objective")
            .and_then(|v| v.parse().ok())
            .expect("mip_objective");
        assert!(
            close(mip_obj, s.cost.objective, 1e-6),
            "{what}: MIP {mip_obj} vs evaluator {}",
            s.cost.objective
        );
        assert!(close(plan.objective, s.cost.objective, 1e-9), "{what}");
    }
}

#[test]
fn mip_matches_exhaustive_enumeration_on_tiny_trips() {
    let (mut feasible, mut infeasible, mut charging, mut typed, mut nights) = (0, 0, 0, 0, 0);
    // Trips where reduced-cost fixing against the warm start removed something.
    let mut fixed = 0;
    for seed in 0..40u64 {
        let trip = tiny(seed);
        let inst = prepare(&trip).expect("compiles");
        let (best, sample) = enumerate(&inst, |_| true);
        let s = mip(&inst, StopRule::default());
        let what = format!("tiny {seed}");
        match best {
            None => {
                infeasible += 1;
                assert_eq!(
                    stat(&s, "status"),
                    Some("infeasible"),
                    "{what}: {:?}",
                    s.stats
                );
                assert!(stat(&s, "diagnostic").is_some(), "{what}: no diagnostic");
            }
            Some((f, route)) => {
                feasible += 1;
                charging += usize::from(route.iter().any(|s| s.charge));
                typed += usize::from(inst.events.iter().any(|e| e.cands.len() > 1));
                nights += usize::from(inst.days > 1);
                fixed += usize::from(stat(&s, "fixed").is_some_and(|v| v != "0"));
                assert!(s.optimal, "{what}: {:?}", s.stats);
                assert!(s.cost.feasible(), "{what}");
                assert!(
                    close(s.cost.objective, f, 1e-6),
                    "{what}: MIP {} vs enumeration {f}",
                    s.cost.objective
                );
                assert!(
                    s.bound.is_some_and(|b| b <= f + 1e-6),
                    "{what}: bound {:?}",
                    s.bound
                );
                assert_verified(&trip, &inst, &s, &what);
                assert_model_agrees(&inst, sample.iter().chain([&route]), &what);
            }
        }
    }
    assert!(
        feasible >= 20 && infeasible >= 5,
        "{feasible} feasible, {infeasible} infeasible"
    );
    assert!(
        charging >= 5 && typed >= 5 && nights >= 5,
        "{charging} charging, {typed} typed, {nights} multi-day"
    );
    assert!(fixed >= 5, "reduced-cost fixing ran on {fixed} trips only");
}

/// A steeply tapering DC curve (full power to 30 %, 10 % of it at 100 %)
/// and an AC curve that drops above 40 %.
fn taper(trip: &mut Trip) {
    let v = &mut trip.vehicle;
    let pt = |soc_pct, kw| CurvePoint { soc_pct, kw };
    let (dc, ac) = (v.max_dc_kw, v.max_ac_kw);
    v.curves.dc = Some(vec![pt(0.0, dc), pt(30.0, dc), pt(100.0, 0.1 * dc)]);
    v.curves.ac = Some(vec![pt(0.0, ac), pt(40.0, ac), pt(100.0, 0.2 * ac)]);
}

#[test]
fn with_charging_curves_the_mip_matches_enumeration() {
    let (mut feasible, mut tapered) = (0, 0);
    for seed in 0..40u64 {
        let mut trip = tiny(seed);
        taper(&mut trip);
        let inst = prepare(&trip).expect("compiles");
        let (best, sample) = enumerate(&inst, |_| true);
        let s = mip(&inst, StopRule::default());
        let what = format!("tiny {seed} with curves");
        let Some((f, route)) = best else {
            assert!(
                !s.cost.feasible(),
                "{what}: a plan where enumeration found none"
            );
            continue;
        };
        feasible += 1;
        // The curve limits some session of the best plan.
        let flat = {
            let mut t = trip.clone();
            t.vehicle.curves = Curves::default();
            evaluate(&prepare(&t).expect("compiles"), &route)
        };
        tapered += usize::from(flat.end_range_km > evaluate(&inst, &route).end_range_km + 1e-6);
        assert!(s.optimal, "{what}: {:?}", s.stats);
        assert!(
            close(s.cost.objective, f, 1e-6),
            "{what}: MIP {} vs enumeration {f}",
            s.cost.objective
        );
        assert!(
            s.bound
                .is_some_and(|b| b <= f + 1e-6 && b >= f - 1e-6 * f.abs().max(1.0)),
            "{what}: bound {:?} vs {f}",
            s.bound
        );
        assert_verified(&trip, &inst, &s, &what);
        assert_model_agrees(&inst, sample.iter().chain([&route]), &what);
    }
    assert!(feasible >= 20, "{feasible} feasible");
    assert!(tapered >= 3, "the curve mattered on {tapered} trips only");
}

/// Prices on every charger of a tiny trip (different per station, so that
/// typed events choose between prices), a fee on some, and a cost weight.
fn priced(trip: &mut Trip, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    for st in &mut trip.stations {
        st.tariff.price_per_kwh = Some(rng.random_range(0.2..0.9));
        st.tariff.session_fee = rng.random_bool(0.3).then(|| rng.random_range(0.5..3.0));
    }
    for p in &mut trip.places {
        if let Some(c) = &mut p.charger {
            c.tariff.price_per_kwh = Some(rng.random_range(0.1..0.4));
        }
    }
    trip.preferences.cost = [0.2, 0.6, 2.0][(seed % 3) as usize];
}

#[test]
fn with_prices_and_a_cost_weight_the_mip_matches_enumeration() {
    let (mut feasible, mut paying, mut cheaper, mut proven) = (0, 0, 0, 0);
    for seed in 0..40u64 {
        let mut trip = tiny(seed);
        priced(&mut trip, seed);
        if seed % 2 == 1 {
            taper(&mut trip);
        }
        let inst = prepare(&trip).expect("compiles");
        let (best, sample) = enumerate(&inst, |_| true);
        let s = mip(&inst, StopRule::default());
        let what = format!("tiny {seed} with prices");
        let Some((f, route)) = best else {
            assert!(
                !s.cost.feasible(),
                "{what}: a plan where enumeration found none"
            );
            continue;
        };
        feasible += 1;
        let optimum = evaluate(&inst, &route);
        paying += usize::from(optimum.money > 0.0);
        // The same instance without the money term: its optimum pays at
        // least as much (argmins of g and g + w·M, any tie broken).
        let mut free = inst.clone();
        free.weights.cost = 0.0;
        if let (Some((_, r0)), _) = enumerate(&free, |_| true) {
            let m0 = evaluate(&inst, &r0).money;
            assert!(
                optimum.money <= m0 + 1e-9,
                "{what}: pays {} with the weight, {m0} without",
                optimum.money
            );
            cheaper += usize::from(optimum.money < m0 - 1e-9);
        }
        // The model may charge less than the whole stay to save money (the
        // evaluator never does), so it is a relaxation: its plan is never
        // better than the optimum, its bound never above it, and a plan it
        // calls optimal is the optimum (docs/mip.md, "Money").
        assert!(s.cost.feasible(), "{what}: {:?}", s.stats);
        assert!(
            s.cost.objective >= f - 1e-6 * f.abs().max(1.0),
            "{what}: MIP {} below enumeration {f}",
            s.cost.objective
        );
        assert!(
            s.bound.is_some_and(|b| b <= f + 1e-6),
            "{what}: bound {:?} vs {f}",
            s.bound
        );
        if s.optimal {
            proven += 1;
            assert!(
                close(s.cost.objective, f, 1e-6),
                "{what}: MIP {} vs enumeration {f}",
                s.cost.objective
            );
        }
        assert_verified(&trip, &inst, &s, &what);
        assert_model_agrees(&inst, sample.iter().chain([&route]), &what);
    }
    assert!(feasible >= 20, "{feasible} feasible");
    assert!(paying >= 5, "the optimum paid on {paying} trips only");
    assert!(
        cheaper >= 2,
        "the weight made {cheaper} optima cheaper only"
    );
    println!("{proven} of {feasible} feasible priced trips proven optimal");
    assert!(proven * 4 >= feasible * 3, "proven {proven} of {feasible}");
}

#[test]
fn repair_finds_the_best_placement_of_the_removed_events() {
    let mut checked = 0;
    for seed in 100..160u64 {
        let trip = tiny(seed);
        let inst = prepare(&trip).expect("compiles");
        let (Some((_, full)), _) = enumerate(&inst, |_| true) else {
            continue;
        };
        let removed: Vec<usize> = full
            .iter()
            .skip(1)
            .step_by(2)
            .map(|s| s.ev as usize)
            .collect();
        let kept: Vec<Stop> = full
            .iter()
            .filter(|s| !removed.contains(&(s.ev as usize)))
            .copied()
            .collect();
        let keeps = |r: &[Stop]| {
            let order: Vec<Stop> = r
                .iter()
                .filter(|s| !removed.contains(&(s.ev as usize)))
                .copied()
                .collect();
            order
                .iter()
                .zip(&kept)
                .all(|(a, b)| a.ev == b.ev && a.loc == b.loc)
        };
        let (Some((f, _)), _) = enumerate(&inst, keeps) else {
            panic!("tiny {seed}: the full plan keeps the order")
        };
        let cancel = std::sync::atomic::AtomicBool::new(false);
        let out = repair(
            &inst,
            &kept,
            &removed,
            None,
            &MipOptions::default(),
            &cancel,
        );
        assert_eq!(
            out.status,
            MipStatus::Optimal,
            "tiny {seed}: {:?}",
            out.diagnostics
        );
        let route = out.route.expect("a route");
        assert!(keeps(&route), "tiny {seed}: kept order changed");
        assert!(
            close(evaluate(&inst, &route).objective, f, 1e-6),
            "tiny {seed}"
        );
        checked += 1;
    }
    assert!(checked >= 15, "only {checked} repairs checked");
}

#[test]
fn generated_trips_solve_to_verified_optima() {
    for (k, &(events, days)) in [(5, 1), (6, 2), (8, 2), (10, 3), (12, 2)]
        .iter()
        .enumerate()
    {
        for seed in 0..3u64 {
            let trip = generate(&GenParams::new(events, days, 500 + 10 * k as u64 + seed));
            let inst = prepare(&trip).expect("compiles");
            let s = mip(&inst, StopRule::iterations(100_000));
            let what = format!("generated {events}/{days} seed {seed}");
            assert!(s.optimal, "{what}: {:?}", s.stats);
            assert!(
                s.cost.objective <= evaluate(&inst, &bfd::bfd_route(&inst)).objective + 1e-9,
                "{what}"
            );
            assert_verified(&trip, &inst, &s, &what);
        }
    }
}

#[test]
fn sample_trips_solve_to_verified_plans() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sample-trips");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    for path in entries.filter_map(|e| e.ok()).map(|e| e.path()) {
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        // A sample trip that does not load is the loader's and its author's test failure, not this one's.
        let Ok(loaded) = evplan::io::load(&path) else {
            eprintln!("skipped {}: it does not load", path.display());
            continue;
        };
        let trip = loaded.trip;
        if matches!(trip.travel, Some(evplan::model::Travel::Engine(_))) {
            continue; // needs a routing engine; its `-matrix.toml` copy is planned instead
        }
        let inst = prepare(&trip).expect("compiles");
        let s = mip(&inst, StopRule::iterations(20_000));
        let what = path.display().to_string();
        assert!(s.cost.feasible(), "{what}: {:?}", s.stats);
        assert_verified(&trip, &inst, &s, &what);
    }
}

#[test]
fn node_limit_gives_a_plan_and_a_bound_and_is_deterministic() {
    let trip = generate(&GenParams::new(25, 3, 7));
    let inst = prepare(&trip).expect("compiles");
    let a = mip(&inst, StopRule::iterations(1));
    let b = mip(&inst, StopRule::iterations(1));
    assert_eq!(a.route, b.route);
    assert!(
        matches!(stat(&a, "status"), Some("optimal" | "feasible at limit")),
        "{:?}",
        a.stats
    );
    let bound = a.bound.expect("a bound");
    assert!(bound <= a.cost.objective + 1e-6);
    for key in ["variables", "binaries", "constraints", "arcs"] {
        assert!(stat(&a, key).is_some(), "no {key} in {:?}", a.stats);
    }
}

/// Records what a solver reports.
#[derive(Default)]
struct Record(Mutex<Vec<ProgressEvent>>);

impl Progress for Record {
    fn report(&self, event: ProgressEvent) {
        if let Ok(mut v) = self.0.lock() {
            v.push(event);
        }
    }
}

#[test]
fn progress_is_reported_and_cancel_returns_the_warm_start() {
    let trip = generate(&GenParams::new(12, 2, 3));
    let inst = prepare(&trip).expect("compiles");
    let rec = Record::default();
    let mut ctx = Context::new(StopRule::default(), 1, &rec);
    let s = Mip.solve(&inst, &mut ctx);
    let events = rec.0.lock().expect("lock").clone();
    assert!(matches!(
        events.first(),
        Some(ProgressEvent::Started { .. })
    ));
    assert!(matches!(events.last(), Some(ProgressEvent::Finished)));
    assert!(
        events
            .iter()
            .any(|e| matches!(e, ProgressEvent::NewBest { feasible: true, .. }))
    );
    assert!(s.optimal);

    let ctx = Context::new(StopRule::default(), 1, &NoProgress);
    ctx.cancel.store(true, Ordering::Relaxed);
    let warm = bfd::bfd_route(&inst);
    let out = solve_exact(&inst, Some(&warm), &MipOptions::from_context(&ctx), &ctx);
    assert_eq!(out.status, MipStatus::Feasible);
    assert_eq!(out.route.as_deref(), Some(&warm[..]));
}

fn fixed(id: &str, start: NaiveDateTime, mins: i64, at: Coord) -> Event {
    let end = start + TimeDelta::minutes(mins);
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Fixed {
            start,
            end,
            location: Location::Site(Site::Coord(at)),
        },
    }
}

#[test]
fn infeasible_trips_name_the_events_and_the_constraint() {
    let mut trip = tiny(1);
    trip.travel = None;
    trip.stations.clear();
    let near = Coord {
        lat: 49.01,
        lon: 12.1,
    };
    let far = Coord {
        lat: 49.6,
        lon: 12.1,
    };
    trip.events = vec![
        fixed("dentist", day(0, 9, 0), 60, near),
        fixed("meeting", day(0, 10, 10), 60, far),
    ];
    let inst = prepare(&trip).expect("compiles");
    let s = mip(&inst, StopRule::default());
    let d: Vec<&str> = s
        .stats
        .iter()
        .filter(|(k, _)| k == "diagnostic")
        .map(|(_, v)| v.as_str())
        .collect();
    assert_eq!(stat(&s, "status"), Some("infeasible"));
    assert!(
        d.iter()
            .any(|m| m.contains("meeting") && m.contains("in time")),
        "{d:?}"
    );

    trip.events = vec![fixed("far away", day(0, 12, 0), 60, far)];
    trip.vehicle.range_km = 60.0;
    trip.vehicle.reserve_km = 20.0;
    let inst = prepare(&trip).expect("compiles");
    let s = mip(&inst, StopRule::default());
    let d: Vec<&str> = s
        .stats
        .iter()
        .filter(|(k, _)| k == "diagnostic")
        .map(|(_, v)| v.as_str())
        .collect();
    assert_eq!(stat(&s, "status"), Some("infeasible"));
    assert!(
        d.iter()
            .any(|m| m.contains("far away") && m.contains("range")),
        "{d:?}"
    );
}

#[test]
fn changing_the_thread_count_between_solves_works() {
    // HiGHS fixes its scheduler per thread at the first solve (NOTES-crates.md §4);
    // the MIP resets it around each solve, so any sequence of thread counts works.
    let trip = generate(&GenParams::new(8, 2, 11));
    let inst = prepare(&trip).expect("compiles");
    let ctx = Context::new(StopRule::default(), 1, &NoProgress);
    let mut objectives = Vec::new();
    for threads in [2, 1, 2] {
        let opts = MipOptions {
            threads,
            ..MipOptions::default()
        };
        let out = solve_exact(&inst, Some(&bfd::bfd_route(&inst)), &opts, &ctx);
        assert_eq!(
            out.status,
            MipStatus::Optimal,
            "threads {threads}: {:?}",
            out.diagnostics
        );
        objectives.push(out.cost.expect("a plan").objective);
    }
    assert!(
        objectives.windows(2).all(|w| close(w[0], w[1], 1e-6)),
        "{objectives:?}"
    );
}

#[test]
fn raw_highs_options_are_applied_and_a_bad_one_is_reported() {
    let trip = generate(&GenParams::new(6, 1, 5));
    let inst = prepare(&trip).expect("compiles");
    let ctx = Context::new(StopRule::default(), 1, &NoProgress);
    let warm = bfd::bfd_route(&inst);
    let with = |highs: &[(&str, &str)]| {
        let opts = MipOptions {
            highs: highs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
            ..MipOptions::default()
        };
        solve_exact(&inst, Some(&warm), &opts, &ctx)
    };
    let plain = with(&[]);
    assert_eq!(plain.status, MipStatus::Optimal, "{:?}", plain.diagnostics);
    let tuned = with(&[("mip_heuristic_run_rins", "false"), ("presolve", "off")]);
    assert_eq!(tuned.status, MipStatus::Optimal, "{:?}", tuned.diagnostics);
    assert!(tuned.diagnostics.is_empty(), "{:?}", tuned.diagnostics);
    let (a, b) = (plain.cost.expect("plan"), tuned.cost.expect("plan"));
    assert!(close(a.objective, b.objective, 1e-6), "{a:?} vs {b:?}");
    let bad = with(&[("no_such_option", "1")]);
    assert_eq!(bad.status, MipStatus::Optimal);
    assert!(
        bad.diagnostics
            .iter()
            .any(|d| d.contains("HiGHS option no_such_option=1")),
        "{:?}",
        bad.diagnostics
    );
}
