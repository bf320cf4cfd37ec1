//! A route with summaries of every prefix, every suffix and every
//! power-of-two piece, forwards and reversed, so that the summary of any
//! contiguous piece, in either direction, is a concatenation of at most
//! ⌈log₂ n⌉ stored summaries (a move costs O(log n), independent of how far
//! it carries a stop).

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
            plug: Vec::new(),
            visits: Vec::new(),
        };
        s.replace(route);
        s
    }

    /// Replaces the route and rebuilds every summary.
    pub fn replace(&mut self, route: Vec<Stop>) {
        let inst = self.inst;
        self.route = route;
        self.cost = simulate(inst, &self.route, &mut self.visits);
        let n = self.route.len();
        self.nodes.clear();
        self.plug.clear();
        self.skel.clear();
        self.skel.push(0);
        for (i, (s, v)) in self.route.iter().zip(&self.visits).enumerate() {
            let plug = if s.charge { v.depart - v.arrive } else { 0 };
            self.plug.push(plug);
            let gain = inst.potential_gain(s.loc as usize, v.range_km, plug);
            self.nodes.push(Summary::stop(inst, s, gain));
            if let Some(p) = self.pos.get_mut(s.ev as usize) {
                *p = i;
            }
            let skeleton = inst.windows[s.ev as usize].kind != Kind::Flexible;
            self.skel.push(self.skel[i] + usize::from(skeleton));
        }
        self.pre.clear();
        self.pre.push(Summary::start(inst));
        for i in 0..n {
            let next = self.cat(&self.pre[i], &self.nodes[i]);
            self.pre.push(next);
        }
        self.suf.clear();
        self.suf.resize(n + 1, Summary::end(inst));
        for i in (0..n).rev() {
            self.suf[i] = self.cat(&self.nodes[i], &self.suf[i + 1]);
        }
        self.fwd.clear();
        self.rev.clear();
        self.fwd.push(self.nodes.clone());
        self.rev.push(self.nodes.clone());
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
    }

    /// The instance.
    pub fn inst(&self) -> &'a Instance {
        self.inst
    }

    /// The route.
    pub fn route(&self) -> &[Stop] {
        &self.route
    }

    /// The route's exact cost (the evaluator's forward pass).
    pub fn cost(&self) -> Cost {
        self.cost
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

    /// The plugged seconds of stop `i` (0 unless it charges).
    pub fn plug(&self, i: usize) -> Secs {
        self.plug[i]
    }

    /// The schedule of stop `i`.
    pub fn visit(&self, i: usize) -> &Visit {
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
