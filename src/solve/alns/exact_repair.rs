//! Repair, exact: the removed events are placed optimally when at most
//! [`ExactLimits::max`] (3) are removed; with more, cheapest insertion first
//! places all but the `max` most expensive ones.
//!
//! - Trips with fewer than [`ExactLimits::mip_below`] events: the MIP
//!   ([`crate::solve::mip::repair`]: the other stops keep their order and
//!   locations; positions and candidates of the removed events and all
//!   charging are chosen optimally), warm-started from the cheapest
//!   insertion, with a node limit (deterministic) and, only when the run has
//!   a time limit, a time limit of at most [`ExactLimits::time_s`]. It is
//!   asked only when that insertion is feasible.
//! - Repeats: the MIP's answer for a partial route and removed set is kept
//!   in a [`Cache`] for the run, so the same repair is solved once.
//! - Larger trips: the MIP takes 0.2–1.5 s per repair at N = 30–120, too
//!   slow for an inner loop, so [`enumerate`] tries every combination of the
//!   [`ExactLimits::slots`] cheapest slots of each removed event (position
//!   and candidate; every order of events sharing a gap) on the route
//!   summaries and takes the best: exhaustive within those slots, exact for
//!   the clock and the distance, charging kept.

use std::collections::HashMap;
use std::time::Duration;

use super::greedy_repair;
use crate::eval::evaluate;
use crate::eval::{Stop, Summary};
use crate::solve::Context;
use crate::solve::better;
use crate::solve::mip::{self, MipOptions};
use crate::solve::moves::Search;
use crate::solve::moves::insertion::{Slot, slots};

/// Limits of the exact repair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactLimits {
    /// Most events the MIP places (default 3).
    pub max: usize,
    /// Branch-and-bound node limit per repair (default 200).
    pub nodes: u64,
    /// Time limit per repair, seconds, when the run has a time limit (default 0.5).
    pub time_s: f64,
    /// Trips with fewer events than this use the MIP (default 15, the
    /// paper's MIP threshold); larger ones [`enumerate`].
    pub mip_below: usize,
    /// Cheapest slots per removed event that [`enumerate`] combines (default 12).
    pub slots: usize,
}

impl Default for ExactLimits {
    fn default() -> Self {
        ExactLimits {
            max: 3,
            nodes: 200,
            time_s: 0.5,
            mip_below: 15,
            slots: 12,
        }
    }
}

/// What the exact repair did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactResult {
    /// The MIP's plan was taken.
    Mip,
    /// The cheapest insertion was kept.
    Greedy,
    /// The enumeration placed the events.
    Enumerated,
}

/// The MIP's answers of one run: partial route (events and locations) and
/// removed events to the MIP's route, or `None` when it found nothing better
/// than the cheapest insertion.
#[derive(Debug, Default)]
pub struct Cache {
    answers: HashMap<Vec<u32>, Option<Vec<Stop>>>,
    /// Repairs answered from the cache.
    pub hits: u64,
}

impl Cache {
    /// The key of a partial route and a removed set.
    fn key(kept: &[Stop], removed: &[usize]) -> Vec<u32> {
        let mut sorted: Vec<u32> = removed.iter().map(|&e| e as u32).collect();
        sorted.sort_unstable();
        let mut key = Vec::with_capacity(2 * kept.len() + 1 + sorted.len());
        for st in kept {
            key.extend([st.ev, st.loc]);
        }
        key.push(u32::MAX);
        key.extend(sorted);
        key
    }
}

/// Inserts `removed` into the route of `s`.
pub fn repair(
    s: &mut Search,
    removed: &mut Vec<usize>,
    limits: &ExactLimits,
    ctx: &Context,
    cache: &mut Cache,
) -> ExactResult {
    let inst = s.inst();
    greedy_repair::repair_but(s, removed, limits.max);
    if removed.is_empty() {
        return ExactResult::Greedy;
    }
    if inst.n() >= limits.mip_below {
        enumerate(s, removed, limits.slots);
        return ExactResult::Enumerated;
    }
    let kept = s.route().to_vec();
    let exact: Vec<usize> = removed.clone();
    let key = Cache::key(&kept, &exact);
    if let Some(answer) = cache.answers.get(&key) {
        cache.hits += 1;
        return match answer {
            Some(route) => {
                removed.clear();
                s.replace(route.clone());
                ExactResult::Mip
            }
            None => {
                greedy_repair::repair(s, removed);
                ExactResult::Greedy
            }
        };
    }
    greedy_repair::repair(s, removed);
    let warm = s.route().to_vec();
    let warm_cost = evaluate(inst, &warm);
    if !warm_cost.feasible() {
        // The MIP is only asked to improve a feasible insertion (and its
        // infeasibility diagnostics are not needed here).
        cache.answers.insert(key, None);
        return ExactResult::Greedy;
    }
    let opts = MipOptions {
        time_limit: ctx
            .time_left()
            .map(|left| left.min(Duration::from_secs_f64(limits.time_s))),
        node_limit: Some(limits.nodes),
        seed: ctx.seed,
        ..MipOptions::default()
    };
    let out = mip::repair(inst, &kept, &exact, Some(&warm), &opts, &ctx.cancel);
    match (out.route, out.cost) {
        (Some(route), Some(cost)) if route.len() == warm.len() && better(&cost, &warm_cost) => {
            cache.answers.insert(key, Some(route.clone()));
            s.replace(route);
            ExactResult::Mip
        }
        _ => {
            cache.answers.insert(key, None);
            ExactResult::Greedy
        }
    }
}

