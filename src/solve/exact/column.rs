//! One segment's route as a column of the master: its stops, and what the
//! master's rows and objective see of it. The schedule rules are those of
//! docs/model.md (earliest schedule); the gain of a charging stop is its
//! *potential*: the charger's rate (before any curve, an upper bound) times
//! the plugged time, at most `k_max − k_min`, which is never less than the
//! true gain of a plan that keeps the reserve. A route also carries its
//! *cap*: the range it leaves its closer with from a full battery at its
//! entry, each stop's potential gain capped at `k_max` — from its last
//! charging stop on, as if that stop filled the battery; `k_max` less what
//! it drives for a route that does not charge. It is an upper bound on the
//! range the route leaves with from any entry (the true range is monotone
//! in the entry range, which is at most `k_max`), which the master's cap
//! rows use.

use super::segments::{Segment, exit_of, latest_arrival};
use crate::eval::Stop;
use crate::instance::{Instance, Kind, Secs};

/// A segment route.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Column {
    /// The segment.
    pub seg: usize,
    /// The opener's exit it starts from.
    pub entry: usize,
    /// The closer's exit it ends at (`None` at the end).
    pub exit: Option<usize>,
    /// The flexible stops, then the closer's stop (not for the end).
    pub stops: Vec<Stop>,
    /// Road km.
    pub km: f64,
    /// Potential gain at the flexible stops, km.
    pub gain_pre: f64,
    /// Potential gain at the closer, km.
    pub gain_close: f64,
    /// Range on leaving the closer (the end: on arrival) from a full
    /// battery at the entry, potential gains capped at `k_max`; km.
    pub cap: f64,
    /// Its share of f without the charge term: distance, the day's time
    /// when it closes a day, ε per charge.
    pub cost: f64,
}

/// What tells two columns apart: segment, entry, stops.
pub(crate) type Key = (usize, usize, Vec<Stop>);

impl Column {
    /// Its [`Key`].
    pub fn key(&self) -> Key {
        (self.seg, self.entry, self.stops.clone())
    }
}

/// The result of one flexible stop: departure, km driven to it, potential gain.
#[inline]
pub(crate) fn flex_step(
    inst: &Instance,
    t: Secs,
    from: usize,
    ev: usize,
    loc: usize,
    charge: bool,
) -> Option<(Secs, f64, f64)> {
    let v = Visit::new(inst, from, (0, ev, loc), charge);
    v.at(inst, t).map(|(g, gain)| (g, v.km, gain))
}

/// A visit of flexible node `node` (event `ev`, without or with charging)
/// from one place, with what does not depend on the departure: what
/// [`flex_step`] computes, read from tables by the passes and the labelling.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Visit {
    pub node: usize,
    pub ev: usize,
    pub charge: bool,
    secs: Secs,
    /// The walk each way (0 without charging).
    walk: Secs,
    open: Secs,
    close: Secs,
    dur: Secs,
    rate: f64,
    /// Road km driven to it.
    pub km: f64,
}

impl Visit {
    /// Visiting `(node, ev, loc)` from `from`.
    #[inline]
    pub fn new(
        inst: &Instance,
        from: usize,
        (node, ev, loc): (usize, usize, usize),
        charge: bool,
    ) -> Visit {
        let w = &inst.windows[ev];
        Visit {
            node,
            ev,
            charge,
            secs: inst.matrix.secs(from, loc),
            walk: if charge { inst.walk_s[loc] } else { 0 },
            open: w.open,
            close: w.close,
            dur: w.dur,
            rate: inst.rate[loc],
            km: inst.matrix.km(from, loc),
        }
    }

    /// Leaving at `t`: the departure and the potential gain; `None` when late.
    #[inline]
    pub fn at(&self, inst: &Instance, t: Secs) -> Option<(Secs, f64)> {
        let a = t + self.secs;
        let b = (a + self.walk).max(self.open);
        if b > self.close {
            return None;
        }
        let g = b + self.dur + self.walk;
        let gain = if self.charge {
            potential_at(inst, self.rate, g - a)
        } else {
            0.0
        };
        Some((g, gain))
    }
}

