//! The event form: kind (fixed, flexible, separator), name, id, the kind's
//! times, and where-lines. One line without `@` is a single site (`home`,
//! `49.02, 12.09`); lines `Name @ site` are candidates (a typed event: the
//! planner picks one).

use chrono::NaiveDateTime;

use super::parse::{self, fmt_candidate, fmt_datetime, fmt_duration, fmt_site};
use super::places::{fmt_category, parse_category};
use super::{Field, Form, FormKind, default_date};
use crate::model::{Candidate, Event, EventKind, Location, Site, Trip};

/// The kinds, as the choice field shows them.
pub const KINDS: &[&str] = &["fixed", "flexible", "separator"];

const WHERE_HINT: &str = "`home`, `lat, lon`, `Name @ site` per candidate, `category cafe near home`; Ctrl-F: OSM search";
const TIME_HINT: &str = "2026-12-14 09:00, or 09:00 on the first day";
const OPT_TIME_HINT: &str = "2026-12-14 09:00, 09:00 on the first day, or empty for none";
const DUR_HINT: &str = "45m, 1h 30m, 2h (a bare number is minutes)";

/// A form for event `index` of the trip, or for a new one of `kind` at `insert_at`.
pub fn form(trip: &Trip, index: Option<usize>, insert_at: usize, kind: &str) -> Form {
    let title = if index.is_some() {
        "Edit event"
    } else {
        "New event"
    };
    let event = index.and_then(|i| trip.events.get(i));
    let kind: &str = match event {
        Some(e) => e.kind_name(),
        None => kind,
    };
    let mut fields = vec![
        Field::choice(
            "kind",
            "kind",
            KINDS,
            kind,
            "←/→ or Space: fixed, flexible or separator",
        ),
        Field::text(
            "name",
            "name",
            event.map_or("", |e| e.name.as_str()),
            "what it is, e.g. Dentist",
        ),
        Field::text(
            "id",
            "id",
            event.map_or("", |e| e.id.as_str()),
            "unique; empty: made from the name",
        ),
    ];
    fields.extend(time_fields(trip, event, kind));
    let lines: Vec<String> = match event.map(Event::location) {
        Some(Location::Site(s)) => vec![fmt_site(s)],
        Some(Location::Candidates(cs)) => cs.iter().map(fmt_candidate).collect(),
        Some(Location::Category(q)) => vec![fmt_category(q)],
        None => vec![trip.start.place.clone()],
    };
    let sources: Vec<(String, String)> = match event.map(Event::location) {
        Some(Location::Candidates(cs)) => cs
            .iter()
            .filter_map(|c| Some((fmt_candidate(c), c.source.clone()?)))
            .collect(),
        _ => Vec::new(),
    };
    for (k, line) in lines.into_iter().enumerate() {
        fields.push(Field::text(
            format!("where.{k}"),
            format!("where {}", k + 1),
            line,
            WHERE_HINT,
        ));
    }
    let mut form = Form::new(FormKind::Event { index, insert_at }, title, fields);
    form.sources = sources;
    form
}

