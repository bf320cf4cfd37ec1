//! Numbers that must make sense: the vehicle, the preferences, coordinates,
//! powers, plugs, the detour.

use super::{Found, num};
use crate::model::{Coord, Location, Site, Travel, Trip};

pub(super) fn check(trip: &Trip, found: &mut Found) {
    vehicle(trip, found);
    preferences(trip, found);
    for (i, p) in trip.places.iter().enumerate() {
        coord(p.coord, &format!("place[{i}]"), found);
        if let Some(c) = &p.charger {
            power(c.power_kw, &format!("place[{i}].charger.power_kw"), found);
            if c.plug.trim().is_empty() {
                found.error(
                    &format!("place[{i}].charger.plug"),
                    "E018",
                    "the plug type is empty",
                    "write the charger's plug, e.g. \"Type2\"",
                );
            }
        }
    }
    for (i, e) in trip.events.iter().enumerate() {
        match e.location() {
            Location::Site(Site::Coord(c)) => coord(*c, &format!("event[{i}]"), found),
            Location::Site(Site::Place(_)) | Location::Category(_) => {}
            Location::Candidates(cs) => {
                for (k, c) in cs.iter().enumerate() {
                    if let Site::Coord(p) = c.site {
                        coord(p, &format!("event[{i}].candidates[{k}]"), found);
                    }
                }
            }
        }
    }
    for (i, s) in trip.stations.iter().enumerate() {
        let at = |f: &str| format!("station[{i}].{f}");
        coord(s.coord, &format!("station[{i}]"), found);
        power(s.power_kw, &at("power_kw"), found);
        plugs(&s.plugs, &at("plugs"), found);
        if s.points == 0 {
            found.error(
                &at("points"),
                "E038",
                "a station with 0 charging points",
                "write points = 1 or more, or remove the station",
            );
        }
    }
    if let Some(Travel::Geographic { detour }) = trip.travel {
        if !(detour.is_finite() && detour > 0.0) {
            found.error(
                "travel.detour",
                "E011",
                format!("detour {detour} is not a positive number"),
                "write a detour factor ≥ 1, e.g. 1.3",
            );
        } else if detour < 1.0 {
            found.warn(
                "travel.detour",
                "W002",
                format!(
                    "detour {detour} is below 1: roads would be shorter than the straight line"
                ),
                "use a detour factor ≥ 1, e.g. 1.3",
            );
        }
    }
}

fn vehicle(trip: &Trip, found: &mut Found) {
    let v = &trip.vehicle;
    let mut ok = true;
    for (name, value) in [
        ("range_km", v.range_km),
        ("max_range_km", v.max_range_km),
        ("reserve_km", v.reserve_km),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            ok = false;
            found.error(
                &format!("vehicle.{name}"),
                "E011",
                format!("{name} = {value} is not a distance ≥ 0"),
                "write a number of km ≥ 0",
            );
        }
    }
    if ok && v.max_range_km <= v.reserve_km {
        found.error(
            "vehicle.reserve_km",
            "E014",
            format!(
                "the reserve ({} km) is not below the full range ({} km)",
                v.reserve_km, v.max_range_km
            ),
            "make reserve_km smaller than max_range_km",
        );
    }
    if ok && v.range_km > v.max_range_km {
        found.error(
            "vehicle.range_km",
            "E015",
            format!(
                "the range at the start ({} km) is above the full range ({} km)",
                v.range_km, v.max_range_km
            ),
            "make range_km at most max_range_km",
        );
    } else if ok && v.range_km < v.reserve_km {
        found.warn(
            "vehicle.range_km",
            "W003",
            format!(
                "the range at the start ({} km) is below the reserve ({} km)",
                v.range_km, v.reserve_km
            ),
            "charge before leaving, or lower reserve_km",
        );
    }
    for (name, value) in [
        ("consumption_kwh_per_100km", v.consumption_kwh_per_100km),
        ("consumption_factor", v.consumption_factor),
    ] {
        if !(value.is_finite() && value > 0.0) {
            found.error(
                &format!("vehicle.{name}"),
                "E016",
                format!("{name} = {value} is not a positive number"),
                "write a number > 0",
            );
        }
    }
    power(v.max_dc_kw, "vehicle.max_dc_kw", found);
    power(v.max_ac_kw, "vehicle.max_ac_kw", found);
    plugs(&v.plugs, "vehicle.plugs", found);
    if let Some(c) = &v.curves.dc {
        super::curves::curve(c, "vehicle.dc_curve", found);
    }
    if let Some(c) = &v.curves.ac {
        super::curves::curve(c, "vehicle.ac_curve", found);
    }
}

