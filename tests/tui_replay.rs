//! The planner driven headless through its replay scripts (tests/replay/*.replay).
//!
//! Screens are compared with tests/replay/expected/<script>/<name>.txt;
//! run with `EVPLAN_UPDATE_SCREENS=1` to write them anew after a deliberate change.

use std::path::{Path, PathBuf};

use evplan::interop::ImportOptions;
use evplan::model::{EventKind, Location};
use evplan::tui::recovery::Store;
use evplan::tui::replay::{ReplayOutcome, run_script};
use icalendar::{Calendar, CalendarComponent, Component};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/replay")
        .join(p)
}

fn replay(script: &str, trip: Option<&str>, out: &Path) -> ReplayOutcome {
    let trip = trip.map(data);
    match run_script(&data(script), trip.as_deref(), (120, 40), out) {
        Ok(o) => o,
        Err(e) => panic!("{script}: {e:#}"),
    }
}

fn assert_ok(o: &ReplayOutcome) {
    assert!(o.ok(), "{}", o.failures.join("\n\n"));
}

/// Compares every snapshot but `last` with its expected screen.
fn compare_screens(script: &str, o: &ReplayOutcome) {
    let stem = script.trim_end_matches(".replay");
    let dir = data("expected").join(stem);
    let update = std::env::var_os("EVPLAN_UPDATE_SCREENS").is_some();
    let mut wrong = Vec::new();
    for shot in o
        .snapshots
        .iter()
        .filter(|p| p.file_stem().is_some_and(|s| s != "last"))
    {
        let name = shot.file_name().expect("a file name");
        let got = std::fs::read_to_string(shot).expect("snapshot");
        let want_path = dir.join(name);
        if update {
            std::fs::create_dir_all(&dir).expect("folder");
            std::fs::write(&want_path, &got).expect("write");
            continue;
        }
        match std::fs::read_to_string(&want_path) {
            // The title bar shows the trip's absolute path, cut to the width,
            // so it depends on where the checkout lives: compare below it.
            Ok(want) if want.lines().skip(1).eq(got.lines().skip(1)) => {}
            Ok(want) => wrong.push(format!(
                "{} differs:\n--- expected\n{want}\n--- got\n{got}",
                want_path.display()
            )),
            Err(_) => wrong.push(format!(
                "{} is missing (EVPLAN_UPDATE_SCREENS=1 writes it):\n{got}",
                want_path.display()
            )),
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_trip_from_nothing_planned_saved_reopened_and_quit_with_unsaved_changes() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let o = replay("from-nothing.replay", None, tmp.path());
    assert_ok(&o);
    assert!(o.quit, "the script ends by quitting");
    let saved = evplan::io::load(&tmp.path().join("my-trip.toml"))
        .expect("the saved trip loads")
        .trip;
    let kinds: Vec<&str> = saved.events.iter().map(|e| e.kind_name()).collect();
    assert_eq!(kinds, ["fixed", "fixed", "flexible", "separator"]);
    let groceries = &saved.events[2];
    assert!(
        matches!(&groceries.kind, EventKind::Flexible { location: Location::Candidates(c), .. } if c.len() == 2)
    );
    assert_eq!(saved.stations.len(), 1);
    assert_eq!(saved.vehicle.range_km, 40.0);
    assert_eq!(
        saved.preferences.distance, 0.45,
        "the slider moved and was saved"
    );
    // The recent-files list lives in the replay's own config folder.
    let recent =
        std::fs::read_to_string(tmp.path().join("config/recent.txt")).expect("recent files");
    assert!(
        recent
            .lines()
            .next()
            .is_some_and(|l| l.ends_with("my-trip.toml")),
        "{recent}"
    );
}

#[test]
fn screens_at_80x24_and_200x50() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let o = replay("screens.replay", Some("trips/two-days.toml"), tmp.path());
    assert_ok(&o);
    compare_screens("screens.replay", &o);
}

#[test]
fn a_live_plan_is_shown_while_the_solver_runs() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let o = replay("live.replay", Some("trips/two-days.toml"), tmp.path());
    assert_ok(&o);
}

#[test]
fn the_same_script_gives_the_same_screens() {
    let (a, b) = (
        tempfile::tempdir().expect("tempdir"),
        tempfile::tempdir().expect("tempdir"),
    );
    let first = replay("screens.replay", Some("trips/two-days.toml"), a.path());
    let second = replay("screens.replay", Some("trips/two-days.toml"), b.path());
    assert_eq!(first.snapshots.len(), second.snapshots.len());
    for (x, y) in first.snapshots.iter().zip(&second.snapshots) {
        let (x, y) = (
            std::fs::read_to_string(x).expect("a"),
            std::fs::read_to_string(y).expect("b"),
        );
        assert_eq!(x, y);
    }
}

