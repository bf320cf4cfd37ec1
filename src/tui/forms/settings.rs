//! The forms for everything but events: the vehicle; the trip's name, start,
//! end and walking preferences; the named places; the charging stations.

use super::parse::{self, fmt_datetime, fmt_place, fmt_station};
use super::{Field, Form, FormKind, default_date};
use crate::model::{End, Start, Trip};

/// The vehicle's fields: key, label, hint.
const VEHICLE: &[(&str, &str, &str)] = &[
    ("range_km", "range now, km", "remaining range at the start"),
    ("max_range_km", "full range, km", "range of a full battery"),
    (
        "reserve_km",
        "reserve, km",
        "never arrive anywhere with less",
    ),
    (
        "consumption_kwh_per_100km",
        "kWh per 100 km",
        "energy use: turns charging power into range",
    ),
    (
        "max_dc_kw",
        "max DC, kW",
        "highest DC power the car accepts",
    ),
    (
        "max_ac_kw",
        "max AC, kW",
        "highest AC power the car accepts",
    ),
    ("plugs", "plugs", "plug types, e.g. CCS Type2"),
    (
        "consumption_factor",
        "range per km",
        "range used per driven km (1.0; 1.2 in winter)",
    ),
];

/// The vehicle form.
pub fn vehicle_form(trip: &Trip) -> Form {
    let v = &trip.vehicle;
    let values = [
        v.range_km,
        v.max_range_km,
        v.reserve_km,
        v.consumption_kwh_per_100km,
        v.max_dc_kw,
        v.max_ac_kw,
        0.0,
        v.consumption_factor,
    ];
    let fields = VEHICLE
        .iter()
        .zip(values)
        .map(|(&(key, label, hint), x)| {
            let value = if key == "plugs" {
                v.plugs.join(" ")
            } else {
                x.to_string()
            };
            Field::text(format!("vehicle.{key}"), label, value, hint)
        })
        .collect::<Vec<_>>();
    // Last, so that the other fields keep their places.
    let preset = Field::text(
        "vehicle.preset".to_string(),
        "preset",
        v.preset.clone().unwrap_or_default(),
        "vw-id3-pro, tesla-model3-rwd, hyundai-ioniq5-77, renault-zoe-r135: fills the car and its curves",
    );
    let fields = fields.into_iter().chain(std::iter::once(preset)).collect();
    Form::new(FormKind::Vehicle, "Vehicle", fields)
}

/// Fills the car from preset `id` (all but the range now and the reserve).
fn apply_preset(v: &mut crate::model::Vehicle, p: &crate::io::presets::Preset) {
    v.max_range_km = p.max_range_km;
    v.consumption_kwh_per_100km = p.consumption_kwh_per_100km;
    v.max_dc_kw = p.max_dc_kw;
    v.max_ac_kw = p.max_ac_kw;
    v.plugs = p.plugs.clone();
    v.curves.dc = Some(p.dc_curve.clone());
    v.curves.ac = Some(p.ac_curve.clone());
    v.preset = Some(p.id.clone());
}

