use std::time::Duration;

use super::*;
use crate::tui::testutil::{app, two_days};

fn wait(app: &mut App) {
    let t0 = std::time::Instant::now();
    while app.busy() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "solver did not finish"
        );
        if let Some(u) = app
            .worker()
            .and_then(|w| w.recv_timeout(Duration::from_secs(1)))
        {
            app.update(Action::Worker(Box::new(u)));
        }
    }
}

fn with_trip() -> App {
    let mut a = app();
    a.doc.trip = two_days();
    a.doc.saved = a.doc.trip.clone();
    a.revalidate();
    a
}

fn type_text(a: &mut App, s: &str) {
    for c in s.chars() {
        a.update(Action::Insert(c));
    }
}

#[test]
fn adding_an_event_through_the_form() {
    let mut a = app();
    assert!(!a.dirty());
    a.update(Action::AddEvent);
    assert!(matches!(a.ui.overlay, Some(Overlay::Form(_))));
    assert_eq!(a.contexts(), vec![Context::Form]);
    a.update(Action::NextField);
    type_text(&mut a, "Dentist");
    a.update(Action::Submit);
    assert!(a.ui.overlay.is_none(), "{:?}", a.ui.overlay);
    assert_eq!(a.doc.trip.events.len(), 1);
    assert_eq!(a.doc.trip.events[0].id, "dentist");
    assert!(a.dirty());
    a.update(Action::Undo);
    assert!(a.doc.trip.events.is_empty());
    assert!(!a.dirty());
}

#[test]
fn reorder_duplicate_delete() {
    let mut a = with_trip();
    let ids = |a: &App| {
        a.doc
            .trip
            .events
            .iter()
            .map(|e| e.id.clone())
            .collect::<Vec<_>>()
    };
    a.update(Action::Down);
    a.update(Action::MoveEventUp);
    assert_eq!(ids(&a)[..2], ["meeting".to_string(), "dentist".to_string()]);
    assert_eq!(a.ui.trip_pane.selected, 0);
    a.update(Action::DuplicateEvent);
    assert_eq!(ids(&a)[1], "meeting-copy");
    assert_eq!(a.ui.trip_pane.selected, 1);
    a.update(Action::DeleteEvent);
    assert_eq!(ids(&a)[..2], ["meeting".to_string(), "dentist".to_string()]);
    a.update(Action::MoveEventDown);
    assert_eq!(
        ids(&a)[1..3],
        ["groceries".to_string(), "dentist".to_string()]
    );
    assert_eq!(a.ui.trip_pane.selected, 2);
}

#[test]
fn sliders_sum_to_one_hundred_and_replan() {
    let mut a = with_trip();
    a.update(Action::Focus(Pane::Prefs));
    a.update(Action::Down);
    a.update(Action::SliderUp);
    assert_eq!(a.percentages(), [37, 45, 18]);
    let p = &a.doc.trip.preferences;
    assert!((p.distance + p.time + p.charge - 1.0).abs() < 1e-12);
    assert!(a.busy(), "a slider change re-plans");
    wait(&mut a);
    assert!(a.planner.plan.is_some());
    assert_eq!(a.planner.run, RunState::Done);
    assert!(!a.plan_is_stale());
    a.update(Action::SlidersReset);
    a.update(Action::Stop);
    wait(&mut a);
    a.update(Action::Focus(Pane::Trip));
    a.update(Action::DeleteEvent);
    assert!(a.plan_is_stale());
}

#[test]
fn quitting_with_unsaved_changes_asks() {
    let mut a = with_trip();
    a.update(Action::Quit);
    assert!(a.ui.quit);
    let mut a = with_trip();
    a.update(Action::DeleteEvent);
    a.update(Action::Quit);
    assert_eq!(a.ui.overlay, Some(Overlay::ConfirmQuit));
    a.update(Action::Back);
    assert!(!a.ui.quit && a.ui.overlay.is_none());
    a.update(Action::Quit);
    a.update(Action::DiscardAndQuit);
    assert!(a.ui.quit);
}

