//! The granular local search: for each flexible stop u and each of its
//! neighbours v, relocate u (or the block of 2–3 stops from u, as it is or
//! reversed) next to v, swap u and v, or reverse the piece between them
//! (2-opt) so that u and v become adjacent. Every move is judged from the
//! route's summaries ([`Sums`]) in O(log n), on the penalised cost with the
//! search's own time-warp penalty; the first improving move is applied, in
//! place on the summaries (O(n)). Where f is the driven km (plus terms that
//! only grow with it), a move that drives more and cannot win back the
//! current time warp is skipped on its O(1) km change, as PyVRP does.
//!
//! Only flexible stops move; a relocation may carry a stop past separators
//! (to another day) and fixed events, whose order never changes.

use std::collections::VecDeque;

use rand::Rng;
use rand::seq::SliceRandom;

pub use super::bound::{delta_km, km_weight};
use super::sums::Sums;
use crate::eval::{Cost, PENALTY_PER_BREAK, PENALTY_PER_SHORT_KM, Stop, Summary};

/// Longest block a relocation moves.
pub const MAX_BLOCK: usize = 3;

/// One move of the local search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LsMove {
    /// Move the stops `from..from + len` (reversed or not) to just after
    /// position `after` of the current route (`-1`: to the front).
    Relocate {
        /// First position of the block.
        from: usize,
        /// Its length (1 to [`MAX_BLOCK`]).
        len: usize,
        /// Reverse it.
        reversed: bool,
        /// The position it goes after, outside the block.
        after: isize,
    },
    /// Exchange the stops at `i < j`.
    Swap {
        /// The first position.
        i: usize,
        /// The second.
        j: usize,
    },
    /// Reverse the stops `a..=b` (`a < b`).
    Reverse {
        /// The first position.
        a: usize,
        /// The last.
        b: usize,
    },
}

/// The penalised cost the local search minimises: f, time warp at `lambda`
/// per minute, shortfall and broken rules at the evaluator's penalties.
#[inline]
pub fn penalised(c: &Cost, lambda: f64) -> f64 {
    c.objective
        + lambda * c.late_s as f64 / 60.0
        + PENALTY_PER_SHORT_KM * c.short_km
        + PENALTY_PER_BREAK * f64::from(c.breaks)
}

/// True when the move is one the search may make on this route: only
/// flexible stops move, and the move changes the route.
pub fn allowed(s: &Sums, mv: &LsMove) -> bool {
    let n = s.len();
    match *mv {
        LsMove::Relocate {
            from,
            len,
            reversed,
            after,
        } => {
            (1..=MAX_BLOCK).contains(&len)
                && from + len <= n
                && after >= -1
                && (after as usize).wrapping_add(1) <= n
                && (after < from as isize - 1 || after >= (from + len) as isize)
                && (len > 1 || !reversed)
                && s.flexible(from, from + len)
        }
        LsMove::Swap { i, j } => i < j && j < n && s.flexible(i, i + 1) && s.flexible(j, j + 1),
        LsMove::Reverse { a, b } => a < b && b < n && s.flexible(a, b + 1),
    }
}

/// The summary of the whole route after an allowed move.
pub fn whole_after(s: &Sums, mv: &LsMove) -> Summary {
    match *mv {
        LsMove::Relocate {
            from,
            len,
            reversed,
            after,
        } => {
            let block = s.seg(from, from + len, reversed);
            if after >= (from + len) as isize {
                let t = after as usize;
                s.chain(
                    s.prefix(from),
                    &[
                        s.seg(from + len, t + 1, false),
                        block,
                        Some(*s.suffix(t + 1)),
                    ],
                )
            } else {
                let t = (after + 1) as usize;
                s.chain(
                    s.prefix(t),
                    &[block, s.seg(t, from, false), Some(*s.suffix(from + len))],
                )
            }
        }
        LsMove::Swap { i, j } => s.chain(
            s.prefix(i),
            &[
                Some(*s.node(j)),
                s.seg(i + 1, j, false),
                Some(*s.node(i)),
                Some(*s.suffix(j + 1)),
            ],
        ),
        LsMove::Reverse { a, b } => s.chain(
            s.prefix(a),
            &[s.seg(a, b + 1, true), Some(*s.suffix(b + 1))],
        ),
    }
}

/// The part `lo..hi` of the route an allowed move changes, and the old
/// positions of the stops that fill it, in their new order.
pub fn reorder(mv: &LsMove) -> (usize, usize, Vec<usize>) {
    match *mv {
        LsMove::Relocate {
            from,
            len,
            reversed,
            after,
        } => {
            let block: Vec<usize> = if reversed {
                (from..from + len).rev().collect()
            } else {
                (from..from + len).collect()
            };
            if after >= (from + len) as isize {
                let t = after as usize;
                let order = (from + len..=t).chain(block).collect();
                (from, t + 1, order)
            } else {
                let t = (after + 1) as usize;
                let order = block.into_iter().chain(t..from).collect();
                (t, from + len, order)
            }
        }
        LsMove::Swap { i, j } => {
            let order = std::iter::once(j)
                .chain(i + 1..j)
                .chain(std::iter::once(i))
                .collect();
            (i, j + 1, order)
        }
        LsMove::Reverse { a, b } => (a, b + 1, (a..=b).rev().collect()),
    }
}

