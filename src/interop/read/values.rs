//! Property values: date-times with their zone, ISO 8601 durations, GEO,
//! EXDATE and RDATE lists, escaped text. Every value out of range is an
//! error message for its event, never a panic.

use chrono::{Datelike, NaiveDate, NaiveDateTime, NaiveTime, TimeDelta};

use super::lines::{Block, Line, shorten};
use super::{Exdate, Rdate, Stamp, Zone};
use crate::interop::tz::Zones;
use crate::model::Coord;

/// The longest DURATION accepted: 100 years.
const MAX_DAYS: i64 = 36_525;

/// The years a date of an event may have: the Gregorian calendar, and far
/// enough from 9999 that a time zone and a long event stay in the years
/// a trip file can hold.
const YEARS: std::ops::RangeInclusive<i32> = 1583..=9000;

/// Unescapes a TEXT value (`\,` `\;` `\\` `\n`).
pub(super) fn text(value: &str) -> String {
    let mut out = String::with_capacity(value.len());
    let mut chars = value.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n' | 'N') => out.push('\n'),
            Some(other) => out.push(other),
            None => out.push('\\'),
        }
    }
    out
}

/// A DTSTART-like property: the time and whether it is a DATE.
pub(super) fn stamp(line: &Line, zones: &Zones) -> Result<(Stamp, bool), String> {
    one(&line.name, line.value.trim(), line, zones)
}

/// One date or date-time `value` of property `key` with `line`'s parameters.
fn one(key: &str, value: &str, line: &Line, zones: &Zones) -> Result<(Stamp, bool), String> {
    let bad = || {
        format!(
            "{key} {:?} is not a date (20261214) or date-time (20261214T090000)",
            shorten(value)
        )
    };
    let (naive, date_only, utc) = parse_date_time(value).ok_or_else(bad)?;
    if !YEARS.contains(&naive.year()) {
        return Err(format!(
            "{key} {} is out of range (years {} – {})",
            shorten(value),
            YEARS.start(),
            YEARS.end()
        ));
    }
    if date_only {
        return Ok((
            Stamp {
                naive,
                zone: Zone::Floating,
            },
            true,
        ));
    }
    let zone = match (utc, line.param("TZID")) {
        (true, _) => Zone::Utc,
        (false, None) => Zone::Floating,
        (false, Some(tzid)) => match zones.resolve(tzid) {
            Some(z) => Zone::Tz(z),
            None => {
                return Err(format!(
                    "{key}: unknown time zone TZID={} (use an IANA name such as Europe/Berlin)",
                    shorten(tzid)
                ));
            }
        },
    };
    Ok((Stamp { naive, zone }, false))
}

/// `YYYYMMDD`, `YYYYMMDDTHHMMSS` or `…Z` (also `THHMM`): the time, whether
/// it is a date only, whether it is UTC. A leap second 60 reads as 59.
pub(super) fn parse_date_time(value: &str) -> Option<(NaiveDateTime, bool, bool)> {
    let v = value.trim();
    let (v, utc) = match v.strip_suffix(['Z', 'z']) {
        Some(rest) => (rest, true),
        None => (v, false),
    };
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    let number = |s: &str| s.parse::<u32>().ok();
    let date = |d: &str| {
        (d.len() == 8 && digits(d)).then_some(())?;
        let y = i32::try_from(number(&d[..4])?).ok()?;
        NaiveDate::from_ymd_opt(y, number(&d[4..6])?, number(&d[6..])?)
    };
    match v.split_once(['T', 't']) {
        None => Some((NaiveDateTime::new(date(v)?, NaiveTime::MIN), true, false)),
        Some((d, t)) => {
            if !(t.len() == 6 || t.len() == 4) || !digits(t) {
                return None;
            }
            let sec = if t.len() == 6 { number(&t[4..])? } else { 0 };
            let time = NaiveTime::from_hms_opt(number(&t[..2])?, number(&t[2..4])?, sec.min(59))?;
            Some((NaiveDateTime::new(date(d)?, time), false, utc))
        }
    }
}

/// An ISO 8601 duration as RFC 5545 writes it: `P1W`, `P1DT2H`, `PT45M`,
/// `-PT5M`; at most 100 years either way.
pub(super) fn duration(value: &str) -> Result<TimeDelta, String> {
    let bad = || {
        format!(
            "DURATION {:?} is not an ISO 8601 duration such as PT1H30M",
            shorten(value)
        )
    };
    let long = || {
        format!(
            "DURATION {} is out of range (at most 100 years)",
            shorten(value)
        )
    };
    let t = value.trim();
    let (sign, t) = match t.strip_prefix('-') {
        Some(rest) => (-1, rest),
        None => (1, t.strip_prefix('+').unwrap_or(t)),
    };
    let t = t.strip_prefix(['P', 'p']).ok_or_else(bad)?;
    let (mut secs, mut num, mut in_time, mut any) = (0i64, String::new(), false, false);
    for c in t.chars() {
        match c.to_ascii_uppercase() {
            '0'..='9' => num.push(c),
            'T' if !in_time && num.is_empty() => in_time = true,
            unit => {
                if num.is_empty() {
                    return Err(bad());
                }
                let unit_secs = match (unit, in_time) {
                    ('W', false) => 7 * 86_400,
                    ('D', false) => 86_400,
                    ('H', true) => 3600,
                    ('M', true) => 60,
                    ('S', true) => 1,
                    _ => return Err(bad()),
                };
                let n: i64 = num.parse().map_err(|_| long())?;
                num.clear();
                any = true;
                secs = n
                    .checked_mul(unit_secs)
                    .and_then(|s| secs.checked_add(s))
                    .ok_or_else(long)?;
            }
        }
    }
    if !any || !num.is_empty() {
        return Err(bad());
    }
    if secs > MAX_DAYS * 86_400 {
        return Err(long());
    }
    Ok(TimeDelta::seconds(sign * secs))
}

