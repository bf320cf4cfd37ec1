//! The rows of the MIP beyond the flow (docs/mip.md): the earliest
//! schedule (arrival after each drive with the tightest big-M, the stay's
//! begin as a max, windows, nights), the range and charging, the order of
//! events, and the valid inequalities that tighten the LP.

use super::model::{Lin, M_TOL, Model, Sense, Tag, depart, min, walk};
use super::prep::Prep;
use crate::instance::{Instance, Kind, Secs};

/// The car arrives after each drive; windows; the stay's begin.
pub(super) fn time_rows(m: &mut Model, inst: &Instance, p: &Prep, may_charge: &[bool]) {
    let n = p.n;
    for (a, arc) in p.arcs.iter().enumerate() {
        let j = p.nodes[arc.to].ev.unwrap_or(n);
        let (g, gmax) = match p.nodes[arc.from].ev {
            Some(i) => (depart(m, inst, p, i), p.gmax[i]),
            None => (Lin::default(), 0),
        };
        let big = min(gmax + arc.secs - p.alpha[j]);
        let lhs = Lin::default().col(m.idx.a[j], 1.0).plus(&g, -1.0);
        if arc.forced {
            m.row(lhs, Sense::Ge, min(arc.secs), Tag::Drive(a));
        } else if big > M_TOL {
            m.row(
                lhs.col(m.idx.x[a], -big),
                Sense::Ge,
                min(arc.secs) - big,
                Tag::Drive(a),
            );
        }
    }
    for i in 0..n {
        let win = inst.windows[i];
        let a = Lin::default().col(m.idx.a[i], 1.0);
        let t = walk(m, p, i);
        match win.kind {
            Kind::Fixed if may_charge[i] => {
                m.row(a.plus(&t, 1.0), Sense::Le, min(win.open), Tag::Window(i))
            }
            Kind::Separator if may_charge[i] => {
                m.row(
                    a.clone().plus(&t, 1.0),
                    Sense::Le,
                    min(win.close),
                    Tag::Window(i),
                );
                m.row(
                    a.plus(&t, 2.0),
                    Sense::Le,
                    min(win.depart - win.dur),
                    Tag::Night(i),
                );
            }
            Kind::Flexible => {
                let Some(b) = m.idx.b[i] else { continue };
                let slack = Lin::default().col(b, 1.0).plus(&a, -1.0).plus(&t, -1.0);
                m.row(slack.clone(), Sense::Ge, 0.0, Tag::Begin(i));
                if !may_charge[i] {
                    continue;
                }
                if win.open <= p.alpha[i] {
                    m.row(slack, Sense::Le, 0.0, Tag::BeginExact(i));
                } else if let Some(y) = m.idx.y[i] {
                    let m1 = min(win.open - p.alpha[i]);
                    let m2 = min(p.bmax[i] - win.open).max(0.0);
                    m.row(slack.col(y, m1), Sense::Le, m1, Tag::BeginExact(i));
                    m.row(
                        Lin::default().col(b, 1.0).col(y, -m2),
                        Sense::Le,
                        min(win.open),
                        Tag::Wait(i),
                    );
                } else {
                    m.row(
                        Lin::default().col(b, 1.0),
                        Sense::Le,
                        min(win.open),
                        Tag::Wait(i),
                    );
                }
            }
            _ => {}
        }
    }
}

