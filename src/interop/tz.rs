//! Time zones: resolving a calendar's TZIDs and turning calendar times into
//! the trip's local wall clock (docs/interop.md, "Time zones").

use std::collections::HashMap;

use chrono::{DateTime, LocalResult, NaiveDateTime, TimeDelta, TimeZone, Utc};
use chrono_tz::Tz;

/// The local zone used when neither `--tz` nor the `TZ` variable names one.
pub const DEFAULT_TZ: Tz = chrono_tz::Europe::Berlin;

/// The zone a `TZ` environment value names, if it is an IANA name
/// (`Europe/Berlin`, also written `:Europe/Berlin`).
pub fn from_env_value(value: &str) -> Option<Tz> {
    value.trim().trim_start_matches(':').parse().ok()
}

/// Windows zone names that calendars from Outlook and Exchange write as TZID
/// (the CLDR `windowsZones` mapping for the zone's main territory).
const WINDOWS_NAMES: &[(&str, &str)] = &[
    ("W. Europe Standard Time", "Europe/Berlin"),
    ("Central Europe Standard Time", "Europe/Budapest"),
    ("Central European Standard Time", "Europe/Warsaw"),
    ("Romance Standard Time", "Europe/Paris"),
    ("GMT Standard Time", "Europe/London"),
    ("E. Europe Standard Time", "Europe/Chisinau"),
    ("FLE Standard Time", "Europe/Kiev"),
    ("UTC", "UTC"),
    ("Eastern Standard Time", "America/New_York"),
    ("Central Standard Time", "America/Chicago"),
    ("Mountain Standard Time", "America/Denver"),
    ("Pacific Standard Time", "America/Los_Angeles"),
    ("Greenwich Standard Time", "Atlantic/Reykjavik"),
    ("GTB Standard Time", "Europe/Bucharest"),
    ("Turkey Standard Time", "Europe/Istanbul"),
    ("Russian Standard Time", "Europe/Moscow"),
    ("Israel Standard Time", "Asia/Jerusalem"),
    ("Egypt Standard Time", "Africa/Cairo"),
    ("South Africa Standard Time", "Africa/Johannesburg"),
    ("Morocco Standard Time", "Africa/Casablanca"),
    ("Arab Standard Time", "Asia/Riyadh"),
    ("Arabian Standard Time", "Asia/Dubai"),
    ("Pakistan Standard Time", "Asia/Karachi"),
    ("India Standard Time", "Asia/Kolkata"),
    ("SE Asia Standard Time", "Asia/Bangkok"),
    ("Singapore Standard Time", "Asia/Singapore"),
    ("China Standard Time", "Asia/Shanghai"),
    ("Taipei Standard Time", "Asia/Taipei"),
    ("Korea Standard Time", "Asia/Seoul"),
    ("Tokyo Standard Time", "Asia/Tokyo"),
    ("AUS Eastern Standard Time", "Australia/Sydney"),
    ("New Zealand Standard Time", "Pacific/Auckland"),
    ("Atlantic Standard Time", "America/Halifax"),
    ("E. South America Standard Time", "America/Sao_Paulo"),
    ("Central Standard Time (Mexico)", "America/Mexico_City"),
    ("Canada Central Standard Time", "America/Regina"),
    ("US Mountain Standard Time", "America/Phoenix"),
    ("Alaskan Standard Time", "America/Anchorage"),
    ("Hawaiian Standard Time", "Pacific/Honolulu"),
];

/// Resolves TZIDs: IANA names, names with a vendor prefix
/// (`/mozilla.org/20070129_1/Europe/Berlin`), common Windows names, and the
/// calendar's own VTIMEZONE ids through their `X-LIC-LOCATION`.
#[derive(Debug, Clone, Default)]
pub struct Zones {
    /// VTIMEZONE TZID → the IANA name it stands for.
    aliases: HashMap<String, String>,
}

impl Zones {
    /// Adds a VTIMEZONE's TZID that stands for the IANA zone `location`.
    pub fn alias(&mut self, tzid: &str, location: &str) {
        self.aliases.insert(tzid.to_string(), location.to_string());
    }

