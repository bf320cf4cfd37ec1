use std::path::PathBuf;
use std::time::{Duration, SystemTime};

use super::super::{App, Overlay};
use crate::tui::action::Action;
use crate::tui::dirs::Dirs;
use crate::tui::keymap::{Context, Keymap};
use crate::tui::recovery::Store;
use crate::tui::testutil::{options, two_days};

/// A temporary folder with the two-day trip saved as `week.toml`, and the data folder `data/`.
struct Setup {
    tmp: tempfile::TempDir,
    trip: PathBuf,
}

impl Setup {
    fn new() -> Setup {
        let tmp = tempfile::tempdir().expect("tempdir");
        let trip = tmp.path().join("week.toml");
        crate::io::save(&two_days(), &trip).expect("save");
        Setup { tmp, trip }
    }

    fn dirs(&self) -> Dirs {
        Dirs::single(self.tmp.path().join("data"))
    }

    fn store(&self) -> Store {
        Store::in_data_dir(&self.dirs().data)
    }

    /// A fresh app (as after a start) on the trip.
    fn app(&self) -> App {
        let mut a = App::new(options(), Keymap::default(), Some(self.dirs()));
        assert!(a.open(&self.trip));
        a
    }

    fn live(&self) -> PathBuf {
        self.store().file(Some(&self.trip))
    }

    fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(self.store().dir)
            .map(|d| {
                d.filter_map(Result::ok)
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }
}

/// An app with an unsaved edit (the first event deleted), then "crashed" (dropped).
fn crash_with_an_edit(s: &Setup) -> crate::model::Trip {
    let mut a = s.app();
    assert!(a.ui.overlay.is_none());
    a.update(Action::DeleteEvent);
    assert!(a.dirty());
    a.flush_recovery();
    assert!(s.live().exists(), "the edit is in the recovery file");
    a.doc.trip.clone()
}

fn offer(a: &App) -> &super::RecoveryOffer {
    match &a.ui.overlay {
        Some(Overlay::Recovery(o)) => o,
        other => panic!("no recovery offer: {other:?}"),
    }
}

#[test]
fn each_edit_is_written_and_saving_removes_the_file() {
    let s = Setup::new();
    let mut a = s.app();
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    let recovered = crate::tui::recovery::parse(
        &std::fs::read_to_string(s.live()).expect("recovery file"),
        &s.live(),
        Some(&s.trip),
    );
    assert_eq!(recovered.as_ref(), Ok(&a.doc.trip));
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    let text = std::fs::read_to_string(s.live()).expect("recovery file");
    assert_eq!(
        crate::tui::recovery::parse(&text, &s.live(), Some(&s.trip)).map(|t| t.events.len()),
        Ok(two_days().events.len() - 2)
    );
    a.update(Action::Save);
    assert!(!a.dirty());
    a.flush_recovery();
    assert!(!s.live().exists(), "saved: no recovery file");
    // Undo back to the saved state: nothing unsaved, nothing kept.
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    assert!(s.live().exists());
    a.update(Action::Undo);
    a.flush_recovery();
    assert!(!a.dirty() && !s.live().exists());
}

#[test]
fn a_quit_that_discards_removes_the_file_and_going_back_keeps_it() {
    let s = Setup::new();
    let mut a = s.app();
    a.update(Action::DeleteEvent);
    a.update(Action::Quit);
    assert_eq!(a.ui.overlay, Some(Overlay::ConfirmQuit));
    a.update(Action::Back);
    a.flush_recovery();
    assert!(s.live().exists());
    a.update(Action::Quit);
    a.update(Action::DiscardAndQuit);
    assert!(a.ui.quit);
    a.flush_recovery();
    assert!(!s.live().exists(), "discarded: {:?}", s.files());
}

#[test]
fn after_a_crash_the_edits_are_offered_and_restored_as_unsaved() {
    let s = Setup::new();
    let edited = crash_with_an_edit(&s);
    let mut a = s.app();
    let o = offer(&a);
    assert_eq!(o.found.trip, edited);
    assert_eq!(o.trip_path.as_deref(), Some(s.trip.as_path()));
    assert!(o.changes[0].starts_with("removed 1: "), "{:?}", o.changes);
    assert_eq!(a.contexts(), vec![Context::Recovery]);
    assert!(!a.dirty(), "nothing is used before the user says so");
    a.update(Action::Solve);
    assert!(
        matches!(a.ui.overlay, Some(Overlay::Recovery(_))),
        "other keys do nothing"
    );
    a.update(Action::RecoverRestore);
    assert!(a.ui.overlay.is_none());
    assert_eq!(a.doc.trip, edited);
    assert!(a.dirty(), "restored edits are unsaved");
    assert_eq!(a.doc.path.as_deref(), Some(s.trip.as_path()));
    a.flush_recovery();
    assert!(s.live().exists(), "still protected");
    a.update(Action::Undo);
    assert_eq!(
        a.doc.trip,
        two_days(),
        "undo brings back the file's version"
    );
    a.update(Action::Save);
    a.flush_recovery();
    assert!(s.files().is_empty(), "{:?}", s.files());
}

#[test]
fn discard_deletes_and_keep_moves_aside_to_be_offered_again() {
    let s = Setup::new();
    crash_with_an_edit(&s);
    let mut a = s.app();
    a.update(Action::RecoverKeep);
    assert!(a.ui.overlay.is_none() && !a.dirty());
    a.flush_recovery();
    assert!(!s.live().exists());
    a.flush_recovery();
    let files = s.files();
    assert!(
        files.len() == 1 && files[0].ends_with(".kept-1.toml"),
        "{files:?}"
    );
    assert!(
        a.ui.status
            .as_ref()
            .is_some_and(|st| st.text.contains("kept for later"))
    );
    // Editing now does not touch the kept file.
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    assert_eq!(s.files().len(), 2);
    a.update(Action::Undo);
    a.flush_recovery();
    assert_eq!(s.files(), files);
    // Next time it is offered again, and discarding deletes it.
    let mut b = s.app();
    assert!(offer(&b).found.kept);
    b.update(Action::RecoverDiscard);
    assert!(b.ui.overlay.is_none());
    b.flush_recovery();
    assert!(s.files().is_empty());
    assert_eq!(b.doc.trip, two_days());
    assert!(s.app().ui.overlay.is_none(), "nothing left to offer");
}

#[test]
fn a_corrupt_file_is_reported_moved_aside_and_never_used() {
    let s = Setup::new();
    std::fs::create_dir_all(s.store().dir).expect("dir");
    std::fs::write(s.live(), "this is not a trip").expect("write");
    let a = s.app();
    assert_eq!(a.doc.trip, two_days());
    assert!(!a.dirty());
    let Some(Overlay::Message { title, lines, .. }) = &a.ui.overlay else {
        panic!("no message: {:?}", a.ui.overlay)
    };
    assert_eq!(title, "A recovery file cannot be read");
    let text = lines.join("\n");
    assert!(text.contains(&s.live().display().to_string()), "{text}");
    assert!(text.contains("not an evplan recovery file"), "{text}");
    assert!(text.contains(".corrupt-1.toml"), "{text}");
    let files = s.files();
    assert!(
        files.len() == 1 && files[0].ends_with(".corrupt-1.toml"),
        "{files:?}"
    );
    let kept = s.store().dir.join(&files[0]);
    assert_eq!(
        std::fs::read_to_string(kept).expect("kept as it was"),
        "this is not a trip"
    );
    assert!(s.app().ui.overlay.is_none(), "told once");
}

#[test]
fn a_file_older_than_the_trip_is_kept_but_not_offered() {
    let s = Setup::new();
    crash_with_an_edit(&s);
    // The trip was saved (elsewhere) after the recovery file was written.
    let later = SystemTime::now() + Duration::from_secs(3600);
    std::fs::File::options()
        .write(true)
        .open(&s.trip)
        .and_then(|f| f.set_modified(later))
        .expect("touch");
    let a = s.app();
    assert!(a.ui.overlay.is_none(), "{:?}", a.ui.overlay);
    assert_eq!(a.doc.trip, two_days());
    let files = s.files();
    assert!(
        files.len() == 1 && files[0].ends_with(".kept-1.toml"),
        "{files:?}"
    );
    assert!(
        a.ui.status
            .as_ref()
            .is_some_and(|st| st.text.contains("older than the trip") && st.text.contains("kept-1")),
        "{:?}",
        a.ui.status
    );
}

#[test]
fn a_file_equal_to_the_trip_holds_nothing_and_goes() {
    let s = Setup::new();
    s.store().write(Some(&s.trip), &two_days()).expect("write");
    let a = s.app();
    assert!(a.ui.overlay.is_none());
    assert!(s.files().is_empty());
}

#[test]
fn terminate_writes_the_edits_and_keeps_them() {
    let s = Setup::new();
    let mut a = s.app();
    a.update(Action::DeleteEvent);
    let edited = a.doc.trip.clone();
    a.flush_recovery();
    std::fs::remove_file(s.live()).expect("remove");
    let kept = a.terminate();
    assert!(a.ui.quit);
    a.flush_recovery();
    assert_eq!(kept.as_deref(), Some(s.live().as_path()));
    let b = s.app();
    assert_eq!(offer(&b).found.trip, edited);
    // Without edits there is nothing to keep.
    let mut c = s.app();
    c.update(Action::RecoverDiscard);
    assert_eq!(c.terminate(), None);
    a.flush_recovery();
    assert!(s.files().is_empty());
}

#[test]
fn opening_another_trip_keeps_the_unsaved_edits_of_the_first() {
    let s = Setup::new();
    let other = s.tmp.path().join("other.toml");
    crate::io::save(&two_days(), &other).expect("save");
    let mut a = s.app();
    a.update(Action::DeleteEvent);
    assert!(a.open(&other));
    a.flush_recovery();
    assert!(s.live().exists(), "the first trip's edits stay");
    assert!(!a.dirty());
    assert!(a.ui.overlay.is_none());
    let b = s.app();
    assert!(matches!(b.ui.overlay, Some(Overlay::Recovery(_))));
}

#[test]
fn a_new_trip_never_saved_is_recovered_too() {
    let s = Setup::new();
    let mut a = App::new(options(), Keymap::default(), Some(s.dirs()));
    a.update(Action::EditVehicle);
    a.update(Action::ClearField);
    for c in "99".chars() {
        a.update(Action::Insert(c));
    }
    a.update(Action::Submit);
    assert!(a.dirty(), "{:?}", a.ui.overlay);
    a.flush_recovery();
    assert!(s.store().file(None).exists());
    drop(a);
    let mut b = App::new(options(), Keymap::default(), Some(s.dirs()));
    b.check_recovery();
    assert_eq!(offer(&b).trip_path, None);
    b.update(Action::RecoverRestore);
    assert!(b.dirty());
    assert_eq!(b.doc.path, None);
    assert!(
        (b.doc.trip.vehicle.range_km - 99.0).abs() < 1e-9,
        "{}",
        b.doc.trip.vehicle.range_km
    );
}

#[test]
fn a_recovery_offer_and_load_warnings_are_both_shown() {
    let s = Setup::new();
    crash_with_an_edit(&s);
    let mut a = s.app();
    a.show(Overlay::message("second", vec!["shown after".into()]));
    assert!(matches!(a.ui.overlay, Some(Overlay::Recovery(_))));
    a.update(Action::RecoverKeep);
    assert!(matches!(&a.ui.overlay, Some(Overlay::Message { title, .. }) if title == "second"));
}

#[test]
fn edits_with_problems_are_recovered_too() {
    let s = Setup::new();
    let mut a = s.app();
    let mut t = a.doc.trip.clone();
    // Two fixed events at once: an error the user has not fixed yet.
    let first = t.events[0].clone();
    let mut twin = first.clone();
    twin.id = "twin".into();
    t.events.insert(1, twin);
    a.set_trip(t.clone());
    a.sync_recovery();
    assert!(a.error_count() > 0);
    drop(a);
    let mut b = s.app();
    assert_eq!(offer(&b).found.trip, t);
    b.update(Action::RecoverRestore);
    assert_eq!(b.doc.trip, t);
    assert!(b.error_count() > 0, "still marked, for the user to fix");
}

#[test]
fn a_recovery_file_that_cannot_be_written_is_said_once() {
    let s = Setup::new();
    // The data folder is a file: nothing can be created in it.
    std::fs::write(s.tmp.path().join("data"), "not a folder").expect("write");
    let mut a = App::new(options(), Keymap::default(), Some(s.dirs()));
    assert!(a.open(&s.trip));
    a.update(Action::DeleteEvent);
    // The write happens on the writer thread; its failure comes back.
    a.flush_recovery();
    let st = a.ui.status.clone().expect("a message");
    assert!(
        st.error && st.text.contains("cannot write the recovery file"),
        "{st:?}"
    );
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    assert!(
        a.ui.status
            .as_ref()
            .is_none_or(|st| !st.text.contains("recovery")),
        "{:?}",
        a.ui.status
    );
    assert!(a.dirty(), "the edits themselves are fine");
}

#[test]
fn two_planners_on_one_trip_keep_their_edits_apart() {
    let s = Setup::new();
    let mut a = s.app();
    a.update(Action::DeleteEvent);
    a.flush_recovery();
    assert!(s.live().exists());
    let a_file = s.live();
    // A second planner on the same trip: a's live file is neither offered nor touched.
    let mut b = s.app();
    assert!(b.ui.overlay.is_none(), "{:?}", b.ui.overlay);
    assert!(
        b.ui.status
            .as_ref()
            .is_some_and(|st| st.text.contains("open in another planner")),
        "{:?}",
        b.ui.status
    );
    a.flush_recovery();
    assert!(a_file.exists());
    b.update(Action::DeleteEvent);
    let spare = b.recovery_file().expect("a recovery file");
    assert!(
        spare.to_string_lossy().ends_with(".kept-1.toml"),
        "{spare:?}"
    );
    b.flush_recovery();
    assert!(spare.exists() && a_file.exists());
    assert!(
        b.ui.status
            .as_ref()
            .is_some_and(|st| st.text.contains(&spare.display().to_string())),
        "{:?}",
        b.ui.status
    );
    // a saves: its recovery file goes, b's stays.
    a.update(Action::Save);
    a.flush_recovery();
    assert!(!a_file.exists());
    a.flush_recovery();
    assert!(spare.exists());
    b.update(Action::DeleteEvent);
    let b_trip = b.doc.trip.clone();
    assert_ne!(b_trip, a.doc.trip);
    // A third planner leaves b's file alone while b runs.
    let c = s.app();
    assert!(c.ui.overlay.is_none(), "{:?}", c.ui.overlay);
    drop(c);
    b.flush_recovery();
    assert!(spare.exists());
    // b ends without saving (a crash): its edits are offered next time.
    drop(b);
    let d = s.app();
    assert_eq!(offer(&d).found.trip, b_trip);
    assert_eq!(offer(&d).found.file, spare);
}

#[test]
fn edits_reach_the_recovery_file_through_the_writer_and_quitting_flushes_it() {
    let s = Setup::new();
    let mut a = s.app();
    // Many edits in a row: the file ends with the last one (latest wins).
    for _ in 0..3 {
        a.update(Action::DeleteEvent);
    }
    a.flush_recovery();
    assert!(!a.recovery_busy(), "every outcome taken");
    let text = std::fs::read_to_string(s.live()).expect("recovery file");
    let back = crate::tui::recovery::parse(&text, &s.live(), Some(&s.trip)).expect("parses");
    assert_eq!(back, a.doc.trip);
    // One more edit, then a signal: terminate waits for the write.
    a.update(Action::DeleteEvent);
    let kept = a.terminate().expect("a recovery file");
    let text = std::fs::read_to_string(&kept).expect("recovery file");
    let back = crate::tui::recovery::parse(&text, &kept, Some(&s.trip)).expect("parses");
    assert_eq!(back, a.doc.trip, "the last edit is on disk");
}
