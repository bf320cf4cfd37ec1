//! Putting an event that is missing from the route back in (the repair
//! step of ALNS): every position and candidate, O(1) each, from the
//! prefix and suffix summaries of the partial route.

use super::Search;
use crate::eval::{Stop, Summary};

/// One way to insert an event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    /// Estimated penalised cost of the route after inserting.
    pub value: f64,
    /// Index the event takes.
    pub pos: usize,
    /// Its location.
    pub loc: u32,
}

/// Positions where event `ev` keeps the fixed order, inclusive (all of
/// `0..=len` for a flexible event).
pub fn allowed_positions(s: &Search, ev: usize) -> (usize, usize) {
    allowed_positions_in(s, s.route(), ev)
}

/// [`allowed_positions`] in another route of the same instance (one being
/// built from `s`'s).
pub fn allowed_positions_in(s: &Search, route: &[Stop], ev: usize) -> (usize, usize) {
    let Some(r) = s.skeleton_rank(ev) else {
        return (0, route.len());
    };
    let mut lo = 0;
    let mut hi = route.len();
    for (i, st) in route.iter().enumerate() {
        match s.skeleton_rank(st.ev as usize) {
            Some(q) if q < r => lo = i + 1,
            Some(q) if q > r => {
                hi = i;
                break;
            }
            _ => {}
        }
    }
    (lo, hi.max(lo))
}

/// Appends every allowed slot of event `ev` (not in the route, inserted
/// without charging) to `out`.
pub fn slots(s: &Search, ev: usize, out: &mut Vec<Slot>) {
    let inst = s.inst();
    let (lo, hi) = allowed_positions(s, ev);
    for &c in &inst.events[ev].cands {
        let node = Summary::stop(inst, &Stop::new(ev, c), 0.0);
        for pos in lo..=hi {
            let whole = s.cat(&s.cat(s.prefix(pos), &node), s.suffix(pos));
            out.push(Slot {
                value: s.value(&whole),
                pos,
                loc: c as u32,
            });
        }
    }
}

/// The cheapest slot of event `ev` (first position and candidate on ties).
pub fn best_slot(s: &Search, ev: usize) -> Slot {
    let inst = s.inst();
    let (lo, hi) = allowed_positions(s, ev);
    let mut best = Slot {
        value: f64::INFINITY,
        pos: lo,
        loc: inst.events[ev].cands[0] as u32,
    };
    for &c in &inst.events[ev].cands {
        let node = Summary::stop(inst, &Stop::new(ev, c), 0.0);
        for pos in lo..=hi {
            let whole = s.cat(&s.cat(s.prefix(pos), &node), s.suffix(pos));
            let value = s.value(&whole);
            if value < best.value {
                best = Slot {
                    value,
                    pos,
                    loc: c as u32,
                };
            }
        }
    }
    best
}

/// Inserts event `ev` at `slot` and rebuilds the summaries.
pub fn insert(s: &mut Search, ev: usize, slot: Slot) {
    let mut route = s.route().to_vec();
    route.insert(slot.pos.min(route.len()), Stop::new(ev, slot.loc as usize));
    s.replace(route);
}
