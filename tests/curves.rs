//! Charging curves through every solver: the evaluator and the independent
//! verifier agree on random plans of trips whose car tapers; every solver's
//! plan on such trips passes the verifier; a curve that never limits the
//! power reproduces the plans without a curve exactly. Deterministic: fixed
//! seeds, solvers stopped by iterations.

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, Stop, evaluate, to_plan};
use evplan::instance::{Instance, Kind};
use evplan::model::{CurvePoint, Trip};
use evplan::solve::{self, Context, NoProgress, StopRule};
use evplan::verify::verify;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn pt(soc_pct: f64, kw: f64) -> CurvePoint {
    CurvePoint { soc_pct, kw }
}

/// A tapering DC curve (ramp up to 10 %, full power to 50 %, down to 10 %
/// of it at 100 %) and an AC curve that drops above 85 %.
fn taper(trip: &mut Trip) {
    let v = &mut trip.vehicle;
    let (dc, ac) = (v.max_dc_kw, v.max_ac_kw);
    v.curves.dc = Some(vec![
        pt(0.0, 0.7 * dc),
        pt(10.0, dc),
        pt(50.0, dc),
        pt(80.0, 0.5 * dc),
        pt(100.0, 0.1 * dc),
    ]);
    v.curves.ac = Some(vec![pt(0.0, ac), pt(85.0, ac), pt(100.0, 0.3 * ac)]);
}

fn trip(events: usize, seed: u64, tight: bool) -> Trip {
    let mut p = GenParams::new(events, 0, seed);
    p.fixed_share = 0.3;
    let mut t = generate(&p);
    if tight {
        let v = &mut t.vehicle;
        v.max_range_km = v.max_range_km.min(v.reserve_km + 80.0);
        v.range_km = v.reserve_km + 10.0;
    }
    t
}

fn meta(name: &str) -> PlanMeta {
    PlanMeta {
        solver: name.into(),
        optimal: false,
        bound: None,
        seed: 1,
        iterations: 1,
        wall_s: 0.0,
    }
}

/// A random route in skeleton order with random candidates and charge flags.
fn random_route(inst: &Instance, rng: &mut ChaCha8Rng) -> Vec<Stop> {
    let mut route: Vec<Stop> = (0..inst.n())
        .map(|ev| {
            let cands = &inst.events[ev].cands;
            let mut s = Stop::new(ev, cands[rng.random_range(0..cands.len())]);
            s.charge = inst.can_charge(s.loc as usize) && rng.random_bool(0.5);
            s
        })
        .collect();
    route.shuffle(rng);
    route.sort_by_key(|s| match inst.windows[s.ev as usize].kind {
        Kind::Flexible => 0,
        _ => {
            1 + inst
                .skeleton
                .iter()
                .position(|&i| i == s.ev as usize)
                .unwrap_or(0)
        }
    });
    route
}

#[test]
fn evaluator_and_verifier_agree_on_random_plans_with_curves() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (mut checked, mut charged, mut tapered) = (0, 0, 0);
    for seed in 0..40u64 {
        let mut t = trip(3 + (seed as usize * 3) % 25, seed, seed % 2 == 0);
        taper(&mut t);
        let inst = solve::prepare(&t).expect("compiles");
        assert!(inst.curved(), "seed {seed}: no curve reached the instance");
        for round in 0..9 {
            let mut route = random_route(&inst, &mut rng);
            if round % 3 != 0 {
                // BFD's order (mostly on time) with two random swaps of flexible events.
                route = solve::bfd::bfd_route(&inst);
                for _ in 0..2 {
                    let (a, b) = (
                        rng.random_range(0..route.len()),
                        rng.random_range(0..route.len()),
                    );
                    let flexible = |s: &Stop| inst.windows[s.ev as usize].kind == Kind::Flexible;
                    if flexible(&route[a]) && flexible(&route[b]) && rng.random_bool(0.5) {
                        route.swap(a, b);
                    }
                }
                // The greedy planner's flags, then (every other time) one flag flipped.
                evplan::eval::plan_charging(&inst, &mut route, &mut Vec::new());
                let j = rng.random_range(0..route.len());
                if round % 3 == 2 && inst.can_charge(route[j].loc as usize) {
                    route[j].charge = !route[j].charge;
                }
            }
            let cost = evaluate(&inst, &route);
            let plan = to_plan(&inst, &route, &meta("random"));
            let report = verify(&t, &plan);
            if cost.feasible() {
                assert!(report.is_ok(), "seed {seed}: {report}");
                let f = report.recomputed.objective;
                assert!(
                    (f - cost.objective).abs() <= 1e-6 * cost.objective.abs().max(1.0),
                    "seed {seed}: verifier f {f} vs evaluator {}",
                    cost.objective
                );
                checked += 1;
            } else {
                assert!(
                    !report.is_ok(),
                    "seed {seed}: verifier accepts an infeasible plan"
                );
            }
            for (s, st) in route.iter().zip(&plan.stops) {
                if let Some(c) = &st.charge {
                    charged += 1;
                    let flat = inst.rate[s.loc as usize] * 60.0 * minutes(&st.arrive, &st.depart);
                    let room = inst.kmax - st.range_on_arrival_km.max(inst.kmin);
                    tapered += usize::from(c.gain_km < flat.min(room) - 1e-6);
                }
            }
        }
    }
    assert!(checked >= 60, "only {checked} feasible random plans");
    assert!(
        tapered >= 20,
        "the curve limited only {tapered} of {charged} sessions"
    );
}

