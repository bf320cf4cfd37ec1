//! Pricing: the segment route of least reduced cost, by labelling over the
//! segment's flexible nodes with ng-route memory (docs/mip.md, "Day
//! routes"). A label is a partial route from one of the opener's exits:
//! where it is, when it leaves, its reduced cost so far and its ng memory.
//! Label A dominates B at the same node when it leaves no later, costs no
//! more and remembers a subset: every extension of B is one of A's, no
//! dearer (earlier departures only lengthen plugged time and never miss a
//! window; gains have a cost ≤ 0). The cap (the range left from a full
//! battery, column.rs) is a resource too: its reward `per_cap·cap` is ≤ 0
//! and extensions move it monotonically by at most what it differs by, so
//! A must cost no more than B plus the reward B's larger cap can still
//! earn. A subset-row cut is paid at every second visit among its events;
//! A may still pay the cuts where it has seen an odd number and B has not,
//! so their duals count against A too. ng-routes include every elementary
//! route, so the minimum found is a lower bound on the minimum over true
//! segment routes — what the Lagrangian bound needs.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

use super::column::{Visit, cap_step, close_step, entry_cap, time_cost, visits_from};
use super::enumerate::Completion;
use super::segments::{Segment, exits, latest_arrival};
use crate::eval::Stop;
use crate::instance::{Instance, Secs};

/// The reduced-cost coefficients of one segment, from the master's duals.
#[derive(Debug, Clone, Default)]
pub(crate) struct Prices {
    /// Per km driven.
    pub per_km: f64,
    /// Per km of potential gain at a flexible stop (≤ 0).
    pub per_gain_pre: f64,
    /// Per km of potential gain at the closer (≤ 0).
    pub per_gain_close: f64,
    /// Per km of the route's cap (≤ 0: the cap row's dual).
    pub per_cap: f64,
    /// The subset-row cuts with a dual: events (bit set), and what a route
    /// pays (≥ 0) per second visit among them.
    pub cuts: Vec<(u128, f64)>,
    /// Per event visited (minus its cover dual), by event index.
    pub per_visit: Vec<f64>,
    /// Per entry exit (the opener's link duals).
    pub per_entry: Vec<f64>,
    /// Per exit of the closer (its link duals).
    pub per_exit: Vec<f64>,
}

/// The active subset-row cuts as bits: per event, the cuts it is in.
pub(crate) struct CutBits {
    ev: Vec<u128>,
    pens: Vec<f64>,
}

impl CutBits {
    /// The bits of `p`'s cuts (the first 128).
    pub fn new(inst: &Instance, p: &Prices) -> CutBits {
        let mut ev = vec![0u128; inst.n()];
        for (k, &(set, _)) in p.cuts.iter().take(128).enumerate() {
            for (e, m) in ev.iter_mut().enumerate() {
                if set >> e & 1 == 1 {
                    *m |= 1u128 << k;
                }
            }
        }
        let pens = p.cuts.iter().take(128).map(|&(_, v)| v).collect();
        CutBits { ev, pens }
    }

    /// What the cuts of `bits` cost together.
    #[inline]
    pub fn owed(&self, mut bits: u128) -> f64 {
        let mut v = 0.0;
        while bits != 0 {
            v += self.pens[bits.trailing_zeros() as usize];
            bits &= bits - 1;
        }
        v
    }

    /// Visiting event `e` with `odd` (the cuts seen an odd number of
    /// times): what it pays, and the new `odd`.
    #[inline]
    pub fn visit(&self, odd: u128, e: usize) -> (f64, u128) {
        let hit = self.ev[e];
        (self.owed(odd & hit), odd ^ hit)
    }
}

/// What one pricing call found.
#[derive(Debug, Clone)]
pub(crate) struct Priced {
    /// The least reduced cost over all ng-routes (`+∞`: none feasible).
    pub min: f64,
    /// The best routes found: reduced cost, entry, flexible stops, closer stop.
    pub routes: Vec<(f64, usize, Vec<Stop>, Option<Stop>)>,
    /// False when the label limit stopped the search (`min` is then not a bound).
    pub exact: bool,
    /// Labels created.
    pub labels: usize,
}

#[derive(Debug, Clone, Copy)]
struct Label {
    node: u32,
    t: Secs,
    cost: f64,
    cap: f64,
    mem: u128,
    /// Per active cut (bit k of `Prices::cuts`), an odd number of its events seen.
    odd: u128,
    parent: u32,
    charge: bool,
    entry: u16,
    alive: bool,
}

const ROOT: u32 = u32::MAX;

/// One visit a label can make from where it is, with the reduced cost of
/// its drive and of the visit, and the shortest drive from there to the
/// closer.
#[derive(Debug, Clone, Copy)]
struct Step {
    visit: Visit,
    drive: f64,
    cost: f64,
    back: Secs,
}

