//! Separation of subset-row cuts over three flexible events (Jepsen et
//! al., 2008): for the master LP's route values x, the sets S of three
//! events with `Σ_r ⌊|r ∩ S| / 2⌋·x_r > 1`, most violated first. The cut is
//! valid for every plan (master.rs); pricing pays its dual.

use super::column::Column;
use crate::instance::{Instance, Kind};

/// How far above 1 a cut's left-hand side must be to be added.
const VIOLATION: f64 = 0.02;

/// The flexible events a route visits (bit set).
fn events(inst: &Instance, c: &Column) -> u128 {
    c.stops
        .iter()
        .filter(|st| inst.windows[st.ev as usize].kind == Kind::Flexible)
        .fold(0u128, |m, st| m | 1u128 << st.ev)
}

/// At most `max` violated cuts not among `have`, most violated first.
pub(crate) fn separate(
    inst: &Instance,
    cols: &[Column],
    x: &[f64],
    have: &[u128],
    max: usize,
) -> Vec<u128> {
    let used: Vec<(u128, f64)> = cols
        .iter()
        .zip(x)
        .filter(|&(_, &v)| v > 1e-6)
        .map(|(c, &v)| (events(inst, c), v))
        .filter(|(s, _)| s.count_ones() >= 2)
        .collect();
    // Only events of routes below 1 can be in a violated cut.
    let frac = used
        .iter()
        .filter(|&&(_, v)| v < 1.0 - 1e-6)
        .fold(0u128, |m, &(s, _)| m | s);
    let evs: Vec<u32> = (0..128).filter(|&e| frac >> e & 1 == 1).collect();
    let mut found: Vec<(f64, u128)> = Vec::new();
    for a in 0..evs.len() {
        for b in a + 1..evs.len() {
            let pair = 1u128 << evs[a] | 1u128 << evs[b];
            // Routes with both of a pair: without one, no triple of it is violated.
            if !used
                .iter()
                .any(|&(s, v)| v < 1.0 - 1e-6 && s & pair == pair)
            {
                continue;
            }
            for c in b + 1..evs.len() {
                let set = pair | 1u128 << evs[c];
                let lhs: f64 = used
                    .iter()
                    .filter(|&&(s, _)| (s & set).count_ones() >= 2)
                    .map(|&(_, v)| v)
                    .sum();
                if lhs > 1.0 + VIOLATION && !have.contains(&set) {
                    found.push((lhs, set));
                }
            }
        }
    }
    found.sort_by(|p, q| q.0.total_cmp(&p.0).then(p.1.cmp(&q.1)));
    found.truncate(max);
    found.into_iter().map(|(_, s)| s).collect()
}
