//! Shared move evaluation for the metaheuristics (STYLE habits 8–9).
//!
//! A [`Search`] holds a route with its O(1)-concatenable summaries
//! ([`Summary`]): one per stop, every prefix (start ⊕ stops before i) and
//! every suffix (stops from i ⊕ end). A [`Move`] is judged by concatenating
//! a few of them, without replaying the route; the scans in [`insert`] and
//! [`swap`] grow the middle piece one stop at a time, so a whole
//! neighbourhood costs O(1) per move. Estimates keep the charge flags and the
//! plugged time of every charging stop (see [`crate::eval::Summary`]); the
//! moves a solver picks are then confirmed exactly by [`settle`], which runs
//! the greedy charging planner only when the kept flags leave the range short.
//!
//! The fixed order (fixed events by time, separators in the file's order,
//! together the instance's skeleton) is never broken: a skeleton stop moves
//! only within the gap between its skeleton neighbours, two skeleton stops
//! are never swapped, and a flexible stop goes anywhere.

pub mod block;
pub mod insert;
pub mod insertion;
mod settle;
pub mod swap;
mod topk;

use crate::eval::{Cost, Stop, Summary, Visit, simulate};
use crate::instance::{Instance, Kind, Secs};

pub use settle::{keeps_order, replan, settle};
pub use topk::TopK;

/// One change to a route.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Move {
    /// Take the stop at `from` out and put it back at index `to` of the
    /// route without it, at location `loc` (`to == from` with another `loc`
    /// switches a typed event's candidate in place).
    Insert {
        /// Position of the stop now.
        from: usize,
        /// Its index in the route without it.
        to: usize,
        /// Its location afterwards.
        loc: u32,
    },
    /// Move the `len` consecutive flexible stops at `from..from + len` to
    /// index `to` of the route without them, reversed or not (`to == from`
    /// reversed: reverse in place).
    Block {
        /// First position of the block now.
        from: usize,
        /// Number of stops (2 or 3).
        len: usize,
        /// Its first index in the route without it.
        to: usize,
        /// Reverse the block.
        reversed: bool,
    },
    /// Exchange the stops at `i < j`.
    Swap {
        /// The first position.
        i: usize,
        /// The second position.
        j: usize,
    },
}

/// A route with its summaries, ready to judge moves.
#[derive(Debug, Clone)]
pub struct Search<'a> {
    inst: &'a Instance,
    route: Vec<Stop>,
    cost: Cost,
    /// Plugged seconds at each charging stop (0 elsewhere).
    plug: Vec<Secs>,
    nodes: Vec<Summary>,
    pre: Vec<Summary>,
    suf: Vec<Summary>,
    /// Position of the previous skeleton stop (or −1) and the next (or n), per position.
    gaps: Vec<(isize, usize)>,
    /// Position of each event in the skeleton (`usize::MAX`: flexible).
    rank: Vec<usize>,
    visits: Vec<Visit>,
}

impl<'a> Search<'a> {
    /// Summarises `route`.
    pub fn new(inst: &'a Instance, route: Vec<Stop>) -> Search<'a> {
        let mut s = Search {
            inst,
            route: Vec::new(),
            cost: Cost::default(),
            plug: Vec::new(),
            nodes: Vec::new(),
            pre: Vec::new(),
            suf: Vec::new(),
            gaps: Vec::new(),
            rank: vec![usize::MAX; inst.n()],
            visits: Vec::new(),
        };
        for (r, &e) in inst.skeleton.iter().enumerate() {
            s.rank[e] = r;
        }
        s.replace(route);
        s
    }

    /// The instance.
    pub fn inst(&self) -> &'a Instance {
        self.inst
    }

    /// The route.
    pub fn route(&self) -> &[Stop] {
        &self.route
    }

    /// Its exact cost.
    pub fn cost(&self) -> Cost {
        self.cost
    }

    /// The schedule of each stop (then the end), as the evaluator found it.
    pub fn visits(&self) -> &[Visit] {
        &self.visits
    }

    /// Number of stops.
    pub fn len(&self) -> usize {
        self.route.len()
    }

    /// True when the route has no stops.
    pub fn is_empty(&self) -> bool {
        self.route.is_empty()
    }