    /// The zone a TZID names, if any.
    pub fn resolve(&self, tzid: &str) -> Option<Tz> {
        let tzid = tzid.trim().trim_matches('"');
        let name = self.aliases.get(tzid).map_or(tzid, String::as_str);
        if let Ok(tz) = name.parse::<Tz>() {
            return Some(tz);
        }
        if let Some((_, iana)) = WINDOWS_NAMES
            .iter()
            .find(|(w, _)| w.eq_ignore_ascii_case(name))
        {
            return iana.parse().ok();
        }
        // Vendor prefixes: try the last two, then the last three path parts.
        let parts: Vec<&str> = name.split('/').filter(|p| !p.is_empty()).collect();
        (2..=3)
            .filter(|&k| parts.len() >= k)
            .find_map(|k| parts[parts.len() - k..].join("/").parse().ok())
    }
}

/// The instant at wall-clock time `t` in `tz`. A time that the clock skips
/// (spring forward) is moved past the gap; a time that occurs twice (fall
/// back) is the earlier one.
pub fn local_to_utc(t: NaiveDateTime, tz: Tz) -> DateTime<Utc> {
    let mut probe = t;
    for _ in 0..8 {
        match tz.from_local_datetime(&probe) {
            LocalResult::Single(d) | LocalResult::Ambiguous(d, _) => return d.with_timezone(&Utc),
            LocalResult::None => probe += TimeDelta::minutes(30),
        }
    }
    // No zone has a gap of four hours; read the time as UTC rather than fail.
    Utc.from_utc_datetime(&t)
}

/// The wall-clock time in `tz` at the instant `t`.
pub fn utc_to_local(t: DateTime<Utc>, tz: Tz) -> NaiveDateTime {
    t.with_timezone(&tz).naive_local()
}

#[cfg(test)]
mod tests {
    use super::*;
    use chrono::NaiveDate;

    fn at(y: i32, m: u32, d: u32, h: u32, min: u32) -> NaiveDateTime {
        NaiveDate::from_ymd_opt(y, m, d)
            .and_then(|x| x.and_hms_opt(h, min, 0))
            .expect("valid")
    }

    #[test]
    fn resolves_iana_prefixed_windows_and_alias_names() {
        let mut z = Zones::default();
        z.alias("tz-1", "Europe/Paris");
        assert_eq!(z.resolve("Europe/Berlin"), Some(chrono_tz::Europe::Berlin));
        assert_eq!(
            z.resolve("/mozilla.org/20070129_1/Europe/Berlin"),
            Some(chrono_tz::Europe::Berlin)
        );
        assert_eq!(
            z.resolve("W. Europe Standard Time"),
            Some(chrono_tz::Europe::Berlin)
        );
        assert_eq!(z.resolve("tz-1"), Some(chrono_tz::Europe::Paris));
        assert_eq!(z.resolve("Mars/Olympus"), None);
        assert_eq!(
            from_env_value(":America/New_York"),
            Some(chrono_tz::America::New_York)
        );
        assert_eq!(from_env_value("garbage"), None);
    }

    #[test]
    fn gaps_move_forward_and_folds_take_the_earlier() {
        let berlin = chrono_tz::Europe::Berlin;
        // 2026-03-29 02:30 does not exist in Berlin: it becomes 03:00 CEST = 01:00 UTC.
        assert_eq!(
            local_to_utc(at(2026, 3, 29, 2, 30), berlin).naive_utc(),
            at(2026, 3, 29, 1, 0)
        );
        // 2026-10-25 02:30 happens twice: the first (CEST) is 00:30 UTC.
        assert_eq!(
            local_to_utc(at(2026, 10, 25, 2, 30), berlin).naive_utc(),
            at(2026, 10, 25, 0, 30)
        );
        let utc = Utc.from_utc_datetime(&at(2026, 12, 14, 8, 0));
        assert_eq!(utc_to_local(utc, berlin), at(2026, 12, 14, 9, 0));
    }
}
