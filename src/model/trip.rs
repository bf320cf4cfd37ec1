//! The trip and everything in it but the events.

use chrono::NaiveDateTime;

use super::event::Event;

/// The file format version this build reads and writes.
pub const FORMAT: u32 = 1;

/// One trip: everything the planner needs, in the user's order.
#[derive(Debug, Clone, PartialEq)]
pub struct Trip {
    /// File format version (always [`FORMAT`] after loading).
    pub format: u32,
    /// A name for people.
    pub name: String,
    /// The car.
    pub vehicle: Vehicle,
    /// Objective weights and walking settings.
    pub preferences: Preferences,
    /// Named places that events, start and end refer to.
    pub places: Vec<Place>,
    /// Where and when the trip starts.
    pub start: Start,
    /// Where the trip ends; `None` means "back at the start place, no deadline".
    pub end: Option<End>,
    /// Events in the user's order (not the visit order).
    pub events: Vec<Event>,
    /// Public charging stations.
    pub stations: Vec<Station>,
    /// The travel model; `None` means the geographic default with detour 1.3.
    pub travel: Option<Travel>,
}

impl Trip {
    /// The place with this id.
    pub fn place(&self, id: &str) -> Option<&Place> {
        self.places.iter().find(|p| p.id == id)
    }

    /// The event with this id.
    pub fn event(&self, id: &str) -> Option<&Event> {
        self.events.iter().find(|e| e.id == id)
    }

    /// The id of the end place (the start place when `[end]` is absent).
    pub fn end_place(&self) -> &str {
        self.end
            .as_ref()
            .and_then(|e| e.place.as_deref())
            .unwrap_or(&self.start.place)
    }

    /// The deadline for arriving at the end, if any.
    pub fn end_latest(&self) -> Option<NaiveDateTime> {
        self.end.as_ref().and_then(|e| e.latest)
    }
}

/// The electric vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Remaining range at the start, km (k at node 0).
    pub range_km: f64,
    /// Range of a full battery, km (k_max).
    pub max_range_km: f64,
    /// Never arrive anywhere with less, km (k_min).
    pub reserve_km: f64,
    /// Energy use, kWh per 100 km: turns charging power into range.
    pub consumption_kwh_per_100km: f64,
    /// Highest DC charging power the car accepts, kW.
    pub max_dc_kw: f64,
    /// Highest AC charging power the car accepts, kW.
    pub max_ac_kw: f64,
    /// Plug types the car has (compared case-insensitively).
    pub plugs: Vec<String>,
    /// Range used per driven km (1.0 = the range is in driven km; 1.2 in winter).
    pub consumption_factor: f64,
    /// Charging curves (power the car accepts by state of charge); absent: flat.
    pub curves: Curves,
    /// The preset the missing fields were filled from (`assets/vehicles.toml`).
    pub preset: Option<String>,
}

/// The charging curves of a vehicle: `None` means flat at `max_dc_kw` / `max_ac_kw`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curves {
    /// `dc_curve`: the DC power limit over the state of charge.
    pub dc: Option<Vec<CurvePoint>>,
    /// `ac_curve`: the AC power limit over the state of charge.
    pub ac: Option<Vec<CurvePoint>>,
}

/// One point `[soc_pct, kw]` of a charging curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// State of charge, % of `max_range_km` (0..=100).
    pub soc_pct: f64,
    /// Power the car accepts there, kW (≥ 0).
    pub kw: f64,
}

/// What charging costs at a charger; both parts optional (absent: free).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tariff {
    /// Price per kWh charged (currency units of the user's choice).
    pub price_per_kwh: Option<f64>,
    /// Fixed price per charging session.
    pub session_fee: Option<f64>,
}

/// The driver's preferences (DESIGN §1, §3, §5).
#[derive(Debug, Clone, PartialEq)]
pub struct Preferences {
    /// Weight on driven distance, w_d.
    pub distance: f64,
    /// Weight on the end of each day, w_t.
    pub time: f64,
    /// Weight on a full battery at the end, w_c.
    pub charge: f64,
    /// Tie-break weight per charging session, ε.
    pub epsilon: f64,
    /// Weight on what charging costs, w_m (0: money is not planned for;
    /// outside the sum-to-1 of the other three, docs/normalisers.md).
    pub cost: f64,
    /// Walking speed between station and event, km/h.
    pub walk_speed_kmh: f64,
    /// Stations farther than this from an event are not considered, m.
    pub max_walk_m: f64,
    /// Extra walk added to every station walk, m (so a backup can be used).
    pub backup_buffer_m: f64,
}

impl Default for Preferences {
    fn default() -> Self {
        Preferences {
            distance: 0.4,
            time: 0.4,
            charge: 0.2,
            epsilon: 0.001,
            cost: 0.0,
            walk_speed_kmh: 4.5,
            max_walk_m: 600.0,
            backup_buffer_m: 150.0,
        }
    }
}