    /// Replaces the route and rebuilds every summary (O(n)).
    pub fn replace(&mut self, route: Vec<Stop>) {
        let inst = self.inst;
        self.route = route;
        self.cost = simulate(inst, &self.route, &mut self.visits);
        let n = self.route.len();
        self.plug.clear();
        self.nodes.clear();
        for (s, v) in self.route.iter().zip(&self.visits) {
            let plug = if s.charge { v.depart - v.arrive } else { 0 };
            self.plug.push(plug);
            let l = s.loc as usize;
            let gain = inst.potential_gain(l, v.range_km, plug);
            self.nodes.push(Summary::stop(inst, s, gain));
        }
        self.pre.clear();
        self.pre.push(Summary::start(inst));
        for i in 0..n {
            let next = Summary::concat(inst, &self.pre[i], &self.nodes[i]);
            self.pre.push(next);
        }
        self.suf.clear();
        self.suf.resize(n + 1, Summary::end(inst));
        for i in (0..n).rev() {
            self.suf[i] = Summary::concat(inst, &self.nodes[i], &self.suf[i + 1]);
        }
        self.gaps.clear();
        let mut prev = -1isize;
        for i in 0..n {
            self.gaps.push((prev, n));
            if self.is_skeleton(i) {
                prev = i as isize;
            }
        }
        let mut next = n;
        for i in (0..n).rev() {
            self.gaps[i].1 = next;
            if self.is_skeleton(i) {
                next = i;
            }
        }
    }

    /// True when the stop at `i` is a fixed event or a separator.
    pub fn is_skeleton(&self, i: usize) -> bool {
        self.inst.windows[self.route[i].ev as usize].kind != Kind::Flexible
    }

    /// The position of event `ev` in the skeleton, if it is a fixed event or a separator.
    pub fn skeleton_rank(&self, ev: usize) -> Option<usize> {
        self.rank.get(ev).copied().filter(|&r| r != usize::MAX)
    }

    /// Previous and next skeleton positions around `i` (−1 and n when none).
    pub fn gap(&self, i: usize) -> (isize, usize) {
        self.gaps[i]
    }

    /// The summary of stop `i` placed at location `loc` (same charge flag
    /// where `loc` can charge, same plugged time).
    pub fn node_at(&self, i: usize, loc: u32) -> Summary {
        let s = self.route[i];
        if s.loc == loc {
            return self.nodes[i];
        }
        let moved = Stop {
            loc,
            charge: s.charge && self.inst.can_charge(loc as usize),
            ..s
        };
        let k = self.visits[i].range_km;
        let gain = self.inst.potential_gain(loc as usize, k, self.plug[i]);
        Summary::stop(self.inst, &moved, gain)
    }

    /// Summary of stop `i`.
    pub fn node(&self, i: usize) -> &Summary {
        &self.nodes[i]
    }

    /// Start ⊕ stops `0..i`.
    pub fn prefix(&self, i: usize) -> &Summary {
        &self.pre[i]
    }

    /// Stops `i..` ⊕ end.
    pub fn suffix(&self, i: usize) -> &Summary {
        &self.suf[i]
    }

    /// `a ⊕ b`.
    #[inline]
    pub fn cat(&self, a: &Summary, b: &Summary) -> Summary {
        Summary::concat(self.inst, a, b)
    }

    /// The penalised cost of a complete summary.
    #[inline]
    pub fn value(&self, whole: &Summary) -> f64 {
        whole.cost(self.inst).penalised()
    }

    /// True when the move keeps the fixed order and stays in range.
    pub fn allowed(&self, mv: &Move) -> bool {
        let n = self.len();
        match *mv {
            Move::Insert { from, to, loc } => {
                if from >= n
                    || to >= n
                    || !self.inst.events[self.route[from].ev as usize]
                        .cands
                        .contains(&(loc as usize))
                {
                    return false;
                }
                if to == from {
                    return loc != self.route[from].loc;
                }
                if !self.is_skeleton(from) {
                    return true;
                }
                let (prev, next) = self.gaps[from];
                if to < from {
                    to as isize > prev
                } else {
                    to < next
                }
            }
            Move::Block {
                from,
                len,
                to,
                reversed,
            } => {
                (2..=block::MAX_BLOCK).contains(&len)
                    && from + len <= n
                    && to + len <= n
                    && (to != from || reversed)
                    && (from..from + len).all(|k| !self.is_skeleton(k))
            }
            Move::Swap { i, j } => {
                if i >= j || j >= n {
                    return false;
                }
                match (self.is_skeleton(i), self.is_skeleton(j)) {
                    (true, true) => false,
                    (true, false) => self.gaps[i].1 > j,
                    (false, true) => self.gaps[j].0 < i as isize,
                    (false, false) => true,
                }
            }
        }
    }

