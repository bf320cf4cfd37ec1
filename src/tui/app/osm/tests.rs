//! The planner with the OSM index of tests/data/osm/tags.osm.pbf in its data folder.

use std::path::Path;

use super::super::{App, Overlay};
use crate::model::{Location, Site};
use crate::osm::Categories;
use crate::tui::action::Action;
use crate::tui::dirs::Dirs;
use crate::tui::keymap::Keymap;
use crate::tui::testutil::options;

const ERRANDS: &str = include_str!("../../../../tests/data/osm/errands.toml");

/// An app whose data folder holds the index, on the errands trip.
fn app(dir: &Path) -> App {
    let extract = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/osm/tags.osm.pbf");
    let out = dir.join(crate::osm::index::FILE_NAME);
    crate::osm::build_index(&extract, &Categories::builtin(), &out).expect("index");
    let mut a = App::new(
        options(),
        Keymap::default(),
        Some(Dirs::single(dir.to_path_buf())),
    );
    let trip = crate::io::parse_allowing(ERRANDS, "errands.toml", &["E045"]).expect("trip");
    a.doc.trip = trip.trip;
    a.revalidate();
    a
}

fn type_text(a: &mut App, s: &str) {
    for c in s.chars() {
        a.update(Action::Insert(c));
    }
}

fn close_message(a: &mut App) -> Vec<String> {
    match a.ui.overlay.take() {
        Some(Overlay::Message { lines, .. }) => lines,
        other => panic!("no message: {other:?}"),
    }
}

#[test]
fn the_enrich_key_resolves_the_trip_and_undo_brings_it_back() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut a = app(dir.path());
    let before = a.doc.trip.clone();
    assert!(a.doc.issues.iter().any(|i| i.code == "E045"));
    a.update(Action::Enrich);
    let lines = close_message(&mut a);
    assert_eq!(lines[0], "groceries: 3 candidate(s)");
    assert_eq!(lines[1], "11 station(s) added, 1 already in the trip");
    assert!(
        a.doc.issues.iter().all(|i| !i.is_error()),
        "{:?}",
        a.doc.issues
    );
    assert_eq!(a.doc.trip.stations.len(), 12);
    a.update(Action::Undo);
    assert_eq!(a.doc.trip, before);
}

#[test]
fn without_an_index_enrich_says_where_it_looked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut a = App::new(
        options(),
        Keymap::default(),
        Some(Dirs::single(dir.path().to_path_buf())),
    );
    a.update(Action::Enrich);
    let lines = close_message(&mut a);
    assert!(lines[0].contains("osm-index.sqlite"), "{lines:?}");
    assert!(lines[0].contains("evplan osm index"), "{lines:?}");
}

#[test]
fn the_where_line_searches_the_index_and_keeps_the_source() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut a = app(dir.path());
    // Edit the office (event 0): focus its where-line, type a name, search.
    a.update(Action::EditEvent);
    let Some(Overlay::Form(form)) = &a.ui.overlay else {
        panic!("no form");
    };
    let where_at = form
        .fields
        .iter()
        .position(|f| f.key == "where.0")
        .expect("where");
    for _ in 0..where_at {
        a.update(Action::NextField);
    }
    a.update(Action::ClearField);
    type_text(&mut a, "café");
    a.update(Action::SearchPlace);
    let Some(Overlay::Form(form)) = &a.ui.overlay else {
        panic!("no form");
    };
    let list = form.places.as_ref().expect("a match list");
    assert_eq!(list.hits.len(), 1);
    assert_eq!(list.hits[0].name, "Café Zentral");
    a.update(Action::Submit); // picks
    let Some(Overlay::Form(form)) = &a.ui.overlay else {
        panic!("no form");
    };
    assert!(form.places.is_none());
    assert_eq!(form.value("where.0"), "Café Zentral @ 48.0101, 11.0099");
    a.update(Action::Submit); // keeps the edit
    assert!(a.ui.overlay.is_none(), "{:?}", a.ui.overlay);
    let Location::Candidates(cs) = a.doc.trip.events[0].location() else {
        panic!("{:?}", a.doc.trip.events[0].location());
    };
    assert_eq!(cs[0].source.as_deref(), Some("osm:node/303"));
    assert!(matches!(cs[0].site, Site::Coord(c) if c.lat == 48.0101));
}

#[test]
fn a_category_where_line_round_trips_through_the_form() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut a = app(dir.path());
    let before = a.doc.trip.clone();
    a.ui.trip_pane.selected = 1;
    a.update(Action::EditEvent);
    let Some(Overlay::Form(form)) = &a.ui.overlay else {
        panic!("no form");
    };
    assert_eq!(
        form.value("where.0"),
        "category supermarket near home max 3"
    );
    // Enter twice: the E045 error is shown, the second Enter keeps the edit.
    a.update(Action::Submit);
    a.update(Action::Submit);
    assert!(a.ui.overlay.is_none(), "{:?}", a.ui.overlay);
    assert_eq!(a.doc.trip, before);
    // Ctrl-R in the form enriches.
    a.update(Action::EditEvent);
    a.update(Action::Enrich);
    let lines = close_message(&mut a);
    assert_eq!(lines[0], "groceries: 3 candidate(s)");
    // The enriched candidates keep their sources through another edit.
    a.update(Action::EditEvent);
    a.update(Action::Submit);
    let Location::Candidates(cs) = a.doc.trip.events[1].location() else {
        panic!("{:?}", a.doc.trip.events[1].location());
    };
    assert_eq!(cs[1].source.as_deref(), Some("osm:node/200"));
}
