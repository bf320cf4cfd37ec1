//! Limits: numbers, times and sizes beyond anything a trip can mean. They
//! keep the arithmetic of the later checks and of the solvers in range and
//! the memory bounded (the travel matrix is quadratic in the locations).

use chrono::{NaiveDateTime, TimeDelta};

use super::{Found, num, when};
use crate::model::{EventKind, Location, Trip};

/// The most events a trip may have (separators included).
pub const MAX_EVENTS: usize = 2_000;
/// The most locations (places, events' own spots, candidates, stations).
pub const MAX_LOCATIONS: usize = 3_000;
/// How far after the start anything may be, and the longest duration, in days.
pub const MAX_TRIP_DAYS: i64 = 366;
/// The largest distance in km (ranges, reserve).
const MAX_KM: f64 = 100_000.0;
/// The largest charging power in kW.
const MAX_KW: f64 = 10_000.0;
/// The largest consumption in kWh per 100 km (far above any car: it only keeps the arithmetic in range).
const MAX_CONSUMPTION: f64 = 1_000_000.0;
/// The largest walking distance in metres.
const MAX_WALK_M: f64 = 100_000.0;
/// The largest weight, walking speed (km/h), detour or consumption factor.
const MAX_FACTOR: f64 = 1_000_000.0;

/// Whether a duration is beyond [`MAX_TRIP_DAYS`]: later checks skip it.
pub(super) fn too_long(d: TimeDelta) -> bool {
    d > TimeDelta::days(MAX_TRIP_DAYS)
}

pub(super) fn check(trip: &Trip, found: &mut Found) {
    magnitudes(trip, found);
    horizon(trip, found);
    sizes(trip, found);
}

fn magnitudes(trip: &Trip, found: &mut Found) {
    let v = &trip.vehicle;
    let p = &trip.preferences;
    let mut stations: Vec<(String, f64)> = Vec::new();
    for (i, s) in trip.stations.iter().enumerate() {
        stations.push((format!("station[{i}].power_kw"), s.power_kw));
    }
    for (i, pl) in trip.places.iter().enumerate() {
        if let Some(c) = &pl.charger {
            stations.push((format!("place[{i}].charger.power_kw"), c.power_kw));
        }
    }
    let fixed = [
        ("vehicle.range_km", v.range_km, MAX_KM, "km"),
        ("vehicle.max_range_km", v.max_range_km, MAX_KM, "km"),
        ("vehicle.reserve_km", v.reserve_km, MAX_KM, "km"),
        (
            "vehicle.consumption_kwh_per_100km",
            v.consumption_kwh_per_100km,
            MAX_CONSUMPTION,
            "kWh/100 km",
        ),
        (
            "vehicle.consumption_factor",
            v.consumption_factor,
            MAX_FACTOR,
            "",
        ),
        ("vehicle.max_dc_kw", v.max_dc_kw, MAX_KW, "kW"),
        ("vehicle.max_ac_kw", v.max_ac_kw, MAX_KW, "kW"),
        ("preferences.distance", p.distance, MAX_FACTOR, ""),
        ("preferences.time", p.time, MAX_FACTOR, ""),
        ("preferences.charge", p.charge, MAX_FACTOR, ""),
        ("preferences.epsilon", p.epsilon, MAX_FACTOR, ""),
        ("preferences.cost", p.cost, MAX_FACTOR, ""),
        (
            "preferences.walk_speed_kmh",
            p.walk_speed_kmh,
            MAX_FACTOR,
            "km/h",
        ),
        ("preferences.max_walk_m", p.max_walk_m, MAX_WALK_M, "m"),
        (
            "preferences.backup_buffer_m",
            p.backup_buffer_m,
            MAX_WALK_M,
            "m",
        ),
    ];
    let fields = fixed
        .iter()
        .map(|&(f, x, max, unit)| (f.to_string(), x, max, unit))
        .chain(stations.into_iter().map(|(f, x)| (f, x, MAX_KW, "kW")));
    for (field, x, max, unit) in fields {
        // Not finite or negative is the business of `numbers`.
        if x.is_finite() && x > max {
            let name = field.rsplit('.').next().unwrap_or(&field).to_string();
            found.error(
                &field,
                "E011",
                format!(
                    "{name} = {} is too large (at most {} {unit})",
                    num(x),
                    num(max)
                ),
                "write a realistic value in the unit the field names",
            );
        }
    }
    if let Some(crate::model::Travel::Geographic { detour }) = trip.travel
        && detour.is_finite()
        && detour > MAX_FACTOR
    {
        found.error(
            "travel.detour",
            "E011",
            format!("detour {} is too large", num(detour)),
            "write a detour factor ≥ 1, e.g. 1.3",
        );
    }
}