#[test]
fn save_open_and_recent_files() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut a = with_trip();
    a.dirs = Some(Dirs::single(tmp.path().join("cfg")));
    a.opts.base_dir = Some(tmp.path().to_path_buf());
    a.update(Action::DeleteEvent);
    a.update(Action::Save);
    let Some(Overlay::Picker(p)) = &a.ui.overlay else {
        panic!("no save-as dialog")
    };
    assert!(
        p.input.value().ends_with("trips/two-days.toml"),
        "{}",
        p.input.value()
    );
    a.update(Action::ClearField);
    type_text(&mut a, "mine.toml");
    a.update(Action::Submit);
    assert!(a.ui.overlay.is_none(), "{:?}", a.ui.status);
    assert!(!a.dirty());
    let saved = a.doc.trip.clone();
    let path = tmp.path().join("mine.toml");
    assert_eq!(a.doc.path.as_deref(), Some(path.as_path()));
    a.update(Action::NewTrip);
    assert!(a.doc.trip.events.is_empty());
    a.update(Action::Open);
    let Some(Overlay::Picker(p)) = &a.ui.overlay else {
        panic!("no open dialog")
    };
    assert_eq!(p.entries.first(), Some(&path));
    a.update(Action::Submit);
    assert_eq!(a.doc.trip, saved);
    a.update(Action::Open);
    type_text(&mut a, "missing.toml");
    a.update(Action::Submit);
    assert!(
        matches!(&a.ui.overlay, Some(Overlay::Message { title, .. }) if title.starts_with("Cannot open"))
    );
    assert_eq!(a.doc.trip, saved);
}

#[test]
fn a_trip_that_breaks_only_the_rules_opens_with_its_problems() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut a = with_trip();
    a.dirs = Some(Dirs::single(tmp.path().join("cfg")));
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let overlap = tmp.path().join("overlap.toml");
    std::fs::copy(data.join("overlap.toml"), &overlap).expect("copy");
    assert!(a.open(&overlap), "{:?}", a.ui.overlay);
    assert_eq!(a.doc.path.as_deref(), Some(overlap.as_path()));
    let text = std::fs::read_to_string(&overlap).expect("read");
    assert_eq!(
        a.doc.trip,
        crate::io::parse_unchecked(&text, "x").expect("parses")
    );
    let Some(Overlay::Message { title, .. }) = &a.ui.overlay else {
        panic!("no problem list: {:?}", a.ui.overlay)
    };
    assert!(title.contains("problem(s) in"), "{title}");
    // Solving waits until they are fixed.
    a.ui.overlay = None;
    a.update(Action::Solve);
    assert!(!a.busy());
    assert!(
        a.ui.status
            .as_ref()
            .is_some_and(|s| s.error && s.text.contains("fix them first")),
        "{:?}",
        a.ui.status
    );
    // A file that is not a trip at all still does not open.
    let before = a.doc.trip.clone();
    let syntax = tmp.path().join("syntax.toml");
    std::fs::copy(data.join("syntax.toml"), &syntax).expect("copy");
    assert!(!a.open(&syntax));
    assert!(
        matches!(&a.ui.overlay, Some(Overlay::Message { title, .. }) if title.starts_with("Cannot open"))
    );
    assert_eq!(a.doc.trip, before);
}

#[test]
fn solving_an_empty_or_invalid_trip_says_why() {
    let mut a = app();
    a.update(Action::Solve);
    assert!(!a.busy());
    assert!(
        a.ui.status
            .as_ref()
            .is_some_and(|s| s.error && s.text.contains("add events"))
    );
}

