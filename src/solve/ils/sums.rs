//! A route with summaries of every prefix, every suffix and every
//! power-of-two piece, forwards and reversed, so that the summary of any
//! contiguous piece, in either direction, is a concatenation of at most
//! ⌈log₂ n⌉ stored summaries (a move costs O(log n), independent of how far
//! it carries a stop). A move is made in place ([`Sums::permute`]: only what
//! overlaps the changed part is recomputed), stops are cut and inserted in
//! O(n), and the schedule is replayed once, by [`Sums::refresh`].

use crate::eval::{Cost, Stop, Summary, Visit, simulate};
use crate::instance::{Instance, Kind, Secs};

/// A route and its summaries.
#[derive(Debug, Clone)]
pub struct Sums<'a> {
    inst: &'a Instance,
    route: Vec<Stop>,
    cost: Cost,
    nodes: Vec<Summary>,
    pre: Vec<Summary>,
    suf: Vec<Summary>,
    /// `fwd[k][i]`: stops `i..i + 2^k` in route order.
    fwd: Vec<Vec<Summary>>,
    /// `rev[k][i]`: stops `i..i + 2^k` in reversed order.
    rev: Vec<Vec<Summary>>,
    /// `skel[i]`: skeleton stops among positions `0..i`.
    skel: Vec<usize>,
    /// Position of each event.
    pos: Vec<usize>,
    /// `kmf[i]`: km driven from stop 0 to stop i in route order.
    kmf: Vec<f64>,
    /// `kmr[i]`: km driven from stop i to stop 0 backwards.
    kmr: Vec<f64>,
    /// The cost and the gains are from the current route's schedule.
    exact: bool,
    /// The piece tables are up to date.
    tables: bool,
    plug: Vec<Secs>,
    visits: Vec<Visit>,
}