/// The labels alive at one node, field by field and by cost (the
/// dominance scans read only the cheaper or the dearer ones, in sequence),
/// each with its index in the arena.
#[derive(Default, Clone)]
struct Bucket {
    cost: Vec<f64>,
    t: Vec<Secs>,
    cap: Vec<f64>,
    mem: Vec<u128>,
    odd: Vec<u128>,
    idx: Vec<u32>,
}

impl Bucket {
    /// Files label `l` (arena index `idx`) after those costing no more.
    fn insert(&mut self, l: &Label, idx: u32) {
        let k = self.cost.partition_point(|&c| c <= l.cost);
        self.cost.insert(k, l.cost);
        self.t.insert(k, l.t);
        self.cap.insert(k, l.cap);
        self.mem.insert(k, l.mem);
        self.odd.insert(k, l.odd);
        self.idx.insert(k, idx);
    }

    /// Whether some label costing at most `lim` leaves no later than `g`
    /// and passes `full` on its index. The time test runs over blocks of
    /// labels without branching, which the compiler vectorises.
    #[inline]
    fn any_cheaper(&self, lim: f64, g: Secs, full: impl Fn(usize) -> bool) -> bool {
        const BLOCK: usize = 16;
        let n = self.cost.partition_point(|&c| c <= lim);
        let mut base = 0;
        for ts in self.t[..n].chunks(BLOCK) {
            let hit = ts.iter().fold(false, |acc, &t| acc | (t <= g));
            if hit && (0..ts.len()).any(|i| ts[i] <= g && full(base + i)) {
                return true;
            }
            base += ts.len();
        }
        false
    }

    /// Drops the labels costing at least `lim` that leave no earlier than
    /// `g` and pass `kill` (on cost, cap, memory, odd cuts and arena
    /// index), keeping the others in order.
    fn drop_dearer(
        &mut self,
        lim: f64,
        g: Secs,
        mut kill: impl FnMut(f64, f64, u128, u128, u32) -> bool,
    ) {
        let from = self.cost.partition_point(|&c| c < lim);
        let mut w = from;
        for k in from..self.cost.len() {
            if self.t[k] >= g
                && kill(
                    self.cost[k],
                    self.cap[k],
                    self.mem[k],
                    self.odd[k],
                    self.idx[k],
                )
            {
                continue;
            }
            if w != k {
                self.cost[w] = self.cost[k];
                self.t[w] = self.t[k];
                self.cap[w] = self.cap[k];
                self.mem[w] = self.mem[k];
                self.odd[w] = self.odd[k];
                self.idx[w] = self.idx[k];
            }
            w += 1;
        }
        self.cost.truncate(w);
        self.t.truncate(w);
        self.cap.truncate(w);
        self.mem.truncate(w);
        self.odd.truncate(w);
        self.idx.truncate(w);
    }
}

/// Labels that can at best tie with the pruning threshold are dropped too
/// (a tie prices nothing out); the minimum reported is then at most the
/// threshold less this.
const TIE: f64 = 1e-9;

