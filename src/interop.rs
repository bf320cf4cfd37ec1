//! Calendar and map interop (issue 8): import an iCalendar file as fixed
//! events and nights, export a plan as iCalendar and as GeoJSON.
//!
//! - [`import_ics`]: VEVENTs → fixed events (times converted to the local
//!   zone of [`ImportOptions::tz`]), nights between event days → separators,
//!   recurrences (RFC 5545, with the `rrule` crate) expanded within the
//!   planning window; what could not be read, placed or was left out is
//!   listed in [`Imported`], never dropped silently.
//! - [`export_ics`]: the plan as a calendar: events, drives, walks and
//!   charging sessions, with stable UIDs.
//! - [`export_geojson`]: stops, stations and legs per day.
//!
//! The rules (time zones, base trip, separators, recurrence) are in
//! `docs/interop.md`.

mod export_ics;
mod geojson;
mod import;
mod locate;
mod nights;
mod read;
mod recur;
pub mod tz;

use chrono::NaiveDateTime;
use chrono_tz::Tz;

pub use export_ics::{export_ics, export_ics_with};
pub use geojson::export_geojson;
pub use import::import_ics;
pub use locate::{PlanMismatch, check_plan};
pub use nights::NightRule;

use crate::model::validate::Issue;
use crate::model::{Coord, Trip};

/// How a calendar is imported.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The trip's local zone: UTC and TZID times are converted to it;
    /// floating times are taken as already local.
    pub tz: Tz,
    /// Start of the planning window (default: the base trip's `start.at`,
    /// else midnight before the first event).
    pub from: Option<NaiveDateTime>,
    /// End of the planning window (default: the base trip's `end.latest`,
    /// else 7 days after the window's start).
    pub until: Option<NaiveDateTime>,
    /// Home when there is no base trip (required then).
    pub home: Option<Coord>,
    /// Make separators for the nights between event days.
    pub nights: bool,
    /// The separator rule.
    pub night_rule: NightRule,
    /// The trip's name (default: the base trip's, else the calendar's X-WR-CALNAME).
    pub name: Option<String>,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            tz: tz::DEFAULT_TZ,
            from: None,
            until: None,
            home: None,
            nights: true,
            night_rule: NightRule::default(),
            name: None,
        }
    }
}

/// The result of an import: the trip and everything the user must know.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The trip (the base trip with the calendar merged in).
    pub trip: Trip,
    /// True when there was no base trip: the vehicle is a placeholder that
    /// the user must edit before the plan means anything.
    pub placeholder_vehicle: bool,
    /// The planning window used, `[from, until]`.
    pub window: (NaiveDateTime, NaiveDateTime),
    /// Ids of the events added from the calendar.
    pub added: Vec<String>,
    /// Ids of base-trip events replaced by calendar events of the same id.
    pub replaced: Vec<String>,
    /// Ids of the separators made for nights.
    pub nights: Vec<String>,
    /// Events without GEO or a known place: kept at home, to be placed.
    pub unplaced: Vec<Unplaced>,
    /// Calendar entries that did not become events, and why.
    pub skipped: Vec<Skipped>,
    /// Other things worth telling (recurrences expanded, short nights).
    pub notes: Vec<String>,
    /// Problems of the resulting trip (`validate`), e.g. overlapping events.
    pub issues: Vec<Issue>,
}

/// An event kept at the home place because its place is unknown.
#[derive(Debug, Clone, PartialEq)]
pub struct Unplaced {
    /// Event id in the trip.
    pub id: String,
    /// Event name.
    pub name: String,
    /// The calendar's LOCATION text, if any.
    pub location: Option<String>,
}

/// A calendar entry that did not become an event.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The entry: summary and time.
    pub what: String,
    /// Why.
    pub reason: String,
}

/// One problem of one calendar event.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IcsProblem {
    /// The event: its summary or UID.
    pub event: String,
    /// The line of its BEGIN:VEVENT.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for IcsProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "event {} (line {}): {}",
            self.event, self.line, self.message
        )
    }
}

/// Why a calendar could not be imported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IcsError {
    /// The text is not iCalendar.
    #[error("not an iCalendar file: {0}")]
    Syntax(String),
    /// No VEVENT at all.
    #[error("the calendar has no events (VEVENT)")]
    NoEvents,
    /// No event could be read; every problem of every event is listed.
    #[error("no event could be read, {} problem(s):\n{}", .0.len(), list(.0))]
    Invalid(Vec<IcsProblem>),
    /// The planning window is empty.
    #[error("bad planning window: {0}")]
    BadWindow(String),
    /// Neither a base trip nor a home was given.
    #[error("no home place: give a base trip (--trip BASE.toml) or --home LAT,LON")]
    NoHome,
}

/// One problem per line, indented.
fn list(problems: &[IcsProblem]) -> String {
    problems
        .iter()
        .map(|p| format!("  {p}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A readable id fragment: lowercase ASCII letters, digits and dashes.
fn slug(text: &str, max: usize) -> String {
    let mut out = String::new();
    for c in text.chars().flat_map(char::to_lowercase) {
        let c = match c {
            'ä' => 'a',
            'ö' => 'o',
            'ü' => 'u',
            'ß' => 's',
            c => c,
        };
        if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
        if out.len() >= max {
            break;
        }
    }
    out.trim_end_matches('-').to_string()
}

/// FNV-1a, 32 bits: a short hash that is the same on every build.
fn fnv(text: &str) -> u32 {
    text.bytes().fold(0x811c_9dc5u32, |h, b| {
        (h ^ u32::from(b)).wrapping_mul(0x0100_0193)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_and_hashes_are_stable() {
        assert_eq!(
            slug("Zahnarzt Dr. Müller, 2. OG", 40),
            "zahnarzt-dr-muller-2-og"
        );
        assert_eq!(slug("  ---  ", 10), "");
        assert_eq!(slug("abcdefghijkl", 5), "abcde");
        assert_eq!(fnv(""), 0x811c_9dc5);
        assert_eq!(format!("{:08x}", fnv("a")), "e40c292c");
    }
}
