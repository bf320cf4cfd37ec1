//! Repair, randomised cheapest insertion (`random-cheapest`): the removed
//! events in random order, each at its cheapest slot (position and
//! candidate) in the route built so far.

use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::solve::moves::Search;
use crate::solve::moves::insertion::{best_slot, insert};

/// Inserts `removed` into the route of `s`.
pub fn repair(s: &mut Search, removed: &mut Vec<usize>, rng: &mut ChaCha8Rng) {
    removed.shuffle(rng);
    for ev in removed.drain(..) {
        let slot = best_slot(s, ev);
        insert(s, ev, slot);
    }
}
