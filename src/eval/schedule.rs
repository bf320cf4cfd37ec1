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
    let m = &inst.matrix;
    let (kmin, kmax, factor) = (inst.kmin, inst.kmax, inst.factor);
    let mut c = Cost::default();
    let mut t: Secs = 0;
    let mut prev = inst.start_loc;
    let mut k = inst.k0;
    let mut reference: Secs = 0;
    let mut day = 1u32;
    let mut last_fixed = -1i32;
    let mut last_sep = -1i32;
    for (i, s) in route.iter().enumerate() {
        let loc = s.loc as usize;
        let w = &inst.windows[s.ev as usize];
        let leg_km = m.km(prev, loc);
        let leg_s = m.secs(prev, loc);
        let a = t + leg_s;
        let (range_km, short) = drive(&mut c, &mut k, leg_km * factor, kmin);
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
            (kmax - k).min(rate * (g - a) as f64).max(0.0)
        } else {
            0.0
        };
        if charging {
            c.charges += 1;
        }
        if w.fixed_rank >= 0 {
            if w.fixed_rank < last_fixed {
                c.breaks += 1;
            }
            last_fixed = w.fixed_rank;
        }
        record(
            i,
            Visit {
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
                day,
            },
        );
        if w.sep_rank >= 0 {
            if w.sep_rank < last_sep {
                c.breaks += 1;
            }
            last_sep = w.sep_rank;
            c.day_s += a - reference;
            reference = w.depart;
            day += 1;
        }
        k += gain;
        t = g;
        prev = loc;
    }
    let leg_km = m.km(prev, inst.end_loc);
    let leg_s = m.secs(prev, inst.end_loc);
    let a = t + leg_s;
    let (range_km, short) = drive(&mut c, &mut k, leg_km * factor, kmin);
    c.distance_km += leg_km;
    let late = (a - inst.end_latest).max(0);
    c.late_s += late;
    c.day_s += a.min(inst.end_latest) - reference;
    c.end_range_km = k;
    record(
        route.len(),
        Visit {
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
            day,
        },
    );
    c.objective = objective(inst, c.distance_km, c.day_s, c.end_range_km, c.charges);
    c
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