/// The time fields of a kind, from the event when it is of that kind, else defaults.
fn time_fields(trip: &Trip, event: Option<&Event>, kind: &str) -> Vec<Field> {
    let day = default_date(trip);
    let at = |h: u32| {
        day.and_hms_opt(h, 0, 0)
            .map(fmt_datetime)
            .unwrap_or_default()
    };
    let next = day.succ_opt().unwrap_or(day);
    let opt = |t: &Option<NaiveDateTime>| t.map(fmt_datetime).unwrap_or_default();
    match (kind, event.map(|e| &e.kind)) {
        ("fixed", Some(EventKind::Fixed { start, end, .. })) => vec![
            Field::text("start", "start", fmt_datetime(*start), TIME_HINT),
            Field::text("end", "end", fmt_datetime(*end), TIME_HINT),
        ],
        ("fixed", _) => {
            vec![
                Field::text("start", "start", at(9), TIME_HINT),
                Field::text("end", "end", at(10), TIME_HINT),
            ]
        }
        (
            "flexible",
            Some(EventKind::Flexible {
                duration,
                earliest,
                latest,
                ..
            }),
        ) => vec![
            Field::text("duration", "duration", fmt_duration(*duration), DUR_HINT),
            Field::text("earliest", "earliest", opt(earliest), OPT_TIME_HINT),
            Field::text("latest", "latest", opt(latest), OPT_TIME_HINT),
        ],
        ("flexible", _) => vec![
            Field::text("duration", "duration", "30m", DUR_HINT),
            Field::text("earliest", "earliest", "", OPT_TIME_HINT),
            Field::text("latest", "latest", "", OPT_TIME_HINT),
        ],
        (
            _,
            Some(EventKind::Separator {
                latest_arrival,
                earliest_departure,
                min_duration,
                ..
            }),
        ) => vec![
            Field::text(
                "latest_arrival",
                "arrive by",
                fmt_datetime(*latest_arrival),
                TIME_HINT,
            ),
            Field::text(
                "earliest_departure",
                "leave at",
                fmt_datetime(*earliest_departure),
                TIME_HINT,
            ),
            Field::text(
                "min_duration",
                "stay at least",
                fmt_duration(*min_duration),
                DUR_HINT,
            ),
        ],
        _ => vec![
            Field::text("latest_arrival", "arrive by", at(20), TIME_HINT),
            Field::text(
                "earliest_departure",
                "leave at",
                next.and_hms_opt(8, 0, 0)
                    .map(fmt_datetime)
                    .unwrap_or_default(),
                TIME_HINT,
            ),
            Field::text("min_duration", "stay at least", "10h", DUR_HINT),
        ],
    }
}

/// Rebuilds the time fields after the kind changed, keeping the other fields.
pub fn rekind(form: &mut Form, trip: &Trip) {
    let FormKind::Event { index, .. } = form.kind else {
        return;
    };
    let kind = form.value("kind").to_string();
    let event = index.and_then(|i| trip.events.get(i));
    let times = time_fields(trip, event, &kind);
    let first_time = 3;
    let old_times = form
        .fields
        .iter()
        .skip(first_time)
        .take_while(|f| f.list_slot().is_none())
        .count();
    form.fields
        .splice(first_time..first_time + old_times, times);
}

/// The trip with the form's event in place (edited, or inserted at `insert_at`).
pub fn build(
    form: &Form,
    trip: &Trip,
    index: Option<usize>,
    insert_at: usize,
) -> Result<Trip, Vec<(usize, String)>> {
    let day = default_date(trip);
    let mut errors = Vec::new();
    let at = |key: &str| {
        form.fields
            .iter()
            .position(|f| f.key == key)
            .unwrap_or(usize::MAX)
    };
    let name = form.value("name").trim().to_string();
    let kind = match form.value("kind") {
        "fixed" => {
            let start = take(
                &mut errors,
                at("start"),
                parse::datetime(form.value("start"), day),
            );
            let end = take(
                &mut errors,
                at("end"),
                parse::datetime(form.value("end"), day),
            );
            start.zip(end).map(|(start, end)| EventKind::Fixed {
                start,
                end,
                location: placeholder(),
            })
        }
        "flexible" => {
            let duration = take(
                &mut errors,
                at("duration"),
                parse::duration(form.value("duration")),
            );
            let earliest = take(
                &mut errors,
                at("earliest"),
                parse::opt_datetime(form.value("earliest"), day),
            );
            let latest = take(
                &mut errors,
                at("latest"),
                parse::opt_datetime(form.value("latest"), day),
            );
            match (duration, earliest, latest) {
                (Some(duration), Some(earliest), Some(latest)) => Some(EventKind::Flexible {
                    duration,
                    earliest,
                    latest,
                    location: placeholder(),
                }),
                _ => None,
            }
        }
        _ => {
            let arrive = take(
                &mut errors,
                at("latest_arrival"),
                parse::datetime(form.value("latest_arrival"), day),
            );
            let leave = take(
                &mut errors,
                at("earliest_departure"),
                parse::datetime(form.value("earliest_departure"), day),
            );
            let min = take(
                &mut errors,
                at("min_duration"),
                parse::duration(form.value("min_duration")),
            );
            match (arrive, leave, min) {
                (Some(latest_arrival), Some(earliest_departure), Some(min_duration)) => {
                    Some(EventKind::Separator {
                        latest_arrival,
                        earliest_departure,
                        min_duration,
                        location: placeholder(),
                    })
                }
                _ => None,
            }
        }
    };
    let location = location(form, trip, &mut errors);
    let (Some(mut kind), Some(location)) = (kind, location) else {
        return Err(errors);
    };
    if !errors.is_empty() {
        return Err(errors);
    }
    set_location(&mut kind, location);
    let others = |id: &str| {
        trip.events
            .iter()
            .enumerate()
            .any(|(i, e)| Some(i) != index && e.id == id)
    };
    let typed = form.value("id").trim();
    let id = if typed.is_empty() {
        let base = parse::slug(&name);
        parse::unique_id(&base, others)
    } else {
        typed.to_string()
    };
    let name = if name.is_empty() { id.clone() } else { name };
    let event = Event { id, name, kind };
    let mut out = trip.clone();
    match index {
        Some(i) if i < out.events.len() => out.events[i] = event,
        _ => out.events.insert(insert_at.min(out.events.len()), event),
    }
    Ok(out)
}

