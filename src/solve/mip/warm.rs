//! Between plans and column vectors: the warm start (a route → the MIP point
//! of its earliest schedule) and the way back (a MIP solution → a route,
//! which the evaluator then schedules).

use super::model::{Model, min};
use super::prep::Prep;
use crate::eval::{Stop, Visit, simulate};
use crate::instance::Instance;

/// The MIP point of a feasible route's earliest schedule, or why it has none.
pub(crate) fn point(
    inst: &Instance,
    p: &Prep,
    m: &Model,
    route: &[Stop],
) -> Result<Vec<f64>, String> {
    let mut visits: Vec<Visit> = Vec::with_capacity(route.len() + 1);
    let cost = simulate(inst, route, &mut visits);
    if !cost.feasible() || route.len() != p.n {
        return Err("the plan is not feasible".into());
    }
    let mut x: Vec<f64> = m.cols.iter().map(|c| c.lo).collect();
    for j in m
        .idx
        .x
        .iter()
        .chain(m.idx.r.iter().flatten())
        .chain(m.idx.y.iter().flatten())
    {
        x[*j] = 0.0;
    }
    let mut prev = 0;
    let mut seg = 0;
    for (pos, (s, v)) in route.iter().zip(&visits).enumerate() {
        let (i, loc) = (s.ev as usize, s.loc as usize);
        let fits = |u: usize| {
            let node = &p.nodes[u];
            node.loc == loc && (node.seg == seg || node.next_seg != node.seg)
        };
        let Some(&u) = p.ev_nodes[i].iter().find(|&&u| fits(u)) else {
            return Err(format!(
                "{} is at a candidate or in a gap the preprocessing ruled out",
                inst.events[i].name
            ));
        };
        seg = p.nodes[u].next_seg;
        let Some(a) = p.arc(prev, u) else {
            return Err(format!(
                "the drive into {} was ruled out",
                inst.events[i].name
            ));
        };
        x[m.idx.x[a]] = 1.0;
        let charging = s.charge && p.nodes[u].can_charge();
        if let Some(r) = m.idx.r[u] {
            x[r] = if charging { 1.0 } else { 0.0 };
        }
        if let (Some(g), true) = (m.idx.g.get(u).copied().flatten(), charging) {
            x[g] = v.gain_km;
        }
        x[m.idx.a[i]] = min(v.arrive);
        if let Some(b) = m.idx.b[i] {
            x[b] = min(v.begin);
        }
        if let Some(y) = m.idx.y[i] {
            let by_arrival = v.arrive + v.walk_s >= inst.windows[i].open;
            x[y] = if by_arrival { 1.0 } else { 0.0 };
        }
        if let Some(k) = m.idx.k[i] {
            x[k] = v.range_km;
        }
        if let Some(c) = m.idx.c[i] {
            x[c] = v.gain_km;
        }
        if let Some(t) = m.idx.t[i] {
            x[t] = if charging { min(p.nodes[u].walk) } else { 0.0 };
        }
        if let Some(pc) = m.idx.p[i] {
            x[pc] = (pos + 1) as f64;
        }
        prev = u;
    }
    let Some(a) = p.arc(prev, p.end) else {
        return Err("the drive into the end was ruled out".into());
    };
    x[m.idx.x[a]] = 1.0;
    let end = visits.last().copied().unwrap_or_default();
    x[m.idx.a[p.n]] = min(end.arrive);
    if let Some(k) = m.idx.k[p.n] {
        x[k] = end.range_km;
    }
    Ok(x)
}

/// The route a MIP solution encodes, following the drives from the start.
pub(crate) fn route(inst: &Instance, p: &Prep, m: &Model, x: &[f64]) -> Option<Vec<Stop>> {
    let mut out = Vec::with_capacity(p.n);
    let mut u = 0;
    while out.len() <= p.n {
        let a = p
            .arcs
            .iter()
            .enumerate()
            .find(|(a, arc)| arc.from == u && x[m.idx.x[*a]] > 0.5)?
            .0;
        let v = p.arcs[a].to;
        if v == p.end {
            break;
        }
        let ev = p.nodes[v].ev?;
        let charge = m.idx.r[v].is_some_and(|r| x[r] > 0.5);
        out.push(Stop {
            ev: ev as u32,
            loc: p.nodes[v].loc as u32,
            charge,
        });
        u = v;
    }
    let mut seen = vec![false; p.n];
    for s in &out {
        seen[s.ev as usize] = true;
    }
    (out.len() == p.n && seen.iter().all(|&s| s) && inst.n() == p.n).then_some(out)
}
