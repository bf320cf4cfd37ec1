//! Tests of the shared move evaluation.

use std::collections::HashSet;

use super::insertion::{best_slot, slots};
use super::*;
use crate::bench::generate::{GenParams, generate};
use crate::eval::evaluate;
use crate::solve::{bfd::bfd_route, prepare};

fn instance(n: usize, seed: u64) -> Instance {
    let mut p = GenParams::new(n, 0, seed);
    p.typed_share = 0.5;
    prepare(&generate(&p)).expect("a generated trip compiles")
}

fn all_moves(s: &Search) -> Vec<(Move, f64)> {
    let mut out = Vec::new();
    insert::scan(s, |m, v| out.push((m, v)));
    block::scan(s, |m, v| out.push((m, v)));
    swap::scan(s, |m, v| out.push((m, v)));
    out
}

/// Every allowed move: all positions, candidates, blocks and swaps.
fn allowed_moves(s: &Search) -> Vec<Move> {
    let n = s.len();
    let mut out = Vec::new();
    for from in 0..n {
        for to in 0..n {
            for &loc in &s.inst().events[s.route()[from].ev as usize].cands {
                out.push(Move::Insert {
                    from,
                    to,
                    loc: loc as u32,
                });
            }
            for len in 2..=block::MAX_BLOCK {
                for reversed in [false, true] {
                    out.push(Move::Block {
                        from,
                        len,
                        to,
                        reversed,
                    });
                }
            }
        }
        for j in from + 1..n {
            out.push(Move::Swap { i: from, j });
        }
    }
    out.retain(|m| s.allowed(m));
    out
}

#[test]
fn scans_generate_the_allowed_moves_and_prune_only_late_ones() {
    for seed in 0..8 {
        let inst = instance(9 + seed as usize, seed);
        let s = Search::new(&inst, bfd_route(&inst));
        let scanned: HashSet<Move> = all_moves(&s).into_iter().map(|(m, _)| m).collect();
        let expected: HashSet<Move> = allowed_moves(&s).into_iter().collect();
        assert!(
            scanned.is_subset(&expected),
            "seed {seed}: a scanned move is not allowed"
        );
        for m in expected.difference(&scanned) {
            assert!(
                evaluate(&inst, &s.apply(m)).late_s > 0,
                "seed {seed}: {m:?} pruned but on time"
            );
        }
    }
}

#[test]
fn on_a_one_day_trip_every_on_time_move_is_scanned() {
    // No separators: only the windows of the stops themselves prune.
    let inst = {
        let mut p = GenParams::new(10, 1, 4);
        p.typed_share = 0.5;
        prepare(&generate(&p)).expect("compiles")
    };
    let s = Search::new(&inst, bfd_route(&inst));
    let scanned: HashSet<Move> = all_moves(&s).into_iter().map(|(m, _)| m).collect();
    let expected: HashSet<Move> = allowed_moves(&s).into_iter().collect();
    assert!(scanned.is_subset(&expected));
    let on_time: HashSet<Move> = expected
        .iter()
        .copied()
        .filter(|m| evaluate(&inst, &s.apply(m)).late_s == 0)
        .collect();
    assert!(!on_time.is_empty());
    assert!(
        on_time.is_subset(&scanned),
        "on-time moves not scanned: {:?}",
        on_time.difference(&scanned).collect::<Vec<_>>()
    );
}

