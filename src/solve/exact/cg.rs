//! Column generation at the root: the restricted master's LP, pricing per
//! segment, and the best Lagrangian bound seen (valid at every round whose
//! pricing ran to the end, not only at convergence).

use std::cell::OnceCell;
use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::column::{self, Column};
use super::cuts;
use super::enumerate;
use super::master::{self, Layout};
use super::options::Duals;
pub use super::options::{CgOptions, CgOutcome, Hot};
use super::pricing::{self, Prices, neighbourhoods};
use super::segments::{self, Segment, Start};
use crate::eval::{Cost, Stop, evaluate};
use crate::instance::{Instance, NEVER_AFTER, Secs};

/// Subset-row cuts at most (pricing keeps one bit per cut in a `u128`).
const MAX_CUTS: usize = 128;

/// Listings tried, each with a quarter of the previous gap.
const LIST_ATTEMPTS: usize = 3;

/// The whole memory is tried first with this fraction of the label limit.
const FULL_MEMORY_SHARE: usize = 10;

/// The ng neighbourhood sizes of the bound of a segment whose pricing
/// stopped at the label limit ([`enumerate::ng_least`]), the larger first
/// (tighter; the smaller where it holds too many partial routes).
const NG_BOUND: [usize; 2] = [12, 8];

/// Partial routes that bound's pass files at most.
const NG_STATES: usize = 2_000_000;

/// An exact round prices a segment whose last exact call took more labels
/// than this heuristically once another segment found columns.
const DEFER_LABELS: usize = 5_000;

/// Integer master solves with no-good rows at most.
const MAX_NOGOODS: usize = 30;

/// Columns above which the integer master is not tried (HiGHS took more
/// than 15 s on 63,000 listed routes of a 30-event trip; the restricted MIP
/// is then the better use of the time).
const MAX_INTEGER_COLUMNS: usize = 20_000;

