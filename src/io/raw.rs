//! The trip file as written (DESIGN §1), before conversion to the model.
//!
//! Every table denies unknown fields. Date-times and durations stay
//! [`toml::Value`]s here so that their conversion can report every bad
//! value at once (see `convert`).

use serde::Deserialize;
use toml::Value;

/// `[vehicle]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [vehicle] table")]
pub(super) struct RawVehicle {
    pub preset: Option<String>,
    pub range_km: Option<f64>,
    pub max_range_km: Option<f64>,
    pub reserve_km: Option<f64>,
    pub consumption_kwh_per_100km: Option<f64>,
    pub max_dc_kw: Option<f64>,
    pub max_ac_kw: Option<f64>,
    pub plugs: Option<Vec<String>>,
    pub consumption_factor: Option<f64>,
    pub dc_curve: Option<Vec<[f64; 2]>>,
    pub ac_curve: Option<Vec<[f64; 2]>>,
}

/// `[preferences]`: every field optional.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [preferences] table")]
pub(super) struct RawPreferences {
    pub distance: Option<f64>,
    pub time: Option<f64>,
    pub charge: Option<f64>,
    pub epsilon: Option<f64>,
    pub cost: Option<f64>,
    pub walk_speed_kmh: Option<f64>,
    pub max_walk_m: Option<f64>,
    pub backup_buffer_m: Option<f64>,
}

/// One `[[place]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [[place]] table")]
pub(super) struct RawPlace {
    pub id: String,
    pub name: Option<String>,
    pub lat: f64,
    pub lon: f64,
    pub charger: Option<RawCharger>,
}

/// `charger = { power_kw, plug }` of a place.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table { power_kw = .., plug = \"..\" }"
)]
pub(super) struct RawCharger {
    pub power_kw: f64,
    pub plug: String,
    pub price_per_kwh: Option<f64>,
    pub session_fee: Option<f64>,
}

/// `[start]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [start] table")]
pub(super) struct RawStart {
    pub place: String,
    pub at: Value,
}

/// `[end]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an [end] table")]
pub(super) struct RawEnd {
    pub place: Option<String>,
    pub latest: Option<Value>,
}

/// The location fields that every kind of event has.
#[derive(Debug, Clone, Copy)]
pub(super) struct RawLocation<'a> {
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub place: Option<&'a str>,
    pub candidates: Option<&'a [RawCandidate]>,
}

/// An `[[event]]` with `kind = "fixed"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an [[event]] table")]
pub(super) struct RawFixed {
    #[allow(dead_code)] // read before choosing this struct
    pub kind: String,
    pub id: String,
    pub name: Option<String>,
    pub start: Value,
    pub end: Value,
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub place: Option<String>,
    pub candidates: Option<Vec<RawCandidate>>,
}

/// An `[[event]]` with `kind = "flexible"`: a location, or `category` with
/// `near`, `radius_m`, `max_candidates` (resolved by `evplan enrich`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an [[event]] table")]
pub(super) struct RawFlexible {
    #[allow(dead_code)] // read before choosing this struct
    pub kind: String,
    pub id: String,
    pub name: Option<String>,
    pub duration: Value,
    pub earliest: Option<Value>,
    pub latest: Option<Value>,
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub place: Option<String>,
    pub candidates: Option<Vec<RawCandidate>>,
    pub category: Option<String>,
    pub near: Option<String>,
    pub radius_m: Option<f64>,
    pub max_candidates: Option<u32>,
}

/// An `[[event]]` with `kind = "separator"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an [[event]] table")]
pub(super) struct RawSeparator {
    #[allow(dead_code)] // read before choosing this struct
    pub kind: String,
    pub id: String,
    pub name: Option<String>,
    pub latest_arrival: Value,
    pub earliest_departure: Value,
    pub min_duration: Value,
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub place: Option<String>,
    pub candidates: Option<Vec<RawCandidate>>,
}

macro_rules! location_of {
    ($t:ty) => {
        impl $t {
            /// The location fields.
            pub fn location(&self) -> RawLocation<'_> {
                RawLocation {
                    lat: self.lat,
                    lon: self.lon,
                    place: self.place.as_deref(),
                    candidates: self.candidates.as_deref(),
                }
            }
        }
    };
}
location_of!(RawFixed);
location_of!(RawFlexible);
location_of!(RawSeparator);

/// One candidate of a typed event: `{ name, lat, lon }` or `{ name?, place }`,
/// with an optional `source`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a candidate { name = .., lat = .., lon = .. } or { place = \"id\" }"
)]
pub(super) struct RawCandidate {
    pub name: Option<String>,
    pub lat: Option<f64>,
    pub lon: Option<f64>,
    pub place: Option<String>,
    pub source: Option<String>,
}

/// One `[[station]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [[station]] table")]
pub(super) struct RawStation {
    pub id: String,
    pub name: Option<String>,
    pub lat: f64,
    pub lon: f64,
    pub power_kw: f64,
    pub plugs: Vec<String>,
    pub points: Option<u32>,
    pub source: Option<String>,
    pub price_per_kwh: Option<f64>,
    pub session_fee: Option<f64>,
}

/// `[travel]`: `detour`, or `ids` + `distance_km` + `duration_min`, or
/// `engine` + `url` (+ `profile`, `timeout_s`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a [travel] table")]
pub(super) struct RawTravel {
    pub detour: Option<f64>,
    pub ids: Option<Vec<String>>,
    pub distance_km: Option<Vec<Vec<f64>>>,
    pub duration_min: Option<Vec<Vec<f64>>>,
    pub engine: Option<String>,
    pub url: Option<String>,
    pub profile: Option<String>,
    pub timeout_s: Option<f64>,
}
