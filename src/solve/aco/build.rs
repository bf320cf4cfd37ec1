//! The ants' graph and the construction of one ant's visit order.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{AcoParams, ETA_FLOOR};
use crate::eval::Stop;
use crate::instance::{Instance, Kind, Secs};

/// Nodes of the ants' graph: 0 is the start, then every (event, candidate).
#[derive(Debug, Clone)]
pub struct Graph {
    /// Number of nodes.
    pub nodes: usize,
    /// First node of each event's candidates.
    first: Vec<usize>,
    /// Candidate locations of each event.
    cands: Vec<Vec<usize>>,
}

impl Graph {
    /// The graph of an instance.
    pub fn new(inst: &Instance) -> Graph {
        let mut first = Vec::with_capacity(inst.n());
        let mut next = 1;
        for e in &inst.events {
            first.push(next);
            next += e.cands.len();
        }
        Graph {
            nodes: next,
            first,
            cands: inst.events.iter().map(|e| e.cands.clone()).collect(),
        }
    }

    /// The node of a stop.
    pub fn node_of(&self, s: &Stop) -> usize {
        let ev = s.ev as usize;
        let k = self.cands[ev]
            .iter()
            .position(|&c| c == s.loc as usize)
            .unwrap_or(0);
        self.first[ev] + k
    }
}

/// One option of a construction step.
#[derive(Debug, Clone, Copy)]
struct Step {
    weight: f64,
    cost: f64,
    ev: usize,
    k: usize,
}

/// An ant with its reusable buffers.
#[derive(Debug)]
pub struct Ant<'a> {
    inst: &'a Instance,
    graph: &'a Graph,
    flexible: Vec<usize>,
    visited: Vec<bool>,
    options: Vec<Step>,
}

impl<'a> Ant<'a> {
    /// An ant for this instance and graph.
    pub fn new(inst: &'a Instance, graph: &'a Graph) -> Ant<'a> {
        let flexible = (0..inst.n())
            .filter(|&e| inst.windows[e].kind == Kind::Flexible)
            .collect();
        Ant {
            inst,
            graph,
            flexible,
            visited: vec![false; inst.n()],
            options: Vec::new(),
        }
    }

    /// τ^α · η^β with the common exponents computed without `powf`.
    fn weight(p: &AcoParams, tau: f64, step_cost: f64) -> f64 {
        let eta = 1.0 / (step_cost + ETA_FLOOR);
        let a = if p.alpha == 1.0 {
            tau
        } else {
            tau.powf(p.alpha)
        };
        let b = if p.beta == 2.0 {
            eta * eta
        } else if p.beta == 1.0 {
            eta
        } else {
            eta.powf(p.beta)
        };
        a * b
    }

    /// Builds one visit order (no charging).
    pub fn walk(&mut self, tau: &[f64], p: &AcoParams, rng: &mut ChaCha8Rng) -> Vec<Stop> {
        let inst = self.inst;
        let w = &inst.weights;
        let (per_km, per_s) = (
            w.distance / inst.norm.distance_km,
            w.time / 60.0 / inst.norm.day_minutes,
        );
        self.visited.iter_mut().for_each(|v| *v = false);
        let mut route = Vec::with_capacity(inst.n());
        let (mut t, mut cur, mut node, mut sk): (Secs, usize, usize, usize) =
            (0, inst.start_loc, 0, 0);
        while route.len() < inst.n() {
            self.options.clear();
            let next = inst.skeleton.get(sk).copied();
            // Latest time to leave a location so that the next skeleton event is on time.
            let deadline = |loc: usize| -> Secs {
                next.map_or(Secs::MAX, |e| {
                    let close = inst.windows[e].close;
                    inst.events[e]
                        .cands
                        .iter()
                        .map(|&c| close - inst.matrix.secs(loc, c))
                        .max()
                        .unwrap_or(close)
                })
            };
            let row = node * self.graph.nodes;
            for &e in &self.flexible {
                if self.visited[e] {
                    continue;
                }
                let win = &inst.windows[e];
                for (k, &loc) in inst.events[e].cands.iter().enumerate() {
                    let begin = (t + inst.matrix.secs(cur, loc)).max(win.open);
                    if begin > win.close || begin + win.dur > deadline(loc) {
                        continue;
                    }
                    let cost = per_km * inst.matrix.km(cur, loc) + per_s * (begin - t) as f64;
                    let tau_here = tau[row + self.graph.node_of(&Stop::new(e, loc))];
                    self.options.push(Step {
                        weight: Self::weight(p, tau_here, cost),
                        cost,
                        ev: e,
                        k,
                    });
                }
            }
            if p.candidates > 0 && self.options.len() > p.candidates {
                // The candidate list: the k cheapest steps (ties by event).
                self.options
                    .select_nth_unstable_by(p.candidates - 1, |a, b| {
                        a.cost
                            .total_cmp(&b.cost)
                            .then((a.ev, a.k).cmp(&(b.ev, b.k)))
                    });
                self.options.truncate(p.candidates);
            }
            if let Some(e) = next {
                self.push_all(e, tau, row, p, t, cur);
            } else if self.options.is_empty() {
                // Only late flexible events are left.
                for i in 0..self.flexible.len() {
                    let e = self.flexible[i];
                    if !self.visited[e] {
                        self.push_all(e, tau, row, p, t, cur);
                    }
                }
            }
            let Some(step) = self.draw(rng) else { break };
            let (e, loc) = (step.ev, inst.events[step.ev].cands[step.k]);
            let win = &inst.windows[e];
            let arrive = t + inst.matrix.secs(cur, loc);
            t = match win.kind {
                Kind::Separator => win.depart,
                _ => arrive.max(win.open) + win.dur,
            };
            if win.kind != Kind::Flexible {
                sk += 1;
            }
            self.visited[e] = true;
            let stop = Stop::new(e, loc);
            node = self.graph.node_of(&stop);
            cur = loc;
            route.push(stop);
        }
        route
    }

    /// Adds every candidate of event `e` as an option, on time or not.
    fn push_all(&mut self, e: usize, tau: &[f64], row: usize, p: &AcoParams, t: Secs, cur: usize) {
        let inst = self.inst;
        let w = &inst.weights;
        let win = &inst.windows[e];
        for (k, &loc) in inst.events[e].cands.iter().enumerate() {
            let begin = (t + inst.matrix.secs(cur, loc)).max(win.open);
            let cost = w.distance * inst.matrix.km(cur, loc) / inst.norm.distance_km
                + w.time * ((begin - t) as f64 / 60.0) / inst.norm.day_minutes;
            let tau_here = tau[row + self.graph.node_of(&Stop::new(e, loc))];
            self.options.push(Step {
                weight: Self::weight(p, tau_here, cost),
                cost,
                ev: e,
                k,
            });
        }
    }

    /// Draws an option with probability ∝ its weight (Ant System's rule).
    fn draw(&self, rng: &mut ChaCha8Rng) -> Option<Step> {
        let total: f64 = self.options.iter().map(|s| s.weight).sum();
        if !(total > 0.0 && total.is_finite()) {
            return self.options.first().copied();
        }
        let mut x = rng.random::<f64>() * total;
        for s in &self.options {
            if x < s.weight {
                return Some(*s);
            }
            x -= s.weight;
        }
        self.options.last().copied()
    }
}