/// GEO as `lat;lon`, or Apple's `X-APPLE-STRUCTURED-LOCATION` `geo:lat,lon`.
pub(super) fn geo(ev: &Block) -> Result<Option<Coord>, String> {
    let (text, sep) = if let Some(g) = ev.get("GEO") {
        let g = g.value.trim();
        (g.to_string(), if g.contains(';') { ';' } else { ',' })
    } else if let Some(a) = ev.get("X-APPLE-STRUCTURED-LOCATION") {
        match a.value.trim().strip_prefix("geo:") {
            Some(g) => (g.to_string(), ','),
            None => return Ok(None),
        }
    } else {
        return Ok(None);
    };
    let bad = || {
        format!(
            "GEO {:?} is not \"latitude;longitude\" in degrees",
            shorten(&text)
        )
    };
    let (lat, lon) = text.split_once(sep).ok_or_else(bad)?;
    let lat: f64 = lat.trim().parse().map_err(|_| bad())?;
    let lon: f64 = lon.trim().parse().map_err(|_| bad())?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(bad());
    }
    Ok(Some(Coord { lat, lon }))
}

/// The values of every `key` line (each may list several, comma-separated).
fn values<'a>(ev: &'a Block, key: &'a str) -> impl Iterator<Item = (&'a Line, &'a str)> + 'a {
    ev.all(key).flat_map(|l| {
        l.value
            .split(',')
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(move |v| (l, v))
    })
}

/// Every EXDATE of the event.
pub(super) fn exdates(ev: &Block, zones: &Zones) -> Result<Vec<Exdate>, String> {
    values(ev, "EXDATE")
        .map(|(line, v)| {
            Ok(match one("EXDATE", v, line, zones)? {
                (s, true) => Exdate::Date(s.naive.date()),
                (s, false) => Exdate::At(s),
            })
        })
        .collect()
}

/// Every RDATE of the event: dates, date-times or periods
/// (`start/end` or `start/duration`).
pub(super) fn rdates(ev: &Block, zones: &Zones) -> Result<Vec<Rdate>, String> {
    values(ev, "RDATE")
        .map(|(line, v)| {
            let Some((from, to)) = v.split_once('/') else {
                let (at, all_day) = one("RDATE", v, line, zones)?;
                return Ok(Rdate {
                    at,
                    all_day,
                    length: None,
                });
            };
            let (at, all_day) = one("RDATE", from, line, zones)?;
            let length = if to.trim_start().starts_with(['P', 'p', '-', '+']) {
                duration(to)?
            } else {
                let (end, _) = one("RDATE", to, line, zones)?;
                end.naive - at.naive
            };
            Ok(Rdate {
                at,
                all_day,
                length: Some(length),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations() {
        assert_eq!(duration("PT1H30M"), Ok(TimeDelta::minutes(90)));
        assert_eq!(duration("P1DT2H"), Ok(TimeDelta::hours(26)));
        assert_eq!(duration("P2W"), Ok(TimeDelta::days(14)));
        assert_eq!(duration("-PT5M"), Ok(TimeDelta::minutes(-5)));
        assert_eq!(duration("pt15m"), Ok(TimeDelta::minutes(15)));
        for bad in ["", "P", "PT", "1H", "PT1X", "PT5", "P1H", "PTH"] {
            let e = duration(bad).expect_err(bad);
            assert!(e.contains("not an ISO 8601"), "{bad}: {e}");
        }
        // Out of range is a message, not a panic (chrono's TimeDelta::seconds panics).
        for long in [
            "P999999999999999999W",
            "P99999999999999999999999D",
            "P5300W",
        ] {
            let e = duration(long).expect_err(long);
            assert!(e.contains("out of range"), "{long}: {e}");
        }
    }

    #[test]
    fn date_times() {
        let p = |v| parse_date_time(v).map(|(t, d, u)| (t.to_string(), d, u));
        assert_eq!(
            p("20261214"),
            Some(("2026-12-14 00:00:00".into(), true, false))
        );
        assert_eq!(
            p("20261214T090000Z"),
            Some(("2026-12-14 09:00:00".into(), false, true))
        );
        assert_eq!(
            p("20261214t0930"),
            Some(("2026-12-14 09:30:00".into(), false, false))
        );
        assert_eq!(
            p("20161231T235960Z"),
            Some(("2016-12-31 23:59:59".into(), false, true))
        );
        for bad in [
            "2026-12-14",
            "20261314",
            "20260230",
            "20261214T250000",
            "tomorrow",
            "+0261214",
            "20261214T",
        ] {
            assert_eq!(p(bad), None, "{bad}");
        }
        assert_eq!(text(r"a\, b\; c\\d\ne\"), "a, b; c\\d\ne\\");
    }
}
