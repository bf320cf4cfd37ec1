//! One `[[event]]`: the kind chooses the fields, then times, durations and
//! the location are converted, every bad value reported.

use toml::de::DeValue;

use super::read_value;
use crate::io::convert::{self, Sink};
use crate::io::raw::{RawFixed, RawFlexible, RawSeparator};
use crate::model::{
    CategoryQuery, DEFAULT_MAX_CANDIDATES, DEFAULT_RADIUS_M, Event, EventKind, Location,
};

/// One `[[event]]`: its kind chooses the fields.
pub(super) fn event(
    item: &toml::Spanned<DeValue<'_>>,
    path: &str,
    place_name: &dyn Fn(&str) -> Option<String>,
    sink: &mut Sink<'_>,
) -> Option<Event> {
    const KINDS: &str = "kind = \"fixed\", \"flexible\" or \"separator\"";
    let Some(table) = item.get_ref().as_table() else {
        let found = item.get_ref().type_str();
        sink.push(
            path,
            "E003",
            format!("expected an [[event]] table, found {found}"),
            "write each event under its own [[event]] header",
        );
        return None;
    };
    let kind_path = format!("{path}.kind");
    let kind = match table.get("kind").map(|k| k.get_ref()) {
        None => {
            sink.push(
                &kind_path,
                "E004",
                "missing field `kind`",
                format!("add {KINDS}"),
            );
            return None;
        }
        Some(DeValue::String(s)) => s.to_string(),
        Some(other) => {
            let found = other.type_str();
            sink.push(
                &kind_path,
                "E003",
                format!("expected a string, found {found}"),
                format!("write {KINDS}"),
            );
            return None;
        }
    };
    let at = |f: &str| format!("{path}.{f}");
    let (id, name, kind) = match kind.as_str() {
        "fixed" => {
            let r: RawFixed = read_value(item, path, sink)?;
            let start = convert::datetime(&r.start, &at("start"), sink);
            let end = convert::datetime(&r.end, &at("end"), sink);
            let location = convert::location(r.location(), path, place_name, sink);
            let kind = EventKind::Fixed {
                start: start?,
                end: end?,
                location: location?,
            };
            (r.id, r.name, kind)
        }
        "flexible" => {
            let r: RawFlexible = read_value(item, path, sink)?;
            let duration = convert::duration(&r.duration, &at("duration"), sink);
            let earliest = convert::opt_datetime(r.earliest.as_ref(), &at("earliest"), sink);
            let latest = convert::opt_datetime(r.latest.as_ref(), &at("latest"), sink);
            let location = match &r.category {
                Some(category) => category_query(&r, category, path, sink),
                None => {
                    no_query_fields(&r, path, sink);
                    convert::location(r.location(), path, place_name, sink)
                }
            };
            let kind = EventKind::Flexible {
                duration: duration?,
                earliest: earliest?,
                latest: latest?,
                location: location?,
            };
            (r.id, r.name, kind)
        }
        "separator" => {
            let r: RawSeparator = read_value(item, path, sink)?;
            let arrival = convert::datetime(&r.latest_arrival, &at("latest_arrival"), sink);
            let departure =
                convert::datetime(&r.earliest_departure, &at("earliest_departure"), sink);
            let min = convert::duration(&r.min_duration, &at("min_duration"), sink);
            let location = convert::location(r.location(), path, place_name, sink);
            let kind = EventKind::Separator {
                latest_arrival: arrival?,
                earliest_departure: departure?,
                min_duration: min?,
                location: location?,
            };
            (r.id, r.name, kind)
        }
        other => {
            sink.push(
                &kind_path,
                "E009",
                format!("unknown kind \"{other}\""),
                format!("write {KINDS}"),
            );
            return None;
        }
    };
    Some(Event {
        name: name.unwrap_or_else(|| id.clone()),
        id,
        kind,
    })
}

/// `category` with `near`, `radius_m`, `max_candidates`, instead of a location.
fn category_query(
    r: &RawFlexible,
    category: &str,
    path: &str,
    sink: &mut Sink<'_>,
) -> Option<Location> {
    const HINT: &str = "give either category + near (evplan enrich finds the candidates) \
                        or a location: lat/lon, place or candidates";
    let other = [
        (r.lat.is_some() || r.lon.is_some(), "coordinates"),
        (r.place.is_some(), "a place"),
        (r.candidates.is_some(), "candidates"),
    ];
    if let Some((_, what)) = other.iter().find(|(given, _)| *given) {
        let message = format!("both a category and {what} are given");
        sink.push(&format!("{path}.category"), "E007", message, HINT);
        return None;
    }
    let Some(near) = &r.near else {
        let hint = "add near = \"PLACE_ID\": the place around which to look";
        sink.push(path, "E004", "missing field `near`", hint);
        return None;
    };
    Some(Location::Category(CategoryQuery {
        category: category.to_string(),
        near: near.clone(),
        radius_m: r.radius_m.unwrap_or(DEFAULT_RADIUS_M),
        max_candidates: r.max_candidates.unwrap_or(DEFAULT_MAX_CANDIDATES),
    }))
}

/// `near`, `radius_m` and `max_candidates` only go with `category`.
fn no_query_fields(r: &RawFlexible, path: &str, sink: &mut Sink<'_>) {
    let given = [
        (r.near.is_some(), "near"),
        (r.radius_m.is_some(), "radius_m"),
        (r.max_candidates.is_some(), "max_candidates"),
    ];
    for (_, field) in given.iter().filter(|(g, _)| *g) {
        let message = format!("`{field}` is given without `category`");
        let hint = "add category = \"..\" (e.g. \"supermarket\") or remove it";
        sink.push(&format!("{path}.{field}"), "E007", message, hint);
    }
}
