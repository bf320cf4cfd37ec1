//! Branch-and-price over segment routes (docs/mip.md, "Branching"): when
//! the root's column generation and listing leave a gap, the plans are
//! split by where an event is done, at which place, whether it charges
//! there, and how a segment closes; each part is a restriction of the
//! segments that pricing and listing respect, solved by [`cg::node`] in
//! best-first order. A part whose bound reaches the best plan is closed;
//! the bound of the whole is the least over the parts left open.

use std::cmp::Ordering as Order;
use std::collections::{BTreeMap, BinaryHeap, HashSet};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::cg::{self, CgOptions, CgOutcome, Hot};
use super::column::{self, Column, Key};
use super::master::{self, Layout};
use super::options::Duals;
use super::segments::{self, Segment};
use crate::eval::{Cost, Stop};
use crate::instance::Instance;

/// A share of a route's LP value below which it counts as zero.
const EPS: f64 = 1e-6;

/// An open part of the plans: the segments as restricted, and the bound
/// of the part it was split from.
struct Open {
    bound: f64,
    order: usize,
    segs: Vec<Segment>,
    /// The duals of the part it was split from.
    duals: Option<Arc<Duals>>,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Order::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Order> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    /// The least bound first (a max-heap of the reverse), then the oldest.
    fn cmp(&self, o: &Self) -> Order {
        o.bound
            .total_cmp(&self.bound)
            .then_with(|| o.order.cmp(&self.order))
    }
}

