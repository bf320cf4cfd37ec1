//! Tests of the ALNS parts.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::accept::Annealing;
use super::exact_repair::enumerate;
use super::select::{Outcome, Roulette};
use super::*;
use crate::bench::generate::{GenParams, generate};
use crate::eval::{Summary, evaluate};
use crate::solve::prepare;

fn instance(n: usize, seed: u64) -> Instance {
    let mut p = GenParams::new(n, 0, seed);
    p.typed_share = 0.6;
    prepare(&generate(&p)).expect("compiles")
}

/// The best estimated value of inserting `events` (in every order and at
/// every position and candidate) into `base`, by brute force.
fn brute_force(inst: &Instance, base: &[Stop], events: &[usize]) -> f64 {
    fn rec(inst: &Instance, route: &mut Vec<Stop>, left: &[usize], best: &mut f64) {
        let Some((&ev, rest)) = left.split_first() else {
            let mut s = Summary::start(inst);
            for st in route.iter() {
                s = Summary::concat(inst, &s, &Summary::stop(inst, st, 0.0));
            }
            let v = Summary::concat(inst, &s, &Summary::end(inst))
                .cost(inst)
                .penalised();
            *best = best.min(v);
            return;
        };
        for &loc in &inst.events[ev].cands {
            for pos in 0..=route.len() {
                route.insert(pos, Stop::new(ev, loc));
                rec(inst, route, rest, best);
                route.remove(pos);
            }
        }
    }
    let mut best = f64::INFINITY;
    rec(inst, &mut base.to_vec(), events, &mut best);
    best
}

#[test]
fn enumeration_finds_the_best_insertion_of_three() {
    for seed in 0..4 {
        let inst = instance(9, 50 + seed);
        let mut route = bfd::bfd_route(&inst);
        for s in route.iter_mut() {
            s.charge = false;
        }
        let flexible: Vec<usize> = (0..route.len())
            .filter(|&i| inst.windows[route[i].ev as usize].kind == Kind::Flexible)
            .collect();
        let take: Vec<usize> = flexible.iter().rev().take(3).copied().collect();
        let events: Vec<usize> = take.iter().map(|&i| route[i].ev as usize).collect();
        let base: Vec<Stop> = (0..route.len())
            .filter(|i| !take.contains(i))
            .map(|i| route[i])
            .collect();
        let want = brute_force(&inst, &base, &events);
        let mut s = Search::new(&inst, base);
        let mut removed = events.clone();
        enumerate(&mut s, &mut removed, 1000);
        assert!(removed.is_empty());
        assert_eq!(s.len(), inst.n());
        let got = evaluate(&inst, s.route()).penalised();
        assert!(
            (got - want).abs() < 1e-9 * (1.0 + want.abs()),
            "seed {seed}: {got} vs {want}"
        );
    }
}

#[test]
fn roulette_follows_the_weights_and_outcomes() {
    let mut w = Roulette::new(&[1.0, 0.0, 3.0], [33.0, 9.0, 13.0, 0.0], 0.8);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut counts = [0; 3];
    for _ in 0..4000 {
        counts[w.pick(&mut rng)] += 1;
    }
    assert_eq!(counts[1], 0);
    assert!(counts[2] > 2 * counts[0], "{counts:?}");
    w.update(0, Outcome::Best);
    assert!((w.weights[0] - (0.8 + 0.2 * 33.0)).abs() < 1e-12);
    for _ in 0..200 {
        w.update(2, Outcome::Rejected);
    }
    assert!(w.weights[2] > 0.0, "a weight never dies");
}

#[test]
fn annealing_accepts_better_and_cools() {
    let a = Annealing::default();
    let t0 = a.start_temperature(2.0);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    assert!(a.accept(1.0, 0.9, t0, &mut rng));
    // 5 % worse than the start is accepted about half of the time at t0.
    let hits = (0..4000)
        .filter(|_| a.accept(2.0, 2.1, t0, &mut rng))
        .count();
    assert!((1700..2300).contains(&hits), "{hits}");
    assert!(a.temperature(t0, 1.0) < a.temperature(t0, 0.5));
    let cold = a.temperature(t0, 1.0);
    assert!((cold - t0 * 1e-3).abs() < 1e-12);
}

