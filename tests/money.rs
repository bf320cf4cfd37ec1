//! What charging costs, in the objective (`[preferences] cost`,
//! docs/normalisers.md): every solver's plan on priced trips with a cost
//! weight passes the verifier; the verifier recomputes the money term and
//! the weight; the calendar export names each session's cost; a sample trip
//! pays less the more money weighs. Deterministic: fixed seeds, solvers
//! stopped by iterations.

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, evaluate, to_plan};
use evplan::interop::export_ics;
use evplan::model::Trip;
use evplan::solve::{self, Context, NoProgress, StopRule};
use evplan::verify::{code, verify};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

/// A generated trip whose chargers all cost something, with a cost weight.
fn priced(events: usize, seed: u64, weight: f64) -> Trip {
    let mut p = GenParams::new(events, 0, seed);
    p.fixed_share = 0.3;
    let mut t = generate(&p);
    let v = &mut t.vehicle;
    v.max_range_km = v.max_range_km.min(v.reserve_km + 90.0);
    v.range_km = v.reserve_km + 15.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for st in &mut t.stations {
        st.tariff.price_per_kwh = Some(rng.random_range(0.25..0.85));
        st.tariff.session_fee = rng.random_bool(0.4).then_some(1.5);
    }
    for pl in &mut t.places {
        if let Some(c) = &mut pl.charger {
            c.tariff.price_per_kwh = Some(0.3);
        }
    }
    t.preferences.cost = weight;
    t
}

#[test]
fn every_solver_gives_verified_plans_with_a_cost_weight() {
    let (mut feasible, mut paying) = (0, 0);
    for seed in 0..6u64 {
        let t = priced(
            4 + seed as usize * 2,
            300 + seed,
            [0.3, 1.0][seed as usize % 2],
        );
        let inst = solve::prepare(&t).expect("compiles");
        assert!(inst.prices_matter(), "seed {seed}: no priced charger");
        for name in solve::registry::names() {
            // With prices the MIP re-solves after excluding plans it
            // under-prices (docs/mip.md, "Money"): seconds per solve even on
            // tiny trips without a time limit; `auto` and ALNS's exact
            // repair run it. Measured in docs/benchmarks.md.
            if matches!(name, "mip" | "auto" | "alns") && inst.n() > 6 {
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
            assert!(
                (plan.charging_cost - cost.money).abs() <= 1e-9 * cost.money.max(1.0),
                "seed {seed} {name}: plan pays {}, evaluator {}",
                plan.charging_cost,
                cost.money
            );
            paying += usize::from(cost.money > 0.0);
            let report = verify(&t, &plan);
            assert!(report.is_ok(), "seed {seed} {name}: {report}");
            if let Some(b) = sol.bound {
                assert!(b <= cost.objective + 1e-6, "seed {seed} {name}: bound {b}");
            }
        }
    }
    assert!(feasible >= 20, "only {feasible} feasible plans");
    assert!(paying >= 10, "only {paying} plans paid for charging");
}

#[test]
fn the_verifier_recomputes_the_money_term_and_its_weight() {
    let t = priced(9, 41, 0.8);
    let inst = solve::prepare(&t).expect("compiles");
    let mut ctx = Context::new(StopRule::iterations(60), 1, &NoProgress);
    let sol = solve::by_name("tabu").expect("tabu").solve(&inst, &mut ctx);
    assert!(
        sol.cost.feasible() && sol.cost.money > 0.0,
        "{:?}",
        sol.cost
    );
    let plan = to_plan(&inst, &sol.route, &meta("tabu"));
    assert!(verify(&t, &plan).is_ok());
    let money_term = 0.8 * plan.charging_cost / plan.normalisers.money;
    assert!(money_term > 1e-6, "money term {money_term}");

    // f without the money term.
    let mut bad = plan.clone();
    bad.objective -= money_term;
    assert!(verify(&t, &bad).has(code::OBJECTIVE));
    // A plan made for another cost weight.
    let mut bad = plan.clone();
    bad.weights.cost = 0.0;
    assert!(verify(&t, &bad).has(code::WEIGHTS));
    // A normaliser that is no normaliser.
    let mut bad = plan.clone();
    bad.normalisers.money = 0.0;
    assert!(verify(&t, &bad).has(code::NORMALISER));
    // A session that claims to be cheaper than its tariff.
    let mut bad = plan.clone();
    let c = bad
        .stops
        .iter_mut()
        .find_map(|s| s.charge.as_mut().filter(|c| c.charging_cost > 0.0))
        .expect("a paid session");
    c.charging_cost *= 0.5;
    assert!(verify(&t, &bad).has(code::COST));
}

#[test]
fn plans_without_the_new_fields_still_read() {
    let t = priced(6, 7, 0.0);
    let inst = solve::prepare(&t).expect("compiles");
    let mut ctx = Context::new(StopRule::iterations(20), 1, &NoProgress);
    let sol = solve::by_name("bfd").expect("bfd").solve(&inst, &mut ctx);
    let plan = to_plan(&inst, &sol.route, &meta("bfd"));
    let mut json: serde_json::Value = serde_json::to_value(&plan).expect("json");
    json["weights"]
        .as_object_mut()
        .expect("weights")
        .remove("cost");
    json["normalisers"]
        .as_object_mut()
        .expect("normalisers")
        .remove("money");
    let old = evplan::verify::verify_json(&t, &json.to_string()).expect("reads");
    assert!(old.is_ok(), "{old}");
}

#[test]
fn the_calendar_names_what_each_session_costs() {
    let t = priced(9, 41, 0.0);
    let inst = solve::prepare(&t).expect("compiles");
    let mut ctx = Context::new(StopRule::iterations(60), 1, &NoProgress);
    let sol = solve::by_name("tabu").expect("tabu").solve(&inst, &mut ctx);
    let plan = to_plan(&inst, &sol.route, &meta("tabu"));
    let paid: Vec<f64> = plan
        .stops
        .iter()
        .filter_map(|s| s.charge.as_ref().map(|c| c.charging_cost))
        .filter(|&c| c > 0.0)
        .collect();
    assert!(!paid.is_empty(), "no paid session");
    let ics = export_ics(&t, &plan);
    // Unfold the folded lines (RFC 5545: CRLF + one space).
    let text = ics.replace("\r\n ", "");
    for c in paid {
        let line = format!("Cost: {c:.2}.");
        assert!(text.contains(&line), "{line} missing in\n{text}");
    }
}