/// Prices segment `seg` with coefficients `p`; `ng` is each event's
/// neighbourhood (bit set), `horizon` the latest arrival at the closer
/// considered, `keep` how many routes to return, `max_labels` the limit;
/// past `deadline` the search stops (inexact). `heuristic` drops the ng
/// memory from dominance (fewer labels, columns only: the result is never
/// exact).
#[allow(clippy::too_many_arguments)]
pub(crate) fn price(
    inst: &Instance,
    seg: &Segment,
    p: &Prices,
    ng: &[u128],
    horizon: Secs,
    keep: usize,
    max_labels: usize,
    deadline: Option<Instant>,
    heuristic: bool,
    prune: Option<(&Completion, f64)>,
) -> Priced {
    let latest = latest_arrival(inst, seg.closer).min(horizon);
    let nodes = &seg.nodes;
    let back: Vec<Secs> = nodes
        .iter()
        .map(|&(_, l)| {
            seg.closer_locs
                .iter()
                .map(|&c| inst.matrix.secs(l, c))
                .min()
                .unwrap_or(0)
        })
        .collect();
    // Per node, each event of the segment with the latest departure from
    // there that still reaches it: past it the event counts as visited,
    // which only strengthens dominance (Feillet et al.'s unreachable events).
    let late: Vec<Vec<(Secs, usize)>> = nodes
        .iter()
        .map(|&(_, from)| {
            let mut by_event: Vec<(Secs, usize)> = Vec::new();
            for &(e, l) in nodes {
                let d = inst.windows[e].close - inst.matrix.secs(from, l);
                match by_event.iter_mut().find(|x| x.1 == e) {
                    Some(x) => x.0 = x.0.max(d),
                    None => by_event.push((d, e)),
                }
            }
            by_event
        })
        .collect();
    // The same per node as latest departures in order, each with the
    // events of it and of every earlier one.
    let late: Vec<(Vec<Secs>, Vec<u128>)> = late
        .into_iter()
        .map(|mut by_event| {
            by_event.sort_unstable();
            let ds = by_event.iter().map(|x| x.0).collect();
            let masks = by_event
                .iter()
                .scan(0u128, |m, &(_, e)| {
                    *m |= 1u128 << e;
                    Some(*m)
                })
                .collect();
            (ds, masks)
        })
        .collect();
    let unreachable = |j: usize, g: Secs| {
        let (ds, masks) = &late[j];
        match ds.partition_point(|&d| d < g) {
            0 => 0,
            k => masks[k - 1],
        }
    };
    // Per place a label can leave from (the nodes, then the entries),
    // the visits it can make, with what does not depend on the departure.
    let steps: Vec<Vec<Step>> = nodes
        .iter()
        .map(|&(_, l)| l)
        .chain(seg.entries.iter().map(|x| x.loc))
        .map(|from| {
            visits_from(inst, seg, from, None)
                .map(|visit| Step {
                    drive: p.per_km * visit.km,
                    cost: p.per_visit[visit.ev],
                    back: back[visit.node],
                    visit,
                })
                .collect()
        })
        .collect();
    let mut arena: Vec<Label> = Vec::new();
    let mut at: Vec<Bucket> = vec![Bucket::default(); nodes.len()];
    let mut heap: BinaryHeap<Reverse<(Secs, u32)>> = BinaryHeap::new();
    let mut min = f64::INFINITY;
    let mut routes: Vec<(f64, usize, Vec<Stop>, Option<Stop>)> = Vec::new();
    let mut exact = true;
    let closer_exits = seg.closer.map(|ev| exits(inst, ev));
    let eps = inst.weights.epsilon;
    let pen = -p.per_cap.min(0.0);
    // The reward a label of cap `b` can still earn over one of cap `a` (≥ 0).
    let slack = |b: f64, a: f64| pen * (b - a).max(0.0);
    let sr = CutBits::new(inst, p);
    let owed = |bits: u128| sr.owed(bits);
    // Completes the partial route ending at `loc` (time t, cost c, cap b).
    let mut complete =
        |arena: &[Label], idx: u32, loc: usize, t: Secs, (c, b): (f64, f64), entry: u16| {
            for &cl in &seg.closer_locs {
                for charge in [false, true] {
                    if charge && (seg.closer.is_none() || !inst.can_charge(cl))
                        || !seg.closer_ok(charge)
                    {
                        continue;
                    }
                    let Some((a, km, gain)) = close_step(inst, seg.closer, t, loc, cl, charge)
                    else {
                        continue;
                    };
                    if a > horizon {
                        continue;
                    }
                    let cap = cap_step(inst, b, km, gain).min(inst.kmax);
                    let mut rc = c + p.per_km * km + time_cost(inst, seg, a) + p.per_cap * cap;
                    if charge {
                        rc += eps + p.per_gain_close * gain;
                    }
                    let stop = seg.closer.map(|ev| Stop {
                        ev: ev as u32,
                        loc: cl as u32,
                        charge,
                    });
                    if let (Some(xs), Some(ev)) = (&closer_exits, seg.closer) {
                        let sep = inst.windows[ev].kind == crate::instance::Kind::Separator;
                        match xs
                            .iter()
                            .position(|x| x.loc == cl && (sep || x.charge == charge))
                        {
                            Some(k) => rc += p.per_exit.get(k).copied().unwrap_or(0.0),
                            None => continue,
                        }
                    }
                    min = min.min(rc);
                    let worst = routes.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
                    if routes.len() < keep || rc < worst {
                        let mut flex = Vec::new();
                        let mut i = idx;
                        while i != ROOT {
                            let l = arena[i as usize];
                            let (e, loc) = nodes[l.node as usize];
                            flex.push(Stop {
                                ev: e as u32,
                                loc: loc as u32,
                                charge: l.charge,
                            });
                            i = l.parent;
                        }
                        flex.reverse();
                        if routes.len() >= keep {
                            if let Some(w) = routes
                                .iter()
                                .enumerate()
                                .max_by(|a, b| a.1.0.total_cmp(&b.1.0))
                                .map(|(i, _)| i)
                            {
                                routes.swap_remove(w);
                            }
                        }
                        routes.push((rc, entry as usize, flex, stop));
                    }
                }
            }
        };
    // Extends from (place, t, cost, mem) to every node; the place is a
    // node or an entry (`steps`), `parent` the label index.
    let extend = |arena: &mut Vec<Label>,
                  at: &mut Vec<Bucket>,
                  heap: &mut BinaryHeap<Reverse<(Secs, u32)>>,
                  from: (usize, Secs, f64, f64, (u128, u128), u32, u16)|
     -> bool {
        let (origin, t, cost, cap, (mem, odd), parent, entry) = from;
        for st in &steps[origin] {
            let Visit {
                node: j,
                ev: e,
                charge,
                km,
                ..
            } = st.visit;
            if mem >> e & 1 == 1 {
                continue;
            }
            let Some((g, gain)) = st.visit.at(inst, t) else {
                continue;
            };
            if g + st.back > latest {
                continue;
            }
            let b = cap_step(inst, cap, km, gain);
            let mut c = cost + st.drive + st.cost;
            if charge {
                c += eps + p.per_gain_pre * gain;
            }
            let m = (mem & ng[e]) | (1u128 << e) | unreachable(j, g);
            let (paid, odd) = sr.visit(odd, e);
            c += paid;
            if prune.is_some_and(|(comp, t)| c + comp.after(j, g) >= t - TIE) {
                continue;
            }
            let bk = &mut at[j];
            // A label that dominates costs no more, one dominated no less.
            let lim = c + 1e-12;
            if bk.any_cheaper(lim, g, |k| {
                bk.cost[k] + slack(b, bk.cap[k]) + owed(bk.odd[k] & !odd) <= lim
                    && (heuristic || bk.mem[k] & !m == 0)
            }) {
                continue;
            }
            bk.drop_dearer(c, g, |cost, cap, mem, ods, idx| {
                let gone =
                    c + slack(cap, b) + owed(odd & !ods) <= cost && (heuristic || m & !mem == 0);
                if gone {
                    arena[idx as usize].alive = false;
                }
                gone
            });
            if arena.len() >= max_labels
                || (arena.len().is_multiple_of(4096)
                    && deadline.is_some_and(|d| Instant::now() >= d))
            {
                return false;
            }
            let idx = arena.len() as u32;
            let label = Label {
                node: j as u32,
                t: g,
                cost: c,
                cap: b,
                mem: m,
                odd,
                parent,
                charge,
                entry,
                alive: true,
            };
            at[j].insert(&label, idx);
            arena.push(label);
            heap.push(Reverse((g, idx)));
        }
        true
    };
    for (k, x) in seg.entries.iter().enumerate() {
        let c0 = p.per_entry.get(k).copied().unwrap_or(0.0);
        let cap = entry_cap(inst);
        complete(&arena, ROOT, x.loc, x.depart, (c0, cap), k as u16);
        if !extend(
            &mut arena,
            &mut at,
            &mut heap,
            (nodes.len() + k, x.depart, c0, cap, (0, 0), ROOT, k as u16),
        ) {
            exact = false;
        }
    }
    while exact {
        let Some(Reverse((_, idx))) = heap.pop() else {
            break;
        };
        let l = arena[idx as usize];
        if !l.alive {
            continue;
        }
        let loc = nodes[l.node as usize].1;
        complete(&arena, idx, loc, l.t, (l.cost, l.cap), l.entry);
        if !extend(
            &mut arena,
            &mut at,
            &mut heap,
            (
                l.node as usize,
                l.t,
                l.cost,
                l.cap,
                (l.mem, l.odd),
                idx,
                l.entry,
            ),
        ) {
            exact = false;
        }
    }
    // Labels dropped by the completion bound end at or above its threshold.
    if let Some((_, t)) = prune {
        min = min.min(t - TIE);
    }
    Priced {
        min,
        routes,
        exact: exact && !heuristic,
        labels: arena.len(),
    }
}

/// ng neighbourhoods: each flexible event with its `size − 1` nearest
/// flexible events (shortest drive between any of their locations).
pub(crate) fn neighbourhoods(inst: &Instance, size: usize) -> Vec<u128> {
    let n = inst.n();
    let dist = |a: usize, b: usize| {
        let mut d = Secs::MAX;
        for &la in &inst.events[a].cands {
            for &lb in &inst.events[b].cands {
                d = d.min(inst.matrix.secs(la, lb).min(inst.matrix.secs(lb, la)));
            }
        }
        d
    };
    (0..n)
        .map(|e| {
            let mut near: Vec<(Secs, usize)> = (0..n)
                .filter(|&f| f != e)
                .map(|f| (dist(e, f), f))
                .collect();
            near.sort();
            let mut m = 1u128 << e;
            for &(_, f) in near.iter().take(size.saturating_sub(1)) {
                m |= 1u128 << f;
            }
            m
        })
        .collect()
}