/// The visits from `from` to the nodes of `seg` of an event other than
/// `skip`, without and (where the place has a charger) with charging, as
/// the segment's restrictions allow, node by node.
pub(crate) fn visits_from(
    inst: &Instance,
    seg: &Segment,
    from: usize,
    skip: Option<usize>,
) -> impl Iterator<Item = Visit> {
    seg.nodes
        .iter()
        .enumerate()
        .filter(move |&(_, &(e, _))| Some(e) != skip)
        .flat_map(move |(j, &(e, l))| {
            [false, true]
                .into_iter()
                .filter(move |&charge| {
                    !(charge && !inst.can_charge(l) || !seg.charge_ok(e, charge))
                })
                .map(move |charge| Visit::new(inst, from, (j, e, l), charge))
        })
}

/// The potential gain at `loc` over `secs` plugged seconds.
#[inline]
pub(crate) fn potential(inst: &Instance, loc: usize, secs: Secs) -> f64 {
    potential_at(inst, inst.rate[loc], secs)
}

/// The potential gain at a charger of `rate` over `secs` plugged seconds.
#[inline]
fn potential_at(inst: &Instance, rate: f64, secs: Secs) -> f64 {
    (rate * secs as f64).min(inst.kmax - inst.kmin).max(0.0)
}

/// Arriving at the closer: the arrival, km, potential gain; `None` when late.
#[inline]
pub(crate) fn close_step(
    inst: &Instance,
    closer: Option<usize>,
    t: Secs,
    from: usize,
    loc: usize,
    charge: bool,
) -> Option<(Secs, f64, f64)> {
    let a = t + inst.matrix.secs(from, loc);
    let km = inst.matrix.km(from, loc);
    let Some(ev) = closer else {
        return (a <= latest_arrival(inst, None)).then_some((a, km, 0.0));
    };
    let w = &inst.windows[ev];
    let walk = if charge { inst.walk_s[loc] } else { 0 };
    let (ok, g) = match w.kind {
        Kind::Separator => (a + walk <= w.close.min(w.depart - w.dur - walk), w.depart),
        _ => (a + walk <= w.open, w.open + w.dur + walk),
    };
    let gain = if charge {
        potential(inst, loc, g - a)
    } else {
        0.0
    };
    ok.then_some((a, km, gain))
}

/// The cap a route starts from at its entry: a full battery (no entry
/// range is more), so a route that does not charge ends at `k_max` less
/// what it drives.
#[inline]
pub(crate) fn entry_cap(inst: &Instance) -> f64 {
    inst.kmax
}

/// The cap after driving `km` and then (if `gain` > 0) charging `gain`
/// potential km: `min(b − factor·km + gain, k_max)`, from [`entry_cap`]
/// (a route's cap is this, at most `k_max`, at the closer).
/// Monotone and 1-Lipschitz in `b`, which pricing's dominance relies on.
#[inline]
pub(crate) fn cap_step(inst: &Instance, b: f64, km: f64, gain: f64) -> f64 {
    let b = b - inst.factor * km;
    if gain > 0.0 {
        (b + gain).min(inst.kmax)
    } else {
        b
    }
}

/// The share of f of a closing arrival at `a`: the day's time when the
/// closer ends a day.
#[inline]
pub(crate) fn time_cost(inst: &Instance, seg: &Segment, a: Secs) -> f64 {
    match seg.reference {
        Some(r) => inst.weights.time * ((a - r) as f64 / 60.0) / inst.norm.day_minutes,
        None => 0.0,
    }
}

