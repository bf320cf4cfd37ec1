//! The MIP as columns and rows (docs/mip.md has the formulation): built
//! from the pruned graph, with the tightest big-M per drive from the
//! preprocessed bounds. Times are minutes since `start.at`, ranges km.
//!
//! The rows are kept here (not only inside HiGHS) so that a plan can be
//! checked against the model ([`Model::violations`]) and an IIS can be
//! named in the user's terms ([`Tag`]).

use super::prep::Prep;
use super::rows;
use crate::instance::{Instance, Kind, Secs};

/// Row sense.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sense {
    /// ≤ rhs.
    Le,
    /// ≥ rhs.
    Ge,
    /// = rhs.
    Eq,
}

/// What a row means (for the IIS and for [`Model::violations`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Tag {
    /// One drive into the event.
    FlowIn(usize),
    /// One drive out of the event.
    FlowOut(usize),
    /// A candidate entered is left.
    Conserve(usize),
    /// One drive out of the start.
    StartOut,
    /// One drive into the end.
    EndIn,
    /// Charge only at the candidate visited.
    ChargeAt(usize),
    /// Arrival after the drive (arc).
    Drive(usize),
    /// Range after the drive (arc).
    Range(usize),
    /// The event's latest start (with the walk).
    Window(usize),
    /// A separator's minimum night (with both walks).
    Night(usize),
    /// A flexible stay begins after the arrival and the walk.
    Begin(usize),
    /// ... and no later than that, unless its window opens later.
    BeginExact(usize),
    /// ... or than its window's opening.
    Wait(usize),
    /// Range at the end = start − used + gained (aggregate).
    Energy,
    /// Gain only where charging.
    GainOn(usize),
    /// Gain up to a full battery.
    GainCap(usize),
    /// Gain up to power × plugged time (node).
    GainRate(usize),
    /// Gain within a tangent cut of the charging curve (node).
    GainCurve(usize),
    /// A node's own gain only when it charges (node; with prices).
    GainNode(usize),
    /// The event's gain is the sum of its nodes' (event; with prices).
    GainSplit(usize),
    /// Not this route with these charge flags again (its true gain is lower; docs/mip.md).
    NoGood,
    /// Order variables along a drive (arc).
    Position(usize),
    /// A segment's closing arrival covers its drives, stays and walks (segment).
    Clock(usize),
    /// The arrival lies in the bounds of the node visited (event).
    Coupling(usize),
    /// The walk of an event is the walk of the node it charges at (event).
    Walk(usize),
    /// Not both ways between two events.
    TwoCycle(usize, usize),
    /// A set of events is entered (or left) at least once.
    Subtour,
    /// Event i before event j.
    Order(usize, usize),
}

/// One row: Σ coef·col (sense) rhs.
#[derive(Debug, Clone)]
pub(crate) struct Row {
    pub terms: Vec<(usize, f64)>,
    pub sense: Sense,
    pub rhs: f64,
    pub tag: Tag,
}

/// One column.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Col {
    pub lo: f64,
    pub hi: f64,
    pub integer: bool,
    pub cost: f64,
}

/// Column indices by meaning. Slots: events `0..n`, the end `n`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Cols {
    /// Per arc: the drive is used.
    pub x: Vec<usize>,
    /// Per node: charge here.
    pub r: Vec<Option<usize>>,
    /// Per slot: arrival, minutes.
    pub a: Vec<usize>,
    /// Per flexible event: the stay begins, minutes.
    pub b: Vec<Option<usize>>,
    /// Per flexible event that may charge and wait: the arrival (not the window) sets the begin.
    pub y: Vec<Option<usize>>,
    /// Per slot: range on arrival, km (events only when some node charges).
    pub k: Vec<Option<usize>>,
    /// Per event that may charge: range gained, km.
    pub c: Vec<Option<usize>>,
    /// Per event: position in the route (only when zero-time cycles are possible).
    pub p: Vec<Option<usize>>,
    /// Per event that may charge at several nodes: the walk one way, minutes.
    pub t: Vec<Option<usize>>,
    /// Per node: range gained there, km (only where an event's charging
    /// nodes differ in price; `money`).
    pub g: Vec<Option<usize>>,
}

/// The built model.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    pub cols: Vec<Col>,
    pub idx: Cols,
    pub rows: Vec<Row>,
    /// Constant of f not carried by any column.
    pub offset: f64,
}

/// A linear expression over columns, with a constant.
#[derive(Debug, Clone, Default)]
pub(super) struct Lin {
    pub(super) t: Vec<(usize, f64)>,
    pub(super) c: f64,
}

