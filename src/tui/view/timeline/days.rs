//! The days of a plan laid out in lanes, from its [`Report`](crate::eval::Report) only.

use crate::instance::{Kind, Secs};
use crate::tui::worker::Solved;

/// What a stretch of a lane shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegKind {
    /// The car drives.
    Drive,
    /// The car waits (parked, not charging).
    Wait,
    /// The car charges.
    Charge,
    /// The driver walks between station and event.
    Walk,
    /// The driver waits at the event for it to begin.
    Early,
    /// The driver is at the event.
    Event,
}

/// One stretch of a lane.
#[derive(Debug, Clone, PartialEq)]
pub struct Seg {
    /// From, seconds since the epoch.
    pub from: Secs,
    /// To.
    pub to: Secs,
    /// What it shows.
    pub kind: SegKind,
    /// Text drawn in it when it fits.
    pub label: String,
}

/// One day of the plan, laid out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Day {
    /// Day number, from 1.
    pub n: u32,
    /// The car leaves (first departure of the day).
    pub t0: Secs,
    /// The car arrives at the day's closing node.
    pub t1: Secs,
    /// Driven km.
    pub km: f64,
    /// The car lane.
    pub car: Vec<Seg>,
    /// The driver's lane.
    pub you: Vec<Seg>,
    /// Range marks: (time, km).
    pub range: Vec<(Secs, f64)>,
    /// Charging details, one line per stop.
    pub notes: Vec<String>,
    /// Where the day ends.
    pub closing: String,
}

/// The station's name for a charger id (`place:home` is a private charger).
fn station_name(plan: &Solved, id: &str) -> String {
    if let Some(p) = id.strip_prefix("place:") {
        return format!(
            "{} charger",
            plan.trip.place(p).map_or(p, |pl| pl.name.as_str())
        );
    }
    plan.trip
        .stations
        .iter()
        .find(|s| s.id == id)
        .map_or(id.to_string(), |s| s.name.clone())
}

/// The days of a plan, from its report.
pub fn days(plan: &Solved) -> Vec<Day> {
    let (inst, r) = (&plan.inst, &plan.report);
    let mut out: Vec<Day> = Vec::new();
    let mut prev_depart = r.start_depart;
    let mut depart_range = inst.k0;
    for sr in &r.stops {
        let (s, v) = (&sr.stop, &sr.visit);
        if out.last().is_none_or(|d| d.n != v.day) {
            out.push(Day {
                n: v.day,
                t0: prev_depart,
                range: vec![(prev_depart, depart_range)],
                ..Day::default()
            });
        }
        let Some(day) = out.last_mut() else { continue };
        let name = inst.events[s.ev as usize].name.clone();
        day.km += v.leg_km;
        day.car.push(Seg {
            from: prev_depart,
            to: v.arrive,
            kind: SegKind::Drive,
            label: format!("{:.0} km", v.leg_km),
        });
        day.range.push((v.arrive, v.range_km));
        let charging = s.charge && inst.can_charge(s.loc as usize);
        let site = inst.locs[s.loc as usize]
            .charge
            .as_ref()
            .filter(|_| charging);
        if let Some(c) = site {
            let backups = if c.backups.is_empty() {
                "no backups".to_string()
            } else {
                format!(
                    "backups {}",
                    c.backups
                        .iter()
                        .map(|b| station_name(plan, b))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            let walk = if v.walk_s > 0 {
                format!("walk {:.0} min each way", v.walk_s as f64 / 60.0)
            } else {
                "no walk".to_string()
            };
            // The gain with the state of charge it takes the car through (the curve's effect).
            let from = v.range_km.max(inst.kmin);
            let soc = |k: f64| 100.0 * k / inst.kmax;
            let money = inst.session_cost(s.loc as usize, v.gain_km);
            let cost = if money > 0.0 {
                format!(", costs {money:.2}")
            } else {
                String::new()
            };
            day.notes.push(format!(
                "▒ {name}: {} ({:.0} kW), {walk}, +{:.0} km, {:.0}→{:.0} %{cost}; {backups}",
                station_name(plan, &c.station),
                c.power_kw,
                v.gain_km,
                soc(from),
                soc(from + v.gain_km)
            ));
        }
        if inst.windows[s.ev as usize].kind == Kind::Separator {
            day.t1 = v.arrive;
            day.closing = format!("→ {name}");
            prev_depart = v.depart;
            depart_range = v.range_km.max(inst.kmin) + v.gain_km;
            continue;
        }
        if site.is_some() {
            day.car.push(Seg {
                from: v.arrive,
                to: v.depart,
                kind: SegKind::Charge,
                label: format!("+{:.0} km", v.gain_km),
            });
            let walked = v.arrive + v.walk_s;
            day.you.push(Seg {
                from: v.arrive,
                to: walked,
                kind: SegKind::Walk,
                label: String::new(),
            });
            day.you.push(Seg {
                from: walked,
                to: v.begin,
                kind: SegKind::Early,
                label: String::new(),
            });
            day.you.push(Seg {
                from: v.end,
                to: v.depart,
                kind: SegKind::Walk,
                label: String::new(),
            });
        } else {
            day.car.push(Seg {
                from: v.arrive,
                to: v.begin,
                kind: SegKind::Wait,
                label: String::new(),
            });
        }
        day.you.push(Seg {
            from: v.begin,
            to: v.end,
            kind: SegKind::Event,
            label: name,
        });
        prev_depart = v.depart;
    }
    let e = &r.end;
    if out.last().is_none_or(|d| d.n != e.day) {
        out.push(Day {
            n: e.day,
            t0: prev_depart,
            range: vec![(prev_depart, depart_range)],
            ..Day::default()
        });
    }
    if let Some(day) = out.last_mut() {
        day.km += e.leg_km;
        day.car.push(Seg {
            from: prev_depart,
            to: e.arrive,
            kind: SegKind::Drive,
            label: format!("{:.0} km", e.leg_km),
        });
        day.range.push((e.arrive, e.range_km));
        day.t1 = e.arrive;
        day.closing = format!("→ {} (end)", inst.end_place);
    }
    out
}
