//! Why a trip cannot be planned, in the user's terms: simple necessary
//! conditions checked before (or after) any solver, each naming the events
//! and the constraint.
//!
//! - a fixed event or night that cannot be reached in time even straight
//!   from the previous time-fixed event;
//! - a flexible event whose window fits in no day;
//! - a leg longer than a full battery allows;
//! - range short somewhere even when the car charges at every stop it can.

use super::bfd::bfd_route;
use crate::eval::{KM_EPS, Visit, simulate};
use crate::instance::{Instance, Kind, NEVER_AFTER, NEVER_BEFORE, Secs};

fn when(inst: &Instance, s: Secs) -> String {
    inst.at(s).format("%a %H:%M").to_string()
}

fn minutes(s: Secs) -> i64 {
    (s as f64 / 60.0).ceil() as i64
}

/// Every reason found why no feasible plan exists (empty when none is found;
/// that does not prove the trip feasible).
pub fn diagnose(inst: &Instance) -> Vec<String> {
    let mut out = Vec::new();
    reachability(inst, &mut out);
    windows(inst, &mut out);
    legs(inst, &mut out);
    if out.is_empty() {
        charging_everywhere(inst, &mut out);
    }
    out
}

/// True when the quick checks of time (a time-fixed event out of reach of
/// the one before, a flexible event that fits no day) prove that no feasible
/// plan exists. (The range check of [`diagnose`] is left out: on the
/// largest trips it costs seconds.)
pub fn proven_late(inst: &Instance) -> bool {
    let mut out = Vec::new();
    reachability(inst, &mut out);
    windows(inst, &mut out);
    !out.is_empty()
}

/// The shortest drive between any candidate of `a` and any of `b` (locations).
fn fastest(inst: &Instance, from: &[usize], to: &[usize]) -> (Secs, f64) {
    let mut best = (Secs::MAX, f64::INFINITY);
    for &a in from {
        for &b in to {
            best.0 = best.0.min(inst.matrix.secs(a, b));
            best.1 = best.1.min(inst.matrix.km(a, b));
        }
    }
    best
}

/// Straight from one time-fixed event to the next: can the driver be on time?
fn reachability(inst: &Instance, out: &mut Vec<String>) {
    let mut from_name = inst.locs[inst.start_loc].name.clone();
    let mut from_locs = vec![inst.start_loc];
    let mut leave: Secs = 0;
    for &i in &inst.skeleton {
        let w = &inst.windows[i];
        let ev = &inst.events[i];
        let (drive, _) = fastest(inst, &from_locs, &ev.cands);
        let arrive = leave + drive;
        let due = w.close;
        if arrive > due {
            let what = if w.kind == Kind::Fixed {
                "starts"
            } else {
                "must be reached by"
            };
            out.push(format!(
                "arrives {} min late at {} ({} {}): leaving {} at {}, the drive takes {} min",
                minutes(arrive - due),
                ev.name,
                what,
                when(inst, due),
                from_name,
                when(inst, leave),
                minutes(drive)
            ));
        }
        leave = match w.kind {
            Kind::Separator => w.depart,
            _ => w.open.max(arrive.min(due)) + w.dur,
        };
        from_name = ev.name.clone();
        from_locs = ev.cands.clone();
    }
    if inst.end_latest < NEVER_AFTER {
        let (drive, _) = fastest(inst, &from_locs, &[inst.end_loc]);
        if leave + drive > inst.end_latest {
            out.push(format!(
                "arrives {} min late at the end ({}): leaving {} at {}, the drive takes {} min",
                minutes(leave + drive - inst.end_latest),
                when(inst, inst.end_latest),
                from_name,
                when(inst, leave),
                minutes(drive)
            ));
        }
    }
}

/// The driving periods of the days: from the day's start to its night's
/// latest arrival (the last day: to the end's deadline).
fn days(inst: &Instance) -> Vec<(Secs, Secs)> {
    let mut out = Vec::new();
    let mut open: Secs = 0;
    for &i in &inst.skeleton {
        let w = &inst.windows[i];
        if w.kind == Kind::Separator {
            out.push((open, w.close));
            open = w.depart;
        }
    }
    out.push((open, inst.end_latest));
    out
}

