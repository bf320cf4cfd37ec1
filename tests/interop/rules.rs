//! Recurrence as RFC 5545 defines it (the examples of §3.8.5.3 and the
//! rules real calendars use), expanded only in the window and bounded.

use super::*;

fn dt(y: i32, mo: u32, d: u32, h: u32, mi: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(y, mo, d)
        .and_then(|x| x.and_hms_opt(h, mi, 0))
        .expect("valid")
}

/// A calendar with one floating event of one minute at `dtstart` and `lines`.
fn calendar(dtstart: &str, lines: &str) -> String {
    format!(
        "BEGIN:VCALENDAR\nVERSION:2.0\nBEGIN:VEVENT\nUID:r@x\nSUMMARY:R\nDTSTART:{dtstart}\nDURATION:PT1M\n{lines}\nEND:VEVENT\nEND:VCALENDAR\n"
    )
}

fn opts(from: NaiveDateTime, until: NaiveDateTime) -> ImportOptions {
    ImportOptions {
        from: Some(from),
        until: Some(until),
        home: Some(Coord {
            lat: 49.0,
            lon: 12.0,
        }),
        nights: false,
        ..ImportOptions::default()
    }
}

/// The imported starts, and the import.
fn starts(text: &str, from: NaiveDateTime, until: NaiveDateTime) -> (Vec<NaiveDateTime>, Imported) {
    let imp = interop::import_ics(text, None, &opts(from, until)).unwrap_or_else(|e| panic!("{e}"));
    let mut s: Vec<NaiveDateTime> = imp
        .trip
        .events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Fixed { start, .. } => Some(start),
            _ => None,
        })
        .collect();
    s.sort();
    (s, imp)
}

fn rule(
    dtstart: &str,
    lines: &str,
    from: NaiveDateTime,
    until: NaiveDateTime,
) -> Vec<NaiveDateTime> {
    let (s, imp) = starts(&calendar(dtstart, lines), from, until);
    assert!(imp.skipped.is_empty(), "{lines}: {:#?}", imp.skipped);
    s
}

#[test]
fn every_by_part_of_rfc_5545() {
    let (from, until) = (dt(1997, 1, 1, 0, 0), dt(1999, 12, 31, 0, 0));
    let nine = |y, m, d| dt(y, m, d, 9, 0);
    // Monthly on the first Friday for ten occurrences (RFC 5545 §3.8.5.3).
    let got = rule(
        "19970905T090000",
        "RRULE:FREQ=MONTHLY;COUNT=10;BYDAY=1FR",
        from,
        until,
    );
    assert_eq!(got.len(), 10);
    assert_eq!(
        &got[..3],
        &[nine(1997, 9, 5), nine(1997, 10, 3), nine(1997, 11, 7)]
    );
    // The last Friday and the second Sunday.
    let got = rule(
        "19970926T090000",
        "RRULE:FREQ=MONTHLY;COUNT=3;BYDAY=-1FR",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![nine(1997, 9, 26), nine(1997, 10, 31), nine(1997, 11, 28)]
    );
    let got = rule(
        "19970914T090000",
        "RRULE:FREQ=MONTHLY;COUNT=2;BYDAY=2SU",
        from,
        until,
    );
    assert_eq!(got, vec![nine(1997, 9, 14), nine(1997, 10, 12)]);
    // The last day of the month; the third instance of TU, WE, TH.
    let got = rule(
        "19970930T090000",
        "RRULE:FREQ=MONTHLY;COUNT=3;BYMONTHDAY=-1",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![nine(1997, 9, 30), nine(1997, 10, 31), nine(1997, 11, 30)]
    );
    let got = rule(
        "19970904T090000",
        "RRULE:FREQ=MONTHLY;COUNT=3;BYDAY=TU,WE,TH;BYSETPOS=3",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![nine(1997, 9, 4), nine(1997, 10, 7), nine(1997, 11, 6)]
    );
    // Yearly in June and July; on day 1, 100 and 200 every third year.
    let got = rule(
        "19970610T090000",
        "RRULE:FREQ=YEARLY;COUNT=4;BYMONTH=6,7",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 6, 10),
            nine(1997, 7, 10),
            nine(1998, 6, 10),
            nine(1998, 7, 10)
        ]
    );
    let got = rule(
        "19970101T090000",
        "RRULE:FREQ=YEARLY;INTERVAL=3;COUNT=4;BYYEARDAY=1,100,200",
        from,
        dt(2001, 1, 1, 0, 0),
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 1, 1),
            nine(1997, 4, 10),
            nine(1997, 7, 19),
            nine(2000, 1, 1)
        ]
    );
    // Monday of week 20.
    let got = rule(
        "19970512T090000",
        "RRULE:FREQ=YEARLY;COUNT=2;BYWEEKNO=20;BYDAY=MO",
        from,
        until,
    );
    assert_eq!(got, vec![nine(1997, 5, 12), nine(1998, 5, 11)]);
    // WKST changes which days an every-other-week rule takes.
    let got = rule(
        "19970805T090000",
        "RRULE:FREQ=WEEKLY;INTERVAL=2;COUNT=4;BYDAY=TU,SU;WKST=MO",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 8, 5),
            nine(1997, 8, 10),
            nine(1997, 8, 19),
            nine(1997, 8, 24)
        ]
    );
    let got = rule(
        "19970805T090000",
        "RRULE:FREQ=WEEKLY;INTERVAL=2;COUNT=4;BYDAY=TU,SU;WKST=SU",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 8, 5),
            nine(1997, 8, 17),
            nine(1997, 8, 19),
            nine(1997, 8, 31)
        ]
    );
    // Every 20 minutes from 9:00 to 9:40, three days.
    let got = rule(
        "19970902T090000",
        "RRULE:FREQ=MINUTELY;INTERVAL=20;BYHOUR=9;COUNT=6",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 9, 2),
            dt(1997, 9, 2, 9, 20),
            dt(1997, 9, 2, 9, 40),
            nine(1997, 9, 3),
            dt(1997, 9, 3, 9, 20),
            dt(1997, 9, 3, 9, 40)
        ]
    );
    // Every three hours until 17:00; RDATE adds, EXDATE removes.
    let got = rule(
        "19970902T090000",
        "RRULE:FREQ=HOURLY;INTERVAL=3;UNTIL=19970902T170000\nRDATE:19970905T120000,19970906T120000\nEXDATE:19970902T120000",
        from,
        until,
    );
    assert_eq!(
        got,
        vec![
            nine(1997, 9, 2),
            dt(1997, 9, 2, 15, 0),
            dt(1997, 9, 5, 12, 0),
            dt(1997, 9, 6, 12, 0)
        ]
    );
}

