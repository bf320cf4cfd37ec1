//! The exact solver (`--solver exact`): its column-generation bound is a
//! true lower bound (against exhaustive enumeration on tiny trips and the
//! MIP's proven optima on generated ones), its plans pass the verifier and
//! are optimal where it says so. Stopped by rounds and node limits only.

#[path = "common/tiny.rs"]
mod tiny_trips;

use evplan::bench::generate::{GenParams, generate};
use evplan::eval::{PlanMeta, Stop, evaluate, to_plan};
use evplan::instance::Instance;
use evplan::model::Trip;
use evplan::solve::exact::{CgOptions, Exact, branch_and_price, root};
use evplan::solve::mip::{Drive, Mip};
use evplan::solve::{Context, NoProgress, Solution, Solver, StopRule, bfd, prepare};
use evplan::verify::verify;
use std::sync::atomic::AtomicBool;

fn stat<'a>(s: &'a Solution, key: &str) -> Option<&'a str> {
    s.stats
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

fn verified(trip: &Trip, inst: &Instance, s: &Solution, what: &str) {
    let meta = PlanMeta {
        solver: "exact".into(),
        optimal: s.optimal,
        bound: s.bound,
        seed: 1,
        iterations: 1,
        wall_s: 0.0,
    };
    let plan = to_plan(inst, &s.route, &meta);
    let report = verify(trip, &plan);
    assert!(report.is_ok(), "{what}: {report}");
}

/// A tiny trip with a feasible plan, and what enumeration found of it.
struct Tiny {
    seed: u64,
    trip: Trip,
    inst: Instance,
    /// The optimum's f and plan.
    f: f64,
    opt: Vec<Stop>,
    /// Feasible plans sampled by the enumeration.
    sample: Vec<Vec<Stop>>,
}

/// The 40 tiny trips of `tiny_trips::tiny`, those with a feasible plan.
fn feasible_tiny_trips() -> impl Iterator<Item = Tiny> {
    (0..40u64).filter_map(|seed| {
        let trip = tiny_trips::tiny(seed);
        let inst = prepare(&trip).expect("compiles");
        let (best, sample) = tiny_trips::enumerate(&inst, |_| true);
        let (f, opt) = best?;
        Some(Tiny {
            seed,
            trip,
            inst,
            f,
            opt,
            sample,
        })
    })
}

fn solve(solver: &dyn Solver, inst: &Instance) -> Solution {
    let mut ctx = Context::new(StopRule::default(), 1, &NoProgress);
    solver.solve(inst, &mut ctx)
}

#[test]
fn the_bound_never_exceeds_the_enumerated_optimum_on_tiny_trips() {
    let (mut feasible, mut tight, mut by_cg) = (0, 0, 0);
    for Tiny {
        seed,
        trip,
        inst,
        f,
        ..
    } in feasible_tiny_trips()
    {
        feasible += 1;
        let what = format!("tiny {seed}");
        let warm = bfd::bfd_route(&inst);
        let upper = Some(f);
        let cg = root(
            &inst,
            &warm,
            upper,
            &CgOptions::default(),
            &AtomicBool::new(false),
        );
        let b = cg
            .bound
            .unwrap_or_else(|| panic!("{what}: no bound: {:?}", cg.note));
        assert!(b <= f + 1e-9, "{what}: bound {b} above the optimum {f}");
        tight += usize::from(f - b <= 0.02 * f.abs());
        let s = solve(&Exact::default(), &inst);
        assert!(s.optimal, "{what}: {:?}", s.stats);
        assert!(
            (s.cost.objective - f).abs() <= 1e-6 * f.abs().max(1e-3),
            "{what}: exact {} vs enumeration {f}",
            s.cost.objective
        );
        assert!(s.bound.is_some_and(|x| x <= f + 1e-9), "{what}");
        by_cg += usize::from(stat(&s, "mip_status").is_none());
        verified(&trip, &inst, &s, &what);
    }
    assert!(feasible >= 20, "{feasible} feasible");
    eprintln!("{feasible} feasible, {tight} within 2 %, {by_cg} proven without the MIP");
    assert!(
        2 * tight >= feasible,
        "the bound was within 2 % on {tight} of {feasible} trips"
    );
}