impl Preferences {
    /// The three weights scaled to sum to 1 (unchanged when they already do
    /// or are all zero).
    pub fn normalised_weights(&self) -> (f64, f64, f64) {
        let sum = self.distance + self.time + self.charge;
        if sum > 0.0 {
            (self.distance / sum, self.time / sum, self.charge / sum)
        } else {
            (self.distance, self.time, self.charge)
        }
    }
}

/// A point on the earth, degrees (WGS84).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coord {
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east.
    pub lon: f64,
}

/// A named place: home, office, hotel.
#[derive(Debug, Clone, PartialEq)]
pub struct Place {
    /// Unique id, referred to by `place = "id"`.
    pub id: String,
    /// Name for people.
    pub name: String,
    /// Where it is.
    pub coord: Coord,
    /// A private charger at the place (no walk).
    pub charger: Option<Charger>,
}

/// A private charger (a wallbox at home).
#[derive(Debug, Clone, PartialEq)]
pub struct Charger {
    /// Power, kW.
    pub power_kw: f64,
    /// Plug type.
    pub plug: String,
    /// What charging there costs (the home tariff).
    pub tariff: Tariff,
}

/// The start of the trip.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// Place id.
    pub place: String,
    /// Earliest departure.
    pub at: NaiveDateTime,
}

/// The end of the trip, as written in `[end]`.
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    /// Place id; `None` means the start place.
    pub place: Option<String>,
    /// Deadline for arriving at the end.
    pub latest: Option<NaiveDateTime>,
}

/// A public charging station.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Unique id.
    pub id: String,
    /// Name for people.
    pub name: String,
    /// Where it is.
    pub coord: Coord,
    /// Power per point, kW.
    pub power_kw: f64,
    /// Plug types offered.
    pub plugs: Vec<String>,
    /// Number of charging points.
    pub points: u32,
    /// Where the station came from, e.g. `osm:way/42` (kept, not planned on).
    pub source: Option<String>,
    /// What charging there costs.
    pub tariff: Tariff,
}

/// How travel distance and time between locations are found (DESIGN §2).
#[derive(Debug, Clone, PartialEq)]
pub enum Travel {
    /// Great-circle distance × detour, time from speed bands.
    Geographic {
        /// Road distance per great-circle distance (default 1.3).
        detour: f64,
    },
    /// An explicit matrix that replaces the geographic model.
    Matrix(TravelMatrix),
    /// A routing engine that the matrix is fetched from before planning
    /// (`travel::resolve` turns it into [`Travel::Matrix`]).
    Engine(EngineSpec),
}

/// The routing engines evplan can ask for a matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineKind {
    /// Valhalla's `/sources_to_targets`.
    Valhalla,
    /// OSRM's `/table/v1`.
    Osrm,
}

impl EngineKind {
    /// Every engine, in the order they are listed to users.
    pub const ALL: [EngineKind; 2] = [EngineKind::Valhalla, EngineKind::Osrm];

    /// The name used in trip files: `"valhalla"`, `"osrm"`.
    pub fn as_str(self) -> &'static str {
        match self {
            EngineKind::Valhalla => "valhalla",
            EngineKind::Osrm => "osrm",
        }
    }

    /// The engine of this name (exact, lower case).
    pub fn parse(name: &str) -> Option<EngineKind> {
        EngineKind::ALL.into_iter().find(|k| k.as_str() == name)
    }

    /// The car profile: Valhalla's costing `"auto"`, OSRM's `"driving"`.
    pub fn default_profile(self) -> &'static str {
        match self {
            EngineKind::Valhalla => "auto",
            EngineKind::Osrm => "driving",
        }
    }
}

/// `[travel] engine = .., url = .., profile = .., timeout_s = ..`.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineSpec {
    /// Which engine.
    pub kind: EngineKind,
    /// Base URL of the server, e.g. `http://127.0.0.1:8002`.
    pub url: String,
    /// Valhalla costing or OSRM profile; `None` means the car default.
    pub profile: Option<String>,
    /// Timeout of one request, seconds; `None` means the default (30 s).
    pub timeout_s: Option<f64>,
}

impl EngineSpec {
    /// The default timeout of one request, seconds.
    pub const DEFAULT_TIMEOUT_S: f64 = 30.0;

    /// The profile in use (the written one or the engine's car default).
    pub fn profile(&self) -> &str {
        self.profile
            .as_deref()
            .unwrap_or(self.kind.default_profile())
    }

    /// The timeout of one request in use, seconds.
    pub fn timeout(&self) -> f64 {
        self.timeout_s.unwrap_or(Self::DEFAULT_TIMEOUT_S)
    }
}

/// An explicit distance and duration matrix over location ids.
#[derive(Debug, Clone, PartialEq)]
pub struct TravelMatrix {
    /// Location ids: place ids, event ids, candidates as `"event#k"`.
    pub ids: Vec<String>,
    /// Road distance, km, `distance_km[from][to]`.
    pub distance_km: Vec<Vec<f64>>,
    /// Driving time, minutes, `duration_min[from][to]`.
    pub duration_min: Vec<Vec<f64>>,
}