/// Root column generation from the plan `warm` (its objective `upper`
/// when feasible), stopped by `opts` or `cancel`.
pub fn root(
    inst: &Instance,
    warm: &[Stop],
    upper: Option<f64>,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> CgOutcome {
    match segments::decline(inst) {
        Some(why) => declined(&why),
        None => node(
            inst,
            &segments::segments(inst),
            Vec::new(),
            warm,
            upper,
            opts,
            cancel,
        ),
    }
}

/// The outcome of declining a trip the method cannot model (`why`).
pub(crate) fn declined(why: &str) -> CgOutcome {
    CgOutcome {
        note: Some(format!("declined: {why}")),
        ..CgOutcome::default()
    }
}

/// Column generation over the segments `segs` (those of the trip, or
/// restricted by branching), from the columns `seed` (they must fit
/// `segs`) and those of the plan `warm` that fit; then, when it converges,
/// the integer master and the listing within the gap.
pub(crate) fn node(
    inst: &Instance,
    segs: &[Segment],
    seed: Vec<Column>,
    warm: &[Stop],
    upper: Option<f64>,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> CgOutcome {
    match columns(inst, segs, seed, warm, upper, opts, cancel) {
        (out, Some(tail)) => tail.close(out),
        (out, None) => out,
    }
}

/// [`node`] up to the end of its column generation: the outcome, and what
/// closing its gap needs when that is left to do.
pub(crate) fn columns<'a>(
    inst: &'a Instance,
    segs: &'a [Segment],
    seed: Vec<Column>,
    warm: &[Stop],
    upper: Option<f64>,
    opts: &'a CgOptions,
    cancel: &'a AtomicBool,
) -> (CgOutcome, Option<Tail<'a>>) {
    let mut out = CgOutcome::default();
    let mut lay = Layout::new(inst, segs, opts.caps);
    let mut cut_rounds = 0;
    let ng = neighbourhoods(inst, opts.ng);
    // Only a smaller neighbourhood than `opts.ng` is a fallback (the same
    // one would price the segment again to the same end).
    let ng_small = (opts.ng_fallback > 0 && opts.ng_fallback < opts.ng)
        .then(|| neighbourhoods(inst, opts.ng_fallback));
    // The memories of the ng-route bound of a segment whose pricing
    // stopped, made the first time one does (most nodes never need them).
    let ng_dp: OnceCell<Vec<Vec<u128>>> = OnceCell::new();
    let (horizons, capped) = horizons(inst, segs, upper);
    let mut cols: Vec<Column> = Vec::new();
    let mut seen: HashSet<column::Key> = HashSet::new();
    let mut push = |cols: &mut Vec<Column>, c: Column| add_new(cols, &mut seen, c);
    // The master's value of the warm plan alone (at the root: no seed).
    if let Some(split) = column::split(inst, segs, warm) {
        if seed.is_empty() && split.iter().all(|c| column::fits(&segs[c.seg], c)) {
            out.warm_master = master::solve(inst, &lay, &split, false, 1e9, &[])
                .filter(|m| !m.artificial)
                .map(|m| m.value);
        }
        for c in split.into_iter().filter(|c| column::fits(&segs[c.seg], c)) {
            push(&mut cols, c);
        }
    }
    for c in seed {
        push(&mut cols, c);
    }
    // The segments as priced: nodes no plan better than `upper` uses dropped.
    let mut work = segs.to_vec();
    let mut eliminated = false;
    out.banned = vec![Vec::new(); segs.len()];
    let tol = upper.map_or(0.0, |u| 1e-9 * u.abs().max(1.0));
    let mut best: Option<f64> = None;
    // The best exact round's duals, least reduced costs and bound.
    let mut last: Option<Duals> = None;
    // Heuristic pricing while it finds columns, then exact pricing.
    let mut heuristic = true;
    // Per segment, the events elementary pricing keeps in its memory once
    // the whole memory took too many labels (`None`: the whole memory).
    let mut theta: Vec<Option<u128>> = segs
        .iter()
        .map(|s| (s.start != Start::Whole).then_some(0))
        .collect();
    // Per segment, the labels of its last exact pricing call.
    let mut effort = vec![0usize; segs.len()];
    // Per segment, its elementary pricing stopped at the label limit and
    // the smaller ng-routes priced it within the limit: it is priced by
    // those only while they stay within it (trying elementary pricing again
    // took the whole limit each round, and mostly stopped again).
    let mut relax_only: Vec<bool> = segs.iter().map(|s| s.start == Start::Relaxed).collect();
    let mut master_lp = master::Lp::default();
    for _ in 0..opts.max_rounds {
        if cancel.load(Ordering::Relaxed) || left(opts) <= 0.0 {
            break;
        }
        let t = Instant::now();
        let lp = if opts.hot == Hot::All {
            master_lp.solve(inst, &lay, &cols, left(opts))
        } else {
            master::solve(inst, &lay, &cols, false, left(opts), &[])
        };
        out.secs[0] += t.elapsed().as_secs_f64();
        let Some(lp) = lp else {
            out.note = Some("the master LP did not solve".into());
            break;
        };
        out.rounds += 1;
        out.lp = Some(lp.value);
        out.x.clone_from(&lp.x);
        let mut mins = vec![f64::NAN; segs.len()];
        // Each segment's completion bound at this round's prices (exact rounds).
        let mut comps: Vec<Option<enumerate::Completion>> = vec![None; segs.len()];
        let mut inexact = Vec::new();
        // Per segment whose pricing stopped, a relaxation's minimum it had.
        let mut floor: Vec<Option<f64>> = vec![None; segs.len()];
        let (mut exact, mut added, mut deferred) = (true, 0, false);
        let t = Instant::now();
        // An exact round prices the cheap segments first; once they found
        // columns, the round gives no bound anyway, so the dear ones are
        // priced heuristically (their exact call waits for a round where
        // nothing else prices out).
        let mut order: Vec<usize> = (0..segs.len()).collect();
        if !heuristic {
            order.sort_by_key(|&s| effort[s]);
        }
        // Segments are priced side by side, `opts.threads` at a time; each
        // group decides heuristic or exact from the columns found before it.
        let prices_of = |s: usize, heuristic: bool, mut theta: Option<u128>, relax_only: bool| {
            let p = lay.prices(inst, segs, s, &lp.duals);
            let labels = if heuristic {
                opts.heuristic_labels
            } else {
                opts.max_labels
            };
            // Exact rounds drop labels that cannot end below the convexity
            // dual (a route there prices out, and the bound keeps that dual).
            let comp = if heuristic {
                None
            } else {
                enumerate::completion_bound(inst, &work[s], &p, horizons[s])
            };
            let prune = comp.as_ref().map(|c| (c, lp.duals[s]));
            let run = |ng: &[u128], labels: usize| {
                let (seg, h) = (&work[s], horizons[s]);
                pricing::price(
                    inst,
                    seg,
                    &p,
                    ng,
                    h,
                    opts.keep,
                    labels,
                    opts.deadline,
                    heuristic,
                    prune,
                )
            };
            // Labels of calls whose routes were kept but whose count is not
            // in the last call's.
            let mut spent = 0;
            // Elementary routes with the whole memory, within a tenth of
            // the labels; where that stops, from then on by decremental
            // state-space relaxation (the memory holds only the events found
            // repeated so far: fewer labels on long segments, more on short).
            let elementary = !heuristic && opts.dssr && opts.ng >= 128;
            let (mut priced, relaxed) =
                if let (false, true, Some(small)) = (heuristic, relax_only, &ng_small) {
                    (run(small, labels), None)
                } else if elementary && theta.is_none() && opts.full_first {
                    let first = run(&ng, labels / FULL_MEMORY_SHARE);
                    if first.exact {
                        (first, None)
                    } else {
                        spent += first.labels;
                        theta = Some(0);
                        let (mut priced, relaxed) =
                            dssr(&run, &mut theta, inst.n(), lp.duals[s], labels);
                        priced.routes.extend(first.routes);
                        (priced, relaxed)
                    }
                } else if elementary {
                    dssr(&run, &mut theta, inst.n(), lp.duals[s], labels)
                } else {
                    (run(&ng, labels), None)
                };
            // Elementary pricing stopped: the ng-route relaxation, weaker
            // but often within the limit, still gives this segment's bound.
            let fall_back = !heuristic && !relax_only && !priced.exact && ng_small.is_some();
            if let (true, Some(small)) = (fall_back, &ng_small) {
                spent += priced.labels;
                let first = std::mem::take(&mut priced.routes);
                priced = run(small, labels);
                priced.routes.extend(first);
                // Both relaxations' minima bound the elementary one.
                if let (true, Some(m)) = (priced.exact, relaxed) {
                    priced.min = priced.min.max(m);
                }
            }
            // The ng-routes price this segment from now on while they stay
            // within the limit.
            let relax_next = !heuristic && (relax_only || fall_back) && priced.exact;
            Round {
                priced,
                relaxed,
                comp,
                spent,
                theta,
                relax_next,
            }
        };
        for group in order.chunks(opts.threads.max(1)) {
            let jobs: Vec<(usize, bool, Option<u128>, bool)> = group
                .iter()
                .map(|&s| {
                    let h = heuristic || added > 0 && effort[s] > DEFER_LABELS;
                    (s, h, theta[s], relax_only[s])
                })
                .collect();
            let results =
                super::side_by_side(&jobs, |&(s, h, th, relaxed)| prices_of(s, h, th, relaxed));
            for (&(s, heuristic, _, _), r) in jobs.iter().zip(results) {
                let Round {
                    priced,
                    relaxed,
                    comp,
                    spent,
                    theta: th,
                    relax_next,
                } = r;
                deferred |= heuristic;
                theta[s] = th;
                if !heuristic {
                    relax_only[s] = relax_next;
                }
                out.labels += spent;
                if !priced.exact {
                    floor[s] = relaxed;
                }
                out.labels += priced.labels;
                if !heuristic {
                    effort[s] = priced.labels;
                }
                exact &= priced.exact;
                if !priced.exact {
                    inexact.push(s);
                }
                mins[s] = priced.min;
                comps[s] = comp;
                for (rc, entry, flex, close) in priced.routes {
                    if rc - lp.duals[s] >= -1e-9 {
                        continue;
                    }
                    if let Some(c) = column::build(inst, segs, s, entry, &flex, close) {
                        added += usize::from(push(&mut cols, c));
                    }
                }
            }
        }
        out.secs[1] += t.elapsed().as_secs_f64();
        if heuristic {
            heuristic = added > 0;
            if !heuristic && opts.heuristic_only {
                break;
            }
            continue;
        }
        if deferred {
            heuristic = true;
            continue;
        }
        heuristic = true;
        if !exact {
            out.note = Some(format!(
                "a pricing call hit the label limit ({})",
                opts.max_labels
            ));
        }
        // Segments whose pricing stopped take the relaxation's bound.
        let t = Instant::now();
        let y = &lp.duals;
        let prices = |s: usize| lay.prices(inst, segs, s, y);
        let relax = |s: usize, p: &Prices| {
            let known = comps[s].as_ref();
            enumerate::node_bounds(inst, &work[s], p, horizons[s], opts.deadline, known)
        };
        let mut lbs: Vec<Option<enumerate::Bounds>> = vec![None; segs.len()];
        let mut bounded = true;
        for &s in &inexact {
            let p = prices(s);
            lbs[s] = relax(s, &p);
            let limits = (NG_STATES, opts.deadline);
            let ng_dp =
                ng_dp.get_or_init(|| NG_BOUND.iter().map(|&k| neighbourhoods(inst, k)).collect());
            let ng_bound = ng_dp
                .iter()
                .find_map(|ng| enumerate::ng_least(inst, &work[s], &p, horizons[s], ng, limits));
            let known = [lbs[s].as_ref().map(|b| b.least), floor[s], ng_bound];
            match known.into_iter().flatten().reduce(f64::max) {
                Some(m) => mins[s] = m,
                None => bounded = false,
            }
        }
        let l = lay.lagrangian(inst, y, &mins);
        if bounded && l == f64::INFINITY && mins.iter().all(|m| !m.is_nan()) {
            // Some segment has no route (better than `upper`) at all.
            out.infeasible = true;
            break;
        }
        // A bound that reaches `upper` proves it: no plan of these
        // segments is better, so converging would find nothing more.
        if bounded && upper.is_some_and(|u| super::proves(u, l)) {
            best = Some(best.map_or(l, |b| b.max(l)));
            out.proven = true;
            break;
        }
        if bounded && l.is_finite() && best.is_none_or(|b| l > b) {
            best = Some(l);
            // Nodes no plan better than u can use in a segment are dropped.
            if let Some(u) = upper {
                for s in 0..segs.len() {
                    if lbs[s].is_none() {
                        lbs[s] = relax(s, &prices(s));
                    }
                }
                for s in 0..segs.len() {
                    if let Some(b) = &lbs[s] {
                        let thr = mins[s] + (u - l) + tol;
                        let nodes = &work[s].nodes;
                        let n = nodes.len();
                        for (j, k) in (0..n * n).map(|x| (x / n, x % n)) {
                            if b.through[j] <= thr && b.through[k] <= thr && b.arcs[j * n + k] > thr
                            {
                                out.banned[s].push((nodes[j], nodes[k]));
                            }
                        }
                        let mut it = b.through.iter();
                        work[s]
                            .nodes
                            .retain(|_| it.next().is_some_and(|&b| b <= thr));
                        eliminated = true;
                    }
                }
            }
            last = Some(Duals {
                y: lp.duals.clone(),
                mins: mins.clone(),
                bound: l,
            });
        }
        out.secs[2] += t.elapsed().as_secs_f64();
        if added == 0 {
            // The LP is optimal over all routes: cut it off, or stop.
            if exact && cut_rounds < opts.cut_rounds && out.cuts < MAX_CUTS {
                let have: Vec<u128> = lay.cut_sets().collect();
                let room = opts.cuts_per_round.min(MAX_CUTS - out.cuts);
                let new = cuts::separate(inst, &cols, &lp.x, &have, room);
                if !new.is_empty() {
                    cut_rounds += 1;
                    out.cuts += new.len();
                    for set in new {
                        lay.add_cut(set);
                    }
                    continue;
                }
            }
            out.converged = exact;
            break;
        }
    }
    out.columns = cols.len();
    out.starts = theta
        .iter()
        .zip(&relax_only)
        .map(|(th, &relaxed)| match (relaxed, th) {
            (true, _) => Start::Relaxed,
            (false, Some(_)) => Start::Decremental,
            (false, None) => Start::Whole,
        })
        .collect();
    out.pool.clone_from(&cols);
    out.lagrangian = best;
    out.duals.clone_from(&last);
    // A bound from a horizon holds for plans better than `upper` only.
    out.bound = best.map(|b| {
        let b = b - 1e-9 * b.abs().max(1.0);
        match (capped || eliminated, upper) {
            (true, Some(u)) => b.min(u),
            _ => b,
        }
    });
    if eliminated {
        out.allowed = Some(work.iter().map(|s| s.nodes.clone()).collect());
    }
    // A whole LP solution is a plan; where the evaluator agrees with the
    // LP's value, no plan of these segments is better.
    if let (true, Some(l)) = (out.converged, best) {
        if let Some((route, cost)) = whole_plan(inst, &cols, &out.x) {
            let better = upper.is_none_or(|u| cost.objective < u);
            if better {
                if super::proves(cost.objective, l) {
                    out.proven = true;
                }
                out.plan = Some((route, cost));
                if out.proven {
                    return (out, None);
                }
            }
        }
    }
    let (Some(u), Some(duals), true) = (upper, last, out.converged) else {
        if left(opts) > 0.0
            && !cancel.load(Ordering::Relaxed)
            && !opts.heuristic_only
            && !out.proven
        {
            out.plan = integer_plan(inst, &lay, &cols, left(opts), &[]).map(|p| (p.0, p.1));
        }
        return (out, None);
    };
    if super::proves(u, duals.bound) || opts.enumerate == 0 {
        return (out, None);
    }
    let tail = Tail {
        inst,
        segs,
        opts,
        cancel,
        lay,
        cols,
        seen,
        work,
        horizons,
        duals,
        u,
        tol,
    };
    (out, Some(tail))
}

/// Seconds left before `opts.deadline` (a large number without one).
pub(crate) fn left(opts: &CgOptions) -> f64 {
    opts.deadline.map_or(1e9, |d| {
        d.saturating_duration_since(Instant::now()).as_secs_f64()
    })
}

/// Adds route `c` to `cols` unless its key is in `seen`; whether it was new.
fn add_new(cols: &mut Vec<Column>, seen: &mut HashSet<column::Key>, c: Column) -> bool {
    let new = seen.insert(c.key());
    if new {
        cols.push(c);
    }
    new
}

/// What closing a converged node's gap needs (the integer master over its
/// routes, then the listing within the gap): see [`Tail::close`].
pub(crate) struct Tail<'a> {
    inst: &'a Instance,
    segs: &'a [Segment],
    opts: &'a CgOptions,
    cancel: &'a AtomicBool,
    lay: Layout,
    cols: Vec<Column>,
    seen: HashSet<column::Key>,
    work: Vec<Segment>,
    horizons: Vec<Secs>,
    /// The best round's duals, least reduced costs and bound.
    duals: Duals,
    /// The upper bound the node was solved with.
    u: f64,
    tol: f64,
}

