//! The metaheuristics and the hybrid (DESIGN §6): same seed ⇒ same plan,
//! never worse than BFD, feasible when BFD is, the fixed order kept, every
//! plan accepted by the independent verifier, progress and cancel.

use std::sync::Mutex;
use std::sync::atomic::Ordering;

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, evaluate, to_plan};
use evplan::instance::Instance;
use evplan::model::Trip;
use evplan::solve::aco::{Aco, AcoParams, Deposit};
use evplan::solve::alns::{Alns, AlnsParams, Dod};
use evplan::solve::better;
use evplan::solve::hybrid::{Hybrid, HybridParams, Policy};
use evplan::solve::moves::keeps_order;
use evplan::solve::tabu::{Tabu, TabuParams, Tenure};
use evplan::solve::{
    self, Context, NoProgress, Progress, ProgressEvent, Solution, Solver, StopRule, bfd,
};

/// The four solvers of this issue by name.
const NAMES: [&str; 4] = ["tabu", "alns", "aco", "auto"];

fn trip(events: usize, seed: u64) -> Trip {
    generate(&GenParams::new(events, 0, seed))
}

fn prepared(events: usize, seed: u64) -> (Trip, Instance) {
    let t = trip(events, seed);
    let inst = solve::prepare(&t).expect("a generated trip compiles");
    (t, inst)
}

fn run(solver: &dyn Solver, inst: &Instance, iterations: u64, seed: u64) -> Solution {
    let mut ctx = Context::new(StopRule::iterations(iterations), seed, &NoProgress);
    solver.solve(inst, &mut ctx)
}

fn by_name(name: &str) -> Box<dyn Solver + Send + Sync> {
    solve::by_name(name).expect("registered")
}

#[test]
fn the_solvers_are_registered() {
    for name in NAMES {
        assert!(
            solve::registry::names().contains(&name),
            "{name} is not listed"
        );
        assert_eq!(by_name(name).name(), name);
    }
}

#[test]
fn same_seed_and_iteration_limit_give_the_same_plan() {
    let (_, inst) = prepared(18, 41);
    for name in NAMES {
        let a = run(by_name(name).as_ref(), &inst, 30, 7);
        let b = run(by_name(name).as_ref(), &inst, 30, 7);
        assert_eq!(a.route, b.route, "{name}: routes differ");
        assert_eq!(a.cost, b.cost, "{name}: costs differ");
        assert_eq!(a.iterations, b.iterations, "{name}");
    }
}

#[test]
fn the_hybrid_with_the_mip_is_reproducible_on_a_small_trip() {
    let (_, inst) = prepared(8, 5);
    let a = run(&Hybrid::default(), &inst, 40, 3);
    let b = run(&Hybrid::default(), &inst, 40, 3);
    assert_eq!(a.route, b.route);
    assert_eq!(a.cost, b.cost);
    assert!(
        a.stats.iter().any(|(k, _)| k == "phase mip"),
        "the MIP phase ran: {:?}",
        a.stats
    );
    assert_eq!(a.bound, b.bound);
    if let Some(bound) = a.bound {
        assert!(
            bound <= a.cost.objective + 1e-6,
            "bound {bound} above f {}",
            a.cost.objective
        );
    }
    if a.optimal {
        assert!(a.bound.is_some(), "an optimal plan has its bound");
    }
}

#[test]
fn plans_are_never_worse_than_bfd_and_feasible_when_it_is() {
    for (events, seed) in [(6, 1), (12, 2), (20, 3), (25, 4), (16, 9)] {
        let (_, inst) = prepared(events, seed);
        let base = evaluate(&inst, &bfd::bfd_route(&inst));
        for name in NAMES {
            let sol = run(by_name(name).as_ref(), &inst, 25, seed);
            assert_eq!(
                sol.cost,
                evaluate(&inst, &sol.route),
                "{name}: the cost is the evaluator's"
            );
            assert!(
                !better(&base, &sol.cost),
                "{name} is worse than BFD on ({events}, {seed})"
            );
            if base.feasible() {
                assert!(
                    sol.cost.feasible(),
                    "{name} lost feasibility on ({events}, {seed})"
                );
            }
            assert_eq!(sol.route.len(), inst.n(), "{name}: every event once");
            assert!(
                keeps_order(&inst, &sol.route),
                "{name} broke the fixed order"
            );
        }
    }
}

#[test]
fn every_plan_passes_the_verifier() {
    for (events, seed) in [(10, 11), (22, 12)] {
        let (t, inst) = prepared(events, seed);
        for name in NAMES {
            let sol = run(by_name(name).as_ref(), &inst, 20, seed);
            let meta = PlanMeta {
                solver: sol.solver.clone(),
                optimal: sol.optimal,
                bound: sol.bound,
                seed,
                iterations: sol.iterations,
                wall_s: 0.0,
            };
            let plan = to_plan(&inst, &sol.route, &meta);
            let report = evplan::verify::verify(&t, &plan);
            if sol.cost.feasible() {
                assert!(
                    report.is_ok(),
                    "{name} on ({events}, {seed}): {:?}",
                    report.violations
                );
            }
        }
    }
}

