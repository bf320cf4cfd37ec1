//! An independent replay of docs/model.md, written for these tests only, to
//! check that a generated trip's reference schedule is feasible.

use chrono::{NaiveDateTime, TimeDelta};
use evplan::bench::generate::{Generated, ReferenceStop};
use evplan::model::{Coord, Event, EventKind, Location, Site, Trip};

/// Great-circle distance, km (R = 6371.0088 km).
pub fn haversine_km(a: Coord, b: Coord) -> f64 {
    let (la1, la2) = (a.lat.to_radians(), b.lat.to_radians());
    let h = ((la2 - la1) / 2.0).sin().powi(2)
        + la1.cos() * la2.cos() * ((b.lon - a.lon).to_radians() / 2.0).sin().powi(2);
    2.0 * 6371.0088 * h.sqrt().min(1.0).asin()
}

fn road_km(a: Coord, b: Coord) -> f64 {
    haversine_km(a, b) * 1.3
}

fn drive(km: f64) -> TimeDelta {
    let h = km.min(3.0) / 25.0 + (km - 3.0).clamp(0.0, 12.0) / 45.0 + (km - 15.0).max(0.0) / 80.0;
    TimeDelta::seconds((h * 3600.0).round() as i64)
}

fn site_coord(t: &Trip, site: &Site) -> Option<Coord> {
    match site {
        Site::Coord(c) => Some(*c),
        Site::Place(id) => t.place(id).map(|p| p.coord),
    }
}

/// Every location id of the trip: places, events with a site, `event#k`.
pub fn location_ids(t: &Trip) -> Vec<String> {
    let mut ids: Vec<String> = t.places.iter().map(|p| p.id.clone()).collect();
    for e in &t.events {
        match e.location() {
            Location::Site(Site::Coord(_)) => ids.push(e.id.clone()),
            Location::Site(Site::Place(_)) | Location::Category(_) => {}
            Location::Candidates(c) => ids.extend((0..c.len()).map(|k| format!("{}#{k}", e.id))),
        }
    }
    ids
}

/// The coordinates of a location id.
pub fn location_coord(t: &Trip, id: &str) -> Option<Coord> {
    if let Some(p) = t.place(id) {
        return Some(p.coord);
    }
    let (event, k) = match id.split_once('#') {
        Some((e, k)) => (e, k.parse::<usize>().ok()),
        None => (id, None),
    };
    match (t.event(event)?.location(), k) {
        (Location::Site(s), None) => site_coord(t, s),
        (Location::Candidates(c), Some(k)) => site_coord(t, &c.get(k)?.site),
        _ => None,
    }
}

/// Every coordinate in the trip.
pub fn all_coords(t: &Trip) -> Vec<Coord> {
    let mut out: Vec<Coord> = t.places.iter().map(|p| p.coord).collect();
    out.extend(t.stations.iter().map(|s| s.coord));
    for id in location_ids(t) {
        out.extend(location_coord(t, &id));
    }
    out
}

fn stop_coord(t: &Trip, e: &Event, r: &ReferenceStop) -> Coord {
    let c = match (e.location(), r.candidate) {
        (Location::Site(s), None) => site_coord(t, s),
        (Location::Candidates(c), Some(k)) => c.get(k).and_then(|c| site_coord(t, &c.site)),
        _ => None,
    };
    c.unwrap_or_else(|| panic!("{}: no location", e.id))
}

/// Driven km of the reference, start to end.
pub fn reference_km(g: &Generated) -> f64 {
    let t = &g.trip;
    let home = t
        .place(&t.start.place)
        .map(|p| p.coord)
        .expect("start place");
    let mut here = home;
    let mut km = 0.0;
    for r in &g.reference {
        let c = stop_coord(t, t.event(&r.event).expect("event"), r);
        km += road_km(here, c);
        here = c;
    }
    km + road_km(here, home)
}

