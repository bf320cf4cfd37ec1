use super::*;
use crate::model::validate::Severity;
use crate::model::{EventKind, Location, Site};
use crate::tui::testutil::two_days;

fn type_into(form: &mut Form, key: &str, text: &str) {
    form.focus = form
        .fields
        .iter()
        .position(|f| f.key == key)
        .unwrap_or_else(|| panic!("no field {key}"));
    form.handle(&Action::ClearField);
    for c in text.chars() {
        form.handle(&Action::Insert(c));
    }
}

#[test]
fn input_edits_by_characters() {
    let mut i = Input::new("Köln");
    assert_eq!(i.cursor(), 4);
    i.edit(&Action::CursorLeft);
    i.edit(&Action::CursorLeft);
    assert!(i.edit(&Action::DeleteBack));
    assert_eq!(i.value(), "Kln");
    i.edit(&Action::Insert('ö'));
    i.edit(&Action::CursorHome);
    assert!(i.edit(&Action::DeleteForward));
    assert_eq!((i.value(), i.cursor()), ("öln", 0));
    assert!(!i.edit(&Action::DeleteBack));
    i.edit(&Action::CursorEnd);
    assert_eq!(i.cursor(), 3);
    assert!(i.edit(&Action::ClearField));
    assert_eq!(i.value(), "");
}

#[test]
fn every_form_left_alone_gives_back_the_same_trip() {
    let trip = two_days();
    for i in 0..trip.events.len() {
        let f = event::form(&trip, Some(i), i, "fixed");
        assert_eq!(f.build(&trip).as_ref(), Ok(&trip), "event {i}");
    }
    for f in [
        settings::vehicle_form(&trip),
        settings::trip_form(&trip),
        settings::places_form(&trip),
        settings::stations_form(&trip),
    ] {
        assert_eq!(f.build(&trip).as_ref(), Ok(&trip), "{}", f.title);
    }
}

#[test]
fn a_new_flexible_event_with_two_candidates() {
    let trip = two_days();
    let mut f = event::form(&trip, None, 2, "fixed");
    f.focus = 0;
    assert_eq!(f.handle(&Action::CursorRight), FormEvent::Rebuilt);
    event::rekind(&mut f, &trip);
    assert_eq!(f.value("kind"), "flexible");
    assert!(f.fields.iter().any(|x| x.key == "duration"));
    type_into(&mut f, "name", "Pharmacy");
    type_into(&mut f, "duration", "20m");
    type_into(&mut f, "latest", "18:00");
    type_into(&mut f, "where.0", "Apotheke Dom @ 49.0190, 12.0970");
    // A second line appeared for the next candidate.
    assert!(f.fields.iter().any(|x| x.key == "where.1"));
    type_into(&mut f, "where.1", "Apotheke Hbf @ home");
    let out = f.build(&trip).expect("builds");
    let e = &out.events[2];
    assert_eq!((e.id.as_str(), e.name.as_str()), ("pharmacy", "Pharmacy"));
    let EventKind::Flexible {
        duration,
        latest,
        location: Location::Candidates(cs),
        ..
    } = &e.kind
    else {
        panic!("not a typed flexible event: {e:?}")
    };
    assert_eq!(duration.num_minutes(), 20);
    assert_eq!(
        latest.map(|t| t.to_string()),
        Some("2026-12-14 18:00:00".into())
    );
    assert_eq!(cs.len(), 2);
    assert_eq!(cs[1].site, Site::Place("home".into()));
    assert_eq!(out.events.len(), trip.events.len() + 1);
}

#[test]
fn parse_errors_go_under_their_fields() {
    let trip = two_days();
    let mut f = event::form(&trip, Some(0), 0, "fixed");
    type_into(&mut f, "start", "soon");
    type_into(&mut f, "where.0", "nowhere");
    let built = f.build(&trip);
    assert_eq!(f.show_issues(&built, &[]), 2);
    let err = |key: &str| {
        f.fields
            .iter()
            .find(|x| x.key == key)
            .and_then(|x| x.error.clone())
    };
    assert!(err("start").is_some_and(|e| e.contains("not a date-time")));
    assert!(err("where.0").is_some_and(|e| e.contains("no place `nowhere` (places: home)")));
}

#[test]
fn validator_issues_are_shown_by_field() {
    let trip = two_days();
    let mut f = event::form(&trip, Some(1), 1, "fixed");
    let issue = |field: &str, severity| Issue {
        field: field.into(),
        code: "E999",
        message: "bad".into(),
        hint: String::new(),
        severity,
    };
    let issues = vec![
        issue("event[1].end", Severity::Error),
        issue("event[1].lat", Severity::Warning),
        issue("event[1]", Severity::Error),
        issue("event[0].end", Severity::Error),
    ];
    let built = f.build(&trip);
    assert_eq!(f.show_issues(&built, &issues), 2);
    let err = |key: &str| {
        f.fields
            .iter()
            .find(|x| x.key == key)
            .and_then(|x| x.error.clone())
    };
    assert_eq!(err("end"), Some("bad [E999]".into()));
    assert_eq!(err("where.0"), Some("bad [E999]".into()));
    assert_eq!(
        f.notes,
        vec![
            "bad [E999]".to_string(),
            "1 other problem(s) in the trip".to_string()
        ]
    );
    assert_eq!(
        event::issue_key("event[1].candidates[1].lon", 1),
        Some("where[1]".into())
    );
    assert_eq!(event::issue_key("event[12].end", 1), None);
}

#[test]
fn places_and_stations_edit_by_line() {
    let trip = two_days();
    let mut f = settings::places_form(&trip);
    type_into(
        &mut f,
        "place.1",
        "office = Office @ 49.0, 12.1 | 22 kW Type2",
    );
    let out = f.build(&trip).expect("builds");
    assert_eq!(out.places.len(), 2);
    assert_eq!(
        out.places[1].charger.as_ref().map(|c| c.power_kw),
        Some(22.0)
    );
    let mut f = settings::stations_form(&trip);
    type_into(&mut f, "station.0", "");
    let out = f.build(&trip).expect("builds");
    assert_eq!(out.stations.len(), trip.stations.len() - 1);
    let issues = vec![Issue {
        field: "station[1].power_kw".into(),
        code: "E100",
        message: "too weak".into(),
        hint: String::new(),
        severity: Severity::Error,
    }];
    let built = f.build(&trip);
    f.show_issues(&built, &issues);
    // station[1] of the edited trip is the third line (the first is empty now).
    assert_eq!(f.fields[2].error.as_deref(), Some("too weak [E100]"));
}

#[test]
fn the_vehicle_form_offers_every_preset_and_applies_a_new_one() {
    let trip = two_days();
    let mut f = settings::vehicle_form(&trip);
    let i = f
        .fields
        .iter()
        .position(|x| x.key == "vehicle.preset")
        .expect("preset field");
    for p in crate::io::presets::all() {
        assert!(
            f.fields[i].hint.contains(p.id.as_str()),
            "{} not offered",
            p.id
        );
    }
    f.fields[i].input = input::Input::new("hyundai-ioniq5-77");
    let built = f.build(&trip).expect("builds");
    let v = &built.vehicle;
    assert_eq!(v.preset.as_deref(), Some("hyundai-ioniq5-77"));
    assert_eq!(v.max_dc_kw, 230.0);
    assert!(v.curves.dc.is_some());
    assert_eq!(v.range_km, trip.vehicle.range_km);
    f.fields[i].input = input::Input::new("no-such-car");
    assert!(f.build(&trip).is_err());
}