#[test]
fn dtstart_counts_even_when_the_rule_misses_it() {
    // DTSTART is a Wednesday, the rule says Mondays: DTSTART and 2 Mondays.
    let got = rule(
        "20261202T090000",
        "RRULE:FREQ=WEEKLY;BYDAY=MO;COUNT=3",
        dt(2026, 12, 1, 0, 0),
        dt(2026, 12, 31, 0, 0),
    );
    assert_eq!(
        got,
        vec![
            dt(2026, 12, 2, 9, 0),
            dt(2026, 12, 7, 9, 0),
            dt(2026, 12, 14, 9, 0)
        ]
    );
    // UNTIL before DTSTART: DTSTART only.
    let got = rule(
        "20261202T090000",
        "RRULE:FREQ=DAILY;UNTIL=20261201T000000Z",
        dt(2026, 12, 1, 0, 0),
        dt(2026, 12, 31, 0, 0),
    );
    assert_eq!(got, vec![dt(2026, 12, 2, 9, 0)]);
}

#[test]
fn dense_and_endless_rules_stop_at_the_window() {
    // Every 15 minutes since 2001, forever: only the window's are generated.
    let got = rule(
        "20010101T000000",
        "RRULE:FREQ=MINUTELY;INTERVAL=15",
        dt(2026, 12, 14, 9, 0),
        dt(2026, 12, 14, 11, 0),
    );
    assert_eq!(got.len(), 8, "{got:?}");
    assert_eq!(got[0], dt(2026, 12, 14, 9, 0));
    // Every second since 1990 in a two-day window: far too many to plan.
    let (got, imp) = starts(
        &calendar("19900101T000000", "RRULE:FREQ=SECONDLY"),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("more than"),
        "{:#?}",
        imp.skipped
    );
    // Every minute: a window's worth is generated, too many to plan.
    let (got, imp) = starts(
        &calendar("19900101T000000", "RRULE:FREQ=MINUTELY"),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("more than 1000"),
        "{:#?}",
        imp.skipped
    );
    // A COUNT of a billion seconds from 2020: the budget stops it, with a reason.
    let (got, imp) = starts(
        &calendar("20200101T000000", "RRULE:FREQ=SECONDLY;COUNT=1000000000"),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("occurrences before the end"),
        "{:#?}",
        imp.skipped
    );
    // A rule with no occurrence at all (30 February) ends.
    let got = rule(
        "20260101T090000",
        "RRULE:FREQ=YEARLY;BYMONTH=2;BYMONTHDAY=30",
        dt(2026, 1, 1, 0, 0),
        dt(2026, 12, 31, 0, 0),
    );
    assert_eq!(got, vec![dt(2026, 1, 1, 9, 0)], "DTSTART only");
}

#[test]
fn a_rule_the_crate_cannot_do_skips_that_event_only() {
    let text = ics("thunderbird.ics");
    let imp = import("thunderbird.ics", Some(&base()), &ImportOptions::default());
    let chinese = imp
        .skipped
        .iter()
        .find(|s| s.what.contains("Chinesisches Neujahr"))
        .unwrap_or_else(|| panic!("{:#?}", imp.skipped));
    assert!(chinese.reason.contains("RSCALE"), "{}", chinese.reason);
    assert!(text.contains("RSCALE"));
    assert!(!imp.added.is_empty());
    // A malformed rule: the same.
    let (got, imp) = starts(
        &calendar("20261214T090000", "RRULE:FREQ=FORTNIGHTLY"),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("FORTNIGHTLY"),
        "{:#?}",
        imp.skipped
    );
}

#[test]
fn a_rule_too_dense_for_memory_is_refused_before_it_is_expanded() {
    let all = |n: u32| (0..n).map(|k| k.to_string()).collect::<Vec<_>>().join(",");
    let dense = format!(
        "RRULE:FREQ=YEARLY;BYHOUR={};BYMINUTE={};BYSECOND={}",
        all(24),
        all(60),
        all(60)
    );
    let (got, imp) = starts(
        &calendar("20260101T000000", &dense),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("too dense"),
        "{:#?}",
        imp.skipped
    );
}

#[test]
fn regression_a_rule_with_other_than_ascii_is_refused_not_a_panic() {
    // Found by tests/interop/mutate.rs: the rrule crate panics slicing
    // `W\u{feff}E` (a byte-order mark inside BYDAY).
    let (got, imp) = starts(
        &calendar("20261214T090000", "RRULE:FREQ=WEEKLY;BYDAY=W\u{feff}E"),
        dt(2026, 12, 14, 0, 0),
        dt(2026, 12, 16, 0, 0),
    );
    assert!(got.is_empty());
    assert!(
        imp.skipped[0].reason.contains("other than ASCII"),
        "{:#?}",
        imp.skipped
    );
}
