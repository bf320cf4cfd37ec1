//! Category events (`category` + `near`, resolved by `evplan enrich`): an
//! unresolved one stops planning (E045); `near` must be a place (E023),
//! `radius_m` and `max_candidates` positive (E011). Whether the category
//! exists is checked by `evplan enrich` against the index's table (E046).

use super::{Found, num};
use crate::model::{Location, Trip};

pub(super) fn check(trip: &Trip, found: &mut Found) {
    for (i, e) in trip.events.iter().enumerate() {
        let Location::Category(q) = e.location() else {
            continue;
        };
        let at = |f: &str| format!("event[{i}].{f}");
        found.error(
            &at("category"),
            "E045",
            format!(
                "event \"{}\" has category \"{}\" but no candidates yet",
                e.id, q.category
            ),
            "run `evplan enrich TRIP --osm INDEX` to find the candidates and nearby stations",
        );
        if trip.place(&q.near).is_none() {
            let places: Vec<&str> = trip.places.iter().map(|p| p.id.as_str()).collect();
            found.error(
                &at("near"),
                "E023",
                format!("unknown place \"{}\"", q.near),
                format!("near names a [[place]] id: {}", places.join(", ")),
            );
        }
        if !(q.radius_m.is_finite() && q.radius_m > 0.0) {
            found.error(
                &at("radius_m"),
                "E011",
                format!("radius_m = {} is not a positive number", num(q.radius_m)),
                "give the search radius in metres, e.g. radius_m = 3000",
            );
        }
        if q.max_candidates == 0 {
            found.error(
                &at("max_candidates"),
                "E011",
                "max_candidates = 0 keeps no candidate",
                "give at least 1 (default 5)",
            );
        }
    }
}
