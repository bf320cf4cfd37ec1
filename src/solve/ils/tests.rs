//! Tests of the iterated local search's move evaluation.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::local::{
    LsMove, LsStats, allowed, apply, delta_km, descend, km_weight, make, moves_between, whole_after,
};
use super::*;
use crate::bench::generate::{GenParams, generate};
use crate::eval::evaluate;
use crate::instance::Kind;
use crate::solve::moves::keeps_order;
use crate::solve::{NoProgress, StopRule, bfd::bfd_route, prepare};

fn instance(n: usize, days: usize, seed: u64) -> Instance {
    let mut p = GenParams::new(n, days, seed);
    p.typed_share = 0.3;
    prepare(&generate(&p)).expect("a generated trip compiles")
}

/// The BFD route with its flexible stops shuffled among their positions
/// (the skeleton stays in place) and no charging.
fn random_route(inst: &Instance, rng: &mut ChaCha8Rng) -> Vec<Stop> {
    let mut route = bfd_route(inst);
    for s in &mut route {
        s.charge = false;
    }
    let flex: Vec<usize> = (0..route.len())
        .filter(|&i| inst.windows[route[i].ev as usize].kind == Kind::Flexible)
        .collect();
    let mut stops: Vec<Stop> = flex.iter().map(|&i| route[i]).collect();
    stops.shuffle(rng);
    for (&i, s) in flex.iter().zip(stops) {
        route[i] = s;
    }
    route
}

#[test]
fn pieces_in_either_direction_match_a_fold() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let inst = instance(23, 2, 3);
    let s = Sums::new(&inst, random_route(&inst, &mut rng));
    for a in 0..s.len() {
        for b in a + 1..=s.len() {
            let fwd = (a + 1..b).fold(*s.node(a), |acc, k| s.cat(&acc, s.node(k)));
            let rev = (a..b - 1)
                .rev()
                .fold(*s.node(b - 1), |acc, k| s.cat(&acc, s.node(k)));
            for (got, want) in [(s.seg(a, b, false), fwd), (s.seg(a, b, true), rev)] {
                let got = got.expect("a non-empty piece");
                // The clock is integer and exact; the km and the range add
                // up in another order, so only to rounding.
                assert_eq!((got.time, got.close), (want.time, want.close), "{a}..{b}");
                assert_eq!(
                    (got.first, got.last, got.charges),
                    (want.first, want.last, want.charges)
                );
                assert!((got.km - want.km).abs() < 1e-9, "{a}..{b}");
                let (gr, wr) = (got.range, want.range);
                for (x, y) in [
                    (gr.f.lo, wr.f.lo),
                    (gr.f.hi, wr.f.hi),
                    (gr.f.d, wr.f.d),
                    (gr.pen, wr.pen),
                ] {
                    assert!(
                        (x - y).abs() < 1e-9 * (1.0 + y.abs()),
                        "{a}..{b}: {x} vs {y}"
                    );
                }
            }
        }
    }
    assert_eq!(s.seg(4, 4, false), None);
}

#[test]
fn every_moves_value_equals_the_evaluators_full_score() {
    let mut checked = [0usize; 3];
    for seed in 0..6u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inst = instance(12 + 3 * seed as usize, (seed % 3) as usize + 1, seed);
        let s = Sums::new(&inst, random_route(&inst, &mut rng));
        let mut buf = Vec::new();
        for i in 0..s.len() {
            for j in 0..s.len() {
                if i == j {
                    continue;
                }
                buf.clear();
                moves_between(i, j, &mut buf);
                for mv in buf.iter().filter(|m| allowed(&s, m)) {
                    let after = apply(s.route(), mv);
                    assert!(keeps_order(&inst, &after), "{mv:?} breaks the order");
                    let exact = evaluate(&inst, &after);
                    let est = whole_after(&s, mv).cost(&inst);
                    assert_eq!(est.late_s, exact.late_s, "{mv:?} (seed {seed})");
                    assert_eq!(est.day_s, exact.day_s, "{mv:?} (seed {seed})");
                    assert!(
                        (est.distance_km - exact.distance_km).abs() < 1e-6,
                        "{mv:?} (seed {seed})"
                    );
                    assert!(
                        (est.objective - exact.objective).abs()
                            < 1e-9 * (1.0 + exact.objective.abs()),
                        "{mv:?}: {} vs {} (seed {seed})",
                        est.objective,
                        exact.objective
                    );
                    let k = match mv {
                        LsMove::Relocate { .. } => 0,
                        LsMove::Swap { .. } => 1,
                        LsMove::Reverse { .. } => 2,
                    };
                    checked[k] += 1;
                }
            }
        }
    }
    assert!(checked.iter().all(|&c| c > 100), "{checked:?}");
}

