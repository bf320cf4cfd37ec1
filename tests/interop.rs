//! Calendar and map interop (issue 8): `.ics` fixtures in `tests/data/ics/`
//! imported (time zones, all-day, recurring, missing GEO, bad input), plans
//! exported to `.ics` and parsed back, GeoJSON checked for structure, and
//! the three subcommands run end to end.

#[path = "interop/clients.rs"]
mod clients;
#[path = "interop/export.rs"]
mod export;
#[path = "interop/mutate.rs"]
mod mutate;
#[path = "interop/rules.rs"]
mod rules;

use std::path::{Path, PathBuf};

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};
use evplan::eval::{PlanMeta, to_plan};
use evplan::interop::{self, IcsError, ImportOptions, Imported};
use evplan::io;
use evplan::model::{Coord, Event, EventKind, Location, Site, Trip};
use evplan::solve::{bfd::bfd_route, prepare};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn ics(name: &str) -> String {
    std::fs::read_to_string(data(&format!("ics/{name}"))).expect("fixture exists")
}

fn week() -> Trip {
    io::load(&data("good/week.toml"))
        .expect("week.toml loads")
        .trip
}

/// week.toml without its events: vehicle, places (home, hotel), stations, start, end.
fn base() -> Trip {
    let mut t = week();
    t.events.clear();
    t
}

fn at(d: u32, h: u32, m: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(2026, 12, d)
        .and_then(|x| x.and_hms_opt(h, m, 0))
        .expect("valid")
}

fn import(name: &str, base: Option<&Trip>, opts: &ImportOptions) -> Imported {
    interop::import_ics(&ics(name), base, opts).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn fixed(t: &Trip, name: &str) -> (NaiveDateTime, NaiveDateTime, Location) {
    let e = t
        .events
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| panic!("no event {name:?} in {:#?}", t.events));
    match &e.kind {
        EventKind::Fixed {
            start,
            end,
            location,
        } => (*start, *end, location.clone()),
        k => panic!("{name} is not fixed: {k:?}"),
    }
}

fn separators(t: &Trip) -> Vec<&Event> {
    t.events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Separator { .. }))
        .collect()
}

fn errors(imp: &Imported) -> Vec<String> {
    imp.issues
        .iter()
        .filter(|i| i.is_error())
        .map(|i| format!("{} {} {}", i.code, i.field, i.message))
        .collect()
}

fn place(id: &str) -> Location {
    Location::Site(Site::Place(id.to_string()))
}

#[test]
fn floating_utc_and_tzid_times_become_local_berlin_time() {
    let imp = import("zones.ics", Some(&base()), &ImportOptions::default());
    let t = &imp.trip;
    assert_eq!(t.name, "Regensburg week", "the base trip's name wins");
    let coord = |lat, lon| Location::Site(Site::Coord(Coord { lat, lon }));
    assert_eq!(
        fixed(t, "Dentist"),
        (at(14, 9, 0), at(14, 10, 0), coord(49.0201, 12.0950))
    );
    assert_eq!(
        fixed(t, "Call at the office").0,
        at(14, 14, 0),
        "13:00Z is 14:00 in Berlin"
    );
    // 03:00 in New York is 09:00 in Berlin; LOCATION "home" names the base place.
    assert_eq!(
        fixed(t, "New York sync"),
        (at(15, 9, 0), at(15, 10, 0), place("home"))
    );
    // Floating with DURATION; a GEO 13 m from home is home.
    assert_eq!(
        fixed(t, "Workshop"),
        (at(15, 15, 0), at(15, 16, 30), place("home"))
    );
    // A vendor-prefixed TZID and a VTIMEZONE alias (X-LIC-LOCATION).
    assert_eq!(
        fixed(t, "Project meeting").0..fixed(t, "Project meeting").1,
        at(16, 10, 0)..at(16, 12, 15)
    );
    assert_eq!(fixed(t, "Lunch").0, at(16, 13, 0), "Windows zone name");
    assert_eq!(imp.added.len(), 6);
    assert!(
        imp.unplaced.is_empty() && imp.skipped.is_empty(),
        "{imp:#?}"
    );
    assert!(!imp.placeholder_vehicle);
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
    // In New York the same calendar reads six hours earlier.
    let ny = ImportOptions {
        tz: chrono_tz::America::New_York,
        from: Some(at(13, 0, 0)),
        ..ImportOptions::default()
    };
    let imp = import("zones.ics", Some(&base()), &ny);
    assert_eq!(fixed(&imp.trip, "Dentist").0, at(14, 3, 0));
    assert_eq!(
        fixed(&imp.trip, "Workshop").0,
        at(15, 15, 0),
        "floating times stay as written"
    );
}

