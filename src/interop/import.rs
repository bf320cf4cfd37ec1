//! `import_ics`: a calendar → the fixed events and nights of a trip.

mod merge;

mod window;

use std::collections::HashSet;

use chrono::{NaiveDate, NaiveDateTime};
use chrono_tz::Tz;

use super::read::lines::{self, shorten};
use super::read::{self, Exdate, Item, Stamp};
use super::recur::{self, Instance};
use super::tz::utc_to_local;
use super::{IcsError, IcsProblem, ImportOptions, Imported, Skipped, fnv, slug};
use crate::model::validate::{MAX_EVENTS, validate};
use crate::model::{EventKind, FORMAT, Place, Preferences, Start, Trip, Vehicle};

/// The placeholder vehicle of a trip imported without a base trip: a
/// mid-size EV, to be edited by the user (docs/interop.md).
pub fn placeholder_vehicle() -> Vehicle {
    Vehicle {
        range_km: 250.0,
        max_range_km: 400.0,
        reserve_km: 30.0,
        consumption_kwh_per_100km: 18.0,
        max_dc_kw: 100.0,
        max_ac_kw: 11.0,
        plugs: vec!["CCS".to_string(), "Type2".to_string()],
        consumption_factor: 1.0,
        curves: Default::default(),
        preset: None,
    }
}

/// More occurrences of one event in the window than this: not imported.
pub const MAX_IN_WINDOW: usize = 1000;

/// One occurrence of a calendar event, in local time.
#[derive(Debug, Clone)]
struct Occurrence<'a> {
    /// The VEVENT.
    item: &'a Item,
    /// The event id it becomes.
    id: String,
    /// The id stem of its VEVENT (the id without a date).
    stem: String,
    /// Local start (an all-day event: midnight of its first day).
    start: NaiveDateTime,
    /// Local end.
    end: NaiveDateTime,
}

/// Reads `text` (an iCalendar file) and merges its events into `base`, or
/// into a new trip at `opts.home` with a placeholder vehicle.
pub fn import_ics(
    text: &str,
    base: Option<&Trip>,
    opts: &ImportOptions,
) -> Result<Imported, IcsError> {
    let parsed = lines::parse(text).map_err(IcsError::Syntax)?;
    let read = read::read(&parsed, opts.tz);
    if read.events == 0 {
        return Err(IcsError::NoEvents);
    }
    if read.items.is_empty() {
        return Err(IcsError::Invalid(read.problems));
    }
    let mut notes = Vec::new();
    let base = base
        .map(|b| window::move_base(b, opts, &mut notes))
        .transpose()?;
    let window = window::window(base.as_ref(), opts, &read.items)?;
    let trip = match &base {
        Some(b) => b.clone(),
        None => {
            let home = opts.home.ok_or(IcsError::NoHome)?;
            Trip {
                format: FORMAT,
                name: String::new(),
                vehicle: placeholder_vehicle(),
                preferences: Preferences::default(),
                places: vec![Place {
                    id: "home".to_string(),
                    name: "Home".to_string(),
                    coord: home,
                    charger: None,
                }],
                start: Start {
                    place: "home".to_string(),
                    at: window.0,
                },
                end: None,
                events: Vec::new(),
                stations: Vec::new(),
                travel: None,
            }
        }
    };
    let mut imp = Imported {
        trip,
        placeholder_vehicle: base.is_none(),
        window,
        added: Vec::new(),
        replaced: Vec::new(),
        nights: Vec::new(),
        unplaced: Vec::new(),
        skipped: unreadable(&read.problems),
        notes: read
            .notes
            .iter()
            .map(|n| format!("calendar: {n}"))
            .collect(),
        issues: Vec::new(),
    };
    imp.notes.append(&mut notes);
    imp.trip.name = opts
        .name
        .clone()
        .or(base.map(|b| b.name.clone()))
        .or(read.name.clone())
        .unwrap_or_else(|| "Imported calendar".to_string());
    let occurrences = occurrences(&read.items, opts.tz, window, &mut imp);
    merge::merge(occurrences, opts, &mut imp);
    imp.issues = validate(&imp.trip);
    Ok(imp)
}

