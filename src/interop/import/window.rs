//! The planning window, and the base trip moved into it
//! (docs/interop.md, "The planning window").

use chrono::{NaiveDateTime, NaiveTime, TimeDelta};

use super::super::read::Item;
use super::super::{IcsError, ImportOptions};
use crate::model::Trip;

/// The base trip with its start and end deadline moved into the window that
/// `--from`/`--until` ask for, keeping the start place and both times of
/// day; `notes` says what moved. A base trip already in the window is
/// unchanged. The base trip's own events are not moved.
pub fn move_base(
    base: &Trip,
    opts: &ImportOptions,
    notes: &mut Vec<String>,
) -> Result<Trip, IcsError> {
    let mut trip = base.clone();
    let start = base.start.at;
    let mut days = TimeDelta::zero();
    if let Some(from) = opts.from
        && (start.date() < from.date() || opts.until.is_some_and(|u| start >= u))
    {
        let moved = NaiveDateTime::new(from.date(), start.time());
        days = moved - start;
        trip.start.at = moved;
        notes.push(format!(
            "the base trip's start was moved into the window: {start} → {moved} (same place \"{}\", same time of day)",
            base.start.place
        ));
    }
    if let Some(end) = trip.end.as_mut()
        && let Some(latest) = end.latest
    {
        let moved = match opts.until {
            Some(u) if u.date() != latest.date() => NaiveDateTime::new(u.date(), latest.time()),
            Some(_) => latest,
            None => latest + days,
        };
        if moved != latest {
            end.latest = Some(moved);
            notes.push(format!(
                "the base trip's end deadline was moved with the window: {latest} → {moved} (same time of day)"
            ));
        }
        if moved <= trip.start.at {
            return Err(IcsError::BadWindow(format!(
                "the base trip's end deadline {moved} is not after its start {}",
                trip.start.at
            )));
        }
    }
    Ok(trip)
}

/// The planning window `[from, until]`: the options, else the (moved) base
/// trip's start and end deadline, else midnight before the first single
/// event and a week.
pub fn window(
    base: Option<&Trip>,
    opts: &ImportOptions,
    items: &[Item],
) -> Result<(NaiveDateTime, NaiveDateTime), IcsError> {
    let first_day = || {
        let single = items
            .iter()
            .filter(|i| !i.recurs() && i.recurrence_id.is_none() && !i.cancelled)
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
        .or(from.checked_add_signed(TimeDelta::days(7)))
        .unwrap_or(from);
    if until <= from {
        return Err(IcsError::BadWindow(format!(
            "the window ends ({until}) before it starts ({from})"
        )));
    }
    Ok((from, until))
}
