use chrono::{NaiveDate, NaiveDateTime, TimeDelta};

use super::*;
use crate::model::{
    Candidate, Coord, End, Event, EventKind, Location, Place, Preferences, Site, Start, Station,
    Travel, TravelMatrix, Vehicle,
};

fn t(day: u32, h: u32, m: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(2026, 12, day)
        .and_then(|d| d.and_hms_opt(h, m, 0))
        .expect("valid")
}

fn here() -> Location {
    Location::Site(Site::Coord(Coord {
        lat: 49.0,
        lon: 12.0,
    }))
}

fn fixed(id: &str, s: NaiveDateTime, e: NaiveDateTime) -> Event {
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Fixed {
            start: s,
            end: e,
            location: here(),
        },
    }
}

fn separator(id: &str, arrive: NaiveDateTime, depart: NaiveDateTime, hours: i64) -> Event {
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Separator {
            latest_arrival: arrive,
            earliest_departure: depart,
            min_duration: TimeDelta::hours(hours),
            location: Location::Site(Site::Place("home".into())),
        },
    }
}

fn trip() -> Trip {
    Trip {
        format: FORMAT,
        name: "t".into(),
        vehicle: Vehicle {
            range_km: 100.0,
            max_range_km: 300.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 17.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into()],
            consumption_factor: 1.0,
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences::default(),
        places: vec![Place {
            id: "home".into(),
            name: "Home".into(),
            coord: Coord {
                lat: 49.0,
                lon: 12.1,
            },
            charger: None,
        }],
        start: Start {
            place: "home".into(),
            at: t(14, 7, 0),
        },
        end: None,
        events: vec![
            fixed("a", t(14, 9, 0), t(14, 10, 0)),
            separator("n1", t(14, 19, 0), t(15, 7, 0), 10),
            fixed("b", t(15, 9, 0), t(15, 10, 0)),
        ],
        stations: vec![Station {
            tariff: Default::default(),
            id: "s".into(),
            name: "s".into(),
            coord: Coord {
                lat: 49.0,
                lon: 12.0,
            },
            power_kw: 50.0,
            plugs: vec!["CCS".into()],
            points: 2,
            source: None,
        }],
        travel: None,
    }
}

fn codes(trip: &Trip) -> Vec<(String, &'static str)> {
    validate(trip)
        .into_iter()
        .map(|i| (i.field, i.code))
        .collect()
}

#[test]
fn a_good_trip_has_no_issues() {
    assert_eq!(codes(&trip()), vec![]);
}

#[test]
fn every_problem_is_reported_together() {
    let mut tr = trip();
    tr.format = 2;
    tr.vehicle.reserve_km = 400.0;
    tr.vehicle.max_ac_kw = 0.0;
    tr.events[0] = fixed("a", t(14, 10, 0), t(14, 9, 0));
    tr.events.push(fixed("home", t(15, 9, 30), t(15, 11, 0)));
    let found = codes(&tr);
    for want in [
        ("format", "E010"),
        ("vehicle.reserve_km", "E014"),
        ("vehicle.max_ac_kw", "E017"),
        ("event[0].end", "E012"),
        ("event[3].id", "E022"),
        ("event[3].start", "E025"),
    ] {
        assert!(
            found.contains(&(want.0.to_string(), want.1)),
            "{want:?} not in {found:?}"
        );
    }
}

#[test]
fn weights_that_do_not_sum_to_one_warn_and_all_zero_is_an_error() {
    let mut tr = trip();
    tr.preferences.distance = 1.0;
    let issues = validate(&tr);
    assert_eq!(issues.len(), 1);
    assert_eq!(
        (issues[0].code, issues[0].severity),
        ("W001", Severity::Warning)
    );
    tr.preferences = Preferences {
        distance: 0.0,
        time: 0.0,
        charge: 0.0,
        ..Preferences::default()
    };
    assert_eq!(codes(&tr), vec![("preferences".to_string(), "E020")]);
}