#[test]
fn a_user_keymap_overrides_the_defaults_and_the_footer_follows() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let script = tmp.path().join("keys.replay");
    std::fs::write(
        &script,
        "key a\nexpect-not New event\nexpect n add\nkey n\nexpect New event\nkey esc q\n",
    )
    .expect("script");
    // The replay keeps its config in <out>/config: a keymap there applies.
    let out = tmp.path().join("with-keymap");
    std::fs::create_dir_all(out.join("config")).expect("folder");
    std::fs::write(
        out.join("config/keymap.toml"),
        "[trip]\nadd_event = \"n\"\n",
    )
    .expect("keymap");
    let o = run_script(&script, None, (100, 30), &out).expect("runs");
    assert_ok(&o);
    assert!(o.quit);
    // Without it, `a` adds (lines 2 and 3 fail; the `n` is typed into the form).
    let o = run_script(&script, None, (100, 30), &tmp.path().join("defaults")).expect("runs");
    assert_eq!(o.failures.len(), 2, "{:?}", o.failures);
    assert!(o.failures[0].starts_with("line 2:") && o.failures[1].starts_with("line 3:"));
}

#[test]
fn failures_and_bad_input_are_reported() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let script = tmp.path().join("s.replay");
    std::fs::write(
        &script,
        "expect something that is not there\nkey q\nkey a\n",
    )
    .expect("script");
    let o = run_script(&script, None, (80, 24), &tmp.path().join("out")).expect("runs");
    assert_eq!(o.failures.len(), 2, "{:?}", o.failures);
    assert!(o.failures[0].starts_with("line 1: expected `something that is not there`"));
    assert!(o.failures[1].contains("the app had quit"));
    assert!(o.snapshots.last().is_some_and(|p| p.ends_with("last.txt")));

    std::fs::write(&script, "key hyper-x\n").expect("script");
    let err = run_script(&script, None, (80, 24), &tmp.path().join("out")).expect_err("bad key");
    assert!(
        err.to_string().contains("line 1: unknown key `hyper-x`"),
        "{err}"
    );

    let bad_trip = tmp.path().join("bad.toml");
    std::fs::write(&bad_trip, "format = 1\nname = \n").expect("trip");
    std::fs::write(&script, "key q\n").expect("script");
    let err = run_script(&script, Some(&bad_trip), (80, 24), &tmp.path().join("out"))
        .expect_err("bad trip");
    assert!(err.to_string().contains("cannot open"), "{err}");
}

/// Copies a file of the source tree into `dir`; the copy.
fn copy_into(src: &Path, dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).expect("folder");
    let to = dir.join(src.file_name().expect("a file name"));
    std::fs::copy(src, &to).expect("copy");
    to
}

fn ics(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ics")
        .join(name)
}

fn run(script: &str, trip: Option<&Path>, out: &Path) -> ReplayOutcome {
    match run_script(&data(script), trip, (80, 24), out) {
        Ok(o) => o,
        Err(e) => panic!("{script}: {e:#}"),
    }
}

fn recovery_files(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out.join("config/recovery"))
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn after_a_crash_the_unsaved_edits_are_offered_and_restored() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let trip = copy_into(&data("trips/two-days.toml"), &out);
    let before = evplan::io::load(&trip).expect("loads").trip;
    let o = run("recover-crash.replay", Some(&trip), &out);
    assert_ok(&o);
    assert!(!o.quit, "the first run ends without quitting, like a crash");
    let store = Store::in_data_dir(&out.join("config"));
    let live = store.file(Some(&trip));
    assert!(live.exists(), "{:?}", recovery_files(&out));
    assert_eq!(
        evplan::io::load(&trip).expect("loads").trip,
        before,
        "the trip file itself is untouched"
    );
    let o = run("recover-restore.replay", Some(&trip), &out);
    assert_ok(&o);
    assert!(o.quit);
    let after = evplan::io::load(&trip).expect("loads").trip;
    let ids: Vec<&str> = after.events.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids.len(), before.events.len() - 2);
    assert!(
        !ids.contains(&"dentist") && !ids.contains(&"meeting"),
        "{ids:?}"
    );
    assert!(
        recovery_files(&out).is_empty(),
        "saved: no recovery file left"
    );
}

#[test]
fn terminate_keeps_the_edits_and_a_corrupt_recovery_file_is_reported_not_used() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let trip = copy_into(&data("trips/two-days.toml"), &out);
    let script = tmp.path().join("term.replay");
    std::fs::write(&script, "key d\nterminate\n").expect("script");
    let o = run_script(&script, Some(&trip), (80, 24), &out).expect("runs");
    assert_ok(&o);
    assert!(o.quit, "terminate quits");
    let live = Store::in_data_dir(&out.join("config")).file(Some(&trip));
    let text = std::fs::read_to_string(&live).expect("the edit is kept");
    assert!(text.starts_with(evplan::tui::recovery::MAGIC));

    // Damage it: the next start says so, moves it aside, and opens the trip as saved.
    std::fs::write(&live, "format = 1\nname = \"half a file").expect("write");
    std::fs::write(
        &script,
        "expect A recovery file cannot be read\nexpect not an evplan recovery file\nexpect It is not used\nexpect-not Restore unsaved\nkey esc\nexpect-not modified\nexpect Dentist\nkey q\n",
    )
    .expect("script");
    let o = run_script(&script, Some(&trip), (100, 30), &out).expect("runs");
    assert_ok(&o);
    assert!(o.quit);
    let files = recovery_files(&out);
    assert!(
        files.len() == 1 && files[0].ends_with(".corrupt-1.toml"),
        "{files:?}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("config/recovery").join(&files[0])).expect("read"),
        "format = 1\nname = \"half a file",
        "kept as it was"
    );
}

