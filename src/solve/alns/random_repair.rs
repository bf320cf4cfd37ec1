//! Repair, random (the paper's): the removed events in random order, each
//! at a uniformly random position and candidate of the route built so far,
//! on time or not. Only the fixed order limits the position: a skeleton
//! event goes between its skeleton neighbours.

use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::eval::Stop;
use crate::solve::moves::Search;

/// Inserts `removed` into the route of `s`.
pub fn repair(s: &mut Search, removed: &mut Vec<usize>, rng: &mut ChaCha8Rng) {
    if removed.is_empty() {
        return;
    }
    let inst = s.inst();
    removed.shuffle(rng);
    let mut route = s.route().to_vec();
    for ev in removed.drain(..) {
        let (lo, hi) = allowed(s, &route, ev);
        let pos = rng.random_range(lo..=hi);
        let cands = &inst.events[ev].cands;
        let loc = cands[rng.random_range(0..cands.len())];
        route.insert(pos, Stop::new(ev, loc));
    }
    s.replace(route);
}

/// Positions of `route` where event `ev` keeps the fixed order, inclusive.
fn allowed(s: &Search, route: &[Stop], ev: usize) -> (usize, usize) {
    let rank = |e: usize| s.skeleton_rank(e);
    let Some(r) = rank(ev) else {
        return (0, route.len());
    };
    let (mut lo, mut hi) = (0, route.len());
    for (i, st) in route.iter().enumerate() {
        match rank(st.ev as usize) {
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