/// Minutes between two plan time stamps.
fn minutes(a: &str, b: &str) -> f64 {
    let p = |s: &str| chrono::NaiveDateTime::parse_from_str(s, "%Y-%m-%dT%H:%M:%S").expect("stamp");
    (p(b) - p(a)).num_seconds() as f64 / 60.0
}

#[test]
fn every_solver_gives_verified_plans_on_curve_trips() {
    let mut feasible = 0;
    for seed in 0..6u64 {
        let mut t = trip(4 + seed as usize * 3, 100 + seed, seed % 2 == 1);
        taper(&mut t);
        let inst = solve::prepare(&t).expect("compiles");
        for name in solve::registry::names() {
            if (name == "mip" || name == "exact") && inst.n() > 8 {
                continue;
            }
            let solver = solve::by_name(name).expect("solver");
            let mut ctx = Context::new(StopRule::iterations(60), seed, &NoProgress);
            let sol = solver.solve(&inst, &mut ctx);
            let cost = evaluate(&inst, &sol.route);
            assert_eq!(cost, sol.cost, "seed {seed} {name}: solver cost");
            if !cost.feasible() {
                continue;
            }
            feasible += 1;
            let plan = to_plan(&inst, &sol.route, &meta(name));
            let report = verify(&t, &plan);
            assert!(report.is_ok(), "seed {seed} {name}: {report}");
            if let Some(b) = sol.bound {
                assert!(b <= cost.objective + 1e-6, "seed {seed} {name}: bound {b}");
            }
        }
    }
    assert!(feasible >= 20, "only {feasible} feasible plans");
}

#[test]
fn a_curve_that_never_limits_reproduces_the_plans_without_one() {
    let mut trips: Vec<Trip> = ["city-errands", "work-week", "intercity"]
        .iter()
        .map(|n| {
            let path = format!("{}/sample-trips/{n}.toml", env!("CARGO_MANIFEST_DIR"));
            let mut t = evplan::io::load(std::path::Path::new(&path))
                .expect("sample trip")
                .trip;
            t.vehicle.curves = Default::default();
            t
        })
        .collect();
    trips.extend((0..4).map(|s| trip(6 + 5 * s as usize, 40 + s, s % 2 == 0)));
    for t in trips {
        let mut flat = t.clone();
        let v = &mut flat.vehicle;
        v.curves.dc = Some(vec![pt(0.0, v.max_dc_kw), pt(100.0, v.max_dc_kw)]);
        v.curves.ac = Some(vec![
            pt(0.0, 400.0),
            pt(37.5, 500.0),
            pt(100.0, v.max_ac_kw),
        ]);
        let (a, b) = (
            solve::prepare(&t).expect("a"),
            solve::prepare(&flat).expect("b"),
        );
        assert!(!b.curved());
        for name in solve::registry::names() {
            if (name == "mip" || name == "exact") && a.n() > 10 {
                continue;
            }
            let run = |inst: &Instance| {
                let mut ctx = Context::new(StopRule::iterations(80), 3, &NoProgress);
                solve::by_name(name).expect("solver").solve(inst, &mut ctx)
            };
            let (x, y) = (run(&a), run(&b));
            assert_eq!(x.route, y.route, "{} {name}: route", t.name);
            assert_eq!(x.cost, y.cost, "{} {name}: cost", t.name);
        }
    }
}

/// The speed cost of curves (docs/benchmarks.md): evaluations and greedy
/// plans of BFD routes per second, flat against tapering curves. Prints
/// only; run with `cargo test --test curves -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement, not a check"]
fn speed_of_curves() {
    for n in [30usize, 120] {
        for curved in [false, true] {
            let mut t = generate(&GenParams::new(n, 5, 1));
            if curved {
                taper(&mut t);
            }
            let inst = solve::prepare(&t).expect("compiles");
            let route = solve::bfd::bfd_route(&inst);
            let reps = 20_000;
            let started = std::time::Instant::now();
            let mut acc = 0.0;
            for _ in 0..reps {
                acc += evaluate(&inst, std::hint::black_box(&route)).objective;
            }
            let eval_ns = started.elapsed().as_nanos() as f64 / reps as f64;
            let mut r = route.clone();
            let mut scratch = Vec::new();
            let started = std::time::Instant::now();
            for _ in 0..reps / 20 {
                acc += evplan::eval::plan_charging(&inst, &mut r, &mut scratch).objective;
            }
            let plan_ns = started.elapsed().as_nanos() as f64 / (reps / 20) as f64;
            let charges = route.iter().filter(|s| s.charge).count();
            println!(
                "n {n} curves {curved}: evaluate {eval_ns:.0} ns, plan_charging {plan_ns:.0} ns ({charges} charging stops; {acc:.1})"
            );
        }
    }
}