#[test]
fn separators_out_of_order_and_fixed_events_in_a_night() {
    let mut tr = trip();
    tr.events
        .push(separator("n0", t(14, 18, 0), t(14, 23, 0), 2));
    tr.events.push(fixed("late", t(14, 20, 0), t(14, 21, 0)));
    let found = codes(&tr);
    assert!(
        found.contains(&("event[3].earliest_departure".into(), "E028")),
        "{found:?}"
    );
    assert!(
        found.contains(&("event[4].start".into(), "E025")),
        "{found:?}"
    );
}

#[test]
fn flexible_windows_and_the_deadline() {
    let mut tr = trip();
    tr.end = Some(End {
        place: None,
        latest: Some(t(15, 12, 0)),
    });
    tr.events.push(Event {
        id: "f".into(),
        name: "f".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::hours(2),
            earliest: Some(t(15, 11, 0)),
            latest: Some(t(15, 12, 0)),
            location: here(),
        },
    });
    let found = codes(&tr);
    assert!(
        found.contains(&("event[3].latest".into(), "E027")),
        "{found:?}"
    );
    assert!(
        found.contains(&("event[3].earliest".into(), "E031")),
        "{found:?}"
    );
}

#[test]
fn the_matrix_must_cover_every_location() {
    let mut tr = trip();
    tr.events.push(Event {
        id: "shop".into(),
        name: "shop".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::minutes(20),
            earliest: None,
            latest: None,
            location: Location::Candidates(vec![
                Candidate {
                    name: "x".into(),
                    site: Site::Coord(Coord { lat: 1.0, lon: 1.0 }),
                    source: None,
                },
                Candidate {
                    name: "y".into(),
                    site: Site::Place("nowhere".into()),
                    source: None,
                },
            ]),
        },
    });
    tr.travel = Some(Travel::Matrix(TravelMatrix {
        ids: vec!["home".into(), "a".into(), "a".into()],
        distance_km: vec![
            vec![0.0, 1.0, 1.0],
            vec![1.0, 0.0],
            vec![1.0, f64::NAN, 0.0],
        ],
        duration_min: vec![vec![0.0; 3]; 2],
    }));
    let found = codes(&tr);
    for want in [
        ("travel.ids[2]", "E033"),
        ("travel.distance_km[1]", "E034"),
        ("travel.distance_km[2][1]", "E035"),
        ("travel.duration_min", "E034"),
        ("travel.ids", "E036"),
        ("event[3].candidates[1].place", "E023"),
    ] {
        assert!(
            found.contains(&(want.0.to_string(), want.1)),
            "{want:?} not in {found:?}"
        );
    }
    let missing = validate(&tr)
        .into_iter()
        .find(|i| i.code == "E036")
        .expect("E036");
    assert!(
        missing.message.contains("\"b\"") && missing.message.contains("\"shop#0\""),
        "{}",
        missing.message
    );
}

#[test]
fn negative_durations_empty_ids_and_warnings() {
    let mut tr = trip();
    tr.events.push(Event {
        id: String::new(),
        name: "x".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::minutes(-5),
            earliest: None,
            latest: None,
            location: here(),
        },
    });
    tr.events[1] = separator("n1", t(14, 6, 0), t(15, 7, 0), -1);
    tr.vehicle.range_km = 10.0;
    tr.travel = Some(Travel::Geographic { detour: 0.9 });
    let issues = validate(&tr);
    let got: Vec<(&str, &str, Severity)> = issues
        .iter()
        .map(|i| (i.field.as_str(), i.code, i.severity))
        .collect();
    for want in [
        ("event[3].duration", "E026", Severity::Error),
        ("event[3].id", "E037", Severity::Error),
        ("event[1].min_duration", "E026", Severity::Error),
        ("event[1].latest_arrival", "E029", Severity::Error),
        ("vehicle.range_km", "W003", Severity::Warning),
        ("travel.detour", "W002", Severity::Warning),
    ] {
        assert!(got.contains(&want), "{want:?} not in {got:?}");
    }
    assert!(
        issues
            .iter()
            .all(|i| !i.message.is_empty() && !i.hint.is_empty())
    );
}