/// Every date-time within [`MAX_TRIP_DAYS`] after the start, every duration shorter.
fn horizon(trip: &Trip, found: &mut Found) {
    let start = trip.start.at;
    let limit = start.checked_add_signed(TimeDelta::days(MAX_TRIP_DAYS));
    let late = |t: NaiveDateTime| limit.is_some_and(|l| t > l);
    let at = |field: String, t: NaiveDateTime, found: &mut Found| {
        if late(t) {
            found.error(
                &field,
                "E039",
                format!(
                    "{} is more than {MAX_TRIP_DAYS} days after the trip starts ({})",
                    when(t),
                    when(start)
                ),
                "plan at most a year at a time: move it earlier or split the trip",
            );
        }
    };
    if let Some(latest) = trip.end_latest() {
        at("end.latest".to_string(), latest, found);
    }
    let long = |field: String, d: TimeDelta, found: &mut Found| {
        if too_long(d) {
            found.error(
                &field,
                "E039",
                format!(
                    "the duration ({} days) is longer than {MAX_TRIP_DAYS} days",
                    d.num_days()
                ),
                "write a duration like \"45m\", \"1h30m\" or \"10h\"",
            );
        }
    };
    for (i, e) in trip.events.iter().enumerate() {
        let f = |name: &str| format!("event[{i}].{name}");
        match &e.kind {
            EventKind::Fixed { start: s, end, .. } => {
                at(f("start"), *s, found);
                if !late(*s) {
                    at(f("end"), *end, found);
                }
            }
            EventKind::Flexible {
                duration,
                earliest,
                latest,
                ..
            } => {
                long(f("duration"), *duration, found);
                if let Some(t) = earliest {
                    at(f("earliest"), *t, found);
                }
                if let Some(t) = latest {
                    at(f("latest"), *t, found);
                }
            }
            EventKind::Separator {
                latest_arrival,
                earliest_departure,
                min_duration,
                ..
            } => {
                long(f("min_duration"), *min_duration, found);
                at(f("latest_arrival"), *latest_arrival, found);
                at(f("earliest_departure"), *earliest_departure, found);
            }
        }
    }
}

/// At most [`MAX_EVENTS`] events and [`MAX_LOCATIONS`] locations.
fn sizes(trip: &Trip, found: &mut Found) {
    let n = trip.events.len();
    if n > MAX_EVENTS {
        found.error(
            &format!("event[{MAX_EVENTS}].kind"),
            "E040",
            format!("the trip has {n} events; evplan plans at most {MAX_EVENTS}"),
            "split the trip into shorter trips",
        );
        return;
    }
    let mut count = trip.places.len();
    let mut over: Option<String> =
        (count > MAX_LOCATIONS).then(|| format!("place[{MAX_LOCATIONS}].id"));
    for (i, e) in trip.events.iter().enumerate() {
        count += match e.location() {
            Location::Candidates(cs) => cs.len(),
            Location::Site(_) => 1,
            Location::Category(q) => q.max_candidates as usize,
        };
        if over.is_none() && count > MAX_LOCATIONS {
            over = Some(match e.location() {
                Location::Candidates(_) => format!("event[{i}].candidates"),
                Location::Category(_) => format!("event[{i}].max_candidates"),
                Location::Site(_) => format!("event[{i}].kind"),
            });
        }
    }
    for i in 0..trip.stations.len() {
        count += 1;
        if over.is_none() && count > MAX_LOCATIONS {
            over = Some(format!("station[{i}].id"));
        }
    }
    if let Some(field) = over {
        found.error(
            &field,
            "E040",
            format!("the trip has {count} places, event locations, candidates and stations; evplan plans with at most {MAX_LOCATIONS}"),
            "split the trip, or keep only the candidates and stations that matter",
        );
    }
}