#[test]
fn the_bound_is_below_the_mips_proven_optimum_on_generated_trips() {
    let (mut tight, mut cuts, mut raised, mut by_tree) = (0, 0, 0, 0);
    for (k, events) in [8usize, 10, 12, 14].into_iter().enumerate() {
        for seed in 0..3u64 {
            let trip = generate(&GenParams::new(events, 0, 700 + 10 * k as u64 + seed));
            let inst = prepare(&trip).expect("compiles");
            let what = format!("N={events} seed {seed}");
            let m = solve(&Mip, &inst);
            assert!(m.optimal, "{what}: the MIP did not prove it");
            let f = m.cost.objective;
            let cg = root(
                &inst,
                &bfd::bfd_route(&inst),
                Some(f),
                &CgOptions::default(),
                &AtomicBool::new(false),
            );
            let b = cg
                .bound
                .unwrap_or_else(|| panic!("{what}: no bound: {:?}", cg.note));
            assert!(b <= f + 1e-9, "{what}: bound {b} above the optimum {f}");
            tight += usize::from(f - b <= 0.02 * f.abs());
            // The root alone, with and without subset-row cuts.
            let root_bound = |cut_rounds: usize| {
                let opts = CgOptions {
                    enumerate: 0,
                    cut_rounds,
                    ..CgOptions::default()
                };
                let cg = root(
                    &inst,
                    &bfd::bfd_route(&inst),
                    Some(f),
                    &opts,
                    &AtomicBool::new(false),
                );
                (cg.bound.unwrap_or(f64::NEG_INFINITY), cg.cuts)
            };
            let ((with, n), (without, _)) = (root_bound(20), root_bound(0));
            assert!(
                with <= f + 1e-9,
                "{what}: bound with cuts {with} above the optimum {f}"
            );
            assert!(with >= without - 1e-9, "{what}: cuts lowered the bound");
            cuts += n;
            raised += usize::from(with > without + 1e-9);
            let s = solve(&Exact::default(), &inst);
            assert!(s.optimal, "{what}: {:?}", s.stats);
            assert!(
                (s.cost.objective - f).abs() <= 1e-6 * f.abs().max(1e-3),
                "{what}"
            );
            verified(&trip, &inst, &s, &what);
            // Branch-and-price alone (no listing): never above the optimum,
            // and the optimum where its tree closes.
            let opts = CgOptions {
                enumerate: 0,
                max_nodes: 300,
                ..CgOptions::default()
            };
            let warm = bfd::bfd_route(&inst);
            let bp = branch_and_price(&inst, &warm, None, &opts, &AtomicBool::new(false));
            let bb = bp.bound.unwrap_or(f64::NEG_INFINITY);
            assert!(
                bb <= f + 1e-9,
                "{what}: tree bound {bb} above the optimum {f}"
            );
            if bp.proven {
                let got = bp.plan.as_ref().map_or(f64::INFINITY, |p| p.1.objective);
                assert!(
                    (got - f).abs() <= 1e-6 * f.abs().max(1e-3),
                    "{what}: tree {got}"
                );
                by_tree += 1;
            }
            eprintln!(
                "{what}: f {f:.6} bound {b:.6} rounds {} cols {} tree {:?} proven {}",
                cg.rounds, cg.columns, bp.tree, bp.proven
            );
        }
    }
    eprintln!("{cuts} subset-row cuts; they raised the root bound on {raised} of 12 trips");
    eprintln!("branch-and-price alone proved {by_tree} of 12");
    assert!(by_tree >= 9, "branch-and-price proved {by_tree} of 12");
    assert!(
        tight >= 6,
        "the bound was within 2 % on {tight} of 12 trips"
    );
    assert!(raised > 0, "the cuts never raised the root bound");
}

