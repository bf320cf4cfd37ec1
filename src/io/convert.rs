//! Raw file values to model values: date-times, durations, locations.
//!
//! Each function records a [`Problem`] in the [`Sink`] and returns `None`
//! when the value is bad, so that every bad value is reported at once.

use chrono::{NaiveDate, NaiveDateTime, NaiveTime, TimeDelta};
use toml::Value;

use super::problem::Problem;
use super::raw::{RawCandidate, RawLocation};
use super::spans::SpanIndex;
use crate::model::{Candidate, Coord, Location, Site};

/// Collects problems, placing each by its field path.
pub(super) struct Sink<'a> {
    file: &'a str,
    index: &'a SpanIndex,
    /// The problems found so far.
    pub problems: Vec<Problem>,
}

impl<'a> Sink<'a> {
    /// An empty sink for `file`.
    pub fn new(file: &'a str, index: &'a SpanIndex) -> Sink<'a> {
        Sink {
            file,
            index,
            problems: Vec::new(),
        }
    }

    /// The problem at `path` (placed on its line, labelled with item ids).
    pub fn problem(
        &self,
        path: &str,
        code: &'static str,
        message: String,
        hint: String,
    ) -> Problem {
        Problem {
            file: self.file.to_string(),
            line: Some(self.index.line(path)),
            field: self.index.label(path),
            code,
            message,
            hint,
        }
    }

    /// Records a problem.
    pub fn push(
        &mut self,
        path: &str,
        code: &'static str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) {
        let p = self.problem(path, code, message.into(), hint.into());
        self.problems.push(p);
    }

    /// The index of the document.
    pub fn index(&self) -> &SpanIndex {
        self.index
    }
}

const DATETIME_HINT: &str = "write a local date-time like 2026-12-14T09:00:00 (no time zone)";

/// A local date-time: a native TOML local date-time or a quoted one.
pub(super) fn datetime(value: &Value, path: &str, sink: &mut Sink<'_>) -> Option<NaiveDateTime> {
    let parsed = match value {
        Value::Datetime(dt) => Ok(*dt),
        Value::String(s) => s
            .trim()
            .parse::<toml::value::Datetime>()
            .map_err(|_| format!("\"{s}\" is not a date-time")),
        other => Err(format!("expected a date-time, found {}", other.type_str())),
    };
    let dt = match parsed {
        Ok(dt) => dt,
        Err(message) => {
            sink.push(path, "E005", message, DATETIME_HINT);
            return None;
        }
    };
    let (Some(date), Some(time)) = (dt.date, dt.time) else {
        sink.push(
            path,
            "E005",
            format!("{dt} is not a date and a time"),
            DATETIME_HINT,
        );
        return None;
    };
    if dt.offset.is_some() {
        sink.push(
            path,
            "E005",
            format!("{dt} has a time zone offset; times are local wall-clock times"),
            "remove the offset (Z or +01:00)",
        );
        return None;
    }
    let day = NaiveDate::from_ymd_opt(date.year.into(), date.month.into(), date.day.into());
    let clock = NaiveTime::from_hms_nano_opt(
        time.hour.into(),
        time.minute.into(),
        time.second.unwrap_or(0).into(),
        time.nanosecond.unwrap_or(0),
    );
    match (day, clock) {
        (Some(d), Some(t)) => Some(NaiveDateTime::new(d, t)),
        _ => {
            sink.push(
                path,
                "E005",
                format!("{dt} is not a valid date-time"),
                DATETIME_HINT,
            );
            None
        }
    }
}

/// An optional date-time.
pub(super) fn opt_datetime(
    value: Option<&Value>,
    path: &str,
    sink: &mut Sink<'_>,
) -> Option<Option<NaiveDateTime>> {
    match value {
        None => Some(None),
        Some(v) => datetime(v, path, sink).map(Some),
    }
}

const DURATION_HINT: &str = "write a duration like \"45m\", \"1h30m\" or \"10h\"";