    /// The estimated penalised cost after the move (O(length of the moved
    /// piece); the scans do the same in O(1) per move).
    pub fn estimate(&self, mv: &Move) -> f64 {
        let between = |a: usize, b: usize| -> Option<Summary> {
            (a < b).then(|| {
                self.nodes[a + 1..b]
                    .iter()
                    .fold(self.nodes[a], |acc, x| self.cat(&acc, x))
            })
        };
        let whole = match *mv {
            Move::Insert { from, to, loc } => {
                let u = self.node_at(from, loc);
                if to == from {
                    self.cat(&self.cat(&self.pre[from], &u), &self.suf[from + 1])
                } else if to < from {
                    let mid = between(to, from).map_or(u, |m| self.cat(&u, &m));
                    self.cat(&self.cat(&self.pre[to], &mid), &self.suf[from + 1])
                } else {
                    let mid = between(from + 1, to + 1).map_or(u, |m| self.cat(&m, &u));
                    self.cat(&self.cat(&self.pre[from], &mid), &self.suf[to + 1])
                }
            }
            Move::Block {
                from,
                len,
                to,
                reversed,
            } => {
                let b = self.block(from, len, reversed);
                if to == from {
                    self.cat(&self.cat(&self.pre[from], &b), &self.suf[from + len])
                } else if to < from {
                    let mid = between(to, from).map_or(b, |m| self.cat(&b, &m));
                    self.cat(&self.cat(&self.pre[to], &mid), &self.suf[from + len])
                } else {
                    let mid = between(from + len, to + len).map_or(b, |m| self.cat(&m, &b));
                    self.cat(&self.cat(&self.pre[from], &mid), &self.suf[to + len])
                }
            }
            Move::Swap { i, j } => {
                let mut mid = self.nodes[j];
                if let Some(m) = between(i + 1, j) {
                    mid = self.cat(&mid, &m);
                }
                mid = self.cat(&mid, &self.nodes[i]);
                self.cat(&self.cat(&self.pre[i], &mid), &self.suf[j + 1])
            }
        };
        self.value(&whole)
    }

    /// The route after the move (charge flags kept; a stop moved to a
    /// location without a charger stops charging).
    pub fn apply(&self, mv: &Move) -> Vec<Stop> {
        let mut r = self.route.clone();
        match *mv {
            Move::Insert { from, to, loc } => {
                let mut s = r.remove(from);
                if s.loc != loc {
                    s.charge = s.charge && self.inst.can_charge(loc as usize);
                    s.loc = loc;
                }
                r.insert(to, s);
            }
            Move::Block {
                from,
                len,
                to,
                reversed,
            } => {
                let mut b: Vec<Stop> = r.drain(from..from + len).collect();
                if reversed {
                    b.reverse();
                }
                r.splice(to..to, b);
            }
            Move::Swap { i, j } => r.swap(i, j),
        }
        r
    }

    /// The summary of the `len` stops from `from`, reversed or not.
    pub fn block(&self, from: usize, len: usize, reversed: bool) -> Summary {
        let nodes = &self.nodes[from..from + len];
        if reversed {
            nodes[..len - 1]
                .iter()
                .rev()
                .fold(nodes[len - 1], |acc, x| self.cat(&acc, x))
        } else {
            nodes[1..].iter().fold(nodes[0], |acc, x| self.cat(&acc, x))
        }
    }

    /// True when a flexible stop whose stay may begin no later than
    /// `latest_begin` makes the plan late if placed anywhere after the stop
    /// at `q`: the car cannot leave `q` before that time (a separator it
    /// leaves later, or a stay that cannot end earlier).
    ///
    /// The clock never runs backwards along a route except by the time warp
    /// of a late stop, so such a placement is late itself or some stop in
    /// between is: the scans stop there.
    #[inline]
    pub fn late_after(&self, q: usize, latest_begin: Secs) -> bool {
        let w = &self.inst.windows[self.route[q].ev as usize];
        let earliest_leave = if w.kind == Kind::Separator {
            w.depart
        } else {
            w.open.saturating_add(w.dur)
        };
        earliest_leave > latest_begin
    }

    /// True when a stop whose stay ends no earlier than `earliest_end`
    /// makes the plan late if placed anywhere before the stop at `q` (whose
    /// stay must begin before that time; see [`Search::late_after`]).
    #[inline]
    pub fn late_before(&self, q: usize, earliest_end: Secs) -> bool {
        self.inst.windows[self.route[q].ev as usize].close < earliest_end
    }

    /// The window of the stop at `i`.
    pub fn window(&self, i: usize) -> &crate::instance::Window {
        &self.inst.windows[self.route[i].ev as usize]
    }
}

#[cfg(test)]
mod tests;