#[test]
fn decremental_memory_reaches_the_full_memorys_root_lp() {
    // Elementary pricing by decremental state-space relaxation and with
    // the whole memory find the same least reduced costs, so the root's
    // column generation converges to the same LP value.
    let mut grew = 0;
    for (k, events) in [8usize, 10, 12, 14].into_iter().enumerate() {
        for seed in 0..3u64 {
            let trip = generate(&GenParams::new(events, 0, 700 + 10 * k as u64 + seed));
            let inst = prepare(&trip).expect("compiles");
            let what = format!("N={events} seed {seed}");
            let lp = |dssr: bool| {
                let opts = CgOptions {
                    enumerate: 0,
                    dssr,
                    ..CgOptions::default()
                };
                let warm = bfd::bfd_route(&inst);
                let cg = root(&inst, &warm, None, &opts, &AtomicBool::new(false));
                assert!(cg.converged, "{what} (dssr {dssr}): {:?}", cg.note);
                (cg.lp.expect("an LP value"), cg.labels)
            };
            let ((on, labels_on), (off, labels_off)) = (lp(true), lp(false));
            assert!(
                (on - off).abs() <= 1e-6 * off.abs().max(1e-3),
                "{what}: root LP {on} with the decremental memory, {off} without"
            );
            grew += usize::from(labels_on > labels_off);
            eprintln!("{what}: LP {on:.6}; labels {labels_on} (decremental) vs {labels_off}");
        }
    }
    eprintln!("the decremental memory took more labels on {grew} of 12 trips");
}

/// True when every flexible stop of `route` is among the nodes `allowed`
/// keeps for its segment and no drive between two of them is `banned`
/// (segments counted by the skeleton's stops).
fn route_allowed(
    inst: &Instance,
    allowed: &[Vec<(usize, usize)>],
    banned: &[Vec<Drive>],
    route: &[Stop],
) -> bool {
    let (mut s, mut prev) = (0, None);
    route.iter().all(|st| {
        let (e, l) = (st.ev as usize, st.loc as usize);
        if inst.skeleton.contains(&e) {
            (s, prev) = (s + 1, None);
            return true;
        }
        let drive_ok = prev.is_none_or(|p| !banned[s].contains(&(p, (e, l))));
        prev = Some((e, l));
        drive_ok && allowed.get(s).is_some_and(|v| v.contains(&(e, l)))
    })
}

#[test]
fn reduced_cost_elimination_keeps_every_plan_better_than_the_upper_bound() {
    let (mut checked, mut dropped, mut all, mut banned) = (0, 0, 0, 0);
    for Tiny {
        seed,
        inst,
        f,
        opt,
        sample,
        ..
    } in feasible_tiny_trips()
    {
        // As if the warm start were 0.5 % above the optimum.
        let upper = f + 0.005 * f.abs().max(1e-3);
        let opts = CgOptions {
            enumerate: 0,
            ..CgOptions::default()
        };
        let cg = root(&inst, &opt, Some(upper), &opts, &AtomicBool::new(false));
        let allowed = cg.allowed.clone().expect("an exact round");
        banned += cg.banned.iter().map(Vec::len).sum::<usize>();
        for route in std::iter::once(&opt).chain(&sample) {
            if evaluate(&inst, route).objective < upper {
                checked += 1;
                assert!(
                    route_allowed(&inst, &allowed, &cg.banned, route),
                    "tiny {seed}: a plan below the upper bound uses an eliminated node"
                );
            }
        }
        let flex = (0..inst.n()).filter(|e| !inst.skeleton.contains(e));
        all += flex.map(|e| inst.events[e].cands.len()).sum::<usize>() * allowed.len();
        dropped += allowed.iter().map(Vec::len).sum::<usize>();
    }
    eprintln!("{checked} plans checked, {dropped} of {all} nodes kept, {banned} drives left out");
    assert!(checked >= 20, "{checked} plans checked");
    assert!(dropped < all, "nothing was eliminated");
}