/// Range on every arrival, gains and their caps.
pub(super) fn range_rows(m: &mut Model, inst: &Instance, p: &Prep, charging: bool) {
    let n = p.n;
    let f = inst.factor;
    let Some(k_end) = m.idx.k[n] else { return };
    let used = p
        .arcs
        .iter()
        .enumerate()
        .fold(Lin::default(), |l, (a, arc)| l.col(m.idx.x[a], f * arc.km));
    if !charging {
        m.row(used.col(k_end, 1.0), Sense::Eq, inst.k0, Tag::Energy);
        return;
    }
    let gained = (0..n).fold(Lin::default(), |l, i| l.opt(m.idx.c[i], -1.0));
    m.row(
        used.plus(&gained, 1.0).col(k_end, 1.0),
        Sense::Le,
        inst.k0,
        Tag::Energy,
    );
    for (a, arc) in p.arcs.iter().enumerate() {
        let j = p.nodes[arc.to].ev.unwrap_or(n);
        let Some(kj) = m.idx.k[j] else { continue };
        let (kdep, lo) = match p.nodes[arc.from].ev {
            Some(i) => (
                Lin::default().opt(m.idx.k[i], 1.0).opt(m.idx.c[i], 1.0),
                p.klo[i],
            ),
            None => (Lin::default().k(inst.k0), inst.k0),
        };
        let used = arc.km * f;
        let big = p.khi[j] - lo + used;
        let lhs = Lin::default().col(kj, 1.0).plus(&kdep, -1.0);
        if arc.forced {
            m.row(lhs, Sense::Le, -used, Tag::Range(a));
        } else if big > M_TOL {
            m.row(
                lhs.col(m.idx.x[a], big),
                Sense::Le,
                big - used,
                Tag::Range(a),
            );
        }
    }
    for i in 0..n {
        let Some(c) = m.idx.c[i] else { continue };
        let cmax = inst.kmax - p.klo[i];
        // Per node, the most it can gain: power × the longest it can be plugged in there.
        let cap = |v: usize| (p.nodes[v].rate * plugged_max(inst, p, v) as f64).min(cmax);
        let on = p.ev_nodes[i]
            .iter()
            .fold(Lin::default(), |l, &v| l.opt(m.idx.r[v], -cap(v)));
        m.row(on.col(c, 1.0), Sense::Le, 0.0, Tag::GainOn(i));
        if let Some(k) = m.idx.k[i] {
            m.row(
                Lin::default().col(c, 1.0).col(k, 1.0),
                Sense::Le,
                inst.kmax,
                Tag::GainCap(i),
            );
        }
        let plugged = depart(m, inst, p, i).col(m.idx.a[i], -1.0);
        let single = p.ev_nodes[i].len() == 1;
        if let Some(k) = m.idx.k[i] {
            curve_rows(m, inst, p, i, (c, k), &plugged, single);
        }
        for &v in &p.ev_nodes[i] {
            let Some(r) = m.idx.r[v] else { continue };
            let per_min = p.nodes[v].rate * 60.0;
            let lhs = Lin::default().col(c, 1.0).plus(&plugged, -per_min);
            if single {
                m.row(lhs, Sense::Le, 0.0, Tag::GainRate(v));
            } else {
                m.row(lhs.col(r, cmax), Sense::Le, cmax, Tag::GainRate(v));
            }
        }
    }
}

/// Tangent cuts of the charging curve (docs/mip.md, "Charging curves"):
/// with T(x) the seconds to charge from the event's lowest arrival range
/// `lo` to x, convex where the rate does not rise with the range, the true
/// gain c from arrival range k in t plugged seconds satisfies
/// T(k + c) − T(k) ≤ t. T lies above each tangent at q and below its secant
/// over [lo, hi], so every plan satisfies
/// T(q) + (k + c − q) / r(q) ≤ S(k) + t: a relaxation, valid for the bound.
fn curve_rows(
    m: &mut Model,
    inst: &Instance,
    p: &Prep,
    i: usize,
    (c, k): (usize, usize),
    plugged: &Lin,
    single: bool,
) {
    let (lo, hi) = (p.klo[i].max(0.0), p.khi[i].min(inst.kmax));
    let cmax = inst.kmax - p.klo[i];
    for &v in &p.ev_nodes[i] {
        let Some(r) = m.idx.r[v] else { continue };
        let Some(prof) = &inst.profile[p.nodes[v].loc] else {
            continue;
        };
        // Convex only where the rate never rises from `lo` on.
        let knots = prof.knots();
        let rising = knots
            .windows(2)
            .any(|w| w[1].0 > lo && w[1].1 > w[0].1 + 1e-15);
        let t_hi = prof.time_between(lo, hi);
        if rising || !t_hi.is_finite() || hi <= lo {
            continue;
        }
        let slope = t_hi / (hi - lo);
        let mut qs: Vec<f64> = knots.iter().map(|kn| kn.0).filter(|&q| q > lo).collect();
        let mids: Vec<f64> = std::iter::once(lo)
            .chain(qs.iter().copied())
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| (w[0] + w[1]) / 2.0)
            .collect();
        qs.extend(mids);
        qs.push(lo);
        for q in qs {
            let rq = prof.rate_at(q);
            let tq = prof.time_between(lo, q);
            if rq <= 1e-9 || !tq.is_finite() || q > inst.kmax {
                continue;
            }
            let rhs = q / rq - tq - slope * lo;
            let lhs = Lin::default()
                .col(c, 1.0 / rq)
                .col(k, 1.0 / rq - slope)
                .plus(plugged, -60.0);
            if single {
                m.row(lhs, Sense::Le, rhs, Tag::GainCurve(v));
            } else {
                let big = cmax / rq;
                m.row(lhs.col(r, big), Sense::Le, rhs + big, Tag::GainCurve(v));
            }
        }
    }
}

/// The longest the car can be plugged in at node v (arrival to departure),
/// seconds, when v is the node visited.
fn plugged_max(inst: &Instance, p: &Prep, v: usize) -> Secs {
    let Some(i) = p.nodes[v].ev else { return 0 };
    let (w, walk, arrive) = (&inst.windows[i], p.nodes[v].walk, p.node_alpha[v]);
    match w.kind {
        Kind::Fixed => w.open + w.dur + walk - arrive,
        Kind::Flexible => walk.max(w.open - arrive) + w.dur + walk,
        Kind::Separator => w.depart - arrive,
    }
    .max(0)
}

