//! The recovery file of unsaved edits (issue 7; the files are in
//! [`crate::tui::recovery`]): kept in step with the trip after every
//! action, removed on save and on a quit that discards, offered when a trip
//! is opened and a recovery file newer than it exists.

use std::path::PathBuf;
use std::time::SystemTime;

use super::{App, Overlay};
use crate::model::Trip;
use crate::tui::action::Action;
use crate::tui::dirs::Dirs;
use crate::tui::recovery::{Candidate, Found, Store, Writer, differences};

/// The app's side of the recovery file.
#[derive(Debug, Default)]
pub(super) struct Recovery {
    /// Where recovery files go (`None`: the platform has no data folder).
    store: Option<Store>,
    /// The thread that writes them (`None`: no store, or it could not start).
    writer: Option<Writer>,
    /// The file this session wrote last and the trip in it.
    written: Option<(PathBuf, Trip)>,
    /// The last write error shown (so it is shown once).
    error: Option<String>,
    /// More recovery files of the trip to offer after the one shown.
    queue: Vec<Found>,
    /// The recovery file this session writes for the current trip, with
    /// its lock (`Store::claim`): the live one, or a spare when another
    /// planner has the trip open too.
    claim: Option<Claim>,
}

/// A recovery file this session holds.
#[derive(Debug, Clone)]
struct Claim {
    /// The trip it belongs to (`None`: new, never saved).
    trip: Option<PathBuf>,
    /// The recovery file.
    file: PathBuf,
    /// The lock, released when the last clone of it goes.
    _lock: std::sync::Arc<std::fs::File>,
}

impl Recovery {
    /// The recovery side of an app with these folders.
    pub(super) fn new(dirs: Option<&Dirs>) -> Recovery {
        let store = dirs.map(|d| Store::in_data_dir(&d.data));
        Recovery {
            writer: store.clone().and_then(|s| Writer::spawn(s).ok()),
            store,
            ..Recovery::default()
        }
    }
}

/// "Restore unsaved edits?": a recovery file newer than the trip.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryOffer {
    /// The recovery file and its trip.
    pub found: Found,
    /// The trip file it belongs to (`None`: a new trip never saved).
    pub trip_path: Option<PathBuf>,
    /// When the trip file was last written.
    pub trip_written: Option<SystemTime>,
    /// What the recovered trip changes, in words.
    pub changes: Vec<String>,
    /// How many more recovery files of this trip follow.
    pub more: usize,
}

impl App {
    /// The recovery file of the current trip, if there is a store: the one
    /// this session holds, else the live one.
    pub fn recovery_file(&self) -> Option<PathBuf> {
        match &self.doc.recovery.claim {
            Some(c) if c.trip == self.doc.path => Some(c.file.clone()),
            _ => self
                .doc
                .recovery
                .store
                .as_ref()
                .map(|s| s.file(self.doc.path.as_deref())),
        }
    }

    /// The file this session's edits of the current trip go to: the live
    /// recovery file, claimed; if another planner holds it, a spare of this
    /// session's own (said once). Where locks do not work, the live file.
    fn recovery_target(&mut self, store: &Store) -> PathBuf {
        if let Some(c) = &self.doc.recovery.claim
            && c.trip == self.doc.path
        {
            return c.file.clone();
        }
        let live = store.file(self.doc.path.as_deref());
        let claimed = match store.claim(&live) {
            Ok(Some(lock)) => Some((live.clone(), lock)),
            Ok(None) => match store.spare(self.doc.path.as_deref()) {
                Ok((file, lock)) => {
                    self.warn(format!(
                        "this trip is open in another planner too: the unsaved edits here go to {}",
                        file.display()
                    ));
                    Some((file, lock))
                }
                Err(_) => None,
            },
            Err(_) => None,
        };
        match claimed {
            Some((file, lock)) => {
                self.doc.recovery.claim = Some(Claim {
                    trip: self.doc.path.clone(),
                    file: file.clone(),
                    _lock: std::sync::Arc::new(lock),
                });
                file
            }
            None => live,
        }
    }

    /// The trip is about to be replaced: its unsaved edits stay in its
    /// recovery file (said in the status line), which this session lets go.
    pub(super) fn leave_recovery(&mut self) {
        self.sync_recovery();
        self.flush_recovery();
        self.doc.recovery.queue.clear();
        self.doc.recovery.claim = None;
        if let Some((file, _)) = self.doc.recovery.written.take() {
            self.warn(format!(
                "the unsaved edits of {} are kept in {}",
                self.doc.trip.name,
                file.display()
            ));
        }
    }

    /// Quitting without saving: the recovery file goes.
    pub(super) fn discard_recovery(&mut self) {
        if let Some((file, _)) = self.doc.recovery.written.take() {
            self.remove_recovery_file(&file);
        }
    }

    /// A signal ends the app: the unsaved edits are written to the recovery
    /// file (if they are not there yet) and the app quits; that file, if any.
    pub fn terminate(&mut self) -> Option<PathBuf> {
        if self.dirty() {
            // Written anew, whatever this session believes is on disk.
            self.doc.recovery.written = None;
        }
        self.sync_recovery();
        self.flush_recovery();
        if let Some(w) = self.worker() {
            w.cancel();
        }
        self.ui.quit = true;
        // The session is over: the next planner may take the file.
        self.doc.recovery.claim = None;
        self.doc.recovery.written.as_ref().map(|(f, _)| f.clone())
    }

