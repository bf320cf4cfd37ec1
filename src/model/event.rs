//! Events: fixed appointments, flexible errands and day separators.

use chrono::{NaiveDateTime, TimeDelta};

use super::trip::Coord;

/// One thing the driver must do.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Unique id (also a location id in an explicit travel matrix).
    pub id: String,
    /// Name for people.
    pub name: String,
    /// What kind of event, with its times and location.
    pub kind: EventKind,
}

impl Event {
    /// Where the event can take place.
    pub fn location(&self) -> &Location {
        match &self.kind {
            EventKind::Fixed { location, .. }
            | EventKind::Flexible { location, .. }
            | EventKind::Separator { location, .. } => location,
        }
    }

    /// The kind as written in the file: `fixed`, `flexible` or `separator`.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            EventKind::Fixed { .. } => "fixed",
            EventKind::Flexible { .. } => "flexible",
            EventKind::Separator { .. } => "separator",
        }
    }
}

/// The three kinds of event (DESIGN §1, §4).
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// Fixed in time: the driver is there from `start` to `end` exactly.
    Fixed {
        /// When the driver must be there.
        start: NaiveDateTime,
        /// When the driver may leave.
        end: NaiveDateTime,
        /// Where.
        location: Location,
    },
    /// Only a duration, with an optional window.
    Flexible {
        /// How long the stay lasts.
        duration: TimeDelta,
        /// Earliest begin of the stay.
        earliest: Option<NaiveDateTime>,
        /// Latest end of the stay.
        latest: Option<NaiveDateTime>,
        /// Where (one site or a choice of candidates).
        location: Location,
    },
    /// Splits days: the night at home or a hotel.
    Separator {
        /// Latest arrival of the driver.
        latest_arrival: NaiveDateTime,
        /// The car leaves at this time.
        earliest_departure: NaiveDateTime,
        /// The stay lasts at least this long.
        min_duration: TimeDelta,
        /// Where.
        location: Location,
    },
}

/// Where an event takes place.
#[derive(Debug, Clone, PartialEq)]
pub enum Location {
    /// One site.
    Site(Site),
    /// A typed event: exactly one candidate is visited.
    Candidates(Vec<Candidate>),
    /// A typed event whose candidates are still to be found in the
    /// OpenStreetMap index (`evplan enrich`); a trip with one cannot be planned.
    Category(CategoryQuery),
}

/// `category = ".."` with `near`, `radius_m` and `max_candidates`: what
/// `evplan enrich` turns into candidates.
#[derive(Debug, Clone, PartialEq)]
pub struct CategoryQuery {
    /// A category name of the index, e.g. `supermarket`.
    pub category: String,
    /// The place id around which to look.
    pub near: String,
    /// Search radius around `near`, metres (default [`DEFAULT_RADIUS_M`]).
    pub radius_m: f64,
    /// Keep at most this many of the nearest matches (default [`DEFAULT_MAX_CANDIDATES`]).
    pub max_candidates: u32,
}

/// Default `radius_m` of a category event, metres.
pub const DEFAULT_RADIUS_M: f64 = 3000.0;
/// Default `max_candidates` of a category event.
pub const DEFAULT_MAX_CANDIDATES: u32 = 5;

/// A single site: a named place or coordinates of the event's own.
#[derive(Debug, Clone, PartialEq)]
pub enum Site {
    /// `place = "id"`.
    Place(String),
    /// `lat`/`lon` on the event itself.
    Coord(Coord),
}

/// One candidate of a typed event.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Name for people.
    pub name: String,
    /// Where.
    pub site: Site,
    /// Where the candidate came from, e.g. `osm:node/123` (kept, not planned on).
    pub source: Option<String>,
}