#[test]
fn clicks_select_events_sliders_and_tabs() {
    let mut a = with_trip();
    a.update(Action::Resize(120, 40));
    let areas = crate::tui::view::areas(Rect::new(0, 0, 120, 40), a.ui.focus);
    let trip_area = areas.trip.expect("wide layout");
    // Border, two summary rows, "Day 1", then the events.
    a.update(Action::Click {
        x: trip_area.x + 3,
        y: trip_area.y + 1 + 2 + 1 + 2,
    });
    assert_eq!(a.ui.trip_pane.selected, 2);
    let prefs = areas.prefs.expect("prefs");
    a.update(Action::Click {
        x: prefs.x + 11,
        y: prefs.y + 3,
    });
    assert_eq!(a.ui.focus, Pane::Prefs);
    assert_eq!(a.ui.prefs.selected, 2);
    assert_eq!(a.percentages()[2], 0);
    let results = areas.results.expect("results");
    a.update(Action::Click {
        x: results.x + 14,
        y: results.y + 1,
    });
    assert_eq!(
        (a.ui.focus, a.ui.results.view),
        (Pane::Results, ResultsView::Legs)
    );
}

use ratatui::layout::Rect;

#[test]
fn every_screen_draws_at_every_size_without_panicking() {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    let mut a = with_trip();
    a.update(Action::Solve);
    wait(&mut a);
    assert!(a.planner.plan.is_some());
    let overlays: Vec<Option<Overlay>> = vec![
        None,
        Some(Overlay::Help { scroll: 3 }),
        Some(Overlay::Form(crate::tui::forms::event::form(
            &a.doc.trip,
            Some(2),
            2,
            "fixed",
        ))),
        Some(Overlay::ConfirmQuit),
        Some(Overlay::message("m", vec!["a long line ".repeat(20)])),
    ];
    let sizes = [
        (1, 1),
        (2, 3),
        (10, 5),
        (20, 8),
        (40, 12),
        (79, 23),
        (80, 24),
        (99, 30),
        (100, 20),
        (120, 40),
        (200, 50),
    ];
    for (w, h) in sizes {
        let mut term = Terminal::new(TestBackend::new(w, h)).expect("terminal");
        a.update(Action::Resize(w, h));
        for pane in Pane::ALL {
            a.ui.focus = pane;
            for view in ResultsView::ALL {
                a.ui.results.view = view;
                a.ui.results.scroll = 1000;
                for o in &overlays {
                    a.ui.overlay = o.clone();
                    term.draw(|f| crate::tui::view::draw(f, &a)).expect("draws");
                    a.update(Action::Click { x: w / 2, y: h / 2 });
                    a.update(Action::ScrollDown { x: w / 3, y: h / 3 });
                    a.ui.overlay = None;
                    a.update(Action::Click { x: w / 2, y: h / 2 });
                }
            }
        }
    }
    a.samples = vec!["a.toml".into(), "b.toml".into()];
    for (w, h) in sizes {
        a.open_picker(PickerPurpose::Open);
        let mut term = Terminal::new(TestBackend::new(w, h)).expect("terminal");
        a.update(Action::Resize(w, h));
        term.draw(|f| crate::tui::view::draw(f, &a)).expect("draws");
        a.update(Action::Click { x: w / 2, y: h / 2 });
        term.draw(|f| crate::tui::view::draw(f, &a)).expect("draws");
    }
}

#[test]
fn long_messages_scroll_within_their_text() {
    let mut a = app();
    a.update(Action::Resize(80, 16));
    let lines: Vec<String> = (0..40).map(|i| format!("line {i}")).collect();
    let max = crate::tui::view::dialogs::message_max_scroll(&lines, (80, 16));
    assert_eq!(
        max,
        40 - (14 - 3),
        "14 rows of popup: border, text, the keys line"
    );
    a.ui.overlay = Some(Overlay::message("m", lines));
    for _ in 0..100 {
        a.update(Action::Down);
    }
    assert!(matches!(a.ui.overlay, Some(Overlay::Message { scroll, .. }) if scroll == max));
    a.update(Action::ScrollUp { x: 10, y: 5 });
    assert!(matches!(a.ui.overlay, Some(Overlay::Message { scroll, .. }) if scroll == max - 3));
    a.update(Action::Back);
    assert!(a.ui.overlay.is_none());
}
