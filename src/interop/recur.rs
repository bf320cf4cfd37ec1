//! Recurrence (RFC 5545 §3.3.10, §3.8.5): an event's RRULEs and RDATEs
//! expanded with the `rrule` crate, only around the planning window and
//! bounded. EXDATE and RECURRENCE-ID are applied by the caller
//! (`import::occurrences`), which knows the whole calendar.

use chrono::{DateTime, NaiveDateTime, NaiveTime, TimeDelta, TimeZone, Utc};
use chrono_tz::Tz;
use rrule::{Frequency, RRule, RRuleSet, Unvalidated};

use super::read::{Item, Stamp, Zone, lines::shorten};
use super::tz::local_to_utc;

/// At most this many occurrences of one event are generated, from the
/// (possibly moved, see [`fast_forward`]) DTSTART up to the window's end.
pub const BUDGET: usize = 100_000;

/// One occurrence's start, in the event's own zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instance {
    /// Where it starts.
    pub at: Stamp,
    /// Its own length (an RDATE period), else the event's.
    pub length: Option<TimeDelta>,
}

/// The occurrences of `item` that may touch the local window `[from,
/// until]` in zone `local` (the caller checks each against the window).
/// DTSTART is always an occurrence (RFC 5545 §3.8.5.3). An RRULE the crate
/// refuses, or one too dense to expand, is an error naming the rule.
pub fn expand(
    item: &Item,
    local: Tz,
    (from, until): (NaiveDateTime, NaiveDateTime),
) -> Result<Vec<Instance>, String> {
    let zone = match item.start.zone {
        Zone::Tz(z) => z,
        Zone::Utc | Zone::Floating => chrono_tz::UTC,
    };
    let slack = TimeDelta::days(2) + item.length.unwrap_or_default().abs();
    let lo = at(item.start.same_zone(from, local) - slack, zone);
    let hi = at(
        item.start.same_zone(until, local) + TimeDelta::days(2),
        zone,
    );
    let start = at(item.start.naive, zone);
    let mut out = vec![Instance {
        at: item.start,
        length: None,
    }];
    for text in &item.rules {
        for dt in rule(text, start, lo, hi, zone)? {
            out.push(Instance {
                at: stamp(dt, item.start.zone),
                length: None,
            });
        }
    }
    for r in &item.rdates {
        out.push(Instance {
            at: if r.all_day && !item.all_day {
                // A date in a series of timed events: at DTSTART's time of day.
                Stamp {
                    naive: NaiveDateTime::new(r.at.naive.date(), item.start.naive.time()),
                    zone: item.start.zone,
                }
            } else {
                r.at
            },
            length: r.length,
        });
    }
    out.sort_by_cached_key(|s| s.at.utc(local));
    out.dedup_by_key(|s| s.at.utc(local));
    Ok(out)
}

/// The wall-clock time `t` of `zone` as the crate's time.
fn at(t: NaiveDateTime, zone: Tz) -> DateTime<rrule::Tz> {
    local_to_utc(t, zone).with_timezone(&rrule::Tz::Tz(zone))
}

/// A time of the crate back as a calendar time in `zone`'s kind.
fn stamp(dt: DateTime<rrule::Tz>, zone: Zone) -> Stamp {
    Stamp {
        naive: match zone {
            Zone::Tz(_) => dt.naive_local(),
            Zone::Utc | Zone::Floating => dt.naive_utc(),
        },
        zone,
    }
}

