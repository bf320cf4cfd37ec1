//! Route enumeration by reduced cost (docs/mip.md, "Closing the gap"):
//! with duals y, Lagrangian bound L and a plan of value U, every plan
//! better than U uses in each segment s a route whose reduced cost is at
//! most `min_s + (U − L)`, since f ≥ L + Σ_s (rc_s − min_s). All such
//! elementary routes are listed by a depth-first search pruned by a
//! completion bound: a backward pass over (node, time bucket) without
//! elementarity but without 2-cycles (no event again after one stop), from
//! the bucket's start (leaving earlier is never worse),
//! with buckets shorter than every stay so that each step moves forward.
//! The relaxations value a route's cap (column.rs) at `k_max`, the most it
//! can be: its reward (≤ 0) is then no smaller than the route's own, so
//! they stay lower bounds; the listing tracks each route's own cap. Subset-row cuts only add to a
//! route's reduced cost: the relaxations leave them out, the listing pays them.

use std::cell::Cell;
use std::time::Instant;

use super::column::{self, Visit, cap_step, close_step, flex_step, time_cost};
use super::pricing::{CutBits, Prices};
use super::segments::{Segment, exits, latest_arrival};
use crate::eval::Stop;
use crate::instance::{Instance, Kind, NEVER_AFTER, Secs};

/// A route: entry, flexible stops, closer stop.
pub(crate) type Route = (usize, Vec<Stop>, Option<Stop>);

/// Lower bounds on reduced costs of a segment's routes ([`node_bounds`]).
#[derive(Debug, Clone)]
pub(crate) struct Bounds {
    /// Of every route.
    pub least: f64,
    /// Per node, of the routes that visit it.
    pub through: Vec<f64>,
    /// Per pair of nodes `j·n + k`, of the routes that drive from j to k.
    pub arcs: Vec<f64>,
}

/// Buckets at most this many per segment (else no enumeration).
const MAX_BUCKETS: i64 = 6_000;

struct Ctx<'a> {
    inst: &'a Instance,
    seg: &'a Segment,
    p: &'a Prices,
    horizon: Secs,
    closer_exits: Option<Vec<super::segments::Exit>>,
    sr: CutBits,
    deadline: Option<Instant>,
    calls: Cell<u64>,
    /// Search steps at most when listing.
    max_calls: u64,
}