/// The events that could not be read: one entry per event, its problems joined.
fn unreadable(problems: &[IcsProblem]) -> Vec<Skipped> {
    let mut out: Vec<(usize, Skipped)> = Vec::new();
    for p in problems {
        match out.last_mut() {
            Some((line, s)) if *line == p.line => {
                s.reason.push_str("; ");
                s.reason.push_str(&p.message);
            }
            _ => out.push((
                p.line,
                Skipped {
                    what: format!("{} (line {})", p.event, p.line),
                    reason: p.message.clone(),
                },
            )),
        }
    }
    out.into_iter().map(|(_, s)| s).collect()
}

/// The id stem of an item: its summary as a slug and a hash of its UID.
fn stem(item: &Item) -> String {
    let key = item.uid.clone().unwrap_or_else(|| {
        format!(
            "{}|{}",
            item.summary.as_deref().unwrap_or(""),
            item.start.naive
        )
    });
    let name = slug(item.summary.as_deref().unwrap_or("event"), 24);
    let name = if name.is_empty() {
        "event".to_string()
    } else {
        name
    };
    format!("{name}-{:06x}", fnv(&key) & 0xff_ffff)
}

/// What an item is called in messages: summary and local start.
fn what(item: &Item, start: NaiveDateTime) -> String {
    let name = lines::clip(item.summary.as_deref().unwrap_or("(no title)"), 80);
    if item.all_day {
        format!("\"{name}\" on {}", start.date())
    } else {
        format!("\"{name}\" at {start}")
    }
}

/// Every occurrence in the window; what is left out goes to `imp.skipped`.
fn occurrences<'a>(
    items: &'a [Item],
    tz: Tz,
    window: (NaiveDateTime, NaiveDateTime),
    imp: &mut Imported,
) -> Vec<Occurrence<'a>> {
    let overrides: HashSet<(&str, i64)> = items
        .iter()
        .filter_map(|i| Some((i.uid.as_deref()?, i.recurrence_id?.utc(tz).timestamp())))
        .collect();
    let mut out = Vec::new();
    for item in items {
        if let Some(reason) = exported_elsewhere(item, &imp.trip) {
            imp.skipped.push(Skipped {
                what: what(item, item.start.local(tz)),
                reason,
            });
            continue;
        }
        let stem = match &item.exported {
            Some((_, id)) => id.clone(),
            None => stem(item),
        };
        let day = |s: &Stamp| Some(s.local(tz).format("%Y%m%d").to_string());
        let one = |at| Instance { at, length: None };
        let starts: Vec<(Instance, Option<String>)> = if let Some(r) = &item.recurrence_id {
            vec![(one(item.start), day(r))]
        } else if item.recurs() {
            if let Some(reason) = series_reason(item) {
                imp.skipped.push(Skipped {
                    what: format!("{} (line {})", what(item, item.start.local(tz)), item.line),
                    reason: format!("{reason}: the whole series"),
                });
                continue;
            }
            let all = match recur::expand(item, tz, window) {
                Ok(all) => all,
                Err(reason) => {
                    imp.skipped.push(Skipped {
                        what: format!("{} (line {})", what(item, item.start.local(tz)), item.line),
                        reason,
                    });
                    continue;
                }
            };
            let mut days = HashSet::new();
            let mut instants = HashSet::new();
            for x in &item.exdates {
                match x {
                    Exdate::Date(d) => days.insert(*d),
                    Exdate::At(x) => instants.insert(x.utc(tz).timestamp()),
                };
            }
            all.into_iter()
                .filter(|s| {
                    let t = s.at.utc(tz).timestamp();
                    let excluded = days.contains(&s.at.local(tz).date())
                        || days.contains(&s.at.naive.date())
                        || instants.contains(&t);
                    let replaced = item
                        .uid
                        .as_deref()
                        .is_some_and(|uid| overrides.contains(&(uid, t)));
                    !excluded && !replaced
                })
                .map(|s| (s, day(&s.at)))
                .collect()
        } else {
            vec![(one(item.start), None)]
        };
        let recurring = item.recurs();
        let mut kept = Vec::new();
        for (s, suffix) in starts {
            let start = s.at.local(tz);
            let id = suffix.map_or_else(|| stem.clone(), |x| format!("{stem}-{x}"));
            let length = s.length.or(item.length);
            let end = match length {
                Some(l) if item.all_day => start.checked_add_signed(l),
                Some(l) => {
                    s.at.utc(tz)
                        .checked_add_signed(l)
                        .map(|e| utc_to_local(e, tz))
                }
                None => Some(start),
            };
            let Some(end) = end else {
                continue;
            };
            let inside = if item.all_day {
                start.date() <= window.1.date() && end.date() > window.0.date()
            } else {
                start >= window.0 && end <= window.1
            };
            let reason = if !inside {
                // Occurrences of a rule outside the window are not listed one by one.
                (!recurring)
                    .then(|| format!("outside the planning window {} – {}", window.0, window.1))
            } else if length.is_none() {
                Some("no DTEND or DURATION: a reminder, not an appointment".to_string())
            } else if item.cancelled {
                Some("cancelled (STATUS:CANCELLED)".to_string())
            } else if end == start {
                Some("ends when it starts: a reminder, not an appointment".to_string())
            } else {
                None
            };
            if let Some(reason) = reason {
                imp.skipped.push(Skipped {
                    what: what(item, start),
                    reason,
                });
                continue;
            }
            if inside {
                kept.push(Occurrence {
                    item,
                    id,
                    stem: stem.clone(),
                    start,
                    end,
                });
            }
        }
        if recurring && kept.len() > MAX_IN_WINDOW {
            imp.skipped.push(Skipped {
                what: format!("{} (line {})", what(item, item.start.local(tz)), item.line),
                reason: format!(
                    "repeats {} times in the planning window (more than {MAX_IN_WINDOW}): not a series of appointments to drive to",
                    kept.len()
                ),
            });
            continue;
        }
        if out.len() + kept.len() > MAX_EVENTS {
            imp.skipped.push(Skipped {
                what: format!("{} (line {})", what(item, item.start.local(tz)), item.line),
                reason: format!(
                    "the trip would have more than {MAX_EVENTS} events from this calendar (evplan plans at most {MAX_EVENTS})"
                ),
            });
            continue;
        }
        if recurring {
            let how = if item.rules.is_empty() {
                "RDATE".to_string()
            } else {
                item.rules
                    .iter()
                    .map(|r| format!("RRULE:{}", shorten(r)))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            imp.notes.push(format!(
                "{} repeats ({how}): {} occurrence(s) in the window",
                item.label(),
                kept.len()
            ));
        }
        out.append(&mut kept);
    }
    out
}