impl Tail<'_> {
    /// The node's outcome `out` with its gap closed as far as the time
    /// allows: a better plan from the integer master, then every route
    /// within the gap listed and the integer master over all of them.
    pub fn close(self, out: CgOutcome) -> CgOutcome {
        self.close_telling(out, |_| {})
    }

    /// [`Tail::close`], telling `tell` the best plan so far once the
    /// integer master over the generated routes has run, then each better
    /// plan as soon as it is found: the tree beside it chooses the root's
    /// split and prunes with it while the listing runs.
    pub fn close_telling(
        self,
        mut out: CgOutcome,
        mut tell: impl FnMut(Option<&(Vec<Stop>, Cost)>),
    ) -> CgOutcome {
        let Tail {
            inst,
            segs,
            opts,
            cancel,
            lay,
            mut cols,
            mut seen,
            work,
            horizons,
            duals: Duals { y, mins, bound: l },
            u,
            tol,
        } = self;
        let mut push = |cols: &mut Vec<Column>, c: Column| add_new(cols, &mut seen, c);
        // A better plan first (a smaller gap to list): the integer master over
        // the generated routes.
        let mut found: Option<(Vec<Stop>, Cost)> = out.plan.take();
        let t = Instant::now();
        if !opts.part {
            if let Some((route, cost, _, _)) = integer_plan(inst, &lay, &cols, left(opts), &[]) {
                let u = found.as_ref().map_or(u, |f| f.1.objective);
                if cost.feasible() && cost.objective < u {
                    found = Some((route, cost));
                }
            }
        }
        tell(found.as_ref());
        out.secs[3] += t.elapsed().as_secs_f64();
        let u = found.as_ref().map_or(u, |f| f.1.objective);
        if super::proves(u, l) {
            out.plan = found;
            out.proven = true;
            return out;
        }
        // Every plan of f below l + gap uses in each segment a route within the
        // gap: the whole gap when the routes fit, else a quarter of it, and so on.
        // Smallest first: a larger gap's listing holds a smaller one's (and
        // its search), so once one does not fit no larger one does, and the
        // largest that fits is kept (one listing that does not fit, not
        // three: 2-3 s of one core on the 45-event trips).
        let t = Instant::now();
        // The largest listing that fit: its routes, their count, its ceiling.
        let mut kept: Option<(Vec<Column>, usize, f64)> = None;
        // A part lists the whole gap or nothing, its integer master over
        // the listed routes alone (the generated ones outside the gap are
        // in no plan better than u).
        let (attempts, in_all) = if opts.part {
            (1, opts.enumerate)
        } else {
            (LIST_ATTEMPTS, MAX_INTEGER_COLUMNS)
        };
        for k in (0..attempts).rev() {
            if left(opts) <= 0.0 || cancel.load(Ordering::Relaxed) {
                break;
            }
            let gap = (u - l) / 4f64.powi(k as i32);
            let (mut listed, mut n) = (Vec::new(), 0);
            let complete = work.iter().enumerate().all(|(s, seg)| {
                let p = lay.prices(inst, segs, s, &y);
                let room = opts.enumerate.min(in_all.saturating_sub(n)).max(1);
                let thr = mins[s] + gap + tol;
                let limits = (room, opts.list_steps);
                let Some(rs) =
                    enumerate::routes(inst, seg, &p, horizons[s], thr, limits, opts.deadline)
                else {
                    return false;
                };
                n += rs.len();
                let built = rs.into_iter().filter_map(|(entry, flex, close)| {
                    column::build(inst, segs, s, entry, &flex, close)
                });
                listed.extend(built);
                true
            });
            if !complete {
                break;
            }
            kept = Some((listed, n, l + gap));
        }
        out.secs[2] += t.elapsed().as_secs_f64();
        let Some((listed, n, ceiling)) = kept else {
            out.columns = cols.len();
            out.unlisted = true;
            out.note = Some(format!(
                "more routes within a sixteenth of the gap than listed (at most {} per segment, {MAX_INTEGER_COLUMNS} in all)",
                opts.enumerate
            ));
            out.plan = found;
            return out;
        };
        out.enumerated = n;
        if opts.part {
            let mut own = HashSet::new();
            cols = listed.into_iter().filter(|c| own.insert(c.key())).collect();
        } else {
            for c in listed {
                push(&mut cols, c);
            }
        }
        out.columns = cols.len();
        // The integer master over all of them, excluding combinations whose
        // true value (the evaluator's) is above the master's.
        let mut nogoods: Vec<Vec<usize>> = Vec::new();
        for _ in 0..MAX_NOGOODS {
            if left(opts) <= 0.0 || cancel.load(Ordering::Relaxed) {
                break;
            }
            let t = Instant::now();
            let plan = integer_plan(inst, &lay, &cols, left(opts), &nogoods);
            out.secs[3] += t.elapsed().as_secs_f64();
            let Some((route, cost, z, picked)) = plan else {
                break;
            };
            let best_f = found.as_ref().map_or(u, |f| f.1.objective.min(u));
            if cost.feasible() && cost.objective < best_f {
                let plan = (route, cost);
                tell(Some(&plan));
                found = Some(plan);
            }
            let best_f = found.as_ref().map_or(u, |f| f.1.objective.min(u));
            // Plans of f below the ceiling are all in the master (z bounds them);
            // excluded combinations were evaluated (best_f bounds them).
            let b = z.min(best_f).min(ceiling);
            out.bound = Some(out.bound.map_or(b, |o| o.max(b - 1e-9 * b.abs().max(1.0))));
            if super::proves(best_f, z.min(ceiling)) {
                out.bound = Some(best_f.min(z.min(ceiling).max(out.bound.unwrap_or(z))));
                out.proven = true;
                break;
            }
            // No plan of the master is better than the best one (within
            // the proof's tolerance) and the ceiling caps the bound:
            // another solve can find nothing.
            if super::proves(best_f, z) {
                break;
            }
            nogoods.push(picked);
        }
        out.plan = found;
        out
    }
}