#[test]
fn moves_of_skeleton_stops_are_not_allowed() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let inst = instance(20, 3, 9);
    let s = Sums::new(&inst, random_route(&inst, &mut rng));
    let skeleton: Vec<usize> = (0..s.len())
        .filter(|&i| inst.windows[s.route()[i].ev as usize].kind != Kind::Flexible)
        .collect();
    assert!(!skeleton.is_empty());
    for &k in &skeleton {
        let mv = LsMove::Relocate {
            from: k,
            len: 1,
            reversed: false,
            after: -1,
        };
        assert!(k == 0 || !allowed(&s, &mv));
        let j = (k + 2).min(s.len() - 1);
        assert!(
            !allowed(
                &s,
                &LsMove::Reverse {
                    a: k.min(j),
                    b: k.max(j)
                }
            ) || k == j
        );
    }
}

#[test]
fn descent_never_worsens_and_ends_in_a_local_optimum() {
    for seed in 0..4u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inst = instance(30, 2, seed);
        let route = random_route(&inst, &mut rng);
        let lambda = 1.0;
        let before = penalised(&evaluate(&inst, &route), lambda);
        let mut s = Sums::new(&inst, route);
        let neigh = granular::neighbours(&inst, s.route(), 10);
        let mut stats = LsStats::default();
        descend(&mut s, &neigh, lambda, &mut rng, &mut stats, None);
        let after = penalised(&evaluate(&inst, s.route()), lambda);
        assert!(after <= before + 1e-9, "seed {seed}: {after} > {before}");
        assert!(stats.applied > 0 && stats.judged > stats.applied);
        assert!(keeps_order(&inst, s.route()));
        let again = stats.applied;
        descend(&mut s, &neigh, lambda, &mut rng, &mut stats, None);
        assert_eq!(stats.applied, again, "seed {seed}: not a local optimum");
    }
}

#[test]
fn neighbours_are_the_nearest_flexible_events() {
    let inst = instance(25, 2, 5);
    let route = bfd_route(&inst);
    let neigh = granular::neighbours(&inst, &route, 5);
    for (e, list) in neigh.iter().enumerate() {
        if inst.windows[e].kind != Kind::Flexible {
            assert!(list.is_empty());
            continue;
        }
        assert_eq!(list.len(), 5.min(inst.n() - 1));
        assert!(!list.contains(&(e as u32)));
        assert!(
            list.iter()
                .all(|&v| inst.windows[v as usize].kind == Kind::Flexible)
        );
    }
}

#[test]
fn same_seed_and_iterations_give_the_same_plan_never_worse_than_the_start() {
    let inst = instance(40, 2, 11);
    let run = |seed| {
        let mut ctx = Context::new(StopRule::iterations(60), seed, &NoProgress);
        Ils::default().solve(&inst, &mut ctx)
    };
    let (a, b) = (run(1), run(1));
    assert_eq!(a.route, b.route);
    let start = evaluate(&inst, &bfd_route(&inst));
    assert!(!crate::solve::better(&start, &a.cost));
    assert!(keeps_order(&inst, &a.route));
}

