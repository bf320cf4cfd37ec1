//! The incremental evaluation against the forward pass.

use super::*;
use crate::bench::generate::{GenParams, generate};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random route of a generated trip: every event once, random order,
/// candidates and charge flags.
fn random_route(inst: &Instance, rng: &mut ChaCha8Rng) -> Vec<Stop> {
    let mut route: Vec<Stop> = (0..inst.n())
        .map(|ev| {
            let cands = &inst.events[ev].cands;
            let mut s = Stop::new(ev, cands[rng.random_range(0..cands.len())]);
            s.charge = inst.can_charge(s.loc as usize) && rng.random_bool(0.3);
            s
        })
        .collect();
    // Mostly in skeleton order with the flexible events shuffled in, sometimes fully random.
    route.shuffle(rng);
    if rng.random_bool(0.7) {
        route.sort_by_key(|s| {
            let w = &inst.windows[s.ev as usize];
            if w.kind == Kind::Flexible {
                0
            } else {
                inst.skeleton
                    .iter()
                    .position(|&i| i == s.ev as usize)
                    .unwrap_or(0)
                    + 1
            }
        });
    }
    route
}

/// Gives the trip's car tapering DC and AC charging curves.
fn taper(trip: &mut crate::model::Trip) {
    use crate::model::CurvePoint;
    let v = &mut trip.vehicle;
    let pt = |soc_pct, kw| CurvePoint { soc_pct, kw };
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

fn assert_close(got: &Cost, want: &Cost, what: &str) {
    assert_eq!(got.late_s, want.late_s, "{what}: late");
    assert_eq!(got.day_s, want.day_s, "{what}: day time");
    assert_eq!(got.charges, want.charges, "{what}: charges");
    assert_eq!(got.breaks, want.breaks, "{what}: breaks");
    assert!(
        (got.distance_km - want.distance_km).abs() < 1e-7,
        "{what}: D"
    );
    assert!((got.short_km - want.short_km).abs() < 1e-6, "{what}: short");
    assert!(
        (got.end_range_km - want.end_range_km).abs() < 1e-6,
        "{what}: K {} vs {}",
        got.end_range_km,
        want.end_range_km
    );
    assert!((got.objective - want.objective).abs() < 1e-9, "{what}: f");
}

#[test]
fn the_cache_and_every_change_match_the_forward_pass() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for seed in 0..40u64 {
        let mut p = GenParams::new(4 + (seed as usize * 7) % 60, 0, seed);
        p.fixed_share = 0.4;
        let mut trip = generate(&p);
        if seed % 3 == 1 {
            taper(&mut trip);
        }
        let inst = crate::solve::prepare(&trip).expect("compiles");
        for round in 0..10 {
            let route = random_route(&inst, &mut rng);
            let what = format!("seed {seed} round {round}");
            let cache = Cache::new(&inst, &route);
            let want = evaluate(&inst, &route);
            assert_eq!(cache.cost, want, "{what}: built cost");
            // Flip one charge flag.
            let j = rng.random_range(0..route.len());
            let mut flipped = route.clone();
            flipped[j].charge = !flipped[j].charge;
            let got = cache.eval_with(&inst, &route, j, &flipped[j..=j], j + 1);
            assert_close(
                &got,
                &evaluate(&inst, &flipped),
                &format!("{what}: flip {j}"),
            );
            // Take one stop out, then put it back elsewhere.
            let i = rng.random_range(0..route.len());
            let mut without = route.clone();
            let taken = without.remove(i);
            let got = cache.eval_with(&inst, &route, i, &[], i + 1);
            assert_close(
                &got,
                &evaluate(&inst, &without),
                &format!("{what}: remove {i}"),
            );
            let c2 = Cache::new(&inst, &without);
            for pos in 0..=without.len() {
                let mut with = without.clone();
                with.insert(pos, taken);
                let got = c2.eval_with(&inst, &without, pos, &[taken], pos);
                assert_close(
                    &got,
                    &evaluate(&inst, &with),
                    &format!("{what}: insert {pos}"),
                );
            }
        }
    }
}

#[test]
fn the_charging_planner_matches_the_evaluators() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut scratch = Vec::new();
    let mut planned = 0;
    for seed in 0..60u64 {
        let mut p = GenParams::new(4 + (seed as usize * 5) % 50, 0, seed);
        p.fixed_share = 0.3;
        let mut trip = generate(&p);
        if seed % 2 == 0 {
            // Tight battery: charging matters.
            let v = &mut trip.vehicle;
            v.max_range_km = v.max_range_km.min(v.reserve_km + 60.0);
            v.range_km = v.reserve_km + 5.0;
        }
        if seed % 3 != 2 {
            taper(&mut trip);
        }
        let inst = crate::solve::prepare(&trip).expect("compiles");
        for _ in 0..5 {
            let route = random_route(&inst, &mut rng);
            let mut a = route.clone();
            let want = crate::eval::plan_charging(&inst, &mut a, &mut scratch);
            let mut b = route.clone();
            let mut cache = Cache::default();
            let got = plan_charging(&inst, &mut b, &mut cache);
            assert_eq!(a, b, "seed {seed}: charge flags");
            assert_eq!(got, want, "seed {seed}: cost");
            assert_eq!(cache.cost, evaluate(&inst, &b));
            // The partly refreshed cache is the one built afresh.
            let fresh = Cache::new(&inst, &b);
            assert_eq!(cache.segs, fresh.segs, "seed {seed}: range summaries");
            let times = |c: &Cache| c.states.iter().map(|s| (s.t, s.k)).collect::<Vec<_>>();
            assert_eq!(times(&cache), times(&fresh), "seed {seed}: states");
            planned += usize::from(b.iter().any(|s| s.charge));
        }
    }
    assert!(planned > 50, "only {planned} routes charged anywhere");
}