/// One segment's pricing in a round: the last call's outcome, the minimum
/// of an exact relaxation it had when that call stopped, the completion
/// bound it pruned with, the labels of its earlier calls, and its
/// decremental memory after it.
struct Round {
    priced: pricing::Priced,
    relaxed: Option<f64>,
    comp: Option<enumerate::Completion>,
    spent: usize,
    theta: Option<u128>,
    /// The smaller ng-routes priced the segment within the limit, after
    /// elementary pricing stopped there (or instead of it).
    relax_next: bool,
}

/// Elementary pricing by decremental state-space relaxation (Righini and
/// Salani; Boland et al.): ng-routes whose memory is the events of `theta`,
/// priced again with the repeated events of the best route added until
/// that route is elementary or prices out against `dual`. The minimum is
/// then the elementary one; only elementary routes are returned. When a
/// call stops at the limit (`labels` over all calls), the outcome is
/// inexact, with the last exact call's minimum beside it (a bound too).
fn dssr(
    run: &impl Fn(&[u128], usize) -> pricing::Priced,
    theta: &mut Option<u128>,
    n: usize,
    dual: f64,
    labels: usize,
) -> (pricing::Priced, Option<f64>) {
    let theta = theta.get_or_insert(0);
    let elementary = |flex: &[Stop]| repeated(flex) == 0;
    let mut kept = Vec::new();
    let (mut used, mut relaxed) = (0, None);
    loop {
        let mut priced = run(&vec![*theta; n], labels.saturating_sub(used).max(1));
        used += priced.labels;
        priced.labels = used;
        let best = priced
            .routes
            .iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|r| (r.0, repeated(&r.2)));
        priced.routes.retain(|r| elementary(&r.2));
        priced.routes.append(&mut kept);
        if !priced.exact {
            return (priced, relaxed);
        }
        match best {
            Some((rc, rep)) if rep != 0 && rc < dual - 1e-9 && *theta | rep != *theta => {
                *theta |= rep;
                relaxed = Some(priced.min);
                kept = priced.routes;
            }
            _ => return (priced, None),
        }
    }
}

