//! Reading each section of the document into the model, collecting problems.

use toml::de::{DeTable, DeValue};

use super::event::event;
use super::{read_table, read_value};
use crate::io::convert::{self, Sink};
use crate::io::raw::{
    RawEnd, RawPlace, RawPreferences, RawStart, RawStation, RawTravel, RawVehicle,
};
use crate::model::validate::{FORMAT, Issue};
use crate::model::{
    Charger, Coord, CurvePoint, Curves, End, Place, Preferences, Start, Station, Tariff, Trip,
    Vehicle,
};

/// The top-level keys of a trip file.
const TOP: [&str; 10] = [
    "format",
    "name",
    "vehicle",
    "preferences",
    "place",
    "start",
    "end",
    "event",
    "station",
    "travel",
];

/// The default road detour of the geographic travel model (DESIGN §2).
pub(crate) const DEFAULT_DETOUR: f64 = 1.3;

/// What could be read: a trip of the good items, and where they came from.
pub(super) struct Read {
    /// The trip (complete when no problem was found).
    pub trip: Trip,
    /// File index of each place, event and station of `trip`.
    places: Vec<usize>,
    events: Vec<usize>,
    stations: Vec<usize>,
    /// Ids of places that could not be read.
    dropped_places: Vec<String>,
}

impl Read {
    /// A model field path as a file path (items that were left out shift indices).
    pub fn file_path(&self, field: &str) -> Option<String> {
        let maps = [
            ("event[", &self.events),
            ("place[", &self.places),
            ("station[", &self.stations),
        ];
        for (prefix, map) in maps {
            if let Some(rest) = field.strip_prefix(prefix) {
                let (num, tail) = rest.split_once(']')?;
                let i: usize = num.parse().ok()?;
                return Some(format!("{prefix}{}]{tail}", map.get(i)?));
            }
        }
        Some(field.to_string())
    }

    /// Whether an issue only arises because a bad place was left out.
    pub fn refers_to_dropped(&self, issue: &Issue) -> bool {
        issue.code == "E023"
            && self
                .dropped_places
                .iter()
                .any(|id| issue.message.contains(&format!("\"{id}\"")))
    }
}

/// Reads every section; `None` when `[vehicle]` or `[start]` is unusable.
pub(super) fn read(table: &DeTable<'_>, file: &str, sink: &mut Sink<'_>) -> Option<Read> {
    for key in table.keys() {
        if !TOP.contains(&key.get_ref().as_ref()) {
            sink.push(
                key.get_ref(),
                "E002",
                format!("unknown field `{}`", key.get_ref()),
                format!(
                    "remove it or fix the spelling; expected one of {}",
                    TOP.join(", ")
                ),
            );
        }
    }
    let format = match table.get("format") {
        None => {
            sink.push(
                "format",
                "E004",
                "missing field `format`",
                "add `format = 1` at the top",
            );
            FORMAT
        }
        Some(v) => read_value::<u32>(v, "format", sink).unwrap_or(FORMAT),
    };
    let name = match table.get("name") {
        None => Some(default_name(file)),
        Some(v) => read_value::<String>(v, "name", sink),
    };
    let vehicle = required::<RawVehicle>(table, "vehicle", sink).and_then(|v| vehicle(v, sink));
    let preferences = table
        .get("preferences")
        .and_then(|v| read_table::<RawPreferences>(v, "preferences", "[preferences]", sink))
        .map(preferences)
        .unwrap_or_default();

    let raw_places: Vec<Option<RawPlace>> = list(table, "place", sink);
    let place_name = |id: &str| {
        raw_places
            .iter()
            .flatten()
            .find(|p| p.id == id)
            .map(|p| p.name.clone().unwrap_or_else(|| p.id.clone()))
    };
    let start = required::<RawStart>(table, "start", sink).and_then(|s| {
        let at = convert::datetime(&s.at, "start.at", sink)?;
        Some(Start { place: s.place, at })
    });
    let end = table
        .get("end")
        .and_then(|v| read_table::<RawEnd>(v, "end", "[end]", sink))
        .and_then(|e| {
            let latest = convert::opt_datetime(e.latest.as_ref(), "end.latest", sink)?;
            Some(End {
                place: e.place,
                latest,
            })
        });
    let end_ok = table.get("end").is_none() || end.is_some();

    let mut events = Vec::new();
    let mut event_map = Vec::new();
    if let Some(v) = array(table, "event", sink) {
        for (i, item) in v.iter().enumerate() {
            if let Some(e) = event(item, &format!("event[{i}]"), &place_name, sink) {
                events.push(e);
                event_map.push(i);
            }
        }
    }
    let (stations, station_map) = indexed(list::<RawStation>(table, "station", sink), station);
    let travel = table
        .get("travel")
        .and_then(|v| read_table::<RawTravel>(v, "travel", "[travel]", sink))
        .and_then(|t| super::travel::travel(t, sink));

    let dropped_places = (0..raw_places.len())
        .filter(|&i| raw_places[i].is_none())
        .filter_map(|i| sink.index().id(&format!("place[{i}]")).map(str::to_string))
        .collect();
    let (places, place_map) = indexed(raw_places, place);
    let trip = Trip {
        format,
        name: name.unwrap_or_default(),
        vehicle: vehicle?,
        preferences,
        places,
        start: start?,
        end: if end_ok { end } else { None },
        events,
        stations,
        travel,
    };
    Some(Read {
        trip,
        places: place_map,
        events: event_map,
        stations: station_map,
        dropped_places,
    })
}