/// Valid inequalities that tighten the LP: each segment's closing arrival
/// comes after its opening departure plus the segment's drives, stays and
/// walks (the arrival chain summed along the segment: a bin of limited
/// time); the arrival lies in the bounds of the node visited; no drive back
/// and forth between two events.
pub(super) fn aggregate_rows(m: &mut Model, inst: &Instance, p: &Prep) {
    let nn = p.nodes.len();
    let flexible = |v: usize| {
        p.nodes[v]
            .ev
            .is_some_and(|i| inst.windows[i].kind == Kind::Flexible)
    };
    let mut into = vec![Lin::default(); nn];
    let mut segs: Vec<Lin> = p
        .closer
        .iter()
        .zip(&p.opener)
        .map(|(&c, o)| {
            let g = o.map_or(Lin::default(), |i| depart(m, inst, p, i));
            Lin::default().col(m.idx.a[c], 1.0).plus(&g, -1.0)
        })
        .collect();
    for (a, arc) in p.arcs.iter().enumerate() {
        let s = p.nodes[arc.to].seg;
        let stay = p.nodes[arc.to]
            .ev
            .filter(|_| flexible(arc.to))
            .map_or(0.0, |i| min(inst.windows[i].dur));
        segs[s] = std::mem::take(&mut segs[s]).col(m.idx.x[a], -min(arc.secs) - stay);
        into[arc.to] = std::mem::take(&mut into[arc.to]).col(m.idx.x[a], 1.0);
    }
    for (v, u) in p.nodes.iter().enumerate() {
        if let (Some(r), true) = (m.idx.r[v], flexible(v)) {
            segs[u.seg] = std::mem::take(&mut segs[u.seg]).col(r, -2.0 * min(u.walk));
        }
    }
    for (s, lin) in segs.into_iter().enumerate() {
        m.row(lin, Sense::Ge, 0.0, Tag::Clock(s));
    }
    for (i, nodes) in p.ev_nodes.iter().enumerate() {
        if nodes.len() < 2 {
            continue;
        }
        let a = Lin::default().col(m.idx.a[i], 1.0);
        let lo = nodes
            .iter()
            .fold(a.clone(), |l, &v| l.plus(&into[v], -min(p.node_alpha[v])));
        let hi = nodes
            .iter()
            .fold(a, |l, &v| l.plus(&into[v], -min(p.node_beta[v])));
        m.row(lo, Sense::Ge, 0.0, Tag::Coupling(i));
        m.row(hi, Sense::Le, 0.0, Tag::Coupling(i));
    }
    let mut between: std::collections::BTreeMap<(usize, usize), (Lin, bool, bool)> =
        Default::default();
    for (a, arc) in p.arcs.iter().enumerate() {
        if let (Some(i), Some(j)) = (p.nodes[arc.from].ev, p.nodes[arc.to].ev) {
            let e = between.entry((i.min(j), i.max(j))).or_default();
            e.0 = std::mem::take(&mut e.0).col(m.idx.x[a], 1.0);
            if i < j { e.1 = true } else { e.2 = true }
        }
    }
    for ((i, j), (lin, fwd, bwd)) in between {
        if fwd && bwd {
            m.row(lin, Sense::Le, 1.0, Tag::TwoCycle(i, j));
        }
    }
}

/// Event i before event j where every plan has it so; order variables
/// along the drives where zero-time cycles are possible.
pub(super) fn order_rows(m: &mut Model, inst: &Instance, p: &Prep) {
    let n = p.n;
    for i in 0..n {
        for j in 0..n {
            let direct = p.prec[i][j] && !(0..n).any(|k| p.prec[i][k] && p.prec[k][j]);
            if !direct {
                continue;
            }
            let lhs = Lin::default()
                .col(m.idx.a[j], 1.0)
                .plus(&depart(m, inst, p, i), -1.0);
            m.row(lhs, Sense::Ge, min(p.spe[i][j]), Tag::Order(i, j));
            if let (Some(pi), Some(pj)) = (m.idx.p[i], m.idx.p[j]) {
                m.row(
                    Lin::default().col(pj, 1.0).col(pi, -1.0),
                    Sense::Ge,
                    1.0,
                    Tag::Order(i, j),
                );
            }
        }
    }
    if !p.positions {
        return;
    }
    let big = n as f64;
    for (a, arc) in p.arcs.iter().enumerate() {
        if let (Some(i), Some(j)) = (p.nodes[arc.from].ev, p.nodes[arc.to].ev)
            && let (Some(pi), Some(pj)) = (m.idx.p[i], m.idx.p[j])
        {
            let lhs = Lin::default()
                .col(pj, 1.0)
                .col(pi, -1.0)
                .col(m.idx.x[a], -big);
            m.row(lhs, Sense::Ge, 1.0 - big, Tag::Position(a));
        }
    }
}