impl<'a> Sums<'a> {
    /// Summarises `route` (O(n log n)).
    pub fn new(inst: &'a Instance, route: Vec<Stop>) -> Sums<'a> {
        let mut s = Sums {
            inst,
            route: Vec::new(),
            cost: Cost::default(),
            nodes: Vec::new(),
            pre: Vec::new(),
            suf: Vec::new(),
            fwd: Vec::new(),
            rev: Vec::new(),
            skel: Vec::new(),
            pos: vec![usize::MAX; inst.n()],
            kmf: Vec::new(),
            kmr: Vec::new(),
            exact: false,
            tables: false,
            plug: Vec::new(),
            visits: Vec::new(),
        };
        s.replace(route);
        s
    }

    /// Replaces the route and rebuilds every summary from a fresh
    /// schedule (the exact cost, and each charging stop's gain).
    pub fn replace(&mut self, route: Vec<Stop>) {
        let inst = self.inst;
        self.route = route;
        self.cost = simulate(inst, &self.route, &mut self.visits);
        self.exact = true;
        self.nodes.clear();
        self.plug.clear();
        for (s, v) in self.route.iter().zip(&self.visits) {
            let plug = if s.charge { v.depart - v.arrive } else { 0 };
            self.plug.push(plug);
            let gain = inst.potential_gain(s.loc as usize, v.range_km, plug);
            self.nodes.push(Summary::stop(inst, s, gain));
        }
        self.relink(0, self.route.len());
        self.build_tables();
    }

    /// Re-schedules the route when a move or an edit has left its cost
    /// from an earlier schedule ([`Sums::permute`], [`Sums::remove`],
    /// [`Sums::insert`]) and rebuilds what is missing: every summary when a
    /// stop charges (its gain follows the schedule), else only the piece
    /// tables if an edit dropped them.
    pub fn refresh(&mut self) {
        if !self.exact {
            if self.route.iter().any(|s| s.charge) {
                let route = std::mem::take(&mut self.route);
                self.replace(route);
                return;
            }
            self.cost = simulate(self.inst, &self.route, &mut self.visits);
            self.exact = true;
        }
        if !self.tables {
            self.build_tables();
        }
    }

    /// Reorders the stops `lo..hi`: `order[k]` is the old position of the
    /// stop that goes to `lo + k` (a permutation of `lo..hi`). The stops
    /// keep their summaries; prefixes, suffixes and the pieces that overlap
    /// `lo..hi` are updated (O(n + (hi − lo) log n)); the cost and the gains
    /// wait for [`Sums::refresh`].
    pub fn permute(&mut self, lo: usize, hi: usize, order: &[usize]) {
        debug_assert_eq!(order.len(), hi - lo);
        let stops: Vec<(Stop, Summary, Secs)> = order
            .iter()
            .map(|&p| (self.route[p], self.nodes[p], self.plug[p]))
            .collect();
        for (k, (st, node, plug)) in stops.into_iter().enumerate() {
            self.route[lo + k] = st;
            self.nodes[lo + k] = node;
            self.plug[lo + k] = plug;
        }
        self.exact = false;
        self.relink(lo, hi);
        if !self.tables {
            return;
        }
        let n = self.route.len();
        self.fwd[0][lo..hi].copy_from_slice(&self.nodes[lo..hi]);
        self.rev[0][lo..hi].copy_from_slice(&self.nodes[lo..hi]);
        for k in 1..self.fwd.len() {
            let (size, half) = (1usize << k, 1usize << (k - 1));
            let first = (lo + 1).saturating_sub(size);
            let last = hi.min(n + 1 - size);
            for i in first..last {
                let (f, r) = (&self.fwd[k - 1], &self.rev[k - 1]);
                let nf = Summary::concat(self.inst, &f[i], &f[i + half]);
                let nr = Summary::concat(self.inst, &r[i + half], &r[i]);
                self.fwd[k][i] = nf;
                self.rev[k][i] = nr;
            }
        }
    }

    /// Takes out the stop at `p` (O(n)); the piece tables wait for
    /// [`Sums::refresh`], the cost and the gains too.
    pub fn remove(&mut self, p: usize) -> Stop {
        let st = self.route.remove(p);
        self.nodes.remove(p);
        self.plug.remove(p);
        self.pos[st.ev as usize] = usize::MAX;
        self.suf.remove(p);
        self.exact = false;
        self.tables = false;
        self.relink(p, p);
        st
    }

    /// Puts `stop` with summary `node` at position `p` (O(n)); the piece
    /// tables wait for [`Sums::refresh`], the cost and the gains too.
    pub fn insert(&mut self, p: usize, stop: Stop, node: Summary) {
        self.route.insert(p, stop);
        self.nodes.insert(p, node);
        self.plug.insert(p, 0);
        self.suf.insert(p, node);
        self.exact = false;
        self.tables = false;
        self.relink(p, p + 1);
    }

    /// After the stops `lo..hi` changed (or, with `lo == hi`, the route was
    /// cut or grown at `lo`): positions, skeleton counts, km sums and
    /// prefixes from `lo` on, suffixes below `hi`. `suf` has its length.
    fn relink(&mut self, lo: usize, hi: usize) {
        let inst = self.inst;
        let n = self.route.len();
        let lo = lo.min(n);
        if self.skel.is_empty() {
            self.skel.push(0);
        }
        self.skel.truncate(lo + 1);
        self.kmf.truncate(lo.max(1));
        self.kmr.truncate(lo.max(1));
        if self.kmf.is_empty() {
            self.kmf.push(0.0);
            self.kmr.push(0.0);
        }
        for i in lo..n {
            let s = self.route[i];
            self.pos[s.ev as usize] = i;
            let skeleton = inst.windows[s.ev as usize].kind != Kind::Flexible;
            self.skel.push(self.skel[i] + usize::from(skeleton));
        }
        for i in self.kmf.len()..n {
            let (a, b) = (self.route[i - 1].loc as usize, self.route[i].loc as usize);
            self.kmf.push(self.kmf[i - 1] + inst.matrix.km(a, b));
            self.kmr.push(self.kmr[i - 1] + inst.matrix.km(b, a));
        }
        if self.pre.is_empty() {
            self.pre.push(Summary::start(inst));
        }
        self.pre.truncate(lo + 1);
        for i in lo..n {
            let next = self.cat(&self.pre[i], &self.nodes[i]);
            self.pre.push(next);
        }
        self.suf.resize(n + 1, Summary::end(inst));
        self.suf[n] = Summary::end(inst);
        for i in (0..hi.min(n)).rev() {
            self.suf[i] = self.cat(&self.nodes[i], &self.suf[i + 1]);
        }
    }

    /// Rebuilds the tables of power-of-two pieces (O(n log n)).
    fn build_tables(&mut self) {
        let inst = self.inst;
        let n = self.route.len();
        self.fwd.resize_with(1, Vec::new);
        self.rev.resize_with(1, Vec::new);
        self.fwd[0].clone_from(&self.nodes);
        self.rev[0].clone_from(&self.nodes);
        let mut half = 1;
        while 2 * half <= n {
            let k = self.fwd.len() - 1;
            let (f, r) = (&self.fwd[k], &self.rev[k]);
            let count = n + 1 - 2 * half;
            let nf: Vec<Summary> = (0..count)
                .map(|i| Summary::concat(inst, &f[i], &f[i + half]))
                .collect();
            let nr: Vec<Summary> = (0..count)
                .map(|i| Summary::concat(inst, &r[i + half], &r[i]))
                .collect();
            self.fwd.push(nf);
            self.rev.push(nr);
            half *= 2;
        }
        self.tables = true;
    }

    /// The instance.
    pub fn inst(&self) -> &'a Instance {
        self.inst
    }