#[test]
fn windows_prune_moves_that_must_be_late() {
    // Tight windows (the TSPTW case): a stop cannot go after a stop that
    // cannot be left before its own latest begin; such moves are pruned and
    // every pruned move is late.
    let t = crate::bench::tsptw::Tsptw {
        name: "tight".into(),
        matrix: (0..6)
            .map(|i: i32| (0..6).map(|j: i32| f64::from((i - j).abs() * 10)).collect())
            .collect(),
        windows: vec![
            (0.0, 1000.0),
            (10.0, 15.0),
            (20.0, 25.0),
            (30.0, 35.0),
            (200.0, 210.0),
            (400.0, 410.0),
        ],
    };
    let inst = prepare(&t.to_trip()).expect("compiles");
    let s = Search::new(&inst, bfd_route(&inst));
    assert_eq!(evaluate(&inst, s.route()).late_s, 0);
    let scanned: HashSet<Move> = all_moves(&s).into_iter().map(|(m, _)| m).collect();
    let expected: HashSet<Move> = allowed_moves(&s).into_iter().collect();
    assert!(scanned.is_subset(&expected));
    assert!(scanned.len() < expected.len(), "nothing was pruned");
    for m in expected.difference(&scanned) {
        assert!(
            evaluate(&inst, &s.apply(m)).late_s > 0,
            "{m:?} pruned but on time"
        );
    }
}

#[test]
fn moves_never_break_the_fixed_order() {
    for seed in 0..8 {
        let inst = instance(14, 100 + seed);
        let s = Search::new(&inst, bfd_route(&inst));
        assert!(keeps_order(&inst, s.route()));
        for (m, _) in all_moves(&s) {
            let r = s.apply(&m);
            assert!(
                keeps_order(&inst, &r),
                "{m:?} breaks the order (seed {seed})"
            );
            assert_eq!(evaluate(&inst, &r).breaks, 0, "{m:?}");
        }
    }
}

#[test]
fn scanned_estimates_match_the_direct_estimate() {
    let inst = instance(16, 5);
    let s = Search::new(&inst, bfd_route(&inst));
    for (m, v) in all_moves(&s) {
        let direct = s.estimate(&m);
        assert!(
            (v - direct).abs() < 1e-9 * (1.0 + direct.abs()),
            "{m:?}: {v} vs {direct}"
        );
    }
}

#[test]
fn estimates_are_exact_without_charging() {
    for seed in 0..6 {
        let inst = instance(12, 200 + seed);
        let mut route = bfd_route(&inst);
        for st in route.iter_mut() {
            st.charge = false;
        }
        let s = Search::new(&inst, route);
        for (m, v) in all_moves(&s) {
            let exact = evaluate(&inst, &s.apply(&m)).penalised();
            assert!(
                (v - exact).abs() < 1e-6 * (1.0 + exact.abs()),
                "{m:?}: {v} vs {exact} (seed {seed})"
            );
        }
    }
}

#[test]
fn insertion_slots_are_exact_without_charging() {
    let inst = instance(12, 9);
    let mut route = bfd_route(&inst);
    for st in route.iter_mut() {
        st.charge = false;
    }
    let flexible = route
        .iter()
        .position(|st| inst.windows[st.ev as usize].kind == Kind::Flexible);
    let Some(k) = flexible else { return };
    let ev = route.remove(k).ev as usize;
    let s = Search::new(&inst, route.clone());
    let mut out = Vec::new();
    slots(&s, ev, &mut out);
    assert_eq!(out.len(), inst.events[ev].cands.len() * (route.len() + 1));
    for slot in &out {
        let mut r = route.clone();
        r.insert(slot.pos, Stop::new(ev, slot.loc as usize));
        let exact = evaluate(&inst, &r).penalised();
        assert!((slot.value - exact).abs() < 1e-6 * (1.0 + exact.abs()));
    }
    let best = best_slot(&s, ev);
    assert!(out.iter().all(|o| o.value >= best.value));
}

#[test]
fn settle_repairs_a_short_range() {
    let inst = instance(20, 3);
    let mut route = bfd_route(&inst);
    let planned = evaluate(&inst, &route);
    for st in route.iter_mut() {
        st.charge = false;
    }
    let mut scratch = Vec::new();
    let c = settle(&inst, &mut route, &mut scratch);
    assert!(c.short_km <= planned.short_km + 1e-9 || c.penalised() <= planned.penalised() + 1e-9);
    assert_eq!(c, evaluate(&inst, &route));
}