/// The trip's name when the file has none: the file's stem.
fn default_name(file: &str) -> String {
    std::path::Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// A required table.
fn required<T: serde::de::DeserializeOwned>(
    table: &DeTable<'_>,
    key: &str,
    sink: &mut Sink<'_>,
) -> Option<T> {
    match table.get(key) {
        Some(v) => read_table(v, key, &format!("[{key}]"), sink),
        None => {
            let fields = match key {
                "vehicle" => {
                    "range_km, max_range_km, reserve_km, consumption_kwh_per_100km, max_dc_kw, max_ac_kw, plugs"
                }
                "start" => "place = \"id\" and at = 2026-12-14T07:00:00",
                _ => "its fields",
            };
            sink.push(
                key,
                "E004",
                format!("missing table [{key}]"),
                format!("add a [{key}] table with {fields}"),
            );
            None
        }
    }
}

/// The items of an array of tables such as `[[event]]`.
fn array<'t, 'i>(
    table: &'t DeTable<'i>,
    key: &str,
    sink: &mut Sink<'_>,
) -> Option<&'t [toml::Spanned<DeValue<'i>>]> {
    let v = table.get(key)?;
    match v.get_ref() {
        DeValue::Array(a) => Some(a),
        other => {
            sink.push(
                key,
                "E003",
                format!("expected [[{key}]] tables, found {}", other.type_str()),
                format!("write each item under its own [[{key}]] header (double brackets)"),
            );
            None
        }
    }
}

/// Each item of an array of tables, read on its own (`None` where bad).
fn list<T: serde::de::DeserializeOwned>(
    table: &DeTable<'_>,
    key: &str,
    sink: &mut Sink<'_>,
) -> Vec<Option<T>> {
    let Some(items) = array(table, key, sink) else {
        return Vec::new();
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| read_table(item, &format!("{key}[{i}]"), &format!("[[{key}]]"), sink))
        .collect()
}

/// The good items, converted, with their file indices.
fn indexed<R, T>(raw: Vec<Option<R>>, f: fn(R) -> T) -> (Vec<T>, Vec<usize>) {
    raw.into_iter()
        .enumerate()
        .filter_map(|(i, r)| r.map(|r| (f(r), i)))
        .unzip()
}