/// Places the (at most three) events of `removed` at the best combination
/// of their `per_event` cheapest slots; empties `removed`.
pub fn enumerate(s: &mut Search, removed: &mut Vec<usize>, per_event: usize) {
    let inst = s.inst();
    let events: Vec<usize> = std::mem::take(removed);
    let mut options: Vec<Vec<Slot>> = Vec::with_capacity(events.len());
    for &ev in &events {
        let mut all = Vec::new();
        slots(s, ev, &mut all);
        all.sort_by(|a, b| a.value.total_cmp(&b.value).then(a.pos.cmp(&b.pos)));
        all.truncate(per_event.max(1));
        options.push(all);
    }
    let m = s.len();
    // Summaries of the partial route between any two slot positions.
    let mut cuts: Vec<usize> = options.iter().flatten().map(|o| o.pos).collect();
    cuts.sort_unstable();
    cuts.dedup();
    let mut between = vec![None; cuts.len() * cuts.len()];
    for (a, &pa) in cuts.iter().enumerate() {
        let mut acc: Option<Summary> = None;
        let mut b = a + 1;
        for q in pa..m {
            acc = Some(acc.map_or(*s.node(q), |x| s.cat(&x, s.node(q))));
            while b < cuts.len() && cuts[b] == q + 1 {
                between[a * cuts.len() + b] = acc;
                b += 1;
            }
        }
    }
    let cut = |p: usize| cuts.partition_point(|&c| c < p);
    let nodes: Vec<Vec<Summary>> = options
        .iter()
        .zip(&events)
        .map(|(o, &ev)| {
            o.iter()
                .map(|sl| Summary::stop(inst, &Stop::new(ev, sl.loc as usize), 0.0))
                .collect()
        })
        .collect();
    let mut best: Option<(f64, Vec<(usize, usize)>)> = None;
    let mut choice = vec![0usize; events.len()];
    loop {
        // Order the chosen slots by position; events sharing a gap in every order.
        let mut order: Vec<usize> = (0..events.len()).collect();
        order.sort_by_key(|&e| (options[e][choice[e]].pos, e));
        for perm in orders(&order, |e| options[e][choice[e]].pos) {
            if !keeps_rank(s, &events, &perm, |e| options[e][choice[e]].pos) {
                continue;
            }
            let mut acc = *s.prefix(options[perm[0]][choice[perm[0]]].pos);
            for (k, &e) in perm.iter().enumerate() {
                let pos = options[e][choice[e]].pos;
                let prev = if k > 0 {
                    options[perm[k - 1]][choice[perm[k - 1]]].pos
                } else {
                    pos
                };
                if prev < pos
                    && let Some(mid) = between[cut(prev) * cuts.len() + cut(pos)]
                {
                    acc = s.cat(&acc, &mid);
                }
                acc = s.cat(&acc, &nodes[e][choice[e]]);
            }
            let last = options[perm[perm.len() - 1]][choice[perm[perm.len() - 1]]].pos;
            let value = s.value(&s.cat(&acc, s.suffix(last)));
            if best.as_ref().is_none_or(|(b, _)| value < *b) {
                best = Some((value, perm.iter().map(|&e| (e, choice[e])).collect()));
            }
        }
        // Next combination of slots.
        let mut k = 0;
        while k < choice.len() {
            choice[k] += 1;
            if choice[k] < options[k].len() {
                break;
            }
            choice[k] = 0;
            k += 1;
        }
        if k == choice.len() {
            break;
        }
    }
    let Some((_, placed)) = best else { return };
    let mut route = s.route().to_vec();
    // Insert from the back so that earlier positions stay valid; within a
    // gap the later event of the order first.
    for &(e, c) in placed.iter().rev() {
        let slot = options[e][c];
        route.insert(slot.pos, Stop::new(events[e], slot.loc as usize));
    }
    s.replace(route);
}

/// Every order of `sorted` (sorted by position) that permutes only events
/// sharing a position.
fn orders(sorted: &[usize], pos: impl Fn(usize) -> usize) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new()];
    let mut i = 0;
    while i < sorted.len() {
        let mut j = i + 1;
        while j < sorted.len() && pos(sorted[j]) == pos(sorted[i]) {
            j += 1;
        }
        let group = &sorted[i..j];
        let perms = permutations(group);
        out = out
            .iter()
            .flat_map(|o| {
                perms
                    .iter()
                    .map(move |p| [o.as_slice(), p.as_slice()].concat())
            })
            .collect();
        i = j;
    }
    out
}

/// All permutations of a short list.
fn permutations(items: &[usize]) -> Vec<Vec<usize>> {
    if items.len() <= 1 {
        return vec![items.to_vec()];
    }
    let mut out = Vec::new();
    for k in 0..items.len() {
        let mut rest = items.to_vec();
        let x = rest.remove(k);
        for mut p in permutations(&rest) {
            p.insert(0, x);
            out.push(p);
        }
    }
    out
}

/// False when two skeleton events sharing a gap would come out of order.
fn keeps_rank(s: &Search, events: &[usize], perm: &[usize], pos: impl Fn(usize) -> usize) -> bool {
    perm.windows(2).all(|w| {
        pos(w[0]) != pos(w[1])
            || match (s.skeleton_rank(events[w[0]]), s.skeleton_rank(events[w[1]])) {
                (Some(a), Some(b)) => a < b,
                _ => true,
            }
    })
}
