//! Where the plan's locations and stations are, for the exports; and a check
//! that a plan belongs to its trip before exporting it.

use chrono::NaiveDateTime;

use crate::io::plan::PlanJson;
use crate::model::{Coord, Location, Site, Trip};

/// A point with a name for people.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Where.
    pub coord: Coord,
    /// Name for people.
    pub name: String,
}

/// The point of a site.
fn site(trip: &Trip, s: &Site, name: &str) -> Option<Point> {
    match s {
        Site::Coord(c) => Some(Point {
            coord: *c,
            name: name.to_string(),
        }),
        Site::Place(id) => trip.place(id).map(|p| Point {
            coord: p.coord,
            name: p.name.clone(),
        }),
    }
}

/// A plan location id: a place id, an event id, or `event#k`.
pub fn location(trip: &Trip, id: &str) -> Option<Point> {
    if let Some(p) = trip.place(id) {
        return Some(Point {
            coord: p.coord,
            name: p.name.clone(),
        });
    }
    if let Some((ev, k)) = id.split_once('#') {
        let k: usize = k.parse().ok()?;
        return match trip.event(ev)?.location() {
            Location::Candidates(c) => c.get(k).and_then(|c| site(trip, &c.site, &c.name)),
            Location::Site(_) | Location::Category(_) => None,
        };
    }
    let ev = trip.event(id)?;
    match ev.location() {
        Location::Site(s) => site(trip, s, &ev.name),
        Location::Candidates(_) | Location::Category(_) => None,
    }
}

/// A plan station id: a station, or `place:<id>` for a private charger.
pub fn station(trip: &Trip, id: &str) -> Option<Point> {
    if let Some(place) = id.strip_prefix("place:") {
        return trip.place(place).map(|p| Point {
            coord: p.coord,
            name: format!("{} (own charger)", p.name),
        });
    }
    trip.stations.iter().find(|s| s.id == id).map(|s| Point {
        coord: s.coord,
        name: s.name.clone(),
    })
}

/// A plan time, `YYYY-MM-DDTHH:MM:SS`.
pub fn time(text: &str) -> Option<NaiveDateTime> {
    NaiveDateTime::parse_from_str(text, "%Y-%m-%dT%H:%M:%S").ok()
}

/// Why a plan cannot be exported with this trip.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the plan does not fit the trip:\n{}", .0.iter().map(|p| format!("  {p}")).collect::<Vec<_>>().join("\n"))]
pub struct PlanMismatch(pub Vec<String>);

/// Checks that every event, location, station and time of `plan` is known
/// to `trip`, so that the exports leave nothing out.
pub fn check_plan(trip: &Trip, plan: &PlanJson) -> Result<(), PlanMismatch> {
    let mut found = Vec::new();
    let mut need_time = |what: &str, t: &str| {
        if time(t).is_none() {
            found.push(format!("{what}: \"{t}\" is not a time YYYY-MM-DDTHH:MM:SS"));
        }
    };
    need_time("start.depart", &plan.start.depart);
    need_time("end.arrive", &plan.end.arrive);
    for (i, s) in plan.stops.iter().enumerate() {
        for (name, t) in [
            ("arrive", &s.arrive),
            ("begin", &s.begin),
            ("end", &s.end),
            ("depart", &s.depart),
        ] {
            need_time(&format!("stops[{i}].{name}"), t);
        }
    }
    for (what, place) in [("start", &plan.start.place), ("end", &plan.end.place)] {
        if trip.place(place).is_none() {
            found.push(format!("{what}.place: no place \"{place}\" in the trip"));
        }
    }
    for (i, s) in plan.stops.iter().enumerate() {
        if trip.event(&s.event).is_none() {
            found.push(format!(
                "stops[{i}].event: no event \"{}\" in the trip",
                s.event
            ));
        }
        if location(trip, &s.location).is_none() {
            found.push(format!(
                "stops[{i}].location: no location \"{}\" in the trip",
                s.location
            ));
        }
        if let Some(c) = &s.charge {
            for id in std::iter::once(&c.station).chain(&c.backups) {
                if station(trip, id).is_none() {
                    found.push(format!(
                        "stops[{i}].charge: no station \"{id}\" in the trip"
                    ));
                }
            }
        }
    }
    if found.is_empty() {
        Ok(())
    } else {
        Err(PlanMismatch(found))
    }
}