    /// Looks for recovery files of the trip just opened: offers the newest
    /// one newer than the trip file, moves aside what cannot be read (and
    /// says so), drops those equal to the trip (nothing is lost).
    pub fn check_recovery(&mut self) {
        let Some(store) = self.doc.recovery.store.clone() else {
            return;
        };
        let path = self.doc.path.clone();
        let trip_written = path
            .as_ref()
            .and_then(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
        let mut offers: Vec<Found> = Vec::new();
        let mut corrupt: Vec<String> = Vec::new();
        let mut older: Vec<String> = Vec::new();
        let mut busy = 0;
        for c in store.candidates(path.as_deref()) {
            let ours = self
                .doc
                .recovery
                .claim
                .as_ref()
                .is_some_and(|h| h.file == c.file());
            if ours {
                continue;
            }
            if store.in_use(c.file()) {
                // Another planner is writing its edits there now.
                busy += 1;
                continue;
            }
            match c {
                Candidate::Corrupt { file, reason, .. } => {
                    corrupt.push(format!("{}:", file.display()));
                    corrupt.push(format!("  {reason}"));
                    match store.move_aside(&file, path.as_deref(), "corrupt") {
                        Ok(to) => corrupt.push(format!(
                            "  It is not used. It was moved to {} — look at it, then delete it.",
                            to.display()
                        )),
                        Err(e) => corrupt.push(format!(
                            "  It is not used, and it could not be moved aside ({e}); this session's edits will overwrite it."
                        )),
                    }
                }
                Candidate::Found(f) if f.trip == self.doc.trip => {
                    // The same as the trip: it holds nothing unsaved.
                    let _ = std::fs::remove_file(&f.file);
                }
                Candidate::Found(f) => {
                    let newer = match (f.written, trip_written) {
                        (Some(r), Some(t)) => r >= t,
                        _ => true,
                    };
                    if newer {
                        offers.push(*f);
                    } else if !f.kept {
                        // Older than the trip file: keep it, out of the way of this session.
                        match store.move_aside(&f.file, path.as_deref(), "kept") {
                            Ok(to) => older.push(to.display().to_string()),
                            Err(e) => {
                                older.push(format!("{} (cannot move it: {e})", f.file.display()))
                            }
                        }
                    } else {
                        older.push(f.file.display().to_string());
                    }
                }
            }
        }
        if busy > 0 {
            self.say(format!(
                "this trip is open in another planner: its {busy} recovery file(s) are left to it"
            ));
        }
        if !older.is_empty() {
            self.say(format!(
                "{} recovery file(s) older than the trip are kept, not offered: {}",
                older.len(),
                older.join(", ")
            ));
        }
        if !offers.is_empty() {
            let first = offers.remove(0);
            self.doc.recovery.queue = offers;
            self.offer(first);
        }
        if !corrupt.is_empty() {
            self.show(Overlay::message("A recovery file cannot be read", corrupt));
        }
    }

    /// Shows the dialog for one recovery file.
    fn offer(&mut self, found: Found) {
        let trip_written = self
            .doc
            .path
            .as_ref()
            .and_then(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
        let mut changes = differences(&self.doc.trip, &found.trip);
        if changes.is_empty() {
            changes.push("the same events; formatting or order of fields differs".into());
        }
        let offer = RecoveryOffer {
            found,
            trip_path: self.doc.path.clone(),
            trip_written,
            changes,
            more: self.doc.recovery.queue.len(),
        };
        self.show(Overlay::Recovery(Box::new(offer)));
    }

    /// The recovery dialog: restore, discard, or keep for later.
    pub(super) fn on_recovery(&mut self, offer: RecoveryOffer, action: Action) {
        let Some(store) = self.doc.recovery.store.clone() else {
            return;
        };
        let file = offer.found.file.clone();
        match action {
            Action::RecoverRestore => {
                self.set_trip(offer.found.trip);
                self.sync_recovery();
                self.flush_recovery();
                let safe = self
                    .doc
                    .recovery
                    .written
                    .as_ref()
                    .is_some_and(|(_, t)| *t == self.doc.trip);
                if offer.found.kept && safe {
                    // Its edits are in the live recovery file now.
                    let _ = std::fs::remove_file(&file);
                }
                let more = self.doc.recovery.queue.len();
                self.doc.recovery.queue.clear();
                let rest = if more > 0 {
                    format!(
                        "; {more} more recovery file(s) stay in {}",
                        store.dir.display()
                    )
                } else {
                    String::new()
                };
                self.say(format!(
                    "restored the unsaved edits: not saved yet (Ctrl-S saves, u undoes){rest}"
                ));
                return;
            }
            Action::RecoverDiscard => match std::fs::remove_file(&file) {
                Ok(()) => self.say(format!("deleted the recovery file {}", file.display())),
                Err(e) => self.warn(format!("cannot delete {}: {e}", file.display())),
            },
            Action::RecoverKeep | Action::Back => {
                if offer.found.kept {
                    self.say(format!("kept {} for later", file.display()));
                } else {
                    match store.move_aside(&file, offer.trip_path.as_deref(), "kept") {
                        Ok(to) => self.say(format!(
                            "kept for later as {} (offered again when you open this trip)",
                            to.display()
                        )),
                        Err(e) => self.warn(format!(
                            "cannot move {} aside: {e}; it stays, and edits now overwrite it",
                            file.display()
                        )),
                    }
                }
            }
            _ => {
                self.ui.overlay = Some(Overlay::Recovery(Box::new(offer)));
                return;
            }
        }
        if !self.doc.recovery.queue.is_empty() {
            let next = self.doc.recovery.queue.remove(0);
            self.offer(next);
        }
    }
}

mod write;

#[cfg(test)]
mod tests;