/// A progress sink that keeps every event.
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
fn solvers_report_start_new_bests_and_finish() {
    let (_, inst) = prepared(14, 21);
    for name in NAMES {
        let rec = Record::default();
        let mut ctx = Context::new(StopRule::iterations(15), 1, &rec);
        let sol = by_name(name).solve(&inst, &mut ctx);
        let events = rec.0.lock().map(|v| v.clone()).unwrap_or_default();
        assert!(
            matches!(events.first(), Some(ProgressEvent::Started { .. })),
            "{name}: {events:?}"
        );
        assert!(
            matches!(events.last(), Some(ProgressEvent::Finished)),
            "{name}"
        );
        let finished = events
            .iter()
            .filter(|e| matches!(e, ProgressEvent::Finished))
            .count();
        assert_eq!(finished, 1, "{name}: one Finished");
        let bests: Vec<f64> = events
            .iter()
            .filter_map(|e| match e {
                ProgressEvent::NewBest {
                    objective,
                    feasible: true,
                    ..
                } => Some(*objective),
                _ => None,
            })
            .collect();
        assert!(!bests.is_empty(), "{name}: a new best was reported");
        assert!(
            bests.windows(2).all(|w| w[1] <= w[0] + 1e-12),
            "{name}: bests only improve: {bests:?}"
        );
        if sol.cost.feasible() {
            let last = bests.last().copied().unwrap_or(f64::NAN);
            assert!(
                (last - sol.cost.objective).abs() < 1e-9,
                "{name}: the last best is the plan"
            );
        }
        if name == "auto" {
            assert!(
                events
                    .iter()
                    .any(|e| matches!(e, ProgressEvent::Phase { .. })),
                "auto reports phases"
            );
        }
    }
}

#[test]
fn a_cancelled_context_stops_at_once() {
    let (_, inst) = prepared(20, 31);
    let base = evaluate(&inst, &bfd::bfd_route(&inst));
    for name in NAMES {
        let ctx_rule = StopRule::iterations(1_000_000);
        let mut ctx = Context::new(ctx_rule, 1, &NoProgress);
        ctx.cancel.store(true, Ordering::Relaxed);
        let sol = by_name(name).solve(&inst, &mut ctx);
        assert!(
            sol.iterations <= 1,
            "{name} ran {} iterations",
            sol.iterations
        );
        assert!(!better(&base, &sol.cost), "{name}");
    }
}

#[test]
fn stale_rule_stops_the_search() {
    let (_, inst) = prepared(12, 8);
    let stop = StopRule {
        max_iterations: Some(100_000),
        max_stale: Some(15),
        ..StopRule::default()
    };
    for name in ["tabu", "alns", "aco"] {
        let mut ctx = Context::new(stop, 2, &NoProgress);
        let sol = by_name(name).solve(&inst, &mut ctx);
        assert!(sol.iterations < 100_000, "{name} ignored the stale rule");
    }
}

#[test]
fn parameter_variants_work() {
    let (_, inst) = prepared(16, 17);
    let base = evaluate(&inst, &bfd::bfd_route(&inst));
    let mut solvers: Vec<Box<dyn Solver>> = Vec::new();
    for tenure in [Tenure::Sixth, Tenure::Quarter, Tenure::Half, Tenure::Full] {
        solvers.push(Box::new(Tabu {
            params: TabuParams {
                tenure,
                ..TabuParams::default()
            },
        }));
    }
    for dod in [
        Dod::Fixed(0.2),
        Dod::Increasing { from: 0.1, to: 0.6 },
        Dod::Random { lo: 0.1, hi: 0.5 },
    ] {
        solvers.push(Box::new(Alns {
            params: AlnsParams {
                dod,
                ..AlnsParams::default()
            },
        }));
    }
    solvers.push(Box::new(Aco {
        params: AcoParams {
            alpha: 2.0,
            beta: 3.0,
            rho: 0.1,
            ants: 4,
            local_search: 5,
            ..AcoParams::default()
        },
    }));
    for deposit in [Deposit::Elitist, Deposit::MaxMin] {
        solvers.push(Box::new(Aco {
            params: AcoParams {
                deposit,
                candidates: 4,
                ..AcoParams::paper()
            },
        }));
    }
    solvers.push(Box::new(Alns {
        params: AlnsParams::paper(),
    }));
    solvers.push(Box::new(Hybrid {
        params: HybridParams {
            policy: Policy::Paper,
            ..HybridParams::default()
        },
    }));
    for s in &solvers {
        let sol = run(s.as_ref(), &inst, 20, 4);
        assert!(!better(&base, &sol.cost));
        assert!(keeps_order(&inst, &sol.route));
    }
}

#[test]
fn tenure_follows_the_paper() {
    assert_eq!(Tenure::default(), Tenure::Half);
    assert_eq!(Tenure::Half.of(120), 60);
    assert_eq!(Tenure::Sixth.of(120), 20);
    assert_eq!(Tenure::Quarter.of(120), 30);
    assert_eq!(Tenure::Full.of(120), 120);
    assert_eq!(Tenure::Sixth.of(3), 1);
    let p = AcoParams::paper();
    assert_eq!((p.alpha, p.beta, p.rho, p.ants), (1.0, 2.0, 0.01, 10));
    assert_eq!(
        (p.deposit, p.local_search, p.candidates),
        (Deposit::Elitist, 0, 0)
    );
    assert_eq!(AlnsParams::default().dod, Dod::Fixed(0.5));
}

#[test]
fn the_paper_rule_picks_by_size() {
    let paper = Hybrid {
        params: HybridParams {
            policy: Policy::Paper,
            ..HybridParams::default()
        },
    };
    for (events, seed, expect) in [(10, 1, "mip"), (20, 2, "tabu"), (50, 3, "aco")] {
        let (_, inst) = prepared(events, seed);
        let sol = run(&paper, &inst, 300, 1);
        let phase = format!("phase {expect}");
        assert!(
            sol.stats.iter().any(|(k, _)| *k == phase),
            "N = {}: {:?}",
            inst.n(),
            sol.stats
        );
    }
    // A short iteration budget is too short for ACO: ALNS instead.
    let (_, inst) = prepared(50, 3);
    let sol = run(&paper, &inst, 10, 1);
    assert!(
        sol.stats.iter().any(|(k, _)| k == "phase alns"),
        "{:?}",
        sol.stats
    );
}