fn preferences(trip: &Trip, found: &mut Found) {
    let p = &trip.preferences;
    let mut ok = true;
    for (name, w) in [
        ("distance", p.distance),
        ("time", p.time),
        ("charge", p.charge),
    ] {
        let field = format!("preferences.{name}");
        if !w.is_finite() {
            ok = false;
            found.error(
                &field,
                "E011",
                format!("weight {name} = {w} is not a number"),
                "write a weight between 0 and 1",
            );
        } else if w < 0.0 {
            ok = false;
            found.error(
                &field,
                "E019",
                format!("weight {name} = {w} is negative"),
                "write a weight between 0 and 1",
            );
        }
    }
    let sum = p.distance + p.time + p.charge;
    if ok && sum == 0.0 {
        found.error(
            "preferences",
            "E020",
            "the weights distance, time and charge are all 0",
            "give at least one of them a weight above 0",
        );
    } else if ok && (sum - 1.0).abs() > 1e-9 {
        let (d, t, c) = p.normalised_weights();
        found.warn(
            "preferences",
            "W001",
            format!("the weights sum to {sum}, not 1; they are used as {d:.3} / {t:.3} / {c:.3}"),
            "make distance + time + charge = 1",
        );
    }
    if !(p.epsilon.is_finite() && p.epsilon >= 0.0) {
        found.error(
            "preferences.epsilon",
            "E011",
            format!("epsilon = {} is not a number ≥ 0", p.epsilon),
            "write a small weight ≥ 0, e.g. 0.001",
        );
    }
    if !(p.cost.is_finite() && p.cost >= 0.0) {
        found.error(
            "preferences.cost",
            "E011",
            format!("cost = {} is not a number ≥ 0", p.cost),
            "write a weight ≥ 0 for what charging costs, e.g. 0.2 (0: money is ignored)",
        );
    }
    if !(p.walk_speed_kmh.is_finite() && p.walk_speed_kmh > 0.0) {
        found.error(
            "preferences.walk_speed_kmh",
            "E021",
            format!("walking speed {} km/h is not above 0", p.walk_speed_kmh),
            "write a walking speed in km/h, e.g. 4.5",
        );
    }
    for (name, value) in [
        ("max_walk_m", p.max_walk_m),
        ("backup_buffer_m", p.backup_buffer_m),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            found.error(
                &format!("preferences.{name}"),
                "E011",
                format!("{name} = {value} is not a distance ≥ 0"),
                "write a number of metres ≥ 0",
            );
        }
    }
}

/// Latitude in [−90, 90] and longitude in [−180, 180].
fn coord(c: Coord, path: &str, found: &mut Found) {
    if !(-90.0..=90.0).contains(&c.lat) {
        found.error(
            &format!("{path}.lat"),
            "E013",
            format!("latitude {} is not between -90 and 90", num(c.lat)),
            "write the latitude in degrees north (WGS84)",
        );
    }
    if !(-180.0..=180.0).contains(&c.lon) {
        found.error(
            &format!("{path}.lon"),
            "E013",
            format!("longitude {} is not between -180 and 180", num(c.lon)),
            "write the longitude in degrees east (WGS84)",
        );
    }
}

fn power(kw: f64, path: &str, found: &mut Found) {
    if !(kw.is_finite() && kw > 0.0) {
        found.error(
            path,
            "E017",
            format!("power {kw} kW is not above 0"),
            "write the charging power in kW, e.g. 11 or 50",
        );
    }
}

fn plugs(plugs: &[String], path: &str, found: &mut Found) {
    if plugs.is_empty() {
        found.error(
            path,
            "E018",
            "no plug types",
            "list the plug types, e.g. plugs = [\"CCS\", \"Type2\"]",
        );
    }
    for (k, p) in plugs.iter().enumerate() {
        if p.trim().is_empty() {
            found.error(
                &format!("{path}[{k}]"),
                "E018",
                "an empty plug type",
                "write the plug's name, e.g. \"CCS\"",
            );
        }
    }
}