#[test]
fn elimination_keeps_the_mips_optimum_on_generated_trips() {
    for (k, events) in [10usize, 14, 18].into_iter().enumerate() {
        for seed in 0..2u64 {
            let trip = generate(&GenParams::new(events, 0, 800 + 10 * k as u64 + seed));
            let inst = prepare(&trip).expect("compiles");
            let what = format!("N={events} seed {seed}");
            let m = solve(&Mip, &inst);
            assert!(m.optimal, "{what}: the MIP did not prove it");
            let f = m.cost.objective;
            let upper = f + 0.002 * f.abs();
            let cg = root(
                &inst,
                &bfd::bfd_route(&inst),
                Some(upper),
                &CgOptions {
                    enumerate: 0,
                    ..CgOptions::default()
                },
                &AtomicBool::new(false),
            );
            let allowed = cg.allowed.clone().expect("an exact round");
            assert!(
                route_allowed(&inst, &allowed, &cg.banned, &m.route),
                "{what}: the optimum uses an eliminated node"
            );
            let kept: usize = allowed.iter().map(Vec::len).sum();
            let banned: usize = cg.banned.iter().map(Vec::len).sum();
            eprintln!("{what}: {kept} nodes kept, {banned} drives left out");
        }
    }
}

#[test]
fn the_master_never_values_a_plan_above_its_f() {
    // Every plan, alone in the master (max_rounds 0: no pricing), is a point
    // of it with the same f or less; the cap rows only raise that value.
    let (mut plans, mut tighter, mut exact_with, mut exact_without) = (0, 0, 0, 0);
    for Tiny {
        seed,
        inst,
        opt,
        sample,
        ..
    } in feasible_tiny_trips()
    {
        for plan in std::iter::once(&opt).chain(&sample) {
            let f = evaluate(&inst, plan).objective;
            let value = |caps: bool| {
                let opts = CgOptions {
                    max_rounds: 0,
                    caps,
                    ..CgOptions::default()
                };
                root(&inst, plan, None, &opts, &AtomicBool::new(false))
                    .warm_master
                    .unwrap_or_else(|| panic!("tiny {seed}: the plan is not a point of the master"))
            };
            let (with, without) = (value(true), value(false));
            let tol = 1e-9 * f.abs().max(1.0);
            assert!(with <= f + tol, "tiny {seed}: master {with} above f {f}");
            assert!(without <= with + tol, "tiny {seed}: caps lowered it");
            plans += 1;
            tighter += usize::from(with > without + tol);
            exact_with += usize::from(with >= f - 1e-7);
            exact_without += usize::from(without >= f - 1e-7);
        }
    }
    eprintln!(
        "{plans} plans: the master's value is f on {exact_with} with caps, {exact_without} without; tighter on {tighter}"
    );
    assert!(plans >= 200, "{plans} plans");
    assert!(tighter > 0, "the cap rows never changed the master's value");
}

#[test]
fn a_listing_within_part_of_the_gap_still_bounds_the_optimum() {
    // From the worst sampled plan, with room for few routes per segment, the
    // listing falls back to a quarter (a sixteenth) of the gap; the bound it
    // gives must stay below the enumerated optimum.
    let (mut bounded, mut proven) = (0, 0);
    for Tiny {
        seed,
        inst,
        f,
        sample,
        ..
    } in feasible_tiny_trips()
    {
        let score = |r: &Vec<Stop>| evaluate(&inst, r).objective;
        let Some(worst) = sample.iter().max_by(|a, b| score(a).total_cmp(&score(b))) else {
            continue;
        };
        for room in [1, 3, 10] {
            let opts = CgOptions {
                enumerate: room,
                ..CgOptions::default()
            };
            let cg = root(
                &inst,
                worst,
                Some(score(worst)),
                &opts,
                &AtomicBool::new(false),
            );
            let Some(b) = cg.bound else { continue };
            assert!(
                b <= f + 1e-9,
                "tiny {seed} room {room}: bound {b} above the optimum {f}"
            );
            bounded += 1;
            proven += usize::from(cg.proven);
        }
    }
    eprintln!("{bounded} bounds checked, {proven} proven");
    assert!(bounded >= 60, "{bounded} bounds checked");
}