/// The selected charger at a location: (walk one way, effective kW).
fn selected(t: &Trip, e: &Event, at: Coord) -> Option<(TimeDelta, f64)> {
    let v = &t.vehicle;
    let has = |plug: &str| v.plugs.iter().any(|p| p.eq_ignore_ascii_case(plug));
    let eff = |kw: f64| {
        if kw <= 22.0 {
            kw.min(v.max_ac_kw)
        } else {
            kw.min(v.max_dc_kw)
        }
    };
    if let Location::Site(Site::Place(id)) = e.location()
        && let Some(ch) = t.place(id).and_then(|p| p.charger.as_ref())
        && has(&ch.plug)
    {
        return Some((TimeDelta::zero(), eff(ch.power_kw)));
    }
    let pr = &t.preferences;
    let mut best: Option<(f64, &str, TimeDelta, f64)> = None;
    for s in &t.stations {
        let d = haversine_km(at, s.coord) * 1000.0;
        if d > pr.max_walk_m || !s.plugs.iter().any(|p| has(p)) {
            continue;
        }
        let walk = ((d + pr.backup_buffer_m) / 1000.0 / pr.walk_speed_kmh * 3600.0).round();
        let kw = eff(s.power_kw);
        let score = kw * (1.0 - 2.0 * walk / 3600.0).max(0.0) + 0.5 * f64::from(s.points.min(10));
        let better = match best {
            None => true,
            Some((b, id, _, _)) => score > b || (score == b && s.id.as_str() < id),
        };
        if better {
            best = Some((score, &s.id, TimeDelta::seconds(walk as i64), kw));
        }
    }
    best.map(|(_, _, w, kw)| (w, kw))
}

/// Replays the reference as early as possible (docs/model.md) and reports
/// the first broken constraint.
pub fn check_reference(g: &Generated) -> Result<(), String> {
    let t = &g.trip;
    let v = &t.vehicle;
    if g.reference.len() != t.events.len() {
        return Err("the reference does not visit every event".into());
    }
    let mut seen: Vec<&str> = g.reference.iter().map(|r| r.event.as_str()).collect();
    seen.sort_unstable();
    seen.dedup();
    if seen.len() != t.events.len() {
        return Err("the reference visits an event twice".into());
    }
    let home = t.place(&t.start.place).ok_or("no start place")?.coord;
    let (mut here, mut g_prev, mut k) = (home, t.start.at, v.range_km);
    for r in &g.reference {
        let e = t.event(&r.event).ok_or(format!("unknown {}", r.event))?;
        let c = stop_coord(t, e, r);
        let km = road_km(here, c);
        let a = g_prev + drive(km);
        k -= km * v.consumption_factor;
        if k < v.reserve_km - 1e-6 {
            return Err(format!("{}: arrives with {k:.1} km", e.id));
        }
        let charger = if r.charge {
            Some(selected(t, e, c).ok_or(format!("{}: charges without a charger", e.id))?)
        } else {
            None
        };
        let walk = charger.map_or(TimeDelta::zero(), |c| c.0);
        let depart: NaiveDateTime = match &e.kind {
            EventKind::Fixed { start, end, .. } => {
                if a + walk > *start {
                    return Err(format!("{}: late by {}", e.id, a + walk - *start));
                }
                *end + walk
            }
            EventKind::Flexible {
                duration,
                earliest,
                latest,
                ..
            } => {
                let b = earliest.map_or(a + walk, |x| x.max(a + walk));
                let end = b + *duration;
                if latest.is_some_and(|l| end > l) {
                    return Err(format!("{}: ends {end}, after its window", e.id));
                }
                end + walk
            }
            EventKind::Separator {
                latest_arrival,
                earliest_departure,
                min_duration,
                ..
            } => {
                let b = a + walk;
                if b > *latest_arrival {
                    return Err(format!("{}: arrives {b}, after {latest_arrival}", e.id));
                }
                if *earliest_departure - walk - b < *min_duration {
                    return Err(format!("{}: night too short", e.id));
                }
                *earliest_departure
            }
        };
        if let Some((_, kw)) = charger {
            let rate = kw / v.consumption_kwh_per_100km * 100.0 / 3600.0;
            k = (k + rate * (depart - a).num_seconds() as f64).min(v.max_range_km);
        }
        here = c;
        g_prev = depart;
    }
    let km = road_km(here, home);
    let a_end = g_prev + drive(km);
    k -= km * v.consumption_factor;
    if k < v.reserve_km - 1e-6 {
        return Err(format!("the end: arrives with {k:.1} km"));
    }
    if t.end_latest().is_some_and(|l| a_end > l) {
        return Err(format!("the end: arrives {a_end}, after the deadline"));
    }
    Ok(())
}