/// The summaries of `got` equal those of a fresh [`Sums`] of its route:
/// every prefix, suffix and piece in both directions (to rounding in km).
fn assert_same_summaries(got: &Sums, what: &str) {
    let inst = got.inst();
    let want = Sums::new(inst, got.route().to_vec());
    let same = |x: &Summary, y: &Summary| {
        x.time == y.time
            && x.close == y.close
            && (x.km - y.km).abs() < 1e-6
            && (x.range.pen - y.range.pen).abs() < 1e-6
            && x.first == y.first
            && x.last == y.last
    };
    for p in 0..=got.len() {
        assert!(same(got.prefix(p), want.prefix(p)), "{what}: prefix {p}");
        assert!(same(got.suffix(p), want.suffix(p)), "{what}: suffix {p}");
        if p < got.len() {
            assert_eq!(got.pos(got.route()[p].ev as usize), p, "{what}: pos {p}");
        }
    }
    for a in 0..got.len() {
        for b in a + 1..=got.len() {
            for rev in [false, true] {
                let (x, y) = (got.seg(a, b, rev), want.seg(a, b, rev));
                assert!(
                    same(&x.expect("piece"), &y.expect("piece")),
                    "{what}: {a}..{b}"
                );
            }
            assert!(
                (got.inner_km(a, b - 1, true) - want.inner_km(a, b - 1, true)).abs() < 1e-6,
                "{what}: km {a}..{b}"
            );
        }
    }
}

#[test]
fn moves_made_in_place_leave_the_summaries_of_a_fresh_build() {
    for seed in 0..4u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inst = instance(14 + 2 * seed as usize, (seed % 2) as usize + 1, seed);
        let mut s = Sums::new(&inst, random_route(&inst, &mut rng));
        let mut buf = Vec::new();
        let mut made = 0;
        for _ in 0..40 {
            let (i, j) = (rng.random_range(0..s.len()), rng.random_range(0..s.len()));
            buf.clear();
            moves_between(i, j, &mut buf);
            let Some(mv) = buf.iter().copied().find(|m| i != j && allowed(&s, m)) else {
                continue;
            };
            let want = apply(s.route(), &mv);
            make(&mut s, &mv);
            assert_eq!(s.route(), want.as_slice(), "{mv:?}");
            assert_same_summaries(&s, &format!("seed {seed} after {mv:?}"));
            made += 1;
        }
        assert!(made > 10, "seed {seed}: {made} moves");
        // Cut and grow, then refresh: the same as a fresh build too.
        let st = s.remove(3);
        let node = *Sums::new(&inst, vec![st]).node(0);
        s.insert(s.len() - 1, st, node);
        s.refresh();
        assert_same_summaries(&s, &format!("seed {seed} after remove and insert"));
        assert_eq!(s.cost(), evaluate(&inst, s.route()));
    }
}

#[test]
fn the_km_change_of_every_move_equals_the_summaries() {
    let mut checked = 0;
    for seed in 0..4u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let inst = instance(13 + 3 * seed as usize, (seed % 3) as usize + 1, seed);
        let s = Sums::new(&inst, random_route(&inst, &mut rng));
        let km = s.cat(s.prefix(0), s.suffix(0)).km;
        let mut buf = Vec::new();
        for i in 0..s.len() {
            for j in (0..s.len()).filter(|&j| j != i) {
                buf.clear();
                moves_between(i, j, &mut buf);
                for mv in buf.iter().filter(|m| allowed(&s, m)) {
                    let want = whole_after(&s, mv).km - km;
                    let got = delta_km(&s, mv);
                    assert!((got - want).abs() < 1e-6, "{mv:?}: {got} vs {want}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn the_km_bound_skips_no_improving_move() {
    // Time without weight: f grows with the km only, so a move that drives
    // more improves only by the time warp it removes.
    let mut skipped = 0;
    for seed in 0..4u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut inst = instance(16 + 2 * seed as usize, 1, seed);
        inst.weights.time = 0.0;
        let s = Sums::new(&inst, random_route(&inst, &mut rng));
        let w = km_weight(&s).expect("no charging, no time weight");
        let now = s.cat(s.prefix(0), s.suffix(0)).cost(&inst);
        for lambda in [0.0, 0.01, 1.0] {
            let current = penalised(&now, lambda);
            let warp = lambda * now.late_s as f64 / 60.0;
            let mut buf = Vec::new();
            for i in 0..s.len() {
                for j in (0..s.len()).filter(|&j| j != i) {
                    buf.clear();
                    moves_between(i, j, &mut buf);
                    for mv in buf.iter().filter(|m| allowed(&s, m)) {
                        let d = delta_km(&s, mv);
                        if d >= 0.0 && w * d >= warp {
                            let value = penalised(&whole_after(&s, mv).cost(&inst), lambda);
                            assert!(value >= current - 1e-9, "{mv:?}: {value} < {current}");
                            skipped += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(skipped > 100, "{skipped}");
}
