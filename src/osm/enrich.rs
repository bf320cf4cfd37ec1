//! Enrichment: a trip's category events get candidates from the index, and
//! the public stations within walking distance of its events become
//! `[[station]]`s.
//!
//! - A flexible event with `category`, `near`, `radius_m`, `max_candidates`
//!   gets the `max_candidates` nearest places of that category within
//!   `radius_m` of the place `near` as its candidates (nearest first, each
//!   with `source = "osm:node/.."`). None in the radius is an error.
//! - Every station of the index within `max_walk_m` + `backup_buffer_m` of
//!   an event's location or candidate is added, unless the trip already has
//!   it: same id, same `source` and power, or one within
//!   [`SAME_SITE_M`] metres with the same power. Stations tagged
//!   `access=private|no|customers` are left out unless asked for.
//! - Nothing else changes; new stations come after the trip's own, in the
//!   order of the events, nearest first.

use super::{Index, OsmError, StationRec};
use crate::model::{Candidate, Coord, Event, EventKind, Location, Site, Station, Trip};

/// Stations closer than this with the same power are the same station, metres.
pub const SAME_SITE_M: f64 = 25.0;

/// Enrichment settings.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// Also add stations tagged `access=private|no|customers`.
    pub include_restricted: bool,
}

/// What enrichment did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Summary {
    /// Each resolved event's id and its number of candidates.
    pub resolved: Vec<(String, usize)>,
    /// Ids of the stations added.
    pub stations_added: Vec<String>,
    /// Stations of the trip's own that the index also has.
    pub stations_known: usize,
}

/// Why a trip cannot be enriched.
#[derive(Debug, thiserror::Error)]
pub enum EnrichError {
    /// The event names a category the index does not have.
    #[error("event \"{event}\": unknown category \"{category}\" (E046); the index knows: {known}")]
    UnknownCategory {
        /// The event id.
        event: String,
        /// The category.
        category: String,
        /// The index's categories, comma-separated.
        known: String,
    },
    /// `near` is not a place of the trip.
    #[error("event \"{event}\": near = \"{near}\" is not a [[place]] of the trip (E023)")]
    UnknownPlace {
        /// The event id.
        event: String,
        /// The place id.
        near: String,
    },
    /// No place of the category in the radius.
    #[error(
        "event \"{event}\": no {category} within {radius_m} m of \"{near}\" in the index; \
         raise radius_m or list candidates by hand"
    )]
    NoCandidates {
        /// The event id.
        event: String,
        /// The category.
        category: String,
        /// The place id.
        near: String,
        /// The radius.
        radius_m: f64,
    },
    /// Reading the index failed.
    #[error(transparent)]
    Index(#[from] OsmError),
}

/// The enriched copy of `trip` (the trip itself is not changed).
pub fn enrich(trip: &Trip, index: &Index, opts: Options) -> Result<(Trip, Summary), EnrichError> {
    let mut out = trip.clone();
    let mut summary = Summary::default();
    for event in &mut out.events {
        if let Some(n) = resolve(event, trip, index)? {
            summary.resolved.push((event.id.clone(), n));
        }
    }
    let walk = trip.preferences.max_walk_m + trip.preferences.backup_buffer_m;
    let original = out.stations.len();
    let mut known = std::collections::BTreeSet::new();
    for at in event_points(&out) {
        for (s, _) in index.stations_near(at, walk)? {
            if !opts.include_restricted && super::tags::is_restricted(s.access.as_deref()) {
                continue;
            }
            let station = to_station(&s);
            if let Some(k) = out.stations.iter().position(|k| same(k, &station)) {
                if k < original {
                    known.insert(k);
                }
                continue;
            }
            summary.stations_added.push(station.id.clone());
            out.stations.push(station);
        }
    }
    summary.stations_known = known.len();
    Ok((out, summary))
}

/// Resolves one category event into candidates; `None` if it has none.
fn resolve(event: &mut Event, trip: &Trip, index: &Index) -> Result<Option<usize>, EnrichError> {
    let EventKind::Flexible { location, .. } = &mut event.kind else {
        return Ok(None);
    };
    let Location::Category(q) = location else {
        return Ok(None);
    };
    if !index.categories().contains(&q.category) {
        return Err(EnrichError::UnknownCategory {
            event: event.id.clone(),
            category: q.category.clone(),
            known: index.categories().names().join(", "),
        });
    }
    let Some(near) = trip.place(&q.near) else {
        return Err(EnrichError::UnknownPlace {
            event: event.id.clone(),
            near: q.near.clone(),
        });
    };
    let found = index.places_near(&q.category, near.coord, q.radius_m)?;
    if found.is_empty() {
        return Err(EnrichError::NoCandidates {
            event: event.id.clone(),
            category: q.category.clone(),
            near: q.near.clone(),
            radius_m: q.radius_m,
        });
    }
    let candidates: Vec<Candidate> = found
        .into_iter()
        .take(q.max_candidates as usize)
        .map(|(p, _)| Candidate {
            name: p
                .name
                .clone()
                .unwrap_or_else(|| format!("{} ({})", p.category, p.osm)),
            site: Site::Coord(p.coord),
            source: Some(p.osm.source()),
        })
        .collect();
    let n = candidates.len();
    *location = Location::Candidates(candidates);
    Ok(Some(n))
}

/// The coordinates of every event location and candidate, in event order.
fn event_points(trip: &Trip) -> Vec<Coord> {
    let site = |s: &Site| match s {
        Site::Coord(c) => Some(*c),
        Site::Place(id) => trip.place(id).map(|p| p.coord),
    };
    let mut out = Vec::new();
    for e in &trip.events {
        match e.location() {
            Location::Site(s) => out.extend(site(s)),
            Location::Candidates(cs) => out.extend(cs.iter().filter_map(|c| site(&c.site))),
            Location::Category(_) => {}
        }
    }
    out
}

/// The `[[station]]` of an index record: id `osm-node-123` (with the power,
/// `osm-node-123-50kw`, for one class of several).
pub fn to_station(s: &StationRec) -> Station {
    let base = format!("osm-{}", s.osm).replace('/', "-");
    let power = format_kw(s.power_kw);
    let (id, suffix) = match s.class {
        Some(_) => (format!("{base}-{power}kw"), format!(" ({power} kW)")),
        None => (base, String::new()),
    };
    let name = s
        .name
        .clone()
        .or_else(|| s.operator.clone())
        .unwrap_or_else(|| "Charging station".to_string());
    Station {
        id,
        name: format!("{name}{suffix}"),
        coord: s.coord,
        power_kw: s.power_kw,
        plugs: s.plugs.clone(),
        points: s.points,
        tariff: crate::model::Tariff::default(),
        source: Some(s.osm.source()),
    }
}

fn format_kw(kw: f64) -> String {
    let s = format!("{kw:.1}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// Whether two stations are the same (see the module docs).
fn same(known: &Station, new: &Station) -> bool {
    let same_power = (known.power_kw - new.power_kw).abs() < 0.05;
    known.id == new.id
        || (known.source.is_some() && known.source == new.source && same_power)
        || (same_power
            && crate::travel::haversine_km(known.coord, new.coord) * 1000.0 < SAME_SITE_M)
}