/// Branch-and-price alone (no listing, no MIP): from the BFD plan it finds
/// the enumerated optimum of the tiny trips and proves it where its tree
/// closes; its bound is never above the optimum. Both with strong
/// branching (the default) and with the fixed order of candidates.
#[test]
fn branch_and_price_without_listing_finds_and_proves_the_tiny_optima() {
    // Strong branching or the fixed order; one node at a time, or two side
    // by side (the root's segments priced two at a time too).
    let strong = CgOptions::default().strong;
    // With a deadline (one that is never reached) two threads take parts as
    // they free up instead of in batches.
    let far = || Some(std::time::Instant::now() + std::time::Duration::from_secs(3600));
    // And with probing: the best two candidates scored after pricing; and
    // with the root's listing, which then runs beside the tree.
    for (strong, probe, threads, deadline, enumerate) in [
        (strong, 0, 1, None, 0),
        (0, 0, 1, None, 0),
        (strong, 0, 2, None, 0),
        (strong, 0, 2, far(), 0),
        (strong, 2, 1, None, 0),
        (strong, 0, 2, far(), 1000),
    ] {
        let (mut feasible, mut closed, mut branched, mut nodes) = (0, 0, 0, 0);
        let mut listed = 0;
        for Tiny { seed, inst, f, .. } in feasible_tiny_trips() {
            feasible += 1;
            let what = format!(
                "tiny {seed} (strong {strong}, probe {probe}, threads {threads}, deadline {}, listing {enumerate})",
                deadline.is_some()
            );
            let warm = bfd::bfd_route(&inst);
            let cost = evaluate(&inst, &warm);
            let upper = cost.feasible().then_some(cost.objective);
            let opts = CgOptions {
                enumerate,
                max_nodes: 500,
                strong,
                probe,
                threads,
                tree_deadline: deadline,
                ..CgOptions::default()
            };
            let out = branch_and_price(&inst, &warm, upper, &opts, &AtomicBool::new(false));
            let b = out
                .bound
                .unwrap_or_else(|| panic!("{what}: no bound: {:?}", out.note));
            assert!(b <= f + 1e-9, "{what}: bound {b} above the optimum {f}");
            let found = out
                .plan
                .as_ref()
                .map_or(upper.unwrap_or(f64::INFINITY), |p| p.1.objective);
            assert!(found >= f - 1e-9, "{what}: a plan below the optimum");
            if let Some((route, c)) = &out.plan {
                assert_eq!(evaluate(&inst, route).objective, c.objective, "{what}");
            }
            branched += usize::from(out.tree.0 > 0);
            nodes += out.tree.0;
            listed += usize::from(out.enumerated > 0);
            if out.proven {
                closed += 1;
                assert!(
                    (found - f).abs() <= 1e-6 * f.abs().max(1e-3),
                    "{what}: proven {found} but the optimum is {f}"
                );
            }
        }
        eprintln!(
            "strong {strong}, probe {probe}, threads {threads}, deadline {}, listing {enumerate}: {feasible} feasible, {closed} proven by branch-and-price, \
             {branched} branched, {nodes} nodes, {listed} listed",
            deadline.is_some()
        );
        assert!(feasible >= 20, "{feasible} feasible");
        // With the listing, whether a trip still branches depends on which
        // of the two finishes first; the listing must have run.
        if enumerate == 0 {
            assert!(branched >= 1, "no trip needed branching");
        } else {
            assert!(listed >= 1, "no root listed routes");
        }
        assert!(10 * closed >= 9 * feasible, "{closed} of {feasible} proven");
    }
}
