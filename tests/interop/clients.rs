//! Calendars as Google Calendar, Outlook, Apple Calendar and Thunderbird
//! write them (tests/data/ics/{google,outlook,apple,thunderbird}.ics), and
//! the reported failures of real files, each with its regression test.

use super::*;

/// Every fixed event: (name, start, end, location), in time order.
fn timed(t: &Trip) -> Vec<(String, NaiveDateTime, NaiveDateTime, Location)> {
    let mut out: Vec<_> = t
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Fixed {
                start,
                end,
                location,
            } => Some((e.name.clone(), *start, *end, location.clone())),
            _ => None,
        })
        .collect();
    out.sort_by_key(|x| x.1);
    out
}

fn skipped_names(imp: &Imported) -> Vec<String> {
    imp.skipped
        .iter()
        .map(|s| format!("{}: {}", s.what, s.reason))
        .collect()
}

fn row(
    name: &str,
    s: NaiveDateTime,
    e: NaiveDateTime,
    l: Location,
) -> (String, NaiveDateTime, NaiveDateTime, Location) {
    (name.to_string(), s, e, l)
}

#[test]
fn google_calendar() {
    let imp = import("google.ics", Some(&base()), &ImportOptions::default());
    assert_eq!(
        timed(&imp.trip),
        vec![
            // Weekly MO,WE,FR since November: the 16th is an EXDATE, the 18th moved.
            row("Standup", at(14, 8, 30), at(14, 9, 0), place("home")),
            // Monthly on the second Monday, since October.
            row("Team review", at(14, 10, 0), at(14, 11, 0), place("hotel")),
            // 13:00Z is 14:00 in Berlin.
            row(
                "Call mit Lissabon",
                at(17, 14, 0),
                at(17, 15, 0),
                place("home")
            ),
            row(
                "Standup (verschoben)",
                at(18, 11, 0),
                at(18, 11, 30),
                place("home")
            ),
        ]
    );
    let skipped = skipped_names(&imp);
    assert_eq!(skipped.len(), 1, "{skipped:#?}");
    assert!(
        skipped[0].contains("Omas Geburtstag\" on 2026-12-15"),
        "a yearly birthday: {skipped:#?}"
    );
    assert!(
        imp.trip
            .events
            .iter()
            .any(|e| e.id.ends_with("-20261218") && e.name.contains("verschoben"))
    );
    assert_eq!(
        imp.unplaced.len(),
        2,
        "the two standups have an empty LOCATION: {:?}",
        imp.unplaced
    );
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn outlook() {
    let text = ics("outlook.ics");
    assert!(
        text.starts_with('\u{feff}') && text.contains("\r\n"),
        "a BOM and CRLF"
    );
    let imp = import("outlook.ics", Some(&base()), &ImportOptions::default());
    assert_eq!(
        timed(&imp.trip),
        vec![
            // TZID="W. Europe Standard Time" is Berlin time.
            row(
                "Projektbesprechung",
                at(15, 13, 0),
                at(15, 14, 30),
                place("hotel")
            ),
            // Monthly on the third Thursday (BYDAY=TH;BYSETPOS=3).
            row("Jour fixe", at(17, 9, 0), at(17, 10, 0), place("home")),
        ]
    );
    let skipped = skipped_names(&imp);
    assert_eq!(skipped.len(), 2, "{skipped:#?}");
    assert!(
        skipped
            .iter()
            .any(|s| s.contains("Urlaub Jonas") && s.contains("all-day")),
        "{skipped:#?}"
    );
    assert!(
        skipped
            .iter()
            .any(|s| s.contains("Lieferantengespräch") && s.contains("CANCELLED")),
        "{skipped:#?}"
    );
    // The last Friday of the month falls on the 25th: none in the window.
    assert!(
        imp.notes
            .iter()
            .any(|n| n.contains("\"Monatsabschluss\" repeats") && n.contains(": 0 occurrence(s)")),
        "{:#?}",
        imp.notes
    );
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn apple_calendar() {
    let imp = import("apple.ics", Some(&base()), &ImportOptions::default());
    let physio = Location::Site(Site::Coord(Coord {
        lat: 49.0185,
        lon: 12.0936,
    }));
    assert_eq!(
        timed(&imp.trip),
        vec![
            // Weekly since November at X-APPLE-STRUCTURED-LOCATION (folded, quoted parameters).
            row("Physio", at(16, 16, 30), at(16, 17, 30), physio),
            // Yearly on 16 December since 2019; LOCATION names no place.
            row(
                "Weihnachtsmarkt mit Ben",
                at(16, 18, 0),
                at(16, 20, 0),
                place("home")
            ),
            // 09:00 in New York is 15:00 in Berlin.
            row(
                "Call mit New York",
                at(17, 15, 0),
                at(17, 16, 0),
                place("home")
            ),
        ]
    );
    assert_eq!(imp.unplaced.len(), 2, "{:?}", imp.unplaced);
    // The all-day hotel booking 15–17 December: the nights of the 15th and 16th.
    let nights: Vec<(String, Location)> = separators(&imp.trip)
        .iter()
        .map(|e| (e.id.clone(), e.location().clone()))
        .collect();
    assert_eq!(
        nights,
        vec![("night-2026-12-16".to_string(), place("hotel"))],
        "events on the 16th and 17th only"
    );
    assert!(imp.skipped.is_empty(), "{:#?}", imp.skipped);
    assert_eq!(imp.trip.name, "Regensburg week");
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn thunderbird() {
    let text = ics("thunderbird.ics");
    assert!(!text.contains('\r') && text.contains("\n\t") && text.contains("TZOFFSETFROM:+002946"));
    let imp = import("thunderbird.ics", Some(&base()), &ImportOptions::default());
    assert_eq!(
        timed(&imp.trip),
        vec![
            // Every other day, five times from the 12th; the 16th excluded;
            // a TZID with the old Mozilla prefix.
            row("Laufen", at(14, 7, 0), at(14, 7, 30), place("home")),
            // Monthly on the third Wednesday.
            row("Elternabend", at(16, 19, 0), at(16, 20, 30), place("home")),
            row("Laufen", at(18, 7, 0), at(18, 7, 30), place("home")),
            // Amsterdam's VTIMEZONE has offsets with seconds (+002946).
            row(
                "Lieferung Amsterdam",
                at(18, 10, 0),
                at(18, 10, 30),
                place("home")
            ),
        ]
    );
    let skipped = skipped_names(&imp);
    assert_eq!(skipped.len(), 2, "{skipped:#?}");
    assert!(
        skipped
            .iter()
            .any(|s| s.contains("Chinesisches Neujahr") && s.contains("RSCALE")),
        "{skipped:#?}"
    );
    assert!(
        skipped.iter().any(|s| s.contains("Weihnachtsfeier")),
        "{skipped:#?}"
    );
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn several_calendars_in_one_file_are_all_read() {
    let both = format!("{}\n{}", ics("google.ics"), ics("thunderbird.ics"));
    let imp =
        interop::import_ics(&both, Some(&base()), &ImportOptions::default()).expect("imports");
    assert_eq!(imp.added.len(), 8);
}

/// A calendar of `events` (VEVENT bodies) around a good event "Good".
fn with_good(events: &[&str]) -> String {
    let mut s = "BEGIN:VCALENDAR\r\nVERSION:2.0\r\nPRODID:-//t//t//EN\r\n".to_string();
    for e in events {
        s.push_str(&format!("BEGIN:VEVENT\r\n{e}\r\nEND:VEVENT\r\n"));
    }
    s.push_str("BEGIN:VEVENT\r\nUID:good\r\nSUMMARY:Good\r\nDTSTART:20261215T090000\r\nDTEND:20261215T100000\r\nLOCATION:home\r\nEND:VEVENT\r\nEND:VCALENDAR\r\n");
    s
}

#[test]
fn regression_a_huge_duration_is_that_events_problem_not_a_panic() {
    let text = with_good(&[
        "UID:d\r\nSUMMARY:Forever\r\nDTSTART:20261214T090000\r\nDURATION:P999999999999999999W",
    ]);
    let imp = interop::import_ics(&text, Some(&base()), &ImportOptions::default())
        .expect("imports the rest");
    assert_eq!(imp.added.len(), 1);
    assert!(
        imp.skipped[0].what.contains("Forever") && imp.skipped[0].what.contains("line 4"),
        "{:#?}",
        imp.skipped
    );
    assert!(
        imp.skipped[0].reason.contains("out of range"),
        "{:#?}",
        imp.skipped
    );
}

#[test]
fn regression_a_byte_order_mark_is_read() {
    let text = format!("\u{feff}{}", with_good(&[]));
    let imp =
        interop::import_ics(&text, Some(&base()), &ImportOptions::default()).expect("imports");
    assert_eq!(imp.added.len(), 1);
}

#[test]
fn regression_offsets_with_seconds_are_read() {
    let text = with_good(&[]).replace(
        "PRODID:-//t//t//EN\r\n",
        "PRODID:-//t//t//EN\r\nBEGIN:VTIMEZONE\r\nTZID:Europe/Amsterdam\r\nBEGIN:STANDARD\r\nTZOFFSETFROM:+002946\r\nTZOFFSETTO:+0100\r\nDTSTART:19400516T000000\r\nEND:STANDARD\r\nEND:VTIMEZONE\r\n",
    );
    let imp =
        interop::import_ics(&text, Some(&base()), &ImportOptions::default()).expect("imports");
    assert_eq!(imp.added.len(), 1);
}

#[test]
fn regression_one_monthly_or_yearly_rule_does_not_reject_the_calendar() {
    let text = with_good(&[
        "UID:m\r\nSUMMARY:Monthly\r\nDTSTART:20261116T140000\r\nDTEND:20261116T150000\r\nRRULE:FREQ=MONTHLY;BYMONTHDAY=16\r\nLOCATION:home",
        "UID:y\r\nSUMMARY:Yearly\r\nDTSTART:20201217T140000\r\nDTEND:20201217T150000\r\nRRULE:FREQ=YEARLY\r\nLOCATION:home",
    ]);
    let imp =
        interop::import_ics(&text, Some(&base()), &ImportOptions::default()).expect("imports");
    let t = timed(&imp.trip);
    assert_eq!(
        t.iter().map(|r| (r.0.as_str(), r.1)).collect::<Vec<_>>(),
        vec![
            ("Good", at(15, 9, 0)),
            ("Monthly", at(16, 14, 0)),
            ("Yearly", at(17, 14, 0))
        ]
    );
}

#[test]
fn regression_the_window_moves_a_base_trip_of_other_dates() {
    // The base trip is 14–18 December 2026; the calendar is in January 2027.
    let text = "BEGIN:VCALENDAR\nBEGIN:VEVENT\nUID:j1\nSUMMARY:Kickoff\nDTSTART:20270111T100000\nDTEND:20270111T120000\nLOCATION:hotel\nEND:VEVENT\nBEGIN:VEVENT\nUID:j2\nSUMMARY:Review\nDTSTART:20270113T150000\nDTEND:20270113T160000\nLOCATION:home\nEND:VEVENT\nEND:VCALENDAR\n";
    let jan = |d, h, m| {
        NaiveDate::from_ymd_opt(2027, 1, d)
            .and_then(|x| x.and_hms_opt(h, m, 0))
            .expect("valid")
    };
    let opts = ImportOptions {
        from: Some(jan(11, 0, 0)),
        until: Some(jan(15, 0, 0)),
        ..ImportOptions::default()
    };
    let imp = interop::import_ics(text, Some(&base()), &opts).expect("imports");
    assert_eq!(
        imp.trip.start.at,
        jan(11, 7, 0),
        "same time of day as the base start"
    );
    assert_eq!(imp.trip.start.place, "home");
    assert_eq!(
        imp.trip.end_latest(),
        Some(jan(15, 22, 0)),
        "the deadline moves to the last day"
    );
    assert!(
        imp.notes.iter().any(|n| n.contains("start was moved")),
        "{:#?}",
        imp.notes
    );
    assert!(
        imp.notes
            .iter()
            .any(|n| n.contains("end deadline was moved")),
        "{:#?}",
        imp.notes
    );
    assert_eq!(
        imp.nights,
        vec!["night-2027-01-11"],
        "no night across the gap to December"
    );
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
    // Only --from: the end keeps the trip's length.
    let from_only = ImportOptions {
        from: Some(jan(11, 0, 0)),
        ..ImportOptions::default()
    };
    let imp = interop::import_ics(text, Some(&base()), &from_only).expect("imports");
    assert_eq!(imp.trip.end_latest(), Some(jan(15, 22, 0)));
    // A base trip inside the window is not moved.
    let imp = import(
        "zones.ics",
        Some(&base()),
        &ImportOptions {
            from: Some(at(14, 0, 0)),
            ..ImportOptions::default()
        },
    );
    assert_eq!(imp.trip.start.at, at(14, 7, 0));
}

#[test]
fn a_plan_exported_with_export_ics_imports_back_into_the_same_fixed_events() {
    let trip = week();
    let prep = prepare(&trip).expect("prepares");
    let plan = to_plan(&prep, &bfd_route(&prep), &meta());
    let fixed: Vec<&str> = trip
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Fixed { .. }))
        .map(|e| e.id.as_str())
        .collect();
    assert!(fixed.len() >= 2);
    for text in [
        interop::export_ics(&trip, &plan),
        interop::export_ics_with(&trip, &plan, Some(chrono_tz::Europe::Berlin)),
    ] {
        // Into the trip itself: every fixed event replaces itself, unchanged.
        let back =
            interop::import_ics(&text, Some(&trip), &ImportOptions::default()).expect("imports");
        assert_eq!(back.trip, trip, "the same trip");
        assert_eq!(back.replaced, fixed);
        assert!(
            back.nights.is_empty(),
            "the trip's separators cover the nights"
        );
        // Drives, walks, charging, and the flexible events' and nights' planned
        // times are not appointments: listed, not imported.
        assert!(
            back.skipped
                .iter()
                .any(|s| s.reason.contains("drive of a plan exported by evplan"))
        );
        assert!(
            back.skipped
                .iter()
                .any(|s| s.reason.contains("stays flexible"))
        );
        // Into an empty base: the same fixed events, at the same places.
        let mut empty = trip.clone();
        empty.events.clear();
        let back = interop::import_ics(
            &text,
            Some(&empty),
            &ImportOptions {
                nights: false,
                ..ImportOptions::default()
            },
        )
        .expect("imports");
        let want: Vec<&Event> = trip
            .events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Fixed { .. }))
            .collect();
        let got: Vec<&Event> = back
            .trip
            .events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Fixed { .. }))
            .collect();
        for w in &want {
            assert!(got.contains(w), "{w:?} in {got:#?}");
        }
    }
}