#[test]
fn a_calendar_is_imported_with_every_event_accounted_for() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    copy_into(&ics("missing-geo.ics"), &out);
    copy_into(&ics("bad.ics"), &out);
    let o = run(
        "import-ics.replay",
        Some(&data("trips/two-days.toml")),
        &out,
    );
    assert_ok(&o);
    assert!(o.quit);
    compare_screens("import-ics.replay", &o);
    // The calendar's phone call overlaps the trip's meeting: the trip was
    // saved with that problem (reported in the import), so read it unchecked.
    let saved_text = std::fs::read_to_string(out.join("imported.toml")).expect("saved");
    let saved = evplan::io::parse_unchecked(&saved_text, "imported.toml").expect("reads");
    // The same trip as the library's import (the TUI adds nothing of its own).
    let base = evplan::io::load(&data("trips/two-days.toml"))
        .expect("base")
        .trip;
    let text = std::fs::read_to_string(ics("missing-geo.ics")).expect("ics");
    let imp = evplan::interop::import_ics(&text, Some(&base), &ImportOptions::default())
        .expect("imports");
    assert_eq!(saved, imp.trip);
    assert!(!imp.unplaced.is_empty() && !imp.skipped.is_empty());
    assert!(
        imp.issues.iter().any(|i| i.code == "E025"),
        "{:?}",
        imp.issues
    );
    // Every event without a place and every skipped entry was on the report.
    let report = ["report.txt", "report-end.txt"]
        .iter()
        .map(|f| std::fs::read_to_string(out.join(f)).expect("snapshot"))
        .collect::<String>();
    for u in &imp.unplaced {
        assert!(report.contains(&u.id), "{} not listed:\n{report}", u.id);
    }
    for s in &imp.skipped {
        let what: String = s.what.chars().take(20).collect();
        assert!(report.contains(&what), "{} not listed:\n{report}", s.what);
    }
}

#[test]
fn the_plan_is_exported_as_ics_and_geojson_that_parse() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let trip_path = data("trips/two-days.toml");
    let o = run("export.replay", Some(&trip_path), &out);
    assert_ok(&o);
    assert!(o.quit);
    assert!(
        !data("trips/two-days.ics").exists(),
        "nothing written into the source tree"
    );
    let trip = evplan::io::load(&trip_path).expect("trip").trip;
    let text = std::fs::read_to_string(out.join("plan.ics")).expect("plan.ics");
    let again = std::fs::read_to_string(out.join("plan.ics.bak")).expect("the first export");
    assert_eq!(
        text, again,
        "exporting the same plan again gives the same file"
    );
    let cal: Calendar = text.parse().expect("the .ics parses");
    let events: Vec<&icalendar::Event> = cal
        .components
        .iter()
        .filter_map(|c| match c {
            CalendarComponent::Event(e) => Some(e),
            _ => None,
        })
        .collect();
    let summaries: Vec<&str> = events.iter().filter_map(|e| e.get_summary()).collect();
    for e in trip.events.iter().filter(|e| e.kind_name() != "separator") {
        assert!(
            summaries.contains(&e.name.as_str()),
            "{} missing in {summaries:?}",
            e.name
        );
    }
    assert!(summaries.iter().any(|s| s.starts_with("Drive to")));
    let mut uids: Vec<&str> = events.iter().filter_map(|e| e.get_uid()).collect();
    assert_eq!(uids.len(), events.len(), "every entry has a UID");
    uids.sort();
    uids.dedup();
    assert_eq!(uids.len(), events.len(), "UIDs are unique");
    assert!(
        events
            .iter()
            .all(|e| e.get_start().is_some() && e.get_end().is_some())
    );

    let geo: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("route.geojson")).expect("read"))
            .expect("the GeoJSON parses");
    assert_eq!(geo["type"], "FeatureCollection");
    let features = geo["features"].as_array().expect("features");
    assert!(!features.is_empty());
    let mut kinds = Vec::new();
    for f in features {
        assert_eq!(f["type"], "Feature");
        assert!(f["properties"].is_object());
        let g = &f["geometry"];
        if !g.is_null() {
            let t = g["type"].as_str().expect("geometry type");
            assert!(matches!(t, "Point" | "LineString"), "{t}");
            assert!(g["coordinates"].is_array());
            kinds.push(t.to_string());
        }
    }
    assert!(kinds.iter().any(|k| k == "Point") && kinds.iter().any(|k| k == "LineString"));
}
