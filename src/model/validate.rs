//! Semantic validation of a [`Trip`]: every problem at once, each with a
//! code, the cause and what to do (STYLE habit 14).
//!
//! [`validate`] is pure and knows nothing about files: an [`Issue`] names
//! its field by a path such as `event[3].end`, `vehicle.reserve_km`,
//! `place[1].id` or `travel.distance_km[2][5]` (indices from 0, in the
//! trip's order), and `io` turns the path into a line of the file.
//!
//! Codes (E = error: the trip is refused; W = warning: it loads):
//!
//! | code | problem |
//! |------|---------|
//! | E001–E009 | reading the file (syntax, unknown field, wrong type, missing field, date-time, duration, location not exactly one, travel both detour and matrix, unknown event kind); see `io` |
//! | E010 | format version is not [`FORMAT`] |
//! | E011 | a number is not finite, or negative (or zero) where that is meaningless (also `travel.timeout_s`) |
//! | E012 | a fixed event ends before (or when) it starts |
//! | E013 | latitude or longitude out of range |
//! | E014 | reserve at or above the full range |
//! | E015 | range at the start above the full range |
//! | E016 | consumption (or consumption factor) ≤ 0 |
//! | E017 | a charging power ≤ 0 |
//! | E018 | no plug types, or an empty plug name |
//! | E019 | a negative weight |
//! | E020 | all three weights are zero |
//! | E021 | walking speed ≤ 0 |
//! | E022 | duplicate id (places and events share one namespace) |
//! | E023 | unknown place |
//! | E024 | a typed event without candidates |
//! | E025 | fixed events overlap each other or a separator's night |
//! | E026 | a negative duration |
//! | E027 | a flexible event's window is shorter than its duration |
//! | E028 | separators out of order |
//! | E029 | a separator that cannot be reached or left after the start |
//! | E030 | an event that cannot happen after the start |
//! | E031 | an event that cannot be over before the end deadline |
//! | E032 | the end deadline is before the start |
//! | E033 | duplicate id in the travel matrix |
//! | E034 | travel matrix of the wrong shape |
//! | E035 | a travel matrix entry that is negative or not finite |
//! | E036 | a location of the trip missing from the travel matrix |
//! | E037 | an empty id, or one with `#` (reserved for candidates) |
//! | E038 | a station with no charging points |
//! | E039 | a date-time more than [`MAX_TRIP_DAYS`] days after the start, or a longer duration |
//! | E040 | more than [`MAX_EVENTS`] events or [`MAX_LOCATIONS`] locations |
//! | E041 | unknown routing engine (`[travel] engine`); see `io` |
//! | E042 | a routing engine together with a detour or an explicit matrix; see `io` |
//! | E043 | an engine URL that cannot be used (not `http://HOST[:PORT][/path]`) |
//! | E044 | an engine profile that is not a profile name |
//! | E045 | a category event not resolved into candidates yet (run `evplan enrich`) |
//! | E046 | a category the OSM index does not know (reported by `evplan enrich`) |
//! | E047 | a charging curve whose points are not sorted by SoC, or lacks 0 % or 100 % |
//! | E048 | a charging curve point with a SoC outside 0–100 % or a power < 0 (or not finite) |
//! | E049 | a negative (or not finite) price per kWh or session fee |
//! | E050 | an unknown `[vehicle] preset` (reported while reading, see `io::presets`) |
//! | W001 | weights do not sum to 1 (they are scaled to sum 1) |
//! | W002 | detour below 1 (roads shorter than the great circle) |
//! | W003 | the range at the start is below the reserve |

use chrono::{NaiveDateTime, Timelike};

use super::Trip;

mod category;
mod curves;
mod engine;
mod ids;
mod limits;
mod matrix;
mod numbers;
mod times;

pub use engine::url_problem;
pub use limits::{MAX_EVENTS, MAX_LOCATIONS, MAX_TRIP_DAYS};

/// The file format version this build reads and writes.
pub use super::trip::FORMAT;

/// How bad an issue is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The trip cannot be planned.
    Error,
    /// The trip can be planned, but probably not as meant.
    Warning,
}

/// One semantic problem of a trip.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// The field path, e.g. `event[3].end`.
    pub field: String,
    /// A stable code, e.g. `E012`.
    pub code: &'static str,
    /// The cause.
    pub message: String,
    /// What to do about it.
    pub hint: String,
    /// Error or warning.
    pub severity: Severity,
}

impl Issue {
    /// Whether this issue stops the trip from being planned.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Every semantic problem of `trip`, errors and warnings.
pub fn validate(trip: &Trip) -> Vec<Issue> {
    let mut found = Found::default();
    if trip.format != FORMAT {
        found.error(
            "format",
            "E010",
            format!("format version {} is not supported", trip.format),
            format!("this evplan reads format = {FORMAT}"),
        );
    }
    numbers::check(trip, &mut found);
    curves::tariffs(trip, &mut found);
    limits::check(trip, &mut found);
    ids::check(trip, &mut found);
    times::check(trip, &mut found);
    matrix::check(trip, &mut found);
    engine::check(trip, &mut found);
    category::check(trip, &mut found);
    found.issues
}

/// The issues found so far.
#[derive(Default)]
struct Found {
    issues: Vec<Issue>,
}

impl Found {
    fn push(
        &mut self,
        severity: Severity,
        field: &str,
        code: &'static str,
        message: String,
        hint: String,
    ) {
        self.issues.push(Issue {
            field: field.to_string(),
            code,
            message,
            hint,
            severity,
        });
    }

    /// Records an error.
    fn error(
        &mut self,
        field: &str,
        code: &'static str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) {
        self.push(Severity::Error, field, code, message.into(), hint.into());
    }

    /// Records a warning.
    fn warn(
        &mut self,
        field: &str,
        code: &'static str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) {
        self.push(Severity::Warning, field, code, message.into(), hint.into());
    }
}

/// A number for messages: `1e300` rather than 301 digits.
fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && (x.abs() >= 1e9 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// An instant for messages: `2026-12-14 09:00` (seconds only when not zero).
fn when(t: NaiveDateTime) -> String {
    if t.second() == 0 && t.nanosecond() == 0 {
        t.format("%Y-%m-%d %H:%M").to_string()
    } else {
        t.format("%Y-%m-%d %H:%M:%S").to_string()
    }
}

/// Two instants for messages, the second without its date when it is the same day.
fn two(a: NaiveDateTime, b: NaiveDateTime) -> (String, String) {
    let (x, y) = (when(a), when(b));
    if a.date() == b.date() {
        (x[11..].to_string(), y[11..].to_string())
    } else {
        (x, y)
    }
}

#[cfg(test)]
mod tests;