/// The value of a parse, or its error recorded against field `at`.
fn take<T>(errors: &mut Vec<(usize, String)>, at: usize, r: Result<T, String>) -> Option<T> {
    r.map_err(|e| errors.push((at, e))).ok()
}

fn placeholder() -> Location {
    Location::Candidates(Vec::new())
}

fn set_location(kind: &mut EventKind, loc: Location) {
    match kind {
        EventKind::Fixed { location, .. }
        | EventKind::Flexible { location, .. }
        | EventKind::Separator { location, .. } => *location = loc,
    }
}

/// The location of the where-lines.
fn location(form: &Form, trip: &Trip, errors: &mut Vec<(usize, String)>) -> Option<Location> {
    let lines = form.list("where");
    if let [(i, text)] = lines.as_slice()
        && let Some(q) = parse_category(text)
    {
        return match q {
            Ok(q) if form.value("kind") == "flexible" => Some(Location::Category(q)),
            Ok(_) => {
                errors.push((*i, "only a flexible event can have a category".into()));
                None
            }
            Err(e) => {
                errors.push((*i, e));
                None
            }
        };
    }
    let mut parsed: Vec<(Option<String>, Site, Option<String>)> = Vec::new();
    for &(i, text) in &lines {
        match parse::where_line(text, trip) {
            Ok((name, site)) => parsed.push((name, site, form.source_of(text))),
            Err(e) => errors.push((i, e)),
        }
    }
    if parsed.len() != lines.len() {
        return None;
    }
    match parsed.as_slice() {
        [] => {
            let at = form
                .fields
                .iter()
                .position(|f| f.key.starts_with("where."))
                .unwrap_or(usize::MAX);
            errors.push((
                at,
                "say where: a place id, `lat, lon`, or candidates `Name @ ...`".into(),
            ));
            None
        }
        [(None, site, _)] => Some(Location::Site(site.clone())),
        many => Some(Location::Candidates(
            many.iter()
                .map(|(name, site, source)| Candidate {
                    name: name
                        .clone()
                        .filter(|n| !n.is_empty())
                        .unwrap_or_else(|| fmt_site(site)),
                    site: site.clone(),
                    source: source.clone(),
                })
                .collect(),
        )),
    }
}

/// The field key of an issue about event `index`: `event[3].end` → `end`,
/// `event[3].candidates[1].lat` → `where[1]`, `event[3].lat` → `where[0]`.
pub fn issue_key(path: &str, index: usize) -> Option<String> {
    let rest = path.strip_prefix(&format!("event[{index}]"))?;
    let rest = rest.strip_prefix('.').unwrap_or(rest);
    let head: String = rest
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    Some(match head.as_str() {
        "candidates" => {
            let k = super::list_index(rest, "candidates").unwrap_or(0);
            format!("where[{k}]")
        }
        "lat" | "lon" | "place" | "location" => "where[0]".to_string(),
        "" => String::new(),
        other => other.to_string(),
    })
}