/// A flexible event must fit its duration into one day within its window.
fn windows(inst: &Instance, out: &mut Vec<String>) {
    let periods = days(inst);
    for (i, w) in inst.windows.iter().enumerate() {
        if w.kind != Kind::Flexible {
            continue;
        }
        let (earliest, latest_end) = (w.open, w.close.saturating_add(w.dur));
        let fits = periods
            .iter()
            .any(|&(a, b)| earliest.max(a) + w.dur <= latest_end.min(b));
        if !fits {
            let ev = &inst.events[i];
            let window = match (earliest > NEVER_BEFORE, w.close < NEVER_AFTER) {
                (true, true) => format!(
                    " between {} and {}",
                    when(inst, earliest),
                    when(inst, latest_end)
                ),
                (true, false) => format!(" after {}", when(inst, earliest)),
                (false, true) => format!(" before {}", when(inst, latest_end)),
                (false, false) => String::new(),
            };
            let who = if ev.cands.len() > 1 {
                format!("no candidate of {} fits on any day", ev.name)
            } else {
                format!("{} fits on no day", ev.name)
            };
            out.push(format!(
                "{who}: its {} min do not fit{window} outside the nights",
                minutes(w.dur)
            ));
        }
    }
}

/// Km of range used to reach each location from `from` (with `have` km above
/// the reserve at the start), when every flexible event's location with a
/// charger may be visited on the way and fills the battery (optimistic).
fn least_use(inst: &Instance, from: &[usize], have: f64, relays: &[usize]) -> Vec<f64> {
    let usable = inst.kmax - inst.kmin;
    let n = inst.locs.len();
    let mut used = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    let (mut relay, mut start) = (vec![false; n], vec![false; n]);
    for &l in relays {
        relay[l] = true;
    }
    for &u in from {
        used[u] = usable - have;
        start[u] = true;
    }
    while let Some(l) = (0..n)
        .filter(|&l| !done[l] && used[l].is_finite())
        .min_by(|&a, &b| used[a].total_cmp(&used[b]))
    {
        done[l] = true;
        let after = if relay[l] && inst.can_charge(l) {
            0.0
        } else {
            used[l]
        };
        if !relay[l] && !start[l] {
            continue; // a target: no further hops from it
        }
        for (m, best) in used.iter_mut().enumerate() {
            let u = after + inst.matrix.km(l, m) * inst.factor;
            if u <= usable + KM_EPS && u < *best {
                *best = u;
            }
        }
    }
    used
}

/// Between two consecutive time-fixed events: out of range even charging at
/// every flexible event on the way (optimistically to full).
fn legs(inst: &Instance, out: &mut Vec<String>) {
    let usable = inst.kmax - inst.kmin;
    let relays: Vec<usize> = (0..inst.n())
        .filter(|&i| inst.windows[i].kind == Kind::Flexible)
        .flat_map(|i| inst.events[i].cands.iter().copied())
        .filter(|&l| inst.can_charge(l))
        .collect();
    let mut from_name = inst.locs[inst.start_loc].name.clone();
    let mut from_locs = vec![inst.start_loc];
    let mut have = inst.k0 - inst.kmin;
    // Returns the most range the car can have left on arrival (optimistic).
    let mut check = |name: &str,
                     locs: &[usize],
                     from_name: &str,
                     from_locs: &[usize],
                     have: f64|
     -> f64 {
        let used = least_use(inst, from_locs, have, &relays);
        let least = locs.iter().map(|&l| used[l]).fold(f64::INFINITY, f64::min);
        if least <= usable + KM_EPS {
            return usable - least;
        }
        {
            let (_, km) = fastest(inst, from_locs, locs);
            out.push(format!(
                "range short by {:.0} km between {} and {} even charging at every stop: the drive is {:.0} km, {:.0} km above the reserve at {}",
                (km * inst.factor - have).max(0.0).ceil(),
                from_name,
                name,
                km,
                have,
                from_name
            ));
        }
        usable // reported once; do not cascade into the next leg
    };
    for &i in &inst.skeleton {
        let ev = &inst.events[i];
        let left = check(&ev.name, &ev.cands, &from_name, &from_locs, have);
        have = if ev.cands.iter().any(|&l| inst.can_charge(l)) {
            usable
        } else {
            left
        };
        from_name = ev.name.clone();
        from_locs = ev.cands.clone();
    }
    check(
        &inst.locs[inst.end_loc].name,
        &[inst.end_loc],
        &from_name,
        &from_locs,
        have,
    );
}

/// The BFD order with a charge at every stop that can: still short?
fn charging_everywhere(inst: &Instance, out: &mut Vec<String>) {
    let mut route = bfd_route(inst);
    for s in route.iter_mut() {
        s.charge = inst.can_charge(s.loc as usize);
    }
    let mut visits: Vec<Visit> = Vec::new();
    simulate(inst, &route, &mut visits);
    let mut prev = inst.locs[inst.start_loc].name.clone();
    for (j, v) in visits.iter().enumerate() {
        let name = route
            .get(j)
            .map_or(inst.locs[inst.end_loc].name.clone(), |s| {
                inst.events[s.ev as usize].name.clone()
            });
        if v.short_km > KM_EPS {
            out.push(format!(
                "range short by {:.0} km between {} and {} even charging at every stop (in the order tried)",
                v.short_km.ceil(),
                prev,
                name
            ));
            break;
        }
        prev = name;
    }
}