#[test]
fn regression_import_ics_does_not_panic_on_a_huge_duration_and_says_what_it_skipped() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cal = tmp.path().join("cal.ics");
    std::fs::write(
        &cal,
        format!("\u{feff}{}", with_good(&["UID:d\r\nSUMMARY:Forever\r\nDTSTART:20261214T090000\r\nDURATION:P999999999999999999W"])),
    )
    .expect("written");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_evplan"))
        .args([
            "import-ics",
            &cal.display().to_string(),
            "--home",
            "49.0134,12.1016",
            "--from",
            "2026-12-14",
        ])
        .args(["-o", &tmp.path().join("trip.toml").display().to_string()])
        .env("TZ", "Europe/Berlin")
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("not imported (1)") && err.contains("\"Forever\" (line 4): DURATION"),
        "{err}"
    );
    assert!(err.contains("imported 1 event(s)"), "{err}");
}

#[test]
fn regression_dates_a_trip_file_cannot_hold_are_that_events_problem() {
    // Found by tests/interop/mutate.rs: 9999-12-31T23:59:59Z is in the year
    // 10000 in Berlin, which a trip file cannot hold.
    let text = with_good(&["UID:f\r\nSUMMARY:Far\r\nDTSTART:99991231T235959Z\r\nDURATION:PT1H"]);
    let imp = interop::import_ics(&text, Some(&base()), &ImportOptions::default())
        .expect("imports the rest");
    assert_eq!(imp.added.len(), 1);
    assert!(
        imp.skipped[0]
            .reason
            .contains("out of range (years 1583 – 9000)"),
        "{:#?}",
        imp.skipped
    );
    let alone = with_good(&[]).replace("DTSTART:20261215T090000", "DTSTART:99991231T235959Z");
    assert!(matches!(
        interop::import_ics(
            &alone,
            None,
            &ImportOptions {
                home: Some(Coord {
                    lat: 49.0,
                    lon: 12.0
                }),
                ..ImportOptions::default()
            }
        ),
        Err(IcsError::Invalid(_))
    ));
}
