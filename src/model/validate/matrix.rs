//! An explicit travel matrix: unique ids, square matrices matching the ids,
//! finite non-negative entries, and a row for every location of the trip
//! (docs/model.md, "Locations").

use std::collections::HashSet;

use super::Found;
use crate::model::{Location, Site, Travel, TravelMatrix, Trip};

/// At most this many bad entries are reported per matrix (then a summary).
const MAX_ENTRY_ISSUES: usize = 10;

pub(super) fn check(trip: &Trip, found: &mut Found) {
    let Some(Travel::Matrix(m)) = &trip.travel else {
        return;
    };
    let mut ids = HashSet::new();
    for (k, id) in m.ids.iter().enumerate() {
        if !ids.insert(id.as_str()) {
            found.error(
                &format!("travel.ids[{k}]"),
                "E033",
                format!("id \"{id}\" appears twice in the matrix"),
                "list every location once in travel.ids",
            );
        }
    }
    entries(m, "distance_km", &m.distance_km, "km", found);
    entries(m, "duration_min", &m.duration_min, "minutes", found);
    let missing: Vec<String> = locations(trip)
        .into_iter()
        .filter(|l| !ids.contains(l.as_str()))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(8).map(|l| format!("\"{l}\"")).collect();
        let more = if missing.len() > 8 {
            format!(" and {} more", missing.len() - 8)
        } else {
            String::new()
        };
        found.error(
            "travel.ids",
            "E036",
            format!("the matrix has no row for {}{more}", shown.join(", ")),
            "add these locations to ids and to both matrices (places by id, events by id, candidates as \"event#k\")",
        );
    }
}

/// Shape and values of one matrix.
fn entries(m: &TravelMatrix, name: &str, rows: &[Vec<f64>], unit: &str, found: &mut Found) {
    let n = m.ids.len();
    if rows.len() != n {
        found.error(
            &format!("travel.{name}"),
            "E034",
            format!("{} rows for {n} ids", rows.len()),
            format!("give {name} one row per id, in the order of ids"),
        );
    }
    let mut bad = 0;
    for (i, row) in rows.iter().enumerate() {
        if row.len() != n {
            found.error(
                &format!("travel.{name}[{i}]"),
                "E034",
                format!("row {i} has {} entries for {n} ids", row.len()),
                format!("give every row of {name} one entry per id"),
            );
        }
        for (j, &v) in row.iter().enumerate() {
            if v.is_finite() && v >= 0.0 {
                continue;
            }
            bad += 1;
            if bad <= MAX_ENTRY_ISSUES {
                found.error(
                    &format!("travel.{name}[{i}][{j}]"),
                    "E035",
                    format!("{v} is not a number of {unit} ≥ 0"),
                    "write a finite value ≥ 0",
                );
            }
        }
    }
    if bad > MAX_ENTRY_ISSUES {
        found.error(
            &format!("travel.{name}"),
            "E035",
            format!(
                "{} more entries are negative or not finite",
                bad - MAX_ENTRY_ISSUES
            ),
            "write finite values ≥ 0",
        );
    }
}

/// Every location id of the trip: places, events with their own
/// coordinates, candidates with coordinates as `"event#k"`.
pub(crate) fn locations(trip: &Trip) -> Vec<String> {
    let mut out: Vec<String> = trip.places.iter().map(|p| p.id.clone()).collect();
    for e in &trip.events {
        match e.location() {
            Location::Site(Site::Coord(_)) => out.push(e.id.clone()),
            Location::Site(Site::Place(_)) | Location::Category(_) => {}
            Location::Candidates(cs) => {
                for (k, c) in cs.iter().enumerate() {
                    if let Site::Coord(_) = c.site {
                        out.push(format!("{}#{k}", e.id));
                    }
                }
            }
        }
    }
    out
}