/// The route after an allowed move (charge flags kept).
pub fn apply(route: &[Stop], mv: &LsMove) -> Vec<Stop> {
    let (lo, hi, order) = reorder(mv);
    let mut r = route.to_vec();
    for (k, &p) in order.iter().enumerate() {
        r[lo + k] = route[p];
    }
    debug_assert!(hi - lo == order.len());
    r
}

/// Makes an allowed move on the summaries ([`Sums::permute`]).
pub fn make(s: &mut Sums, mv: &LsMove) {
    let (lo, hi, order) = reorder(mv);
    s.permute(lo, hi, &order);
}

/// The moves that bring the stop at `i` next to the stop at `j` (`i ≠ j`).
pub fn moves_between(i: usize, j: usize, out: &mut Vec<LsMove>) {
    let (ii, jj) = (i as isize, j as isize);
    for len in 1..=MAX_BLOCK {
        for reversed in [false, true] {
            if len == 1 && reversed {
                continue;
            }
            for after in [jj, jj - 1] {
                out.push(LsMove::Relocate {
                    from: i,
                    len,
                    reversed,
                    after,
                });
            }
        }
    }
    out.push(LsMove::Swap {
        i: i.min(j),
        j: i.max(j),
    });
    if i < j {
        out.push(LsMove::Reverse { a: i + 1, b: j });
        if ii < jj - 1 {
            out.push(LsMove::Reverse { a: i, b: j - 1 });
        }
    } else {
        out.push(LsMove::Reverse { a: j, b: i - 1 });
        if jj + 1 < ii {
            out.push(LsMove::Reverse { a: j + 1, b: i });
        }
    }
}

/// What one local search did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LsStats {
    /// Moves judged.
    pub judged: u64,
    /// Moves applied.
    pub applied: u64,
    /// Moves skipped by the km bound ([`km_weight`]) without a score.
    pub skipped: u64,
}

/// Runs the local search under `lambda` from the stops of `todo` (every
/// flexible stop when `None`) until no stop on the work list has an
/// improving move: for each stop u taken off the list and each neighbour v
/// (`neigh[u]`), the moves that bring u next to v and v next to u; the first
/// improving one is applied and the stops whose neighbours changed go back
/// on the list (after PyVRP's search around the perturbed clients).
pub fn descend<R: Rng>(
    s: &mut Sums,
    neigh: &[Vec<u32>],
    lambda: f64,
    rng: &mut R,
    stats: &mut LsStats,
    todo: Option<&[u32]>,
) {
    let inst = s.inst();
    s.refresh();
    let mut queue: VecDeque<u32> = match todo {
        Some(t) => t.iter().copied().collect(),
        None => {
            let mut all: Vec<u32> = s.route().iter().map(|st| st.ev).collect();
            all.shuffle(rng);
            all.into()
        }
    };
    queue.retain(|&e| !neigh[e as usize].is_empty());
    let mut queued = vec![false; inst.n()];
    for &e in &queue {
        queued[e as usize] = true;
    }
    let whole = |s: &Sums| s.cat(s.prefix(0), s.suffix(0)).cost(inst);
    let km_w = km_weight(s);
    let mut now = whole(s);
    let mut current = penalised(&now, lambda);
    let mut buf = Vec::with_capacity(32);
    let mut applied_in_pass = 0u64;
    loop {
        let Some(u) = queue.pop_front() else {
            // Without a work list: full passes until one applies nothing.
            if todo.is_some() || applied_in_pass == 0 {
                break;
            }
            applied_in_pass = 0;
            let mut all: Vec<u32> = s
                .route()
                .iter()
                .map(|st| st.ev)
                .filter(|&e| !neigh[e as usize].is_empty())
                .collect();
            all.shuffle(rng);
            for &e in &all {
                queued[e as usize] = true;
            }
            queue.extend(all);
            continue;
        };
        queued[u as usize] = false;
        let mut touched = false;
        let tol = 1e-12 * current.abs().max(1.0);
        // What the current time warp costs: a move that drives more must
        // gain more than this to improve (see `km_weight`).
        let warp = lambda * now.late_s as f64 / 60.0;
        'neighbours: for &v in &neigh[u as usize] {
            let (i, j) = (s.pos(u as usize), s.pos(v as usize));
            buf.clear();
            moves_between(i, j, &mut buf);
            moves_between(j, i, &mut buf);
            for mv in &buf {
                if !allowed(s, mv) {
                    continue;
                }
                if let Some(w) = km_w {
                    let d = delta_km(s, mv);
                    if d >= 0.0 && w * d >= warp - tol {
                        stats.skipped += 1;
                        continue;
                    }
                }
                stats.judged += 1;
                let value = penalised(&whole_after(s, mv).cost(inst), lambda);
                if value < current - tol {
                    let n = s.len();
                    let near = [
                        i.saturating_sub(1),
                        (i + 1).min(n - 1),
                        j.saturating_sub(1),
                        (j + 1).min(n - 1),
                    ];
                    let old: Vec<u32> = near.iter().map(|&p| s.route()[p].ev).collect();
                    make(s, mv);
                    now = whole(s);
                    current = penalised(&now, lambda);
                    stats.applied += 1;
                    applied_in_pass += 1;
                    touched = true;
                    for e in old.into_iter().chain([u, v]) {
                        if !queued[e as usize] && !neigh[e as usize].is_empty() {
                            queued[e as usize] = true;
                            queue.push_back(e);
                        }
                    }
                    break 'neighbours;
                }
            }
        }
        if touched && !queued[u as usize] {
            queued[u as usize] = true;
            queue.push_back(u);
        }
    }
    s.refresh();
}