/// The vehicle, with the fields it does not set taken from its preset
/// (`io::presets`); `None` after reporting an unknown preset or a missing field.
fn vehicle(v: RawVehicle, sink: &mut Sink<'_>) -> Option<Vehicle> {
    let preset = match v.preset.as_deref() {
        None => None,
        Some(id) => {
            let found = super::super::presets::find(id);
            if found.is_none() {
                let ids: Vec<&str> = super::super::presets::all()
                    .iter()
                    .map(|p| p.id.as_str())
                    .collect();
                sink.push(
                    "vehicle.preset",
                    "E050",
                    format!("unknown vehicle preset `{id}`"),
                    format!("use one of: {}", ids.join(", ")),
                );
                return None;
            }
            found
        }
    };
    let mut missing = Vec::new();
    let mut get = |name: &'static str, own: Option<f64>, from: Option<f64>| {
        own.or(from).or_else(|| {
            missing.push(name);
            None
        })
    };
    let range_km = get("range_km", v.range_km, None);
    let reserve_km = get("reserve_km", v.reserve_km, None);
    let max_range_km = get(
        "max_range_km",
        v.max_range_km,
        preset.map(|p| p.max_range_km),
    );
    let consumption = get(
        "consumption_kwh_per_100km",
        v.consumption_kwh_per_100km,
        preset.map(|p| p.consumption_kwh_per_100km),
    );
    let max_dc_kw = get("max_dc_kw", v.max_dc_kw, preset.map(|p| p.max_dc_kw));
    let max_ac_kw = get("max_ac_kw", v.max_ac_kw, preset.map(|p| p.max_ac_kw));
    let plugs = v.plugs.or_else(|| preset.map(|p| p.plugs.clone()));
    if plugs.is_none() {
        missing.push("plugs");
    }
    for name in &missing {
        sink.push(
            "vehicle",
            "E004",
            format!("missing field `{name}`"),
            format!("add {name} = … to [vehicle], or a preset = \"…\" that gives it"),
        );
    }
    Some(Vehicle {
        range_km: range_km?,
        max_range_km: max_range_km?,
        reserve_km: reserve_km?,
        consumption_kwh_per_100km: consumption?,
        max_dc_kw: max_dc_kw?,
        max_ac_kw: max_ac_kw?,
        plugs: plugs?,
        consumption_factor: v.consumption_factor.unwrap_or(1.0),
        curves: Curves {
            dc: v
                .dc_curve
                .map(curve)
                .or_else(|| preset.map(|p| p.dc_curve.clone())),
            ac: v
                .ac_curve
                .map(curve)
                .or_else(|| preset.map(|p| p.ac_curve.clone())),
        },
        preset: v.preset,
    })
}

/// `[[soc_pct, kw], ...]` as curve points.
fn curve(points: Vec<[f64; 2]>) -> Vec<CurvePoint> {
    points
        .into_iter()
        .map(|[soc_pct, kw]| CurvePoint { soc_pct, kw })
        .collect()
}

fn preferences(p: RawPreferences) -> Preferences {
    let d = Preferences::default();
    Preferences {
        distance: p.distance.unwrap_or(d.distance),
        time: p.time.unwrap_or(d.time),
        charge: p.charge.unwrap_or(d.charge),
        epsilon: p.epsilon.unwrap_or(d.epsilon),
        cost: p.cost.unwrap_or(d.cost),
        walk_speed_kmh: p.walk_speed_kmh.unwrap_or(d.walk_speed_kmh),
        max_walk_m: p.max_walk_m.unwrap_or(d.max_walk_m),
        backup_buffer_m: p.backup_buffer_m.unwrap_or(d.backup_buffer_m),
    }
}

fn place(p: RawPlace) -> Place {
    Place {
        name: p.name.unwrap_or_else(|| p.id.clone()),
        id: p.id,
        coord: Coord {
            lat: p.lat,
            lon: p.lon,
        },
        charger: p.charger.map(|c| Charger {
            power_kw: c.power_kw,
            plug: c.plug,
            tariff: Tariff {
                price_per_kwh: c.price_per_kwh,
                session_fee: c.session_fee,
            },
        }),
    }
}

fn station(s: RawStation) -> Station {
    Station {
        name: s.name.unwrap_or_else(|| s.id.clone()),
        id: s.id,
        coord: Coord {
            lat: s.lat,
            lon: s.lon,
        },
        power_kw: s.power_kw,
        plugs: s.plugs,
        points: s.points.unwrap_or(1),
        source: s.source,
        tariff: Tariff {
            price_per_kwh: s.price_per_kwh,
            session_fee: s.session_fee,
        },
    }
}