impl<'a> Ctx<'a> {
    /// The search over one segment at these prices.
    fn new(
        inst: &'a Instance,
        seg: &'a Segment,
        p: &'a Prices,
        horizon: Secs,
        deadline: Option<Instant>,
    ) -> Ctx<'a> {
        Ctx {
            inst,
            seg,
            p,
            horizon,
            closer_exits: seg.closer.map(|ev| exits(inst, ev)),
            sr: CutBits::new(inst, p),
            deadline,
            calls: Cell::new(0),
            max_calls: u64::MAX,
        }
    }

    /// The ways to close from `loc` leaving at `t` with cap `b` (`None`:
    /// the relaxations' `k_max`): reduced cost and stop.
    fn close(&self, loc: usize, t: Secs, b: Option<f64>, mut each: impl FnMut(f64, Option<Stop>)) {
        let (inst, seg, p) = (self.inst, self.seg, self.p);
        for &cl in &seg.closer_locs {
            for charge in [false, true] {
                if charge && (seg.closer.is_none() || !inst.can_charge(cl))
                    || !seg.closer_ok(charge)
                {
                    continue;
                }
                let Some((a, km, gain)) = close_step(inst, seg.closer, t, loc, cl, charge) else {
                    continue;
                };
                if a > self.horizon {
                    continue;
                }
                let cap = b.map_or(inst.kmax, |b| cap_step(inst, b, km, gain).min(inst.kmax));
                let mut rc = p.per_km * km + time_cost(inst, seg, a) + p.per_cap * cap;
                if charge {
                    rc += inst.weights.epsilon + p.per_gain_close * gain;
                }
                if let (Some(xs), Some(ev)) = (&self.closer_exits, seg.closer) {
                    let sep = inst.windows[ev].kind == Kind::Separator;
                    match xs
                        .iter()
                        .position(|x| x.loc == cl && (sep || x.charge == charge))
                    {
                        Some(k) => rc += p.per_exit.get(k).copied().unwrap_or(0.0),
                        None => continue,
                    }
                }
                each(
                    rc,
                    seg.closer.map(|ev| Stop {
                        ev: ev as u32,
                        loc: cl as u32,
                        charge,
                    }),
                );
            }
        }
    }

    /// [`Ctx::visit`] of node `j` without and (where its location has a
    /// charger) with charging: `each(departure, reduced cost)`.
    fn visits(&self, loc: usize, t: Secs, j: usize, mut each: impl FnMut(Secs, f64)) {
        for charge in [false, true] {
            if charge && !self.inst.can_charge(self.seg.nodes[j].1) {
                continue;
            }
            if let Some((g, c, _)) = self.visit(loc, t, j, charge, None) {
                each(g, c);
            }
        }
    }

    /// Visiting node `j` from `loc` at `t` with cap `b`: departure, reduced
    /// cost and the cap on leaving (`b` `None`: from +∞).
    fn visit(
        &self,
        loc: usize,
        t: Secs,
        j: usize,
        charge: bool,
        b: Option<f64>,
    ) -> Option<(Secs, f64, f64)> {
        let (e, l) = self.seg.nodes[j];
        if !self.seg.charge_ok(e, charge) {
            return None;
        }
        let (g, km, gain) = flex_step(self.inst, t, loc, e, l, charge)?;
        let mut c = self.p.per_km * km + self.p.per_visit[e];
        if charge {
            c += self.inst.weights.epsilon + self.p.per_gain_pre * gain;
        }
        Some((
            g,
            c,
            cap_step(self.inst, b.unwrap_or(f64::INFINITY), km, gain),
        ))
    }
}

/// A visit with the reduced cost of its drive and stay: the passes over
/// (node, bucket) read these instead of the instance ([`Ctx::visit`]
/// without a cap, the same values).
#[derive(Debug, Clone, Copy)]
struct Step {
    visit: Visit,
    base: f64,
}

impl Ctx<'_> {
    /// The visits from `loc` to every node of an event other than `skip`,
    /// in the order of [`Ctx::visits`].
    fn steps(&self, loc: usize, skip: Option<usize>) -> Vec<Step> {
        let p = self.p;
        column::visits_from(self.inst, self.seg, loc, skip)
            .map(|visit| Step {
                base: p.per_km * visit.km + p.per_visit[visit.ev],
                visit,
            })
            .collect()
    }

    /// Taking step `s` leaving at `t`: the departure and reduced cost, as
    /// [`Ctx::visit`] gives them.
    #[inline]
    fn take(&self, s: &Step, t: Secs) -> Option<(Secs, f64)> {
        let (g, gain) = s.visit.at(self.inst, t)?;
        let c = if s.visit.charge {
            s.base + (self.inst.weights.epsilon + self.p.per_gain_pre * gain)
        } else {
            s.base
        };
        Some((g, c))
    }
}

/// Every elementary route of `seg` with reduced cost ≤ `threshold`, or
/// `None` when more than `limit` exist, the search takes more than
/// `steps` steps, the time span is too long or the deadline passes.
#[allow(clippy::too_many_arguments)]
pub(crate) fn routes(
    inst: &Instance,
    seg: &Segment,
    p: &Prices,
    horizon: Secs,
    threshold: f64,
    (limit, steps): (usize, u64),
    deadline: Option<Instant>,
) -> Option<Vec<Route>> {
    let mut cx = Ctx::new(inst, seg, p, horizon, deadline);
    cx.max_calls = steps;
    let comp = completion(&cx, grid(&cx)?);
    let mut out = Vec::new();
    let mut path: Vec<Stop> = Vec::new();
    for (k, x) in seg.entries.iter().enumerate() {
        let c0 = p.per_entry.get(k).copied().unwrap_or(0.0);
        let at = (x.loc, x.depart, c0, column::entry_cap(inst));
        let ok = dfs(
            &cx,
            &comp,
            k,
            at,
            (0, 0),
            threshold,
            limit,
            &mut path,
            &mut out,
        );
        if !ok {
            return None;
        }
    }
    Some(out)
}