impl Lin {
    pub(super) fn col(mut self, j: usize, a: f64) -> Lin {
        self.t.push((j, a));
        self
    }
    pub(super) fn opt(self, j: Option<usize>, a: f64) -> Lin {
        match j {
            Some(j) => self.col(j, a),
            None => self,
        }
    }
    pub(super) fn plus(mut self, other: &Lin, a: f64) -> Lin {
        self.t.extend(other.t.iter().map(|&(j, b)| (j, a * b)));
        self.c += a * other.c;
        self
    }
    pub(super) fn k(mut self, c: f64) -> Lin {
        self.c += c;
        self
    }
}

/// Seconds to the model's minutes.
pub(crate) fn min(s: Secs) -> f64 {
    s as f64 / 60.0
}

/// Below this a big-M is no constraint at all.
pub(super) const M_TOL: f64 = 1e-9;

impl Model {
    pub(super) fn add_col(&mut self, lo: f64, hi: f64, integer: bool, cost: f64) -> usize {
        self.cols.push(Col {
            lo,
            hi: hi.max(lo),
            integer,
            cost,
        });
        self.cols.len() - 1
    }

    pub(super) fn row(&mut self, lin: Lin, sense: Sense, rhs: f64, tag: Tag) {
        let mut terms: Vec<(usize, f64)> = Vec::with_capacity(lin.t.len());
        for (j, a) in lin.t {
            match terms.iter_mut().find(|(k, _)| *k == j) {
                Some(t) => t.1 += a,
                None => terms.push((j, a)),
            }
        }
        terms.retain(|t| t.1 != 0.0);
        self.rows.push(Row {
            terms,
            sense,
            rhs: rhs - lin.c,
            tag,
        });
    }

    /// Number of integer columns.
    pub fn binaries(&self) -> usize {
        self.cols.iter().filter(|c| c.integer).count()
    }

    /// f at a column vector.
    pub fn objective(&self, x: &[f64]) -> f64 {
        self.offset
            + self
                .cols
                .iter()
                .zip(x)
                .map(|(c, v)| c.cost * v)
                .sum::<f64>()
    }

    /// The rows and bounds a column vector violates by more than `tol`.
    pub fn violations(&self, x: &[f64], tol: f64) -> Vec<String> {
        let mut out = Vec::new();
        for (j, (c, &v)) in self.cols.iter().zip(x).enumerate() {
            if v < c.lo - tol || v > c.hi + tol {
                out.push(format!("column {j} = {v} outside [{}, {}]", c.lo, c.hi));
            }
        }
        for r in &self.rows {
            let lhs: f64 = r.terms.iter().map(|&(j, a)| a * x[j]).sum();
            let bad = match r.sense {
                Sense::Le => lhs > r.rhs + tol,
                Sense::Ge => lhs < r.rhs - tol,
                Sense::Eq => (lhs - r.rhs).abs() > tol,
            };
            if bad {
                out.push(format!("{:?}: {lhs} {:?} {}", r.tag, r.sense, r.rhs));
            }
        }
        out
    }
}

