//! Preprocessing before the model is built (DESIGN §6): the graph of nodes
//! and the drives between them, pruned to what the windows, the order of
//! fixed events and separators, and the range allow; bounds on every
//! arrival time and range; the drives that are forced.
//!
//! A node is the start, the end, or an (event, candidate, segment). The
//! time-fixed events (fixed events and separators) come in one forced order,
//! the skeleton (a fixed event cannot overlap a night, and both keep their
//! order); they cut the plan into segments, and every flexible event lies in
//! exactly one of them. A drive only joins nodes of the same segment (a
//! skeleton event closes its segment and opens the next). Laying the
//! segments out in the graph lets the LP see each gap between appointments
//! as a bin of limited time (BFD's bin packing, DESIGN §6), not only the
//! week's route.
//!
//! Everything here is a valid implication of docs/model.md: a drive is cut
//! only when no feasible plan uses it, a bound only when no feasible plan's
//! earliest schedule violates it. [`prune`](super::prune) repeats its round
//! until nothing changes.

use super::Restriction;
use crate::instance::{Instance, Kind, NEVER_AFTER, NEVER_BEFORE, Secs};

/// Range kept above the reserve on every arrival, km: HiGHS's feasibility
/// tolerance must never yield a plan that the evaluator finds short.
pub(crate) const RANGE_MARGIN_KM: f64 = 1e-4;

/// Rounds of the fixpoint at most (it usually settles in a few).
const MAX_ROUNDS: usize = 200;

/// Why a drive was ruled out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cut {
    /// Not a drive of the model (same event, another day, into the start, out of the end).
    Invalid,
    /// The order of fixed events, separators (or a repair's kept events).
    Order,
    /// No schedule makes it in time.
    Time,
    /// Too far for the range.
    Range,
    /// Another drive into or out of the same event is forced.
    Forced,
    /// Its other end was ruled out.
    Dead,
}

/// A node of the graph.
#[derive(Debug, Clone)]
pub(crate) struct Node {
    /// The event (`None` for the start and the end).
    pub ev: Option<usize>,
    /// The location.
    pub loc: usize,
    /// Walk one way when charging, seconds (0 without a charger).
    pub walk: Secs,
    /// Charging rate, km per second (0 without a charger).
    pub rate: f64,
    /// The segment the car arrives in (from 0).
    pub seg: usize,
    /// The segment the car leaves in (a skeleton event's next one).
    pub next_seg: usize,
}

impl Node {
    /// True when the car can charge here.
    pub fn can_charge(&self) -> bool {
        self.rate > 0.0
    }
}

/// A drive that survived the pruning.
#[derive(Debug, Clone)]
pub(crate) struct Arc {
    /// From node.
    pub from: usize,
    /// To node.
    pub to: usize,
    /// Road km.
    pub km: f64,
    /// Driving seconds.
    pub secs: Secs,
    /// Every feasible plan uses it.
    pub forced: bool,
}

/// The pruned graph with its bounds. Slots: events `0..n`, the end `n`.
#[derive(Debug, Clone)]
pub(crate) struct Prep {
    /// Number of events.
    pub n: usize,
    /// Per segment: the skeleton event that opens it (`None`: the start).
    pub opener: Vec<Option<usize>>,
    /// Per segment: the slot that closes it (a skeleton event, or `n` for the end).
    pub closer: Vec<usize>,
    /// Node 0 is the start, node `end` the end; dead nodes are kept but have no arcs.
    pub nodes: Vec<Node>,
    /// The end node.
    pub end: usize,
    /// The surviving nodes of each event.
    pub ev_nodes: Vec<Vec<usize>>,
    /// The surviving drives.
    pub arcs: Vec<Arc>,
    /// Arc index by `from * nodes.len() + to`.
    pub arc_of: Vec<Option<u32>>,
    /// Drives considered before pruning (between nodes of the same segment).
    pub pairs: usize,
    /// Earliest arrival per slot, seconds.
    pub alpha: Vec<Secs>,
    /// Latest arrival per slot, seconds.
    pub beta: Vec<Secs>,
    /// Earliest arrival per node, when it is the one visited.
    pub node_alpha: Vec<Secs>,
    /// Latest arrival per node, when it is the one visited.
    pub node_beta: Vec<Secs>,
    /// Latest begin of the stay per event (flexible), seconds.
    pub bmax: Vec<Secs>,
    /// Latest departure per event.
    pub gmax: Vec<Secs>,
    /// Longest walk per event among its surviving nodes.
    pub walk_max: Vec<Secs>,
    /// Lowest range on arrival per slot, km.
    pub klo: Vec<f64>,
    /// Highest range on arrival per slot, km.
    pub khi: Vec<f64>,
    /// `prec[i][j]`: event i comes before event j in every feasible plan.
    pub prec: Vec<Vec<bool>>,
    /// Shortest drive (through any locations) from a node of i to one of slot j, seconds.
    pub spe: Vec<Vec<Secs>>,
    /// Order variables are needed (zero-time cycles would otherwise be possible).
    pub positions: bool,
}

impl Prep {
    /// The arc from node `u` to node `v`, if it survived.
    pub fn arc(&self, u: usize, v: usize) -> Option<usize> {
        self.arc_of[u * self.nodes.len() + v].map(|a| a as usize)
    }

    /// True when some node can charge.
    pub fn any_charging(&self) -> bool {
        self.ev_nodes
            .iter()
            .flatten()
            .any(|&v| self.nodes[v].can_charge())
    }
}

/// The shortest stay at an event (the car is there at least this long).
pub(crate) fn stay_min(inst: &Instance, i: usize) -> Secs {
    inst.windows[i].dur.max(0)
}