/// The completion bound ([`completion`]) of one segment at one set of
/// prices, on its time grid: what listing, the node bounds and pricing
/// prune with.
#[derive(Debug, Clone)]
pub(crate) struct Completion {
    t0: Secs,
    bucket: Secs,
    nb: usize,
    /// `comp[j][b]`: the least completion cost leaving node j at the start
    /// of bucket b.
    comp: Vec<Vec<f64>>,
}

impl Completion {
    /// The bucket that holds `t` (its start is ≤ t).
    fn bucket(&self, t: Secs) -> usize {
        (((t - self.t0) / self.bucket).max(0) as usize).min(self.nb)
    }

    /// A lower bound on the reduced cost still to come after leaving node
    /// `j` (of the segment it was computed for) at `t`.
    pub fn after(&self, j: usize, t: Secs) -> f64 {
        self.comp[j][self.bucket(t)]
    }
}

/// The completion bound of `seg` at prices `p`; `None` when the span is
/// too long for the grid.
pub(crate) fn completion_bound(
    inst: &Instance,
    seg: &Segment,
    p: &Prices,
    horizon: Secs,
) -> Option<Completion> {
    let cx = Ctx::new(inst, seg, p, horizon, None);
    Some(completion(&cx, grid(&cx)?))
}

/// The time grid of a segment: first departure, bucket length (no longer
/// than the shortest stay, so every visit moves at least one bucket on),
/// bucket count; `None` when the span is too long.
fn grid(cx: &Ctx) -> Option<(Secs, Secs, usize)> {
    let (inst, seg) = (cx.inst, cx.seg);
    let min_dur = seg
        .nodes
        .iter()
        .map(|&(e, _)| inst.windows[e].dur)
        .min()
        .unwrap_or(60);
    let bucket = min_dur.clamp(1, 60);
    let t0 = seg.entries.iter().map(|x| x.depart).min()?;
    let end = latest_arrival(inst, seg.closer).min(cx.horizon);
    let end = if end >= NEVER_AFTER {
        seg.nodes
            .iter()
            .map(|&(e, l)| {
                let w = &inst.windows[e];
                w.close.saturating_add(w.dur + inst.walk_s[l] + bucket)
            })
            .max()
            .unwrap_or(t0)
    } else {
        end
    };
    let nb = (end - t0) / bucket + 2;
    if !(0..=MAX_BUCKETS).contains(&nb) {
        return None;
    }
    Some((t0, bucket, nb as usize))
}

/// `comp[j][b]`: the least completion cost (closer included) leaving node
/// j at the start of bucket b, over completions that never come back to an
/// event after one stop (no e–x–e: 2-cycle elimination, Houck et al.): a
/// lower bound for every elementary completion departing in that bucket
/// (leaving earlier is never worse). Per (node, bucket) it keeps the least
/// completion, the event it visits first, and the least whose first event
/// differs, which is what a predecessor of that event may use.
fn completion(cx: &Ctx, (t0, bucket, nb): (Secs, Secs, usize)) -> Completion {
    /// The first "event" of a completion that closes at once.
    const CLOSE: usize = usize::MAX;
    let seg = cx.seg;
    let n = seg.nodes.len();
    // Per (node, bucket): the least, its first event, the least with another.
    let mut top = vec![vec![(f64::INFINITY, CLOSE, f64::INFINITY); nb + 1]; n];
    let steps: Vec<Vec<Step>> = (0..n)
        .map(|j| cx.steps(seg.nodes[j].1, Some(seg.nodes[j].0)))
        .collect();
    for b in (0..nb).rev() {
        let t = t0 + b as Secs * bucket;
        for j in 0..n {
            let (ej, loc) = seg.nodes[j];
            // The least, its first event, and the least with another one.
            let mut here = (f64::INFINITY, CLOSE, f64::INFINITY);
            let mut offer = |v: f64, ev: usize| {
                let (best, by, second) = &mut here;
                if v < *best {
                    if ev != *by {
                        *second = *best;
                    }
                    (*best, *by) = (v, ev);
                } else if ev != *by && v < *second {
                    *second = v;
                }
            };
            cx.close(loc, t, None, |rc, _| offer(rc, CLOSE));
            for st in &steps[j] {
                let Some((g, c)) = cx.take(st, t) else {
                    continue;
                };
                let k = st.visit.node;
                let gb = (((g - t0) / bucket).max(b as Secs + 1) as usize).min(nb);
                let (least, by, second) = top[k][gb];
                offer(c + if by == ej { second } else { least }, st.visit.ev);
            }
            top[j][b] = here;
        }
    }
    Completion {
        t0,
        bucket,
        nb,
        comp: top
            .into_iter()
            .map(|v| v.into_iter().map(|x| x.0).collect())
            .collect(),
    }
}