/// The column of a segment route: `flex` are the flexible stops, `close`
/// the closer's stop (ignored at the end). `None` when infeasible in time or
/// when a stop does not belong (wrong kind, location not a candidate).
pub(crate) fn build(
    inst: &Instance,
    segs: &[Segment],
    s: usize,
    entry: usize,
    flex: &[Stop],
    close: Option<Stop>,
) -> Option<Column> {
    let seg = &segs[s];
    let x = seg.entries.get(entry)?;
    let (mut t, mut at) = (x.depart, x.loc);
    let w = &inst.weights;
    let (mut km, mut gain_pre, mut charges) = (0.0, 0.0, 0u32);
    let mut cap = entry_cap(inst);
    for st in flex {
        let (e, l) = (st.ev as usize, st.loc as usize);
        if inst.windows.get(e)?.kind != Kind::Flexible || !inst.events[e].cands.contains(&l) {
            return None;
        }
        let charge = st.charge && inst.can_charge(l);
        let (g, d, gain) = flex_step(inst, t, at, e, l, charge)?;
        km += d;
        gain_pre += gain;
        cap = cap_step(inst, cap, d, gain);
        charges += u32::from(charge);
        (t, at) = (g, l);
    }
    let (stop, exit, cl) = match seg.closer {
        None => (None, None, inst.end_loc),
        Some(ev) => {
            let c = close?;
            let l = c.loc as usize;
            if c.ev as usize != ev || !inst.events[ev].cands.contains(&l) {
                return None;
            }
            let charge = c.charge && inst.can_charge(l);
            let stop = Stop {
                ev: ev as u32,
                loc: l as u32,
                charge,
            };
            (Some(stop), Some(exit_of(inst, ev, l, charge)?), l)
        }
    };
    let charge = stop.is_some_and(|s| s.charge);
    let (a, d, gain_close) = close_step(inst, seg.closer, t, at, cl, charge)?;
    km += d;
    charges += u32::from(charge);
    let cap = cap_step(inst, cap, d, gain_close).min(inst.kmax);
    let cost = w.distance * km / inst.norm.distance_km
        + time_cost(inst, seg, a)
        + w.epsilon * f64::from(charges);
    let mut stops = flex.to_vec();
    for st in &mut stops {
        st.charge = st.charge && inst.can_charge(st.loc as usize);
    }
    stops.extend(stop);
    Some(Column {
        seg: s,
        entry,
        exit,
        stops,
        km,
        gain_pre,
        gain_close,
        cap,
        cost,
    })
}

/// A complete route cut into segment columns (the warm start's columns);
/// `None` when it does not follow the skeleton or misses a window.
pub(crate) fn split(inst: &Instance, segs: &[Segment], route: &[Stop]) -> Option<Vec<Column>> {
    let mut cols = Vec::with_capacity(segs.len());
    let mut entry = 0;
    let mut flex: Vec<Stop> = Vec::new();
    let mut it = route.iter();
    for s in 0..segs.len() {
        let close = match segs[s].closer {
            None => {
                flex.extend(it.by_ref());
                None
            }
            Some(ev) => loop {
                let st = *it.next()?;
                if inst.windows[st.ev as usize].kind == Kind::Flexible {
                    flex.push(st);
                } else if st.ev as usize == ev {
                    break Some(st);
                } else {
                    return None;
                }
            },
        };
        let col = build(inst, segs, s, entry, &flex, close)?;
        entry = col.exit.unwrap_or(0);
        cols.push(col);
        flex.clear();
    }
    Some(cols)
}

/// The route of one column per segment, in order.
pub(crate) fn join(cols: &[&Column]) -> Vec<Stop> {
    cols.iter().flat_map(|c| c.stops.iter().copied()).collect()
}

/// The column is a route of `seg` as branching restricted it: its nodes,
/// charge flags and closer stop are allowed there.
pub(crate) fn fits(seg: &Segment, c: &Column) -> bool {
    let flex = if seg.closer.is_some() {
        c.stops.len().saturating_sub(1)
    } else {
        c.stops.len()
    };
    let (head, tail) = c.stops.split_at(flex);
    head.iter().all(|st| {
        let (e, l) = (st.ev as usize, st.loc as usize);
        seg.nodes.contains(&(e, l)) && seg.charge_ok(e, st.charge)
    }) && tail
        .iter()
        .all(|st| seg.closer_locs.contains(&(st.loc as usize)) && seg.closer_ok(st.charge))
}