/// True when a time is a real bound rather than "never".
pub(super) fn finite(t: Secs) -> bool {
    t > NEVER_BEFORE / 2 && t < NEVER_AFTER / 2
}

/// The fixpoint's state (shared with `prune` and `diagnose`).
pub(super) struct Work<'a> {
    pub inst: &'a Instance,
    pub n: usize,
    pub nodes: Vec<Node>,
    pub end: usize,
    pub alive: Vec<bool>,
    pub cut: Vec<Option<Cut>>,
    pub forced: Vec<bool>,
    /// Per slot (events, then the end).
    pub alpha: Vec<Secs>,
    pub beta: Vec<Secs>,
    pub gcap: Vec<Secs>,
    /// Per node.
    pub nalpha: Vec<Secs>,
    pub nbeta: Vec<Secs>,
    pub ngcap: Vec<Secs>,
    pub khi: Vec<f64>,
    pub klo: Vec<f64>,
    pub prec: Vec<Vec<bool>>,
    pub sp: Vec<Secs>,
    pub nloc: usize,
    pub chain: Vec<(usize, usize)>,
    pub opener: Vec<Option<usize>>,
    pub closer: Vec<usize>,
}

/// Runs the preprocessing; `Err` holds the diagnostics of an infeasible trip.
pub(crate) fn prepare(
    inst: &Instance,
    restrict: Option<&Restriction>,
) -> Result<Prep, Vec<String>> {
    let mut w = Work::new(inst, restrict)?;
    let mut rounds = 0;
    while w.round()? && rounds < MAX_ROUNDS {
        rounds += 1;
    }
    Ok(w.finish())
}

impl<'a> Work<'a> {
    /// The slot of a node: its event, or `n` for the end (and the start).
    pub fn slot(&self, u: usize) -> usize {
        self.nodes[u].ev.unwrap_or(self.n)
    }

    /// Shortest drive between the locations of two nodes.
    pub fn sp_nodes(&self, u: usize, v: usize) -> Secs {
        self.sp[self.nodes[u].loc * self.nloc + self.nodes[v].loc]
    }

    /// Alive nodes of event `i` (or of the end for `i == n`).
    pub fn nodes_of(&self, i: usize) -> Vec<usize> {
        (1..self.nodes.len())
            .filter(|&u| self.alive[u] && self.slot(u) == i)
            .collect()
    }

    /// True when the drive u → v is still possible.
    pub fn is_arc(&self, u: usize, v: usize) -> bool {
        self.cut[u * self.nodes.len() + v].is_none()
    }

    /// Driving seconds and km between two nodes.
    pub fn leg(&self, u: usize, v: usize) -> (Secs, f64) {
        let (a, b) = (self.nodes[u].loc, self.nodes[v].loc);
        (self.inst.matrix.secs(a, b), self.inst.matrix.km(a, b))
    }

    pub fn walk_max(&self, i: usize) -> Secs {
        self.nodes_of(i)
            .iter()
            .map(|&u| self.nodes[u].walk)
            .max()
            .unwrap_or(0)
    }

    /// Latest begin of a flexible event's stay.
    pub fn bmax(&self, i: usize, walk_max: Secs) -> Secs {
        let w = &self.inst.windows[i];
        w.close
            .min((self.beta[i] + walk_max).max(w.open))
            .min(self.gcap[i] - w.dur)
    }

    /// Earliest and latest departure from event `i`.
    pub fn departures(&self, i: usize) -> (Secs, Secs) {
        let w = &self.inst.windows[i];
        let walk = self.walk_max(i);
        match w.kind {
            Kind::Fixed => (w.open + w.dur, w.open + w.dur + walk),
            Kind::Flexible => (
                self.alpha[i].max(w.open) + w.dur,
                self.bmax(i, walk) + w.dur + walk,
            ),
            Kind::Separator => (w.depart, w.depart),
        }
    }

    /// Earliest departure from a node when it is the one visited (the start leaves at 0).
    pub fn node_dep_min(&self, u: usize) -> Secs {
        let Some(i) = self.nodes[u].ev else { return 0 };
        let w = &self.inst.windows[i];
        match w.kind {
            Kind::Fixed => w.open + w.dur,
            Kind::Flexible => self.nalpha[u].max(w.open) + w.dur,
            Kind::Separator => w.depart,
        }
    }

    /// Highest range when leaving a node.
    pub fn dep_hi(&self, u: usize) -> f64 {
        if u == 0 {
            self.inst.k0
        } else if self.nodes[u].can_charge() {
            self.inst.kmax
        } else {
            self.khi[u]
        }
    }

    /// Shortest drive from any node of event `i` (`None`: the start) to any of slot `j`.
    pub fn spe(&self, i: Option<usize>, j: usize) -> Secs {
        let from = i.map_or(vec![0], |i| self.nodes_of(i));
        let to = self.nodes_of(j);
        let mut best = NEVER_AFTER;
        for &u in &from {
            for &v in &to {
                best = best.min(self.sp_nodes(u, v));
            }
        }
        best
    }

    /// Rules out the drive u → v; true when it was still possible.
    pub fn set_cut(&mut self, u: usize, v: usize, why: Cut) -> bool {
        let k = u * self.nodes.len() + v;
        if self.cut[k].is_none() {
            self.cut[k] = Some(why);
            true
        } else {
            false
        }
    }

    /// Rules out a node and every drive into or out of it.
    pub fn kill(&mut self, u: usize) {
        self.alive[u] = false;
        for v in 0..self.nodes.len() {
            self.set_cut(u, v, Cut::Dead);
            self.set_cut(v, u, Cut::Dead);
        }
    }
}
