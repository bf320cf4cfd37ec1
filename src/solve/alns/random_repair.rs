//! Repair, random (the paper's): the removed events in random order, each
//! at a uniformly random position and candidate of the route built so far,
//! on time or not. Only the fixed order limits the position: a skeleton
//! event goes between its skeleton neighbours.

use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::eval::Stop;
use crate::solve::moves::Search;
use crate::solve::moves::insertion::allowed_positions_in;

/// Inserts `removed` into the route of `s`.
pub fn repair(s: &mut Search, removed: &mut Vec<usize>, rng: &mut ChaCha8Rng) {
    if removed.is_empty() {
        return;
    }
    let inst = s.inst();
    removed.shuffle(rng);
    let mut route = s.route().to_vec();
    for ev in removed.drain(..) {
        let (lo, hi) = allowed_positions_in(s, &route, ev);
        let pos = rng.random_range(lo..=hi);
        let cands = &inst.events[ev].cands;
        let loc = cands[rng.random_range(0..cands.len())];
        route.insert(pos, Stop::new(ev, loc));
    }
    s.replace(route);
}