/// The occurrences of one RRULE in `[lo, hi]`, DTSTART `start` aside.
fn rule(
    text: &str,
    start: DateTime<rrule::Tz>,
    lo: DateTime<rrule::Tz>,
    hi: DateTime<rrule::Tz>,
    zone: Tz,
) -> Result<Vec<DateTime<rrule::Tz>>, String> {
    let named = |m: String| format!("RRULE {}: {m}", shorten(text));
    if !text.is_ascii() {
        // The crate slices weekday codes by bytes and panics inside a
        // multi-byte character (`BYDAY=W\u{feff}E`); a rule is ASCII.
        return Err(named("has characters other than ASCII".to_string()));
    }
    let (rest, until) = split_until(text, zone).map_err(named)?;
    let mut parsed: RRule<Unvalidated> = format!("RRULE:{rest}")
        .parse()
        .map_err(|e: rrule::RRuleError| named(e.to_string()))?;
    if let Some(u) = until {
        if u < start {
            // Only DTSTART, which the caller has.
            return Ok(Vec::new());
        }
        parsed = parsed.until(u);
    }
    let validated = parsed
        .clone()
        .validate(start)
        .map_err(|e| named(e.to_string()))?;
    // The crate makes a whole period's occurrences at once: refuse a rule
    // whose one period alone would be more than the budget (every second of
    // a year), before it fills the memory.
    let per_day = [
        validated.get_by_hour().len(),
        validated.get_by_minute().len(),
        validated.get_by_second().len(),
    ]
    .iter()
    .fold(1usize, |n, &k| n.saturating_mul(k.max(1)));
    let (days, period) = match validated.get_freq() {
        Frequency::Yearly => (366, "year"),
        Frequency::Monthly => (31, "month"),
        Frequency::Weekly => (7, "week"),
        _ => (1, "day"),
    };
    if per_day.saturating_mul(days) > BUDGET {
        return Err(named(format!(
            "up to {} occurrences in each {period}: too dense to expand",
            per_day.saturating_mul(days)
        )));
    }
    let count = validated.get_count();
    let mut first = start;
    if count.is_none() {
        first = fast_forward(&validated, start, lo, zone);
    }
    let set = |r: RRule| RRuleSet::new(first).rrule(r).limit();
    let mut set = set(validated);
    if let Some(c) = count {
        // DTSTART counts as the first occurrence even when the rule does
        // not produce it: then the rule gives one fewer.
        let produced = (&set).into_iter().next() == Some(start);
        if !produced {
            if c <= 1 {
                return Ok(Vec::new());
            }
            let again = parsed
                .count(c - 1)
                .validate(start)
                .map_err(|e| named(e.to_string()))?;
            set = RRuleSet::new(first).rrule(again).limit();
        }
    }
    let mut out = Vec::new();
    for (n, dt) in (&set).into_iter().enumerate() {
        if dt > hi {
            break;
        }
        if n >= BUDGET {
            return Err(named(format!(
                "more than {BUDGET} occurrences before the end of the planning window; not expanded"
            )));
        }
        if dt >= lo {
            out.push(dt);
        }
    }
    Ok(out)
}

/// `UNTIL` taken out of the rule text and turned into UTC (the crate wants
/// UTC when DTSTART has a zone): a DATE means the end of that day, a
/// floating date-time is in the event's zone.
fn split_until(text: &str, zone: Tz) -> Result<(String, Option<DateTime<rrule::Tz>>), String> {
    let mut rest = Vec::new();
    let mut until = None;
    for part in text.split(';').filter(|p| !p.trim().is_empty()) {
        let Some(value) = part
            .split_once('=')
            .filter(|(k, _)| k.trim().eq_ignore_ascii_case("UNTIL"))
            .map(|(_, v)| v.trim())
        else {
            rest.push(part.trim());
            continue;
        };
        let (naive, date_only, utc) = super::read::date_time(value)
            .ok_or_else(|| format!("UNTIL={} is not a date or date-time", shorten(value)))?;
        let instant = if utc {
            Utc.from_utc_datetime(&naive)
        } else if date_only {
            let end = NaiveTime::from_hms_opt(23, 59, 59).unwrap_or(NaiveTime::MIN);
            local_to_utc(NaiveDateTime::new(naive.date(), end), zone)
        } else {
            local_to_utc(naive, zone)
        };
        until = Some(instant.with_timezone(&rrule::Tz::UTC));
    }
    Ok((rest.join(";"), until))
}

/// A later DTSTART for a rule without COUNT whose DTSTART lies far before
/// the window: moved by whole periods (INTERVAL × FREQ), so the same
/// occurrences follow, and kept off a DST gap so its time of day (the rule's
/// default BYHOUR/BYMINUTE/BYSECOND) is unchanged. MONTHLY and YEARLY are
/// not moved: their periods differ in length, and they are never dense.
fn fast_forward(
    rule: &RRule,
    start: DateTime<rrule::Tz>,
    lo: DateTime<rrule::Tz>,
    zone: Tz,
) -> DateTime<rrule::Tz> {
    let unit = match rule.get_freq() {
        Frequency::Secondly => 1,
        Frequency::Minutely => 60,
        Frequency::Hourly => 3600,
        Frequency::Daily => 86_400,
        Frequency::Weekly => 7 * 86_400,
        Frequency::Monthly | Frequency::Yearly => return start,
    };
    let step = unit * i64::from(rule.get_interval().max(1));
    let naive = start.naive_local();
    let gap = (lo.naive_local() - naive).num_seconds();
    // One period less than fits, and one more on each try that lands in a gap.
    let mut periods = gap / step - 1;
    while periods > 0 {
        let moved =
            TimeDelta::try_seconds(periods * step).and_then(|d| naive.checked_add_signed(d));
        if let Some(m) = moved
            && let chrono::LocalResult::Single(t) = zone.from_local_datetime(&m)
        {
            return t.with_timezone(&rrule::Tz::Tz(zone));
        }
        periods -= 1;
    }
    start
}
