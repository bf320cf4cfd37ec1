//! The trip as the user wrote it: vehicle, preferences, places, start and end,
//! events, stations and the travel model (DESIGN §1).
//!
//! These types are plain data, free of file concerns: `io` turns TOML into a
//! [`Trip`] (and back) and `validate` checks one for every semantic problem.
//! Units follow one convention across the crate: distances in km, powers in
//! kW, durations as [`chrono::TimeDelta`], instants as wall-clock
//! [`chrono::NaiveDateTime`] (a TOML local date-time, no zone).

mod event;
mod trip;
pub mod validate;

pub use event::{
    Candidate, CategoryQuery, DEFAULT_MAX_CANDIDATES, DEFAULT_RADIUS_M, Event, EventKind, Location,
    Site,
};
pub use trip::{
    Charger, Coord, End, EngineKind, EngineSpec, FORMAT, Place, Preferences, Start, Station,
    Travel, TravelMatrix, Trip, Vehicle,
};
pub use trip::{CurvePoint, Curves, Tariff};
