//! Reading a calendar's VEVENTs into plain items: times with their zone,
//! place hints, recurrence. The structure is read leniently
//! ([`lines::parse`]); a problem of one event is that event's problem, none
//! stops the reading of the next.

use chrono::{DateTime, NaiveDate, NaiveDateTime, TimeDelta, TimeZone, Utc};
use chrono_tz::Tz;

use super::IcsProblem;
use super::tz::{Zones, local_to_utc, utc_to_local};
use crate::model::Coord;

pub mod lines;
mod values;

use lines::{Block, Parsed};
use values::{duration, exdates, geo, rdates, stamp, text};

/// The zone a calendar time is written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Zone {
    /// No zone: already the local wall clock.
    Floating,
    /// `…Z`.
    Utc,
    /// `TZID=…`.
    Tz(Tz),
}

/// A calendar time as written: wall-clock time in its zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stamp {
    /// The wall-clock time in `zone`.
    pub naive: NaiveDateTime,
    /// Its zone.
    pub zone: Zone,
}

impl Stamp {
    /// The instant, reading a floating time in `local`.
    pub fn utc(&self, local: Tz) -> DateTime<Utc> {
        match self.zone {
            Zone::Floating => local_to_utc(self.naive, local),
            Zone::Utc => Utc.from_utc_datetime(&self.naive),
            Zone::Tz(z) => local_to_utc(self.naive, z),
        }
    }

    /// The local wall-clock time in `local`.
    pub fn local(&self, local: Tz) -> NaiveDateTime {
        match self.zone {
            Zone::Floating => self.naive,
            _ => utc_to_local(self.utc(local), local),
        }
    }

    /// The same zone's wall clock at local time `t`.
    pub fn same_zone(&self, t: NaiveDateTime, local: Tz) -> NaiveDateTime {
        match self.zone {
            Zone::Floating => t,
            Zone::Utc => local_to_utc(t, local).naive_utc(),
            Zone::Tz(z) => utc_to_local(local_to_utc(t, local), z),
        }
    }
}

/// An EXDATE entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Exdate {
    /// Every occurrence on this date.
    Date(NaiveDate),
    /// The occurrence at this time.
    At(Stamp),
}

/// An RDATE entry: one more occurrence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rdate {
    /// Its start.
    pub at: Stamp,
    /// It is a DATE.
    pub all_day: bool,
    /// Its own length (a PERIOD); else the event's.
    pub length: Option<TimeDelta>,
}

/// One VEVENT, read.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// UID, if any.
    pub uid: Option<String>,
    /// SUMMARY, if any.
    pub summary: Option<String>,
    /// LOCATION text, if any.
    pub location: Option<String>,
    /// GEO (or Apple's structured location), if any.
    pub geo: Option<Coord>,
    /// STATUS:CANCELLED.
    pub cancelled: bool,
    /// DTSTART (an all-day event starts at midnight, floating).
    pub start: Stamp,
    /// DTSTART is a DATE.
    pub all_day: bool,
    /// From DTEND or DURATION; `None` when neither is given.
    pub length: Option<TimeDelta>,
    /// The RRULE values, as written.
    pub rules: Vec<String>,
    /// RDATEs.
    pub rdates: Vec<Rdate>,
    /// EXDATEs.
    pub exdates: Vec<Exdate>,
    /// RECURRENCE-ID: this item replaces one occurrence of its UID's rule.
    pub recurrence_id: Option<Stamp>,
    /// The line of its BEGIN:VEVENT.
    pub line: usize,
    /// An entry of a plan evplan exported: its kind (`event`, `drive`,
    /// `walk`, `charging`) and key (the event id), from its UID.
    pub exported: Option<(String, String)>,
}

impl Item {
    /// The event for messages: its summary, or its UID.
    pub fn label(&self) -> String {
        label(self.summary.as_deref(), self.uid.as_deref())
    }

    /// It repeats: RRULE or RDATE, and it is not an override.
    pub fn recurs(&self) -> bool {
        (!self.rules.is_empty() || !self.rdates.is_empty()) && self.recurrence_id.is_none()
    }
}

/// `YYYYMMDD`, `YYYYMMDDTHHMMSS` or `…Z`: the time, whether it is a date
/// only, whether it is UTC.
pub fn date_time(value: &str) -> Option<(NaiveDateTime, bool, bool)> {
    values::parse_date_time(value)
}

/// An event for messages.
fn label(summary: Option<&str>, uid: Option<&str>) -> String {
    match (summary, uid) {
        (Some(s), _) => format!("\"{}\"", lines::clip(s, 80)),
        (None, Some(u)) => format!("UID {}", lines::clip(u, 80)),
        (None, None) => "an event without SUMMARY or UID".to_string(),
    }
}