/// The root, then branch-and-price while a gap is left, within
/// `opts.deadline` and `opts.max_nodes` nodes after the root. The outcome
/// is the root's, with the best plan, the bound of the whole tree and
/// `tree` filled in.
pub fn solve(
    inst: &Instance,
    warm: &[Stop],
    upper: Option<f64>,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> CgOutcome {
    if let Some(why) = segments::decline(inst) {
        return cg::declined(&why);
    }
    let segs = segments::segments(inst);
    let mut root = cg::node(inst, &segs, Vec::new(), warm, upper, opts, cancel);
    if opts.max_nodes == 0 {
        return root;
    }
    // Only a feasible plan bounds the tree (the integer master of a root
    // that did not converge may use artificial columns).
    let mut best: Option<(Vec<Stop>, Cost)> = root.plan.clone().filter(|p| p.1.feasible());
    let mut u = upper
        .into_iter()
        .chain(best.as_ref().map(|b| b.1.objective));
    let Some(mut ub) = u.next() else {
        return root;
    };
    ub = u.fold(ub, f64::min);
    let done = |b: f64, ub: f64| super::proves(ub, b);
    let Some(root_bound) = node_bound(&root) else {
        return root;
    };
    if root.proven || root.infeasible || done(root_bound, ub) {
        root.proven |= done(root_bound, ub);
        return root;
    }
    let full = narrowed(segs, &root);
    // Below the root no listing (measured: it cost more nodes than it closed).
    // Nodes are solved side by side, each pricing on one thread.
    let child = CgOptions {
        enumerate: 0,
        threads: 1,
        // The tree's LPs are hot unless they are hot nowhere.
        hot: if opts.hot == Hot::Off {
            Hot::Off
        } else {
            Hot::All
        },
        deadline: opts.tree_deadline.or(opts.deadline),
        ..*opts
    };
    let mut pool: Vec<Column> = std::mem::take(&mut root.pool);
    let mut seen: HashSet<Key> = pool.iter().map(Column::key).collect();
    let mut heap = BinaryHeap::new();
    let mut order = 0;
    let mut stuck: Vec<f64> = Vec::new();
    let (cols, x) = usable(inst, &full, (&pool, &root.x, &root.duals), ub, opts);
    match split(inst, &full, &cols, &x, root.lp, ub, opts) {
        Some(children) => {
            let duals = root.duals.clone().map(Arc::new);
            push(&mut heap, &mut order, children, root_bound, duals);
        }
        None => stuck.push(root_bound),
    }
    let warm_of =
        |best: &Option<(Vec<Stop>, Cost)>| best.as_ref().map_or(warm.to_vec(), |b| b.0.clone());
    let (mut solved, mut labels) = (0, 0);
    let out_of_time =
        || cancel.load(Ordering::Relaxed) || child.deadline.is_some_and(|d| Instant::now() >= d);
    let workers = opts.threads.max(1);
    loop {
        // The best open parts not closed by the best plan, one per worker.
        let room = opts.max_nodes.saturating_sub(solved).min(workers);
        let mut batch = Vec::new();
        while batch.len() < room.max(1) {
            match heap.pop() {
                Some(open) if done(open.bound, ub) => {}
                Some(open) => batch.push(open),
                None => break,
            }
        }
        if batch.is_empty() {
            break;
        }
        if room == 0 || out_of_time() {
            heap.extend(batch);
            break;
        }
        solved += batch.len();
        let route = warm_of(&best);
        let outcomes = solve_parts(inst, &batch, &pool, &route, ub, &child, opts, cancel);
        for (open, (mut out, children)) in batch.into_iter().zip(outcomes) {
            labels += out.labels;
            if let Some((r, c)) = out.plan.take() {
                if c.feasible() && c.objective < ub {
                    ub = c.objective;
                    best = Some((r, c));
                }
            }
            let b = node_bound(&out).map_or(open.bound, |b| b.max(open.bound));
            if out.proven || out.infeasible || done(b, ub) {
                continue;
            }
            for c in std::mem::take(&mut out.pool) {
                if seen.insert(c.key()) {
                    pool.push(c);
                }
            }
            match children {
                // Stopped by the deadline before it converged: open as it is.
                _ if !out.converged && out_of_time() => heap.push(Open { bound: b, ..open }),
                Some(children) => {
                    let duals = out.duals.take().map(Arc::new);
                    push(&mut heap, &mut order, children, b, duals);
                }
                None => stuck.push(b),
            }
        }
    }
    let open: Vec<f64> = heap
        .iter()
        .map(|o| o.bound)
        .chain(stuck.iter().copied())
        .filter(|&b| !done(b, ub))
        .collect();
    let lower = open.iter().copied().fold(ub, f64::min);
    root.tree = (solved, open.len());
    root.labels += labels;
    root.columns = pool.len();
    if best.as_ref().is_some_and(|b| {
        root.plan
            .as_ref()
            .is_none_or(|p| super::replaces(&b.1, &p.1))
    }) {
        root.plan = best;
    }
    root.bound = Some(root.bound.map_or(lower, |r| r.max(lower)));
    root.proven = open.is_empty();
    root
}

/// Solves the parts `batch` side by side (one thread each), each from the
/// columns of `pool` that fit it and the plan `route`, with the best plan's
/// objective `ub`: each part's outcome and, unless it closed, its split
/// (with `ub` or the part's own plan, whichever is better).
#[allow(clippy::too_many_arguments)]
fn solve_parts(
    inst: &Instance,
    batch: &[Open],
    pool: &[Column],
    route: &[Stop],
    ub: f64,
    child: &CgOptions,
    opts: &CgOptions,
    cancel: &AtomicBool,
) -> Vec<(CgOutcome, Option<Vec<Vec<Segment>>>)> {
    let one = |open: &Open| {
        // The routes of the pool that fit the part and that a plan better
        // than `ub` may use by the parent's duals.
        let lay = Layout::new(inst, &open.segs, opts.caps);
        let seed: Vec<Column> = pool
            .iter()
            .filter(|c| column::fits(&open.segs[c.seg], c))
            .filter(|c| {
                open.duals
                    .as_ref()
                    .is_none_or(|d| lay.may_use(inst, d, c, ub))
            })
            .cloned()
            .collect();
        let out = cg::node(inst, &open.segs, seed, route, Some(ub), child, cancel);
        let ub = out
            .plan
            .as_ref()
            .filter(|p| p.1.feasible())
            .map_or(ub, |p| p.1.objective.min(ub));
        let b = node_bound(&out).map_or(open.bound, |b| b.max(open.bound));
        let closed = out.proven || out.infeasible || super::proves(ub, b);
        let children = (!closed)
            .then(|| {
                let narrow = narrowed(open.segs.clone(), &out);
                let (cols, x) = usable(inst, &narrow, (&out.pool, &out.x, &out.duals), ub, opts);
                split(inst, &narrow, &cols, &x, out.lp, ub, opts)
            })
            .flatten();
        (out, children)
    };
    super::side_by_side(batch, one)
}

/// The columns of a node (over segments `segs`: its columns, their LP
/// values and its duals) that its LP solution uses or that a plan better
/// than `ub` may use by its duals, with their LP values.
fn usable(
    inst: &Instance,
    segs: &[Segment],
    (cols, x, duals): (&[Column], &[f64], &Option<Duals>),
    ub: f64,
    opts: &CgOptions,
) -> (Vec<Column>, Vec<f64>) {
    let lay = Layout::new(inst, segs, opts.caps);
    cols.iter()
        .enumerate()
        .map(|(j, c)| (c, x.get(j).copied().unwrap_or(0.0)))
        .filter(|&(c, v)| v > EPS || duals.as_ref().is_none_or(|d| lay.may_use(inst, d, c, ub)))
        .map(|(c, v)| (c.clone(), v))
        .unzip()
}

/// Opens the parts `children` of a part whose bound is `bound` and
/// duals `duals`.
fn push(
    heap: &mut BinaryHeap<Open>,
    order: &mut usize,
    children: Vec<Vec<Segment>>,
    bound: f64,
    duals: Option<Arc<Duals>>,
) {
    for segs in children {
        *order += 1;
        heap.push(Open {
            bound,
            order: *order,
            segs,
            duals: duals.clone(),
        });
    }
}

/// The bound a node's outcome gives for the plans of the node better than
/// the upper bound it was solved with.
fn node_bound(out: &CgOutcome) -> Option<f64> {
    match (out.lagrangian, out.bound) {
        (Some(l), Some(b)) => Some(l.max(b)),
        (l, b) => l.or(b),
    }
}

/// What a branching decision splits on: the kind (see [`split`]) and its key.
type Candidate = (usize, (usize, usize, usize));

/// The two parts the LP solution `x` (over the first columns of `cols`)
/// is split into, each as restricted segments. Without strong branching
/// (`strong` ≤ 1): by the most fractional of, in turn, an event's segment,
/// its place there, its charging there, the closer's charging and the
/// closer's place. With it: of the `strong` most fractional of all of
/// these, the one whose two parts' restricted master LPs (over the columns
/// of `cols` that fit them) rise most above `parent`, the product of the
/// two rises (Achterberg's product score), each capped at `ub`; past the
/// tree's deadline only the first of them is tried. `None`
/// when all of these are whole (routes that differ only in order), or the
/// LP used no route.
#[allow(clippy::too_many_arguments)]
fn split(
    inst: &Instance,
    segs: &[Segment],
    cols: &[Column],
    x: &[f64],
    parent: Option<f64>,
    ub: f64,
    opts: &CgOptions,
) -> Option<Vec<Vec<Segment>>> {
    let cands = candidates(segs, cols, x);
    let first = cands.first()?;
    let (Some(parent), true) = (parent, opts.strong > 1 && cands.len() > 1) else {
        let (kind, (a, b, c)) = first.1;
        return Some(children(segs, kind, a, b, c));
    };
    let mut by_share = cands.clone();
    by_share.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
    let lay = Layout::new(inst, segs, opts.caps);
    let deadline = opts.tree_deadline.or(opts.deadline);
    let left = || {
        deadline.map_or(STRONG_LP_S, |d| {
            d.saturating_duration_since(Instant::now()).as_secs_f64()
        })
    };
    // The parts' LPs are the parent's with the routes that do not fit them
    // at 0, each re-solved from the parent's basis.
    let mut lp = master::Lp::default();
    let solved = lp
        .solve(inst, &lay, cols, STRONG_LP_S.min(left()))
        .is_some();
    let mut best: Option<(f64, Vec<Vec<Segment>>)> = None;
    for &(_, (kind, (a, b, c))) in by_share.iter().take(opts.strong) {
        if left() <= 0.0 && best.is_some() {
            break;
        }
        let kids = children(segs, kind, a, b, c);
        let mut rise = |part: &[Segment]| {
            let zero: Vec<usize> = (0..cols.len())
                .filter(|&j| !column::fits(&part[cols[j].seg], &cols[j]))
                .collect();
            let v = solved
                .then(|| lp.value_without(inst, &zero, STRONG_LP_S.min(left())))
                .flatten()
                .map_or(ub, |v| v.min(ub));
            (v - parent).max(1e-9)
        };
        let score = rise(&kids[0]) * rise(&kids[1]);
        // Ties (within the LPs' round-off) go to the first candidate.
        if best.as_ref().is_none_or(|b| score > b.0 * (1.0 + TIE)) {
            best = Some((score, kids));
        }
    }
    best.map(|b| b.1)
}

/// Relative difference below which two strong-branching scores tie.
const TIE: f64 = 1e-6;

/// Seconds one strong-branching LP may take at most.
const STRONG_LP_S: f64 = 1.0;

/// The fractional shares of `x`, each with how fractional it is
/// (min(v, 1 − v)), in [`split`]'s order: by kind, then the most
/// fractional first.
fn candidates(segs: &[Segment], cols: &[Column], x: &[f64]) -> Vec<(f64, Candidate)> {
    // Shares keyed by what they decide, in a fixed order.
    let mut share: [BTreeMap<(usize, usize, usize), f64>; 5] = Default::default();
    for (c, &v) in cols.iter().zip(x) {
        if v <= EPS {
            continue;
        }
        let s = c.seg;
        let closes = segs[s].closer.is_some();
        let flex = if closes {
            c.stops.len() - 1
        } else {
            c.stops.len()
        };
        for st in &c.stops[..flex] {
            let (e, l) = (st.ev as usize, st.loc as usize);
            *share[0].entry((e, s, 0)).or_default() += v;
            *share[1].entry((e, s, l)).or_default() += v;
            if st.charge {
                *share[2].entry((e, s, 0)).or_default() += v;
            }
        }
        if let Some(st) = c.stops.get(flex) {
            if st.charge {
                *share[3].entry((s, 0, 0)).or_default() += v;
            } else {
                share[3].entry((s, 0, 0)).or_default();
            }
            *share[4].entry((s, st.loc as usize, 0)).or_default() += v;
        }
    }
    let mut out = Vec::new();
    for (kind, m) in share.iter().enumerate() {
        let mut part: Vec<(f64, Candidate)> = m
            .iter()
            .filter(|&(_, &v)| v > EPS && v < 1.0 - EPS)
            .map(|(&key, &v)| (v.min(1.0 - v), (kind, key)))
            .collect();
        part.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
        out.extend(part);
    }
    out
}

/// The two restrictions of `segs` for the chosen share (see [`split`]).
fn children(segs: &[Segment], kind: usize, a: usize, b: usize, c: usize) -> Vec<Vec<Segment>> {
    let (mut no, mut yes) = (segs.to_vec(), segs.to_vec());
    match kind {
        // Event a in segment b, or not.
        0 => {
            no[b].nodes.retain(|n| n.0 != a);
            for (s, seg) in yes.iter_mut().enumerate() {
                if s != b {
                    seg.nodes.retain(|n| n.0 != a);
                }
            }
        }
        // Event a at place c in segment b, or not.
        1 => {
            no[b].nodes.retain(|&n| n != (a, c));
            for (s, seg) in yes.iter_mut().enumerate() {
                seg.nodes.retain(|&n| n.0 != a || (s == b && n.1 == c));
            }
        }
        // Event a charging in segment b, or not.
        2 => {
            no[b].no_charge |= 1u128 << a;
            yes[b].must_charge |= 1u128 << a;
            for (s, seg) in yes.iter_mut().enumerate() {
                if s != b {
                    seg.nodes.retain(|n| n.0 != a);
                }
            }
        }
        // Segment a's closer charging, or not.
        3 => {
            no[a].closer_charge = Some(false);
            yes[a].closer_charge = Some(true);
        }
        // Segment a's closer at place b, or not.
        _ => {
            no[a].closer_locs.retain(|&l| l != b);
            yes[a].closer_locs.retain(|&l| l == b);
        }
    }
    vec![no, yes]
}

/// The segments without the nodes that a node's reduced-cost elimination
/// dropped (no plan of it better than the upper bound visits them; the
/// upper bound only falls, so this holds for its parts too).
fn narrowed(mut segs: Vec<Segment>, out: &CgOutcome) -> Vec<Segment> {
    if let Some(allowed) = &out.allowed {
        for (seg, keep) in segs.iter_mut().zip(allowed) {
            seg.nodes.retain(|n| keep.contains(n));
        }
    }
    segs
}
