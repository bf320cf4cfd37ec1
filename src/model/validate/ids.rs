//! Ids and references: unique ids, known places, non-empty candidates.
//!
//! Place ids and event ids share one namespace (both are location ids of an
//! explicit travel matrix); station ids have their own.

use std::collections::HashMap;

use super::Found;
use crate::model::{Location, Site, Trip};

pub(super) fn check(trip: &Trip, found: &mut Found) {
    // Location namespace: places, then events.
    let mut seen: HashMap<&str, &'static str> = HashMap::new();
    for (i, p) in trip.places.iter().enumerate() {
        id(&p.id, &format!("place[{i}].id"), "place", &mut seen, found);
    }
    for (i, e) in trip.events.iter().enumerate() {
        id(&e.id, &format!("event[{i}].id"), "event", &mut seen, found);
    }
    let mut stations: HashMap<&str, &'static str> = HashMap::new();
    for (i, s) in trip.stations.iter().enumerate() {
        id(
            &s.id,
            &format!("station[{i}].id"),
            "station",
            &mut stations,
            found,
        );
    }

    let known = |id: &str| trip.place(id).is_some();
    let list = known_list(trip);
    let reference = |id: &str, field: &str, found: &mut Found| {
        if !known(id) {
            found.error(
                field,
                "E023",
                format!("unknown place \"{id}\""),
                list.clone(),
            );
        }
    };
    reference(&trip.start.place, "start.place", found);
    if let Some(place) = trip.end.as_ref().and_then(|e| e.place.as_deref()) {
        reference(place, "end.place", found);
    }
    for (i, e) in trip.events.iter().enumerate() {
        match e.location() {
            Location::Site(Site::Place(p)) => reference(p, &format!("event[{i}].place"), found),
            Location::Site(Site::Coord(_)) => {}
            Location::Candidates(cs) if cs.is_empty() => found.error(
                &format!("event[{i}].candidates"),
                "E024",
                "a typed event with no candidates",
                "list at least one candidate { name, lat, lon } or { place = \"id\" }",
            ),
            Location::Candidates(cs) => {
                for (k, c) in cs.iter().enumerate() {
                    if let Site::Place(p) = &c.site {
                        reference(p, &format!("event[{i}].candidates[{k}].place"), found);
                    }
                }
            }
            // `near` is checked with the category (validate/category.rs).
            Location::Category(_) => {}
        }
    }
}

/// Checks one id: not empty, no `#`, not used before in its namespace.
fn id<'t>(
    id: &'t str,
    field: &str,
    what: &'static str,
    seen: &mut HashMap<&'t str, &'static str>,
    found: &mut Found,
) {
    if id.trim().is_empty() {
        found.error(
            field,
            "E037",
            format!("the {what} id is empty"),
            "give it a short unique id, e.g. \"dentist\"",
        );
        return;
    }
    if id.contains('#') {
        found.error(
            field,
            "E037",
            format!("id \"{id}\" contains '#'"),
            "'#' is reserved for candidates (\"event#k\"); use '-' or '_' instead",
        );
    }
    match seen.get(id) {
        Some(earlier) => found.error(
            field,
            "E022",
            format!(
                "id \"{id}\" is already used by {} {earlier}",
                article(earlier)
            ),
            if what == "station" {
                "give every station its own id".to_string()
            } else {
                "give every place and event its own id (they share one namespace)".to_string()
            },
        ),
        None => {
            seen.insert(id, what);
        }
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// The hint for an unknown place: the places there are.
fn known_list(trip: &Trip) -> String {
    if trip.places.is_empty() {
        return "add a [[place]] with this id".to_string();
    }
    let mut ids: Vec<&str> = trip.places.iter().take(8).map(|p| p.id.as_str()).collect();
    if trip.places.len() > 8 {
        ids.push("…");
    }
    format!(
        "use one of the [[place]] ids ({}) or add that place",
        ids.join(", ")
    )
}
