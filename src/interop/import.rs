//! `import_ics`: a calendar → the fixed events and nights of a trip.

mod merge;

use chrono::{NaiveDate, NaiveDateTime, NaiveTime, TimeDelta};
use chrono_tz::Tz;
use icalendar::Calendar;

use super::read::{self, Exdate, Item, Stamp};
use super::tz::utc_to_local;
use super::{IcsError, ImportOptions, Imported, Skipped, fnv, rrule, slug};
use crate::model::validate::validate;
use crate::model::{FORMAT, Place, Preferences, Start, Trip, Vehicle};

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
    let cal: Calendar = text
        .parse()
        .map_err(|e: String| IcsError::Syntax(first_line(&e)))?;
    if !text.to_ascii_uppercase().contains("BEGIN:VCALENDAR") {
        return Err(IcsError::Syntax("there is no BEGIN:VCALENDAR".to_string()));
    }
    let read = read::read(&cal, opts.tz).map_err(IcsError::Invalid)?;
    if read.items.is_empty() {
        return Err(IcsError::NoEvents);
    }
    let window = window(base, opts, &read.items)?;
    let trip = match base {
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
        skipped: Vec::new(),
        notes: Vec::new(),
        issues: Vec::new(),
    };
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

/// The first line of a parser message (nom's can be long).
fn first_line(e: &str) -> String {
    e.lines()
        .next()
        .unwrap_or("unreadable")
        .chars()
        .take(200)
        .collect()
}

/// The planning window `[from, until]` (docs/interop.md, "The window").
fn window(
    base: Option<&Trip>,
    opts: &ImportOptions,
    items: &[Item],
) -> Result<(NaiveDateTime, NaiveDateTime), IcsError> {
    let first_day = || {
        let single = items
            .iter()
            .filter(|i| i.rule.is_none() && i.recurrence_id.is_none() && !i.cancelled)
            .map(|i| i.start.local(opts.tz))
            .min();
        let any = items.iter().map(|i| i.start.local(opts.tz)).min();
        let t = single.or(any).unwrap_or(NaiveDateTime::MIN);
        NaiveDateTime::new(t.date(), NaiveTime::MIN)
    };
    let from = opts
        .from
        .or(base.map(|b| b.start.at))
        .unwrap_or_else(first_day);
    let until = opts
        .until
        .or(base.and_then(Trip::end_latest))
        .unwrap_or(from + TimeDelta::days(7));
    if until <= from {
        return Err(IcsError::BadWindow(format!(
            "the window ends ({until}) before it starts ({from})"
        )));
    }
    Ok((from, until))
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
    let name = item.summary.as_deref().unwrap_or("(no title)");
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
    let overrides: Vec<(&str, Stamp)> = items
        .iter()
        .filter_map(|i| Some((i.uid.as_deref()?, i.recurrence_id?)))
        .collect();
    let mut out = Vec::new();
    for item in items {
        let stem = stem(item);
        let starts: Vec<(Stamp, Option<String>)> = match (&item.rule, item.recurrence_id) {
            (Some(rule), None) => {
                let last = item.start.same_zone(window.1, tz) + TimeDelta::days(1);
                let all = rrule::expand(rule, item.start.naive, item.until, last);
                let mut kept = Vec::new();
                for t in all {
                    let s = Stamp {
                        naive: t,
                        zone: item.start.zone,
                    };
                    let excluded = item.exdates.iter().any(|x| match x {
                        Exdate::Date(d) => *d == s.local(tz).date() || *d == t.date(),
                        Exdate::At(x) => x.utc(tz) == s.utc(tz),
                    });
                    let replaced = overrides.iter().any(|(uid, r)| {
                        Some(*uid) == item.uid.as_deref() && r.utc(tz) == s.utc(tz)
                    });
                    if !excluded && !replaced {
                        kept.push((s, Some(s.local(tz).format("%Y%m%d").to_string())));
                    }
                }
                kept
            }
            (_, Some(r)) => vec![(item.start, Some(r.local(tz).format("%Y%m%d").to_string()))],
            (None, None) => vec![(item.start, None)],
        };
        let recurring = item.rule.is_some() && item.recurrence_id.is_none();
        let mut in_window = 0;
        for (s, suffix) in starts {
            let start = s.local(tz);
            let id = suffix.map_or_else(|| stem.clone(), |x| format!("{stem}-{x}"));
            let end = match item.length {
                Some(l) if item.all_day => start + l,
                Some(l) => utc_to_local(s.utc(tz) + l, tz),
                None => start,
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
            } else if item.length.is_none() {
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
            if !inside {
                continue;
            }
            in_window += 1;
            out.push(Occurrence {
                item,
                id,
                stem: stem.clone(),
                start,
                end,
            });
        }
        if recurring {
            imp.notes.push(format!(
                "{} repeats ({}): {in_window} occurrence(s) in the window",
                item.label(),
                if item
                    .rule
                    .as_ref()
                    .is_some_and(|r| r.freq == rrule::Freq::Weekly)
                {
                    "weekly"
                } else {
                    "daily"
                }
            ));
        }
    }
    out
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