/// Builds the model of docs/mip.md on the pruned graph.
pub(crate) fn build(inst: &Instance, p: &Prep) -> Model {
    let n = p.n;
    let w = &inst.weights;
    let span = inst.kmax - inst.kmin;
    let charging = p.any_charging();
    let mut m = Model {
        cols: Vec::new(),
        idx: Cols::default(),
        rows: Vec::new(),
        offset: w.charge * inst.kmax / span,
    };
    let mut idx = Cols::default();
    for a in &p.arcs {
        let lo = if a.forced { 1.0 } else { 0.0 };
        idx.x
            .push(m.add_col(lo, 1.0, true, w.distance * a.km / inst.norm.distance_km));
    }
    idx.r = p
        .nodes
        .iter()
        .map(|u| (u.ev.is_some() && u.can_charge()).then(|| m.add_col(0.0, 1.0, true, w.epsilon)))
        .collect();
    let per_min = w.time / inst.norm.day_minutes;
    for i in 0..=n {
        let closes = i == n || inst.windows[i].kind == Kind::Separator;
        idx.a.push(m.add_col(
            min(p.alpha[i]),
            min(p.beta[i]),
            false,
            if closes { per_min } else { 0.0 },
        ));
        if i < n && inst.windows[i].kind == Kind::Separator {
            m.offset -= per_min * min(inst.windows[i].depart);
        }
    }
    let may_charge: Vec<bool> = (0..n)
        .map(|i| p.ev_nodes[i].iter().any(|&v| p.nodes[v].can_charge()))
        .collect();
    for i in 0..n {
        let win = &inst.windows[i];
        let flex = win.kind == Kind::Flexible;
        idx.b.push(
            flex.then(|| m.add_col(min(win.open.max(p.alpha[i])), min(p.bmax[i]), false, 0.0)),
        );
        let waits =
            flex && may_charge[i] && win.open > p.alpha[i] && win.open < p.beta[i] + p.walk_max[i];
        idx.y.push(waits.then(|| m.add_col(0.0, 1.0, true, 0.0)));
    }
    for i in 0..=n {
        let cost = if i == n { -w.charge / span } else { 0.0 };
        idx.k
            .push((i == n || charging).then(|| m.add_col(p.klo[i], p.khi[i], false, cost)));
    }
    idx.c = (0..n)
        .map(|i| may_charge[i].then(|| m.add_col(0.0, inst.kmax - p.klo[i], false, 0.0)))
        .collect();
    idx.p = (0..n)
        .map(|_| p.positions.then(|| m.add_col(1.0, n as f64, false, 0.0)))
        .collect();
    let walkers = |i: usize| {
        p.ev_nodes[i]
            .iter()
            .filter(|&&v| idx.r[v].is_some())
            .count()
    };
    idx.t = (0..n)
        .map(|i| (walkers(i) > 1).then(|| m.add_col(0.0, min(p.walk_max[i]), false, 0.0)))
        .collect();
    m.idx = idx;
    for i in 0..n {
        if let Some(t) = m.idx.t[i] {
            let sum = walk_sum(&m, p, i);
            m.row(
                Lin::default().col(t, 1.0).plus(&sum, -1.0),
                Sense::Eq,
                0.0,
                Tag::Walk(i),
            );
        }
    }
    flow_rows(&mut m, p);
    rows::time_rows(&mut m, inst, p, &may_charge);
    rows::range_rows(&mut m, inst, p, charging);
    rows::order_rows(&mut m, inst, p);
    rows::aggregate_rows(&mut m, inst, p);
    super::money::add(&mut m, inst, p);
    m
}

/// Walking time of event i, minutes: Σ walk·r over its nodes.
pub(super) fn walk(m: &Model, p: &Prep, i: usize) -> Lin {
    match m.idx.t[i] {
        Some(t) => Lin::default().col(t, 1.0),
        None => walk_sum(m, p, i),
    }
}

/// Σ walk·r over the nodes of event i, minutes.
fn walk_sum(m: &Model, p: &Prep, i: usize) -> Lin {
    p.ev_nodes[i].iter().fold(Lin::default(), |l, &v| {
        l.opt(m.idx.r[v], min(p.nodes[v].walk))
    })
}

/// The car leaves event i (minutes).
pub(super) fn depart(m: &Model, inst: &Instance, p: &Prep, i: usize) -> Lin {
    let win = &inst.windows[i];
    match win.kind {
        Kind::Fixed => walk(m, p, i).k(min(win.open + win.dur)),
        Kind::Flexible => walk(m, p, i).opt(m.idx.b[i], 1.0).k(min(win.dur)),
        Kind::Separator => Lin::default().k(min(win.depart)),
    }
}

fn flow_rows(m: &mut Model, p: &Prep) {
    let nn = p.nodes.len();
    let mut into = vec![Lin::default(); nn];
    let mut out = vec![Lin::default(); nn];
    for (a, arc) in p.arcs.iter().enumerate() {
        into[arc.to] = std::mem::take(&mut into[arc.to]).col(m.idx.x[a], 1.0);
        out[arc.from] = std::mem::take(&mut out[arc.from]).col(m.idx.x[a], 1.0);
    }
    m.row(out[0].clone(), Sense::Eq, 1.0, Tag::StartOut);
    m.row(into[p.end].clone(), Sense::Eq, 1.0, Tag::EndIn);
    for (i, nodes) in p.ev_nodes.iter().enumerate() {
        let sum = |side: &Vec<Lin>| {
            nodes
                .iter()
                .fold(Lin::default(), |l, &v| l.plus(&side[v], 1.0))
        };
        m.row(sum(&into), Sense::Eq, 1.0, Tag::FlowIn(i));
        m.row(sum(&out), Sense::Eq, 1.0, Tag::FlowOut(i));
        if nodes.len() > 1 {
            for &v in nodes {
                m.row(
                    into[v].clone().plus(&out[v], -1.0),
                    Sense::Eq,
                    0.0,
                    Tag::Conserve(v),
                );
                if let Some(r) = m.idx.r[v] {
                    m.row(
                        Lin::default().col(r, 1.0).plus(&into[v], -1.0),
                        Sense::Le,
                        0.0,
                        Tag::ChargeAt(v),
                    );
                }
            }
        }
    }
}