#[test]
fn degree_of_destruction_modes() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    assert_eq!(Dod::Fixed(0.5).count(40, 0.3, &mut rng), 20);
    assert_eq!(Dod::Fixed(0.0).count(40, 0.3, &mut rng), 1, "at least one");
    let inc = Dod::Increasing { from: 0.1, to: 0.5 };
    assert_eq!(inc.count(100, 0.0, &mut rng), 10);
    assert_eq!(inc.count(100, 1.0, &mut rng), 50);
    for _ in 0..50 {
        let k = Dod::Random { lo: 0.2, hi: 0.4 }.count(100, 0.0, &mut rng);
        assert!((20..=40).contains(&k));
    }
}

#[test]
fn every_operator_pair_gives_a_complete_route() {
    let inst = instance(16, 77);
    for d in [Destroy::Random, Destroy::Worst, Destroy::Related] {
        for r in [
            Repair::Random,
            Repair::RandomCheapest,
            Repair::Constructive,
            Repair::Exact,
        ] {
            let params = AlnsParams {
                destroy: vec![(d, 1.0)],
                repair: vec![(r, 1.0)],
                ..AlnsParams::default()
            };
            let mut ctx = Context::new(
                crate::solve::StopRule::iterations(8),
                1,
                &crate::solve::NoProgress,
            );
            let sol = Alns { params }.solve(&inst, &mut ctx);
            assert_eq!(sol.route.len(), inst.n(), "{d:?} + {r:?}");
            assert!(crate::solve::moves::keeps_order(&inst, &sol.route));
        }
    }
}

#[test]
fn the_papers_random_repair_places_anywhere_in_the_fixed_order() {
    let inst = instance(14, 21);
    let route = bfd::bfd_route(&inst);
    let removable: Vec<usize> = (0..route.len())
        .filter(|&i| {
            let ev = route[i].ev as usize;
            inst.windows[ev].kind == Kind::Flexible || inst.events[ev].cands.len() > 1
        })
        .collect();
    assert!(removable.len() >= 4, "the trip has removable events");
    let take: Vec<usize> = removable.iter().take(4).copied().collect();
    let events: Vec<usize> = take.iter().map(|&i| route[i].ev as usize).collect();
    let base: Vec<Stop> = (0..route.len())
        .filter(|i| !take.contains(i))
        .map(|i| route[i])
        .collect();
    let mut cheapest = Search::new(&inst, base.clone());
    greedy_repair::repair(&mut cheapest, &mut events.clone());
    let mut results = std::collections::HashSet::new();
    for seed in 0..40 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut s = Search::new(&inst, base.clone());
        let mut removed = events.clone();
        random_repair::repair(&mut s, &mut removed, &mut rng);
        assert!(removed.is_empty());
        assert_eq!(s.len(), inst.n());
        assert!(crate::solve::moves::keeps_order(&inst, s.route()));
        results.insert(s.route().to_vec());
    }
    assert!(results.len() > 10, "{} different routes", results.len());
    assert!(results.iter().any(|r| r.as_slice() != cheapest.route()));
}

#[test]
fn exact_repairs_of_the_same_removed_set_are_solved_once() {
    let inst = instance(8, 5);
    let params = AlnsParams {
        repair: vec![(Repair::Exact, 1.0)],
        ..AlnsParams::default()
    };
    let mut ctx = Context::new(
        crate::solve::StopRule::iterations(60),
        3,
        &crate::solve::NoProgress,
    );
    let sol = Alns { params }.solve(&inst, &mut ctx);
    let stat = |name: &str| -> u64 {
        sol.stats
            .iter()
            .find(|(k, _)| k == name)
            .and_then(|(_, v)| v.parse().ok())
            .expect("the statistic is there")
    };
    assert!(stat("exact repairs from the cache") > 0);
    assert!(crate::solve::moves::keeps_order(&inst, &sol.route));
}