/// The trip with the vehicle of the form.
pub fn build_vehicle(form: &Form, trip: &Trip) -> Result<Trip, Vec<(usize, String)>> {
    let mut out = trip.clone();
    let mut errors = Vec::new();
    for (i, f) in form.fields.iter().enumerate() {
        let v = &mut out.vehicle;
        let key = f.key.trim_start_matches("vehicle.");
        if key == "preset" {
            continue;
        }
        if key == "plugs" {
            v.plugs = parse::words(f.input.value());
            continue;
        }
        let x = match parse::number(f.input.value()) {
            Ok(x) => x,
            Err(e) => {
                errors.push((i, e));
                continue;
            }
        };
        match key {
            "range_km" => v.range_km = x,
            "max_range_km" => v.max_range_km = x,
            "reserve_km" => v.reserve_km = x,
            "consumption_kwh_per_100km" => v.consumption_kwh_per_100km = x,
            "max_dc_kw" => v.max_dc_kw = x,
            "max_ac_kw" => v.max_ac_kw = x,
            "consumption_factor" => v.consumption_factor = x,
            _ => {}
        }
    }
    // A preset typed in (a new one) wins over the fields; an emptied one is dropped.
    if let Some((i, f)) = form
        .fields
        .iter()
        .enumerate()
        .find(|(_, f)| f.key == "vehicle.preset")
    {
        let id = f.input.value().trim();
        if id.is_empty() {
            out.vehicle.preset = None;
        } else if trip.vehicle.preset.as_deref() != Some(id) {
            match crate::io::presets::find(id) {
                Some(p) => apply_preset(&mut out.vehicle, p),
                None => errors.push((i, format!("no preset `{id}`"))),
            }
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// The trip form: name, start, end, walking preferences.
pub fn trip_form(trip: &Trip) -> Form {
    let p = &trip.preferences;
    let end = trip.end.as_ref();
    let fields = vec![
        Field::text("name", "trip name", trip.name.clone(), "a name for people"),
        Field::text(
            "start.place",
            "start place",
            trip.start.place.clone(),
            "a place id (edit places with p)",
        ),
        Field::text(
            "start.at",
            "leave after",
            fmt_datetime(trip.start.at),
            "earliest departure: 2026-12-14 07:00",
        ),
        Field::text(
            "end.place",
            "end place",
            end.and_then(|e| e.place.clone()).unwrap_or_default(),
            "a place id; empty: back at the start place",
        ),
        Field::text(
            "end.latest",
            "arrive by",
            end.and_then(|e| e.latest)
                .map(fmt_datetime)
                .unwrap_or_default(),
            "deadline at the end, or empty for none",
        ),
        Field::text(
            "preferences.walk_speed_kmh",
            "walk speed, km/h",
            p.walk_speed_kmh.to_string(),
            "between station and event",
        ),
        Field::text(
            "preferences.max_walk_m",
            "max walk, m",
            p.max_walk_m.to_string(),
            "farther stations are not used",
        ),
        Field::text(
            "preferences.backup_buffer_m",
            "backup buffer, m",
            p.backup_buffer_m.to_string(),
            "extra walk, so a backup station can be used",
        ),
        Field::text(
            "preferences.epsilon",
            "per charge stop",
            p.epsilon.to_string(),
            "tie-break weight ε per charging stop",
        ),
        Field::text(
            "preferences.cost",
            "weight on money",
            p.cost.to_string(),
            "what charging costs, beside the three weights (0: ignored)",
        ),
    ];
    Form::new(FormKind::Trip, "Trip: name, start and end", fields)
}

/// The trip with the name, start, end and preferences of the form.
pub fn build_trip(form: &Form, trip: &Trip) -> Result<Trip, Vec<(usize, String)>> {
    let day = default_date(trip);
    let mut out = trip.clone();
    let mut errors = Vec::new();
    let mut end = End {
        place: None,
        latest: None,
    };
    for (i, f) in form.fields.iter().enumerate() {
        let text = f.input.value().trim();
        let r: Result<(), String> = match f.key.as_str() {
            "name" => {
                out.name = text.to_string();
                Ok(())
            }
            "start.place" => {
                out.start = Start {
                    place: text.to_string(),
                    ..out.start.clone()
                };
                Ok(())
            }
            "start.at" => parse::datetime(text, day).map(|at| out.start.at = at),
            "end.place" => {
                end.place = (!text.is_empty()).then(|| text.to_string());
                Ok(())
            }
            "end.latest" => parse::opt_datetime(text, day).map(|t| end.latest = t),
            key => match parse::number(text) {
                Ok(x) => {
                    let p = &mut out.preferences;
                    match key {
                        "preferences.walk_speed_kmh" => p.walk_speed_kmh = x,
                        "preferences.max_walk_m" => p.max_walk_m = x,
                        "preferences.backup_buffer_m" => p.backup_buffer_m = x,
                        "preferences.epsilon" => p.epsilon = x,
                        "preferences.cost" => p.cost = x,
                        _ => {}
                    }
                    Ok(())
                }
                Err(e) => Err(e),
            },
        };
        if let Err(e) = r {
            errors.push((i, e));
        }
    }
    // An [end] that says nothing is no [end]; keep the user's explicit one otherwise.
    out.end = if end.place.is_none() && end.latest.is_none() && trip.end.is_none() {
        None
    } else {
        Some(end)
    };
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// The field key of an issue in the vehicle or trip form.
pub fn issue_key(kind: FormKind, path: &str) -> Option<String> {
    match kind {
        FormKind::Vehicle => {
            let rest = path.strip_prefix("vehicle.")?;
            let head = rest.split(['.', '[']).next().unwrap_or(rest);
            Some(format!("vehicle.{head}"))
        }
        FormKind::Trip => {
            let prefixes = [
                "name",
                "start.place",
                "start.at",
                "start",
                "end.place",
                "end.latest",
                "end",
                "preferences.",
            ];
            let hit = prefixes.iter().find(|p| path.starts_with(*p))?;
            Some(match *hit {
                "start" => "start.place".to_string(),
                "end" => "end.place".to_string(),
                "preferences." => path.to_string(),
                other => other.to_string(),
            })
        }
        _ => None,
    }
}

const PLACE_HINT: &str = "id = Name @ lat, lon   (optional: | 11 kW Type2 for a private charger)";
const STATION_HINT: &str = "id = Name @ lat, lon | 50 kW | CCS Type2 | points";

/// The places form: one line per place.
pub fn places_form(trip: &Trip) -> Form {
    let mut fields: Vec<Field> = trip
        .places
        .iter()
        .enumerate()
        .map(|(k, p)| {
            Field::text(
                format!("place.{k}"),
                format!("place {}", k + 1),
                fmt_place(p),
                PLACE_HINT,
            )
        })
        .collect();
    if fields.is_empty() {
        fields.push(Field::text("place.0", "place 1", "", PLACE_HINT));
    }
    Form::new(
        FormKind::Places,
        "Places (empty a line to remove it)",
        fields,
    )
}

/// The trip with the places of the form.
pub fn build_places(form: &Form, trip: &Trip) -> Result<Trip, Vec<(usize, String)>> {
    let mut out = trip.clone();
    let mut errors = Vec::new();
    out.places = form
        .list("place")
        .into_iter()
        .filter_map(|(i, text)| parse::place(text).map_err(|e| errors.push((i, e))).ok())
        .collect();
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// The stations form: one line per station.
pub fn stations_form(trip: &Trip) -> Form {
    let mut fields: Vec<Field> = trip
        .stations
        .iter()
        .enumerate()
        .map(|(k, s)| {
            Field::text(
                format!("station.{k}"),
                format!("station {}", k + 1),
                fmt_station(s),
                STATION_HINT,
            )
        })
        .collect();
    if fields.is_empty() {
        fields.push(Field::text("station.0", "station 1", "", STATION_HINT));
    }
    Form::new(
        FormKind::Stations,
        "Charging stations (empty a line to remove it)",
        fields,
    )
}

/// The trip with the stations of the form.
pub fn build_stations(form: &Form, trip: &Trip) -> Result<Trip, Vec<(usize, String)>> {
    let mut out = trip.clone();
    let mut errors = Vec::new();
    out.stations = form
        .list("station")
        .into_iter()
        .filter_map(|(i, text)| parse::station(text).map_err(|e| errors.push((i, e))).ok())
        .map(|mut s| {
            // The line has no room for the source: keep the one of the station of this id.
            s.source = trip
                .stations
                .iter()
                .find(|o| o.id == s.id)
                .and_then(|o| o.source.clone());
            s
        })
        .collect();
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}