/// Why a whole series is not imported, before it is expanded.
fn series_reason(item: &Item) -> Option<&'static str> {
    if item.cancelled {
        Some("cancelled (STATUS:CANCELLED)")
    } else if item.length.is_none() {
        Some("no DTEND or DURATION: a reminder, not an appointment")
    } else if item.length == Some(chrono::TimeDelta::zero()) {
        Some("ends when it starts: a reminder, not an appointment")
    } else {
        None
    }
}

/// Why an entry of a plan evplan exported is not an appointment to import:
/// a drive, walk or charging session, or an event that the base trip has
/// as a flexible event or a night (the plan only chose its time).
fn exported_elsewhere(item: &Item, trip: &Trip) -> Option<String> {
    let (kind, id) = item.exported.as_ref()?;
    if kind != "event" {
        return Some(format!(
            "a {kind} of a plan exported by evplan, not an appointment"
        ));
    }
    match trip.event(id).map(|e| &e.kind) {
        Some(EventKind::Flexible { .. }) => Some(format!(
            "the planned time of the base trip's flexible event \"{id}\" (exported by evplan); the event stays flexible"
        )),
        Some(EventKind::Separator { .. }) => Some(format!(
            "the planned night of the base trip's separator \"{id}\" (exported by evplan); the separator stays"
        )),
        _ => None,
    }
}

/// Dates from `first` up to but not including `end`'s date, within the window.
fn dates(
    first: NaiveDate,
    end: NaiveDate,
    window: (NaiveDateTime, NaiveDateTime),
) -> Vec<NaiveDate> {
    first
        .iter_days()
        .take_while(|d| *d < end)
        .filter(|d| *d >= window.0.date() && *d <= window.1.date())
        .collect()
}