    /// The route.
    pub fn route(&self) -> &[Stop] {
        &self.route
    }

    /// The route's exact cost (the evaluator's forward pass; call
    /// [`Sums::refresh`] first after a move or an edit).
    pub fn cost(&self) -> Cost {
        debug_assert!(self.exact, "Sums::cost before refresh");
        self.cost
    }

    /// The km driven over the stops `a..=b` (`a ≤ b`), in route order or
    /// backwards (O(1)).
    pub fn inner_km(&self, a: usize, b: usize, reversed: bool) -> f64 {
        if reversed {
            self.kmr[b] - self.kmr[a]
        } else {
            self.kmf[b] - self.kmf[a]
        }
    }

    /// The location before position `p` (`p` = 0: the start) … at `p`
    /// (`p` = n: the end): `loc(p)` with the start at −1 and the end at n.
    pub fn loc(&self, p: isize) -> usize {
        if p < 0 {
            self.inst.start_loc
        } else if p as usize >= self.len() {
            self.inst.end_loc
        } else {
            self.route[p as usize].loc as usize
        }
    }

    /// Number of stops.
    pub fn len(&self) -> usize {
        self.route.len()
    }

    /// True when the route has no stops.
    pub fn is_empty(&self) -> bool {
        self.route.is_empty()
    }

    /// The position of event `ev`.
    pub fn pos(&self, ev: usize) -> usize {
        self.pos[ev]
    }

    /// True when the stops `a..b` are all flexible.
    pub fn flexible(&self, a: usize, b: usize) -> bool {
        a <= b && b <= self.len() && self.skel[b] == self.skel[a]
    }

    /// Start ⊕ stops `0..i`.
    pub fn prefix(&self, i: usize) -> &Summary {
        &self.pre[i]
    }

    /// Stops `i..` ⊕ end.
    pub fn suffix(&self, i: usize) -> &Summary {
        &self.suf[i]
    }

    /// Summary of stop `i`.
    pub fn node(&self, i: usize) -> &Summary {
        &self.nodes[i]
    }

    /// The plugged seconds of stop `i` (0 unless it charges; of the
    /// schedule the stop's summary was made from).
    pub fn plug(&self, i: usize) -> Secs {
        self.plug[i]
    }

    /// The schedule of stop `i` (of the last [`Sums::refresh`]).
    pub fn visit(&self, i: usize) -> &Visit {
        debug_assert!(self.exact, "Sums::visit before refresh");
        &self.visits[i]
    }

    /// `a ⊕ b`.
    #[inline]
    pub fn cat(&self, a: &Summary, b: &Summary) -> Summary {
        Summary::concat(self.inst, a, b)
    }

    /// The summary of stops `a..b` (`None` when empty), in route order or
    /// reversed; at most ⌈log₂ n⌉ concatenations.
    pub fn seg(&self, a: usize, b: usize, reversed: bool) -> Option<Summary> {
        if a >= b {
            return None;
        }
        debug_assert!(self.tables, "Sums::seg before refresh");
        if b - a == 1 {
            return Some(self.nodes[a]);
        }
        let mut acc: Option<Summary> = None;
        let join = |acc: Option<Summary>, x: &Summary| match acc {
            None => *x,
            Some(s) => self.cat(&s, x),
        };
        if reversed {
            let mut hi = b;
            while hi > a {
                let k = (usize::BITS - 1 - (hi - a).leading_zeros()) as usize;
                let lo = hi - (1 << k);
                acc = Some(join(acc, &self.rev[k][lo]));
                hi = lo;
            }
        } else {
            let mut lo = a;
            while lo < b {
                let k = (usize::BITS - 1 - (b - lo).leading_zeros()) as usize;
                acc = Some(join(acc, &self.fwd[k][lo]));
                lo += 1 << k;
            }
        }
        acc
    }

    /// Concatenates the pieces in order (the `None`s are empty pieces).
    pub fn chain(&self, first: &Summary, rest: &[Option<Summary>]) -> Summary {
        rest.iter()
            .flatten()
            .fold(*first, |acc, x| self.cat(&acc, x))
    }
}