/// A lower bound on the reduced cost of every route of `seg`, per node of
/// every route that visits it, and per pair of nodes (`[j·n + k]`) of every
/// route that drives from j to k (`+∞`: none can); `None` when the span is
/// too long or the deadline passes. A forward pass over (node, bucket)
/// like [`completion`]'s, times rounded down to the bucket's start (which
/// only makes what follows cheaper), joined with the completion bound.
pub(crate) fn node_bounds(
    inst: &Instance,
    seg: &Segment,
    p: &Prices,
    horizon: Secs,
    deadline: Option<Instant>,
    known: Option<&Completion>,
) -> Option<Bounds> {
    let cx = Ctx::new(inst, seg, p, horizon, deadline);
    let computed;
    let comp = match known {
        Some(c) => c,
        None => {
            computed = completion(&cx, grid(&cx)?);
            &computed
        }
    };
    if deadline.is_some_and(|d| Instant::now() >= d) {
        return None;
    }
    let (t0, bucket, nb) = (comp.t0, comp.bucket, comp.nb);
    let at = |g: Secs| comp.bucket(g);
    let comp = &comp.comp;
    let n = seg.nodes.len();
    // fwd[j][b]: the least cost of a partial route leaving node j in bucket b.
    let mut fwd = vec![vec![f64::INFINITY; nb + 1]; n];
    // The least route: closing at once, or a first stop and the least
    // completion from there (every route does one or the other).
    let mut least = f64::INFINITY;
    let mut arcs = vec![f64::INFINITY; n * n];
    for (k, x) in seg.entries.iter().enumerate() {
        let c0 = p.per_entry.get(k).copied().unwrap_or(0.0);
        cx.close(x.loc, x.depart, None, |rc, _| least = least.min(c0 + rc));
        for j in 0..n {
            cx.visits(x.loc, x.depart, j, |g, c| {
                let b = at(g);
                fwd[j][b] = fwd[j][b].min(c0 + c);
                least = least.min(c0 + c + comp[j][b]);
            });
        }
    }
    let steps: Vec<Vec<Step>> = (0..n)
        .map(|j| cx.steps(seg.nodes[j].1, Some(seg.nodes[j].0)))
        .collect();
    for b in 0..nb {
        let t = t0 + b as Secs * bucket;
        for j in 0..n {
            let f = fwd[j][b];
            if !f.is_finite() {
                continue;
            }
            for st in &steps[j] {
                let Some((g, c)) = cx.take(st, t) else {
                    continue;
                };
                let k = st.visit.node;
                let gb = at(g).max(b + 1);
                fwd[k][gb] = fwd[k][gb].min(f + c);
                let a = &mut arcs[j * n + k];
                *a = a.min(f + c + comp[k][gb]);
            }
        }
    }
    let through: Vec<f64> = (0..n)
        .map(|j| {
            (0..=nb)
                .map(|b| fwd[j][b] + comp[j][b])
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    Some(Bounds {
        least,
        through,
        arcs,
    })
}

/// A lower bound on the reduced cost of every route of `seg` by ng-routes
/// on its time grid: a forward pass over (node, bucket) like
/// [`node_bounds`]'s (times rounded down to the bucket's start), where
/// each partial route also carries its ng memory (`ng`: each event's
/// neighbourhood) and may not visit an event it remembers. Every
/// elementary route is an ng-route, so the least over them bounds the
/// segment where labelling stopped at its limit; unlike the completion
/// bound it does not let a route come back to an event of its
/// neighbourhood. `None` when the span is too long, the pass holds more
/// than `max_states` partial routes or the deadline passes.
pub(crate) fn ng_least(
    inst: &Instance,
    seg: &Segment,
    p: &Prices,
    horizon: Secs,
    ng: &[u128],
    (max_states, deadline): (usize, Option<Instant>),
) -> Option<f64> {
    let cx = Ctx::new(inst, seg, p, horizon, deadline);
    let (t0, bucket, nb) = grid(&cx)?;
    let at = |g: Secs| (((g - t0) / bucket).max(0) as usize).min(nb);
    let n = seg.nodes.len();
    // Per (node, bucket): the memories of partial routes leaving there
    // and the least cost of each, none dominated by another (a subset of
    // its memory at no more cost).
    let mut states: Vec<Vec<Vec<(u128, f64)>>> = vec![vec![Vec::new(); nb + 1]; n];
    // Partial routes filed so far.
    let mut held = 0usize;
    let offer = |v: &mut Vec<(u128, f64)>, m: u128, c: f64| {
        if v.iter().any(|&(m2, c2)| m2 & !m == 0 && c2 <= c) {
            return 0;
        }
        v.retain(|&(m2, c2)| !(m & !m2 == 0 && c <= c2));
        v.push((m, c));
        1
    };
    let mut least = f64::INFINITY;
    for (k, x) in seg.entries.iter().enumerate() {
        let c0 = p.per_entry.get(k).copied().unwrap_or(0.0);
        cx.close(x.loc, x.depart, None, |rc, _| least = least.min(c0 + rc));
        for j in 0..n {
            let e = seg.nodes[j].0;
            cx.visits(x.loc, x.depart, j, |g, c| {
                held += offer(&mut states[j][at(g)], 1u128 << e, c0 + c);
            });
        }
    }
    let steps: Vec<Vec<Step>> = (0..n)
        .map(|j| cx.steps(seg.nodes[j].1, Some(seg.nodes[j].0)))
        .collect();
    for b in 0..=nb {
        if held > max_states || deadline.is_some_and(|d| Instant::now() >= d) {
            return None;
        }
        let t = t0 + b as Secs * bucket;
        for j in 0..n {
            let here = std::mem::take(&mut states[j][b]);
            let Some(cheapest) = here.iter().map(|x| x.1).reduce(f64::min) else {
                continue;
            };
            cx.close(seg.nodes[j].1, t, None, |rc, _| {
                least = least.min(cheapest + rc);
            });
            if b == nb {
                continue;
            }
            for st in &steps[j] {
                let e = st.visit.ev;
                let Some((g, c)) = cx.take(st, t) else {
                    continue;
                };
                let (k, gb) = (st.visit.node, at(g).max(b + 1));
                for &(m, f) in &here {
                    if m >> e & 1 == 0 {
                        held += offer(&mut states[k][gb], (m & ng[e]) | (1u128 << e), f + c);
                    }
                }
            }
        }
    }
    Some(least)
}

#[allow(clippy::too_many_arguments)]
fn dfs(
    cx: &Ctx,
    comp: &Completion,
    entry: usize,
    (loc, t, cost, cap): (usize, Secs, f64, f64),
    (visited, odd): (u128, u128),
    threshold: f64,
    limit: usize,
    path: &mut Vec<Stop>,
    out: &mut Vec<Route>,
) -> bool {
    cx.calls.set(cx.calls.get() + 1);
    if cx.calls.get() > cx.max_calls
        || (cx.calls.get().is_multiple_of(4096) && cx.deadline.is_some_and(|d| Instant::now() >= d))
    {
        return false;
    }
    let mut full = false;
    cx.close(loc, t, Some(cap), |rc, stop| {
        if cost + rc <= threshold {
            if out.len() >= limit {
                full = true;
            } else {
                out.push((entry, path.clone(), stop));
            }
        }
    });
    if full {
        return false;
    }
    for (j, &(e, l)) in cx.seg.nodes.iter().enumerate() {
        if visited >> e & 1 == 1 {
            continue;
        }
        for charge in [false, true] {
            if charge && !cx.inst.can_charge(l) {
                continue;
            }
            let Some((g, c, b)) = cx.visit(loc, t, j, charge, Some(cap)) else {
                continue;
            };
            let (paid, odd) = cx.sr.visit(odd, e);
            let c = c + paid;
            if cost + c + comp.after(j, g) > threshold {
                continue;
            }
            path.push(Stop {
                ev: e as u32,
                loc: l as u32,
                charge,
            });
            let ok = dfs(
                cx,
                comp,
                entry,
                (l, g, cost + c, b),
                (visited | 1u128 << e, odd),
                threshold,
                limit,
                path,
                out,
            );
            path.pop();
            if !ok {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::generate::{GenParams, generate};
    use crate::instance::NEVER_AFTER;
    use crate::solve::exact::segments;
    use crate::solve::prepare;

    /// The least elementary completion leaving node `j` at `t`, having
    /// visited the events of `seen`, by trying them all.
    fn least(cx: &Ctx, j: usize, t: Secs, seen: u128) -> f64 {
        let loc = cx.seg.nodes[j].1;
        let mut best = f64::INFINITY;
        cx.close(loc, t, None, |rc, _| best = best.min(rc));
        for k in 0..cx.seg.nodes.len() {
            let ek = cx.seg.nodes[k].0;
            if seen >> ek & 1 == 1 {
                continue;
            }
            cx.visits(loc, t, k, |g, c| {
                best = best.min(c + least(cx, k, g, seen | 1 << ek));
            });
        }
        best
    }

    /// The least elementary route of the segment, by trying them all.
    fn least_route(cx: &Ctx) -> f64 {
        let mut route = f64::INFINITY;
        for x in &cx.seg.entries {
            cx.close(x.loc, x.depart, None, |rc, _| route = route.min(rc));
            for (j, &(ej, _)) in cx.seg.nodes.iter().enumerate() {
                cx.visits(x.loc, x.depart, j, |g, c| {
                    route = route.min(c + least(cx, j, g, 1 << ej));
                });
            }
        }
        route
    }

    /// Prices that pay for every visit (so that coming back would pay again).
    fn paying(inst: &Instance) -> Prices {
        Prices {
            per_km: 0.002,
            per_visit: (0..inst.n())
                .map(|e| -0.05 - 0.01 * (e % 5) as f64)
                .collect(),
            ..Prices::default()
        }
    }

    /// With every visit paid for (so that coming back would pay again),
    /// the completion bound never exceeds the least elementary completion,
    /// nor the node bounds' least route the least elementary route, and
    /// somewhere the completion bound is above the one that allows 2-cycles.
    #[test]
    fn the_completion_bound_is_below_every_elementary_completion() {
        let (mut checked, mut raised) = (0, 0);
        for seed in 0..8u64 {
            let inst = prepare(&generate(&GenParams::new(8, 0, 760 + seed))).expect("compiles");
            for seg in segments::segments(&inst) {
                if seg.nodes.is_empty() || seg.nodes.len() > 9 {
                    continue;
                }
                let p = paying(&inst);
                let cx = Ctx::new(&inst, &seg, &p, NEVER_AFTER, None);
                let Some((t0, bucket, nb)) = grid(&cx) else {
                    continue;
                };
                let comp = completion(&cx, (t0, bucket, nb));
                // The least route of the segment, and the node bounds' one.
                let route = least_route(&cx);
                let bounds =
                    node_bounds(&inst, &seg, &p, NEVER_AFTER, None, Some(&comp)).expect("a grid");
                assert!(
                    bounds.least <= route + 1e-9,
                    "seed {seed}: least {} above the least route {route}",
                    bounds.least
                );
                for (j, &(ej, _)) in seg.nodes.iter().enumerate() {
                    for b in (0..nb).step_by(7) {
                        let t = t0 + b as Secs * bucket;
                        let exact = least(&cx, j, t, 1 << ej);
                        let bound = comp.after(j, t);
                        assert!(
                            bound <= exact + 1e-9,
                            "seed {seed} node {j} bucket {b}: bound {bound} above {exact}"
                        );
                        checked += 1;
                    }
                }
                // The same pass with 2-cycles allowed.
                let mut loose = vec![vec![f64::INFINITY; nb + 1]; seg.nodes.len()];
                for b in (0..nb).rev() {
                    let t = t0 + b as Secs * bucket;
                    for (j, &(ej, loc)) in seg.nodes.iter().enumerate() {
                        let mut best = f64::INFINITY;
                        cx.close(loc, t, None, |rc, _| best = best.min(rc));
                        for (k, &(ek, _)) in seg.nodes.iter().enumerate() {
                            if ek != ej {
                                cx.visits(loc, t, k, |g, c| {
                                    let gb =
                                        (((g - t0) / bucket).max(b as Secs + 1) as usize).min(nb);
                                    best = best.min(c + loose[k][gb]);
                                });
                            }
                        }
                        loose[j][b] = best;
                    }
                }
                for (j, row) in comp.comp.iter().enumerate() {
                    for (b, &v) in row.iter().enumerate().take(nb) {
                        assert!(v >= loose[j][b] - 1e-9, "seed {seed}: tighter than allowed");
                        raised += usize::from(v > loose[j][b] + 1e-9);
                    }
                }
            }
        }
        assert!(checked >= 100, "{checked} checked");
        assert!(raised > 0, "the 2-cycles never mattered");
    }

    /// The ng-route bound never exceeds the least elementary route, with a
    /// small memory or the whole one; with the whole memory it is never
    /// below the node bounds' least route (the same time grid, and every
    /// elementary route is free of 2-cycles) and somewhere above it.
    #[test]
    fn the_ng_route_bound_is_below_every_elementary_route() {
        use crate::solve::exact::pricing::neighbourhoods;
        let (mut checked, mut raised) = (0, 0);
        for seed in 0..8u64 {
            let inst = prepare(&generate(&GenParams::new(8, 0, 760 + seed))).expect("compiles");
            let (small, whole) = (neighbourhoods(&inst, 2), neighbourhoods(&inst, 128));
            for seg in segments::segments(&inst) {
                if seg.nodes.is_empty() || seg.nodes.len() > 9 {
                    continue;
                }
                let p = paying(&inst);
                let cx = Ctx::new(&inst, &seg, &p, NEVER_AFTER, None);
                let route = least_route(&cx);
                let limits = (1_000_000, None);
                let ng = |ng: &[u128]| ng_least(&inst, &seg, &p, NEVER_AFTER, ng, limits);
                let (Some(loose), Some(tight)) = (ng(&small), ng(&whole)) else {
                    continue;
                };
                let nodes = node_bounds(&inst, &seg, &p, NEVER_AFTER, None, None).expect("a grid");
                assert!(loose <= route + 1e-9, "seed {seed}: {loose} above {route}");
                assert!(tight <= route + 1e-9, "seed {seed}: {tight} above {route}");
                assert!(
                    tight >= nodes.least - 1e-9,
                    "seed {seed}: {tight} below the node bounds' {}",
                    nodes.least
                );
                checked += 1;
                raised += usize::from(tight > nodes.least + 1e-9);
            }
        }
        assert!(checked >= 10, "{checked} checked");
        assert!(raised > 0, "the memory never mattered");
    }
}