/// The events visited more than once among `flex` (bit set).
fn repeated(flex: &[Stop]) -> u128 {
    let (mut seen, mut twice) = (0u128, 0u128);
    for st in flex {
        let b = 1u128 << st.ev;
        twice |= seen & b;
        seen |= b;
    }
    twice
}

/// The latest closing arrival considered per segment. Without a deadline at
/// the end, a plan better than `upper` arrives there before
/// `reference + upper·60·N_T / w_t` (every other term of f is ≥ 0); the
/// flag says that this cap was used.
fn horizons(inst: &Instance, segs: &[Segment], upper: Option<f64>) -> (Vec<Secs>, bool) {
    let mut capped = false;
    let h = segs
        .iter()
        .map(|s| {
            if s.closer.is_some() || inst.end_latest < NEVER_AFTER {
                return NEVER_AFTER;
            }
            match (upper, inst.weights.time > 0.0, s.reference) {
                (Some(u), true, Some(r)) => {
                    capped = true;
                    let secs = u * 60.0 * inst.norm.day_minutes / inst.weights.time;
                    r + secs.ceil().min(1e12) as Secs + 1
                }
                _ => NEVER_AFTER,
            }
        })
        .collect();
    (h, capped)
}

/// The integer master of layout `lay` over the routes `cols` (solved
/// within `time_limit` seconds): its plan, when the evaluator finds it
/// feasible.
pub(crate) fn pool_plan(
    inst: &Instance,
    lay: &Layout,
    cols: &[Column],
    time_limit: f64,
) -> Option<(Vec<Stop>, Cost)> {
    integer_plan(inst, lay, cols, time_limit, &[])
        .map(|p| (p.0, p.1))
        .filter(|p| p.1.feasible())
}