#[test]
fn nights_between_event_days_become_separators_at_home() {
    let imp = import("zones.ics", Some(&base()), &ImportOptions::default());
    assert_eq!(imp.nights, vec!["night-2026-12-14", "night-2026-12-15"]);
    let seps = separators(&imp.trip);
    let EventKind::Separator {
        latest_arrival,
        earliest_departure,
        min_duration,
        location,
    } = &seps[0].kind
    else {
        unreachable!()
    };
    assert_eq!(
        (*latest_arrival, *earliest_departure, *min_duration),
        (at(14, 21, 0), at(15, 7, 0), TimeDelta::hours(8))
    );
    assert_eq!(location, &place("home"));
    // Events and nights are in time order; the trip is valid and can be planned.
    let keys: Vec<NaiveDateTime> = imp
        .trip
        .events
        .iter()
        .map(|e| match e.kind {
            EventKind::Fixed { start, .. } => start,
            EventKind::Separator { latest_arrival, .. } => latest_arrival,
            EventKind::Flexible { .. } => unreachable!(),
        })
        .collect();
    assert!(keys.windows(2).all(|w| w[0] <= w[1]), "{keys:?}");
    let inst = prepare(&imp.trip).expect("the imported trip compiles");
    let plan = to_plan(&inst, &bfd_route(&inst), &meta());
    assert_eq!(plan.status, "feasible", "{:?}", plan.diagnostics);
    let off = ImportOptions {
        nights: false,
        ..ImportOptions::default()
    };
    assert!(separators(&import("zones.ics", Some(&base()), &off).trip).is_empty());
}

