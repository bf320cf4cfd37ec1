//! Granular neighbourhoods: for each flexible event, the `k` flexible events
//! nearest by a time-window-aware distance (after Vidal et al. 2013 and
//! PyVRP): the drive, plus a share of the wait when one follows the other,
//! plus the time warp when one cannot follow the other in time; the smaller
//! of the two directions.

use crate::eval::Stop;
use crate::instance::{Instance, Kind};

/// Weight of the waiting time in the distance.
pub const WAIT_WEIGHT: f64 = 0.2;
/// Weight of the time warp in the distance.
pub const WARP_WEIGHT: f64 = 1.0;

/// The time-window-aware distance from event `a` at location `la` to event
/// `b` at `lb`, seconds.
pub fn proximity(inst: &Instance, a: usize, la: usize, b: usize, lb: usize) -> f64 {
    let (wa, wb) = (&inst.windows[a], &inst.windows[b]);
    let d = inst.matrix.secs(la, lb) as f64;
    let (open_a, close_a) = (wa.open as f64, wa.close as f64);
    let (open_b, close_b) = (wb.open as f64, wb.close as f64);
    let wait = (open_b - d - close_a - wa.dur as f64).max(0.0);
    let warp = (open_a + wa.dur as f64 + d - close_b).max(0.0);
    d + WAIT_WEIGHT * wait + WARP_WEIGHT * warp
}

/// For each event (by index), its `k` nearest flexible events, nearest
/// first; empty for skeleton events. `route` gives each event's location.
pub fn neighbours(inst: &Instance, route: &[Stop], k: usize) -> Vec<Vec<u32>> {
    let n = inst.n();
    let mut loc = vec![0usize; n];
    for s in route {
        loc[s.ev as usize] = s.loc as usize;
    }
    let flexible: Vec<usize> = (0..n)
        .filter(|&e| inst.windows[e].kind == Kind::Flexible)
        .collect();
    let mut out = vec![Vec::new(); n];
    let mut scored: Vec<(f64, usize)> = Vec::with_capacity(flexible.len());
    for &a in &flexible {
        scored.clear();
        for &b in flexible.iter().filter(|&&b| b != a) {
            let p =
                proximity(inst, a, loc[a], b, loc[b]).min(proximity(inst, b, loc[b], a, loc[a]));
            scored.push((p, b));
        }
        let take = k.min(scored.len());
        if take > 0 && take < scored.len() {
            scored.select_nth_unstable_by(take - 1, |x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        }
        scored.truncate(take);
        scored.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        out[a] = scored.iter().map(|&(_, b)| b as u32).collect();
    }
    out
}