/// A non-negative duration written as a string (`"45m"`, `"1h30m"`, `"0s"`).
pub(super) fn duration(value: &Value, path: &str, sink: &mut Sink<'_>) -> Option<TimeDelta> {
    let Value::String(s) = value else {
        sink.push(
            path,
            "E006",
            format!("expected a duration string, found {}", value.type_str()),
            DURATION_HINT,
        );
        return None;
    };
    if s.trim_start().starts_with('-') {
        sink.push(
            path,
            "E006",
            format!("duration \"{s}\" is negative"),
            DURATION_HINT,
        );
        return None;
    }
    match humantime::parse_duration(s.trim()) {
        Ok(d) => match TimeDelta::from_std(d) {
            Ok(d) => Some(d),
            Err(_) => {
                sink.push(
                    path,
                    "E006",
                    format!("duration \"{s}\" is too long"),
                    DURATION_HINT,
                );
                None
            }
        },
        Err(e) => {
            sink.push(
                path,
                "E006",
                format!("\"{s}\" is not a duration ({e})"),
                DURATION_HINT,
            );
            None
        }
    }
}

const LOCATION_HINT: &str = "give exactly one of lat + lon, place = \"id\" or candidates = [...]";

/// A site from `lat`/`lon` or `place`, exactly one of them.
fn site(
    lat: Option<f64>,
    lon: Option<f64>,
    place: Option<&str>,
    path: &str,
    sink: &mut Sink<'_>,
) -> Option<Site> {
    match (lat, lon, place) {
        (Some(lat), Some(lon), None) => Some(Site::Coord(Coord { lat, lon })),
        (None, None, Some(p)) => Some(Site::Place(p.to_string())),
        (Some(_), None, None) => {
            sink.push(
                &format!("{path}.lon"),
                "E007",
                "lat is given without lon",
                "add lon",
            );
            None
        }
        (None, Some(_), None) => {
            sink.push(
                &format!("{path}.lat"),
                "E007",
                "lon is given without lat",
                "add lat",
            );
            None
        }
        (None, None, None) => {
            sink.push(path, "E007", "no location", LOCATION_HINT);
            None
        }
        (_, _, Some(_)) => {
            sink.push(
                &format!("{path}.place"),
                "E007",
                "both coordinates and a place are given",
                LOCATION_HINT,
            );
            None
        }
    }
}

/// An event's location: `lat`/`lon`, `place` or `candidates`, exactly one.
pub(super) fn location(
    raw: RawLocation<'_>,
    path: &str,
    place_name: &dyn Fn(&str) -> Option<String>,
    sink: &mut Sink<'_>,
) -> Option<Location> {
    let Some(candidates) = raw.candidates else {
        return site(raw.lat, raw.lon, raw.place, path, sink).map(Location::Site);
    };
    if raw.lat.is_some() || raw.lon.is_some() || raw.place.is_some() {
        let other = if raw.place.is_some() {
            "a place"
        } else {
            "coordinates"
        };
        sink.push(
            &format!("{path}.candidates"),
            "E007",
            format!("both candidates and {other} are given"),
            LOCATION_HINT,
        );
        return None;
    }
    let mut out = Vec::with_capacity(candidates.len());
    let mut ok = true;
    for (k, c) in candidates.iter().enumerate() {
        match candidate(c, &format!("{path}.candidates[{k}]"), place_name, sink) {
            Some(c) => out.push(c),
            None => ok = false,
        }
    }
    ok.then_some(Location::Candidates(out))
}

/// One candidate; a candidate at a place is named after the place unless named.
fn candidate(
    raw: &RawCandidate,
    path: &str,
    place_name: &dyn Fn(&str) -> Option<String>,
    sink: &mut Sink<'_>,
) -> Option<Candidate> {
    let site = site(raw.lat, raw.lon, raw.place.as_deref(), path, sink)?;
    let name = match (&raw.name, &site) {
        (Some(n), _) => n.clone(),
        (None, Site::Place(p)) => place_name(p).unwrap_or_else(|| p.clone()),
        (None, Site::Coord(_)) => {
            sink.push(
                &format!("{path}.name"),
                "E004",
                "missing field `name`",
                "name the candidate: { name = \"..\", lat = .., lon = .. }",
            );
            return None;
        }
    };
    Some(Candidate {
        name,
        site,
        source: raw.source.clone(),
    })
}