#[test]
fn all_day_events_with_a_place_are_hotel_nights_others_are_listed() {
    let imp = import("all-day.ics", Some(&base()), &ImportOptions::default());
    let seps = separators(&imp.trip);
    let places: Vec<(String, Location)> = seps
        .iter()
        .map(|e| (e.id.clone(), e.location().clone()))
        .collect();
    let munich = imp
        .trip
        .places
        .iter()
        .find(|p| p.name == "Hotel Bayerischer Hof")
        .expect("a place made from GEO");
    assert_eq!(
        places,
        vec![
            ("night-2026-12-14".to_string(), place("home")),
            ("night-2026-12-15".to_string(), place("hotel")), // LOCATION names the base place
            ("night-2026-12-16".to_string(), place(&munich.id)),
        ]
    );
    assert_eq!(seps[1].name, "Night at Hotel am Fluss");
    let reasons: Vec<&str> = imp.skipped.iter().map(|s| s.what.as_str()).collect();
    assert_eq!(
        reasons,
        vec!["\"Name day\" on 2026-12-14", "\"Somewhere\" on 2026-12-17"],
        "{:#?}",
        imp.skipped
    );
    assert!(
        imp.skipped[1].reason.contains("Pension Unbekannt"),
        "{}",
        imp.skipped[1].reason
    );
    assert_eq!(imp.added.len(), 4);
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn recurring_events_are_expanded_in_the_window() {
    let imp = import("recurring.ics", Some(&base()), &ImportOptions::default());
    let starts = |name: &str| -> Vec<NaiveDateTime> {
        imp.trip
            .events
            .iter()
            .filter_map(|e| match e.kind {
                EventKind::Fixed { start, .. } if e.name == name => Some(start),
                _ => None,
            })
            .collect()
    };
    // MO,WE,FR from Mon 7 Dec, COUNT=8, the 11th excluded, the 16th moved.
    assert_eq!(starts("Standup"), vec![at(14, 8, 30), at(18, 8, 30)]);
    assert_eq!(starts("Standup (moved)"), vec![at(16, 11, 0)]);
    // Every other day at 18:30Z = 19:30 in Berlin, until the 18th.
    assert_eq!(
        starts("Gym"),
        vec![at(14, 19, 30), at(16, 19, 30), at(18, 19, 30)]
    );
    assert!(
        imp.trip
            .events
            .iter()
            .any(|e| e.id.ends_with("-20261214") && e.name == "Standup")
    );
    assert_eq!(
        imp.nights,
        vec!["night-2026-12-14", "night-2026-12-16"],
        "no events on the 15th: one night spans it"
    );
    assert!(
        imp.notes.iter().any(
            |n| n.contains("\"Gym\" repeats (RRULE:FREQ=DAILY;INTERVAL=2;UNTIL=")
                && n.ends_with(": 3 occurrence(s) in the window")
        ),
        "{:?}",
        imp.notes
    );
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn events_without_geo_are_kept_at_home_and_listed_nothing_is_dropped() {
    let imp = import("missing-geo.ics", Some(&base()), &ImportOptions::default());
    let unplaced: Vec<(&str, Option<&str>)> = imp
        .unplaced
        .iter()
        .map(|u| (u.name.as_str(), u.location.as_deref()))
        .collect();
    assert_eq!(
        unplaced,
        vec![
            ("Hairdresser", Some("Salon Haarmonie, Gesandtenstr. 7")),
            ("Phone call", None)
        ]
    );
    assert_eq!(fixed(&imp.trip, "Hairdresser").2, place("home"));
    assert_eq!(
        fixed(&imp.trip, "Night at the hotel").2,
        place("hotel"),
        "LOCATION matches a place id"
    );
    let skipped: Vec<(&str, &str)> = imp
        .skipped
        .iter()
        .map(|s| (s.what.as_str(), s.reason.as_str()))
        .collect();
    assert_eq!(skipped.len(), 3, "{skipped:#?}");
    assert!(skipped[0].0.contains("Reminder") && skipped[0].1.contains("no DTEND"));
    assert!(skipped[1].0.contains("Cancelled lunch") && skipped[1].1.contains("CANCELLED"));
    assert!(skipped[2].0.contains("Next year") && skipped[2].1.contains("window"));
    // Every VEVENT is accounted for: imported, or listed as skipped.
    assert_eq!(imp.added.len() + imp.skipped.len(), 6);
}

#[test]
fn bad_calendars_are_refused_with_every_problem() {
    let Err(IcsError::Invalid(problems)) =
        interop::import_ics(&ics("bad.ics"), Some(&base()), &ImportOptions::default())
    else {
        panic!("bad.ics must be refused");
    };
    let text: Vec<String> = problems.iter().map(ToString::to_string).collect();
    for (event, what) in [
        ("Mars meeting", "Mars/Olympus_Mons"),
        ("Bad GEO", "GEO"),
        ("Forever", "out of range"),
        ("No start", "no DTSTART"),
        ("Backwards", "ends before it starts"),
        ("Garbage time", "tomorrow"),
    ] {
        assert!(
            text.iter().any(|t| t.contains(event) && t.contains(what)),
            "{event}/{what} in {text:#?}"
        );
    }
    let opts = ImportOptions::default();
    assert!(matches!(
        interop::import_ics(&ics("not-a-calendar.ics"), None, &opts),
        Err(IcsError::Syntax(_))
    ));
    assert!(matches!(
        interop::import_ics(&ics("empty.ics"), Some(&base()), &opts),
        Err(IcsError::NoEvents)
    ));
    assert!(matches!(
        interop::import_ics(&ics("zones.ics"), None, &opts),
        Err(IcsError::NoHome)
    ));
    let backwards = ImportOptions {
        from: Some(at(18, 0, 0)),
        until: Some(at(14, 0, 0)),
        ..ImportOptions::default()
    };
    assert!(matches!(
        interop::import_ics(&ics("zones.ics"), Some(&base()), &backwards),
        Err(IcsError::BadWindow(_))
    ));
}

#[test]
fn without_a_base_trip_the_vehicle_is_a_placeholder() {
    let opts = ImportOptions {
        home: Some(Coord {
            lat: 49.0134,
            lon: 12.1016,
        }),
        ..ImportOptions::default()
    };
    let imp = import("zones.ics", None, &opts);
    assert!(imp.placeholder_vehicle);
    assert_eq!(imp.trip.name, "Zones week", "X-WR-CALNAME");
    assert_eq!(
        imp.trip.start.at,
        at(14, 0, 0),
        "midnight before the first event"
    );
    assert_eq!(imp.window.1, at(21, 0, 0), "a week");
    assert_eq!(fixed(&imp.trip, "New York sync").2, place("home"));
    assert!(errors(&imp).is_empty(), "{:?}", errors(&imp));
}

#[test]
fn re_importing_updates_instead_of_duplicating_and_the_toml_round_trips() {
    for name in [
        "zones.ics",
        "all-day.ics",
        "recurring.ics",
        "missing-geo.ics",
    ] {
        let first = import(name, Some(&base()), &ImportOptions::default());
        let again = import(name, Some(&first.trip), &ImportOptions::default());
        assert_eq!(again.trip, first.trip, "{name}");
        assert_eq!(
            again.replaced.len(),
            first.added.len() + first.nights.len(),
            "{name}"
        );
        let text = io::to_toml(&first.trip);
        let back = io::parse(&text, name).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(back.trip, first.trip, "{name}");
    }
    // Into a trip that has its own events: the overlaps are reported, not hidden.
    let imp = import("zones.ics", Some(&week()), &ImportOptions::default());
    assert!(
        errors(&imp).iter().any(|e| e.starts_with("E025")),
        "{:?}",
        errors(&imp)
    );
}

fn meta() -> PlanMeta {
    PlanMeta {
        solver: "bfd".into(),
        optimal: false,
        bound: None,
        seed: 1,
        iterations: 0,
        wall_s: 0.0,
    }
}