/// What the calendar holds.
#[derive(Debug, Clone, Default)]
pub struct Read {
    /// Its readable VEVENTs.
    pub items: Vec<Item>,
    /// The VEVENTs that could not be read, one problem each.
    pub problems: Vec<IcsProblem>,
    /// How many VEVENTs there are.
    pub events: usize,
    /// X-WR-CALNAME, if any.
    pub name: Option<String>,
    /// What was ignored while reading.
    pub notes: Vec<String>,
}

/// Reads every VEVENT of every calendar in `parsed`; a floating DTEND is
/// read in `local` for the event's length.
pub fn read(parsed: &Parsed, local: Tz) -> Read {
    let mut zones = Zones::default();
    for cal in &parsed.calendars {
        for tz in cal.blocks("VTIMEZONE") {
            if let (Some(id), Some(loc)) = (tz.get("TZID"), tz.get("X-LIC-LOCATION")) {
                zones.alias(&text(&id.value), &text(&loc.value));
            }
        }
    }
    let mut out = Read {
        notes: parsed.notes.clone(),
        name: parsed
            .calendars
            .iter()
            .find_map(|c| c.get("X-WR-CALNAME"))
            .map(|l| text(&l.value).trim().to_string())
            .filter(|n| !n.is_empty()),
        ..Read::default()
    };
    for ev in parsed.calendars.iter().flat_map(|c| c.blocks("VEVENT")) {
        out.events += 1;
        match read_event(ev, &zones, local) {
            Ok(item) => out.items.push(item),
            Err(messages) => {
                let event = label(
                    ev.get("SUMMARY").map(|l| text(&l.value)).as_deref(),
                    ev.get("UID").map(|l| l.value.as_str()),
                );
                out.problems
                    .extend(messages.into_iter().map(|message| IcsProblem {
                        event: event.clone(),
                        line: ev.line,
                        message,
                    }));
            }
        }
    }
    out
}

/// One VEVENT, or every problem it has.
fn read_event(ev: &Block, zones: &Zones, local: Tz) -> Result<Item, Vec<String>> {
    let mut problems = Vec::new();
    let mut problem = |m: String| problems.push(m);
    let geo = geo(ev).map_err(&mut problem).ok().flatten();
    let start = match ev.get("DTSTART") {
        None => {
            problem("has no DTSTART".to_string());
            None
        }
        Some(l) => stamp(l, zones).map_err(&mut problem).ok(),
    };
    let end = ev
        .get("DTEND")
        .and_then(|l| stamp(l, zones).map_err(&mut problem).ok());
    let length = ev
        .get("DURATION")
        .and_then(|l| duration(&l.value).map_err(&mut problem).ok());
    let rdates = rdates(ev, zones).map_err(&mut problem).unwrap_or_default();
    let exdates = exdates(ev, zones).map_err(&mut problem).unwrap_or_default();
    let recurrence_id = ev
        .get("RECURRENCE-ID")
        .and_then(|l| stamp(l, zones).map_err(&mut problem).ok());
    let Some((start, all_day)) = start else {
        return Err(problems);
    };
    let length = match (end, length) {
        (Some((e, _)), _) => Some(e.utc(local) - start.utc(local)),
        (None, Some(d)) => Some(d),
        (None, None) if all_day => Some(TimeDelta::days(1)),
        (None, None) => None,
    };
    if let Some(l) = length
        && l < TimeDelta::zero()
    {
        problem(format!(
            "ends before it starts (DTSTART {}, length {} min)",
            start.naive,
            l.num_minutes()
        ));
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let value = |name: &str| {
        ev.get(name)
            .map(|l| text(&l.value).trim().to_string())
            .filter(|s| !s.is_empty())
    };
    Ok(Item {
        uid: ev.get("UID").map(|l| l.value.trim().to_string()),
        summary: value("SUMMARY"),
        location: value("LOCATION"),
        geo,
        cancelled: ev
            .get("STATUS")
            .is_some_and(|s| s.value.trim().eq_ignore_ascii_case("CANCELLED")),
        start,
        all_day,
        length,
        rules: ev
            .all("RRULE")
            .map(|l| l.value.trim().to_string())
            .collect(),
        rdates,
        exdates,
        recurrence_id: recurrence_id.map(|(s, _)| s),
        line: ev.line,
        exported: ev.get("UID").and_then(|l| exported(l.value.trim())),
    })
}

/// `<kind>-<key>.<trip>@evplan`, the UIDs `export_ics` writes.
fn exported(uid: &str) -> Option<(String, String)> {
    let (entry, _trip) = uid.strip_suffix("@evplan")?.rsplit_once('.')?;
    ["event", "drive", "walk", "charging"].iter().find_map(|k| {
        let key = entry.strip_prefix(k)?.strip_prefix('-')?;
        (!key.is_empty()).then(|| (k.to_string(), key.to_string()))
    })
}