/// The integer master over the columns: its route and the evaluator's
/// cost of it (when it uses no artificial column), the master's bound, and
/// the columns picked.
fn integer_plan(
    inst: &Instance,
    lay: &Layout,
    cols: &[Column],
    time_limit: f64,
    nogoods: &[Vec<usize>],
) -> Option<(Vec<Stop>, Cost, f64, Vec<usize>)> {
    let sol = master::solve(inst, lay, cols, true, time_limit, nogoods)?;
    let picked: Vec<usize> = (0..cols.len()).filter(|&j| sol.x[j] > 0.5).collect();
    let (route, mut cost, covers) = plan_of(inst, cols, &picked);
    if sol.artificial || !covers {
        cost.breaks += 1;
    }
    Some((route, cost, sol.value, picked))
}

/// The plan of the columns `picked`, in segment order, the evaluator's
/// cost of it, and whether it holds every event.
fn plan_of(inst: &Instance, cols: &[Column], picked: &[usize]) -> (Vec<Stop>, Cost, bool) {
    let mut chosen: Vec<&Column> = picked.iter().map(|&j| &cols[j]).collect();
    chosen.sort_by_key(|c| c.seg);
    let route = column::join(&chosen);
    let cost = evaluate(inst, &route);
    let covers = route.len() == inst.n();
    (route, cost, covers)
}

/// The plan of an LP solution whose route columns are all 0 or 1, when it
/// covers every event, with the evaluator's cost (feasible only).
fn whole_plan(inst: &Instance, cols: &[Column], x: &[f64]) -> Option<(Vec<Stop>, Cost)> {
    if x.is_empty() || x.iter().any(|&v| v > 1e-6 && v < 1.0 - 1e-6) {
        return None;
    }
    let picked: Vec<usize> = (0..x.len()).filter(|&j| x[j] > 0.5).collect();
    let (route, cost, covers) = plan_of(inst, cols, &picked);
    (covers && cost.feasible()).then_some((route, cost))
}
