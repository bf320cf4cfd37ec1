//! The forward pass: one route in, its [`Cost`] (and optionally the times
//! of every stop) out.

use super::{Cost, KM_EPS, Stop, objective};
use crate::instance::{Instance, Kind, Secs};

/// The schedule at one stop, as the forward pass found it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Visit {
    /// The car arrives (at the station when charging).
    pub arrive: Secs,
    /// The driver's stay begins.
    pub begin: Secs,
    /// The driver's stay ends.
    pub end: Secs,
    /// The car leaves.
    pub depart: Secs,
    /// The drive into this stop, km.
    pub leg_km: f64,
    /// The drive into this stop, seconds.
    pub leg_s: Secs,
    /// Range on arrival, km (before any shortfall is clamped).
    pub range_km: f64,
    /// Range gained here, km.
    pub gain_km: f64,
    /// Seconds late here (time warp).
    pub late_s: Secs,
    /// Km below the reserve on arrival.
    pub short_km: f64,
    /// Walk between station and event, one way, seconds (0 unless charging).
    pub walk_s: Secs,
    /// Day number, from 1.
    pub day: u32,
}

/// Evaluates a route (all events, each once, in visit order).
#[inline]
pub fn evaluate(inst: &Instance, route: &[Stop]) -> Cost {
    run(inst, route, &mut |_, _| {})
}

/// Evaluates a route and records each stop's schedule into `out`
/// (`route.len()` stops, then the end as a last entry).
pub fn simulate(inst: &Instance, route: &[Stop], out: &mut Vec<Visit>) -> Cost {
    out.clear();
    run(inst, route, &mut |_, v| out.push(v))
}

/// The forward pass of docs/model.md; `record` sees each visit (the end last).
#[inline(always)]
fn run<F: FnMut(usize, Visit)>(inst: &Instance, route: &[Stop], record: &mut F) -> Cost {
    let mut pass = Pass::start(inst);
    for (i, s) in route.iter().enumerate() {
        let leg = pass.leg_to(inst, s.loc as usize);
        record(i, pass.step(inst, s, leg));
    }
    let (cost, end) = pass.finish(inst, pass.leg_to(inst, inst.end_loc));
    record(route.len(), end);
    cost
}

/// The state of the forward pass between two stops, with the totals so far.
/// The one implementation of the schedule rules: [`evaluate`] runs it from
/// the start, BFD's incremental evaluation (`solve::bfd::fast`) resumes it
/// from a cached state.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Pass {
    /// The car leaves the last stop (seconds since the start).
    pub t: Secs,
    /// Range on leaving the last stop, km.
    pub k: f64,
    /// The last stop's location.
    pub loc: usize,
    /// The current day's reference start (the last night's departure).
    pub reference: Secs,
    /// The last fixed event's and separator's rank seen (−1: none).
    pub last_fixed: i32,
    pub last_sep: i32,
    /// Day number, from 1.
    pub day: u32,
    /// Totals so far: km, day seconds, charges, lateness, shortfall, breaks
    /// (`end_range_km` and `objective` are set by [`Pass::finish`]).
    pub tot: Cost,
}

impl Pass {
    /// At the start: second 0, range k0, day 1.
    #[inline(always)]
    pub fn start(inst: &Instance) -> Pass {
        Pass {
            t: 0,
            k: inst.k0,
            loc: inst.start_loc,
            reference: 0,
            last_fixed: -1,
            last_sep: -1,
            day: 1,
            tot: Cost::default(),
        }
    }

    /// The leg from the last stop to `to`: km and seconds.
    #[inline(always)]
    pub fn leg_to(&self, inst: &Instance, to: usize) -> (f64, Secs) {
        (inst.matrix.km(self.loc, to), inst.matrix.secs(self.loc, to))
    }

    /// Drives `leg` to stop `s` and stays there; returns its schedule.
    #[inline(always)]
    pub fn step(&mut self, inst: &Instance, s: &Stop, leg: (f64, Secs)) -> Visit {
        let (leg_km, leg_s) = leg;
        let c = &mut self.tot;
        let loc = s.loc as usize;
        let w = &inst.windows[s.ev as usize];
        let a = self.t + leg_s;
        let (range_km, short) = drive(c, &mut self.k, leg_km * inst.factor, inst.kmin);
        c.distance_km += leg_km;
        let rate = inst.rate[loc];
        let charging = s.charge && rate > 0.0;
        if s.charge && !charging {
            c.breaks += 1;
        }
        let walk = if charging { inst.walk_s[loc] } else { 0 };
        let close = if w.kind == Kind::Separator {
            w.close.min(w.depart - w.dur - walk)
        } else {
            w.close
        };
        let mut b = (a + walk).max(w.open);
        let late = (b - close).max(0);
        if late > 0 {
            c.late_s += late;
            b = close;
        }
        let (e, g) = if w.kind == Kind::Separator {
            (w.depart - walk, w.depart)
        } else {
            (b + w.dur, b + w.dur + walk)
        };
        let gain = if charging {
            inst.gain(loc, self.k, g - a)
        } else {
            0.0
        };
        if charging {
            c.charges += 1;
            c.money += inst.session_cost(loc, gain);
        }
        if w.fixed_rank >= 0 {
            if w.fixed_rank < self.last_fixed {
                c.breaks += 1;
            }
            self.last_fixed = w.fixed_rank;
        }
        let visit = Visit {
            arrive: a,
            begin: b,
            end: e,
            depart: g,
            leg_km,
            leg_s,
            range_km,
            gain_km: gain,
            late_s: late,
            short_km: short,
            walk_s: walk,
            day: self.day,
        };
        if w.sep_rank >= 0 {
            if w.sep_rank < self.last_sep {
                c.breaks += 1;
            }
            self.last_sep = w.sep_rank;
            c.day_s += a - self.reference;
            self.reference = w.depart;
            self.day += 1;
        }
        self.k += gain;
        self.t = g;
        self.loc = loc;
        visit
    }

    /// Drives `leg` to the end: the cost of the whole route and the end's
    /// schedule. Leaves the pass as it was.
    #[inline(always)]
    pub fn finish(&self, inst: &Instance, leg: (f64, Secs)) -> (Cost, Visit) {
        let (leg_km, leg_s) = leg;
        let mut c = self.tot;
        let mut k = self.k;
        let a = self.t + leg_s;
        let (range_km, short) = drive(&mut c, &mut k, leg_km * inst.factor, inst.kmin);
        c.distance_km += leg_km;
        let late = (a - inst.end_latest).max(0);
        c.late_s += late;
        c.day_s += a.min(inst.end_latest) - self.reference;
        c.end_range_km = k;
        c.objective = objective(inst, &c);
        let end = Visit {
            arrive: a,
            begin: a,
            end: a,
            depart: a,
            leg_km,
            leg_s,
            range_km,
            gain_km: 0.0,
            late_s: late,
            short_km: short,
            walk_s: 0,
            day: self.day,
        };
        (c, end)
    }
}

/// Uses `used_km` of range on a leg: returns the range on arrival and the
/// shortfall below the reserve `kmin`, which is counted in `c` and clamped
/// away (the car is treated as arriving at the reserve).
#[inline(always)]
fn drive(c: &mut Cost, k: &mut f64, used_km: f64, kmin: f64) -> (f64, f64) {
    *k -= used_km;
    let range_km = *k;
    if *k < kmin - KM_EPS {
        let short = kmin - *k;
        c.short_km += short;
        *k = kmin;
        (range_km, short)
    } else {
        (range_km, 0.0)
    }
}
