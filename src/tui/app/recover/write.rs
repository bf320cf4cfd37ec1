//! Keeping the recovery file in step with the trip, off the key path: the
//! writes and removals go to the [`Writer`] thread (the recovery file is at
//! most one write behind), their outcomes come back on the next action or
//! tick, and a flush waits for them (on quit, before the trip is replaced,
//! and where a decision needs the file on disk). Without the thread (it
//! could not start) the writes happen here, as before.

use std::path::{Path, PathBuf};

use super::super::App;
use crate::tui::recovery::{Outcome, Writer};

impl App {
    /// Brings the recovery file in step with the trip: written when there
    /// are unsaved edits (only when they changed), removed when there are none.
    pub(in crate::tui::app) fn sync_recovery(&mut self) {
        if self.ui.quit {
            return;
        }
        let Some(store) = self.doc.recovery.store.clone() else {
            return;
        };
        if !self.dirty() {
            if let Some((file, _)) = self.doc.recovery.written.take() {
                self.remove_recovery_file(&file);
            }
            return;
        }
        let target = self.recovery_target(&store);
        if matches!(&self.doc.recovery.written, Some((f, t)) if *f == target && *t == self.doc.trip)
        {
            return;
        }
        let path = self.doc.path.clone();
        let queued = self
            .doc
            .recovery
            .writer
            .as_mut()
            .is_some_and(|w| w.write(target.clone(), path.clone(), &self.doc.trip));
        let old = self.doc.recovery.written.take();
        self.doc.recovery.written = Some((target.clone(), self.doc.trip.clone()));
        if !queued {
            let error = store
                .write_to(&target, path.as_deref(), &self.doc.trip)
                .err()
                .map(|e| e.to_string());
            self.on_recovery_outcome(Outcome {
                file: target.clone(),
                removal: false,
                error,
            });
        }
        // The old file goes after the new one is written (the writer keeps the order).
        if let Some((old, _)) = old
            && old != target
        {
            self.remove_recovery_file(&old);
        }
    }

    /// Removes a recovery file this session wrote; a failure is shown.
    pub(in crate::tui::app) fn remove_recovery_file(&mut self, file: &Path) {
        let file: PathBuf = file.to_path_buf();
        let queued = self
            .doc
            .recovery
            .writer
            .as_mut()
            .is_some_and(|w| w.remove(file.clone()));
        if !queued {
            let error = match std::fs::remove_file(&file) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => Some(e.to_string()),
                _ => None,
            };
            self.on_recovery_outcome(Outcome {
                file,
                removal: true,
                error,
            });
        }
    }

    /// True while the recovery writer has work whose outcome is not in yet
    /// (the event loop then keeps ticking to collect it).
    pub fn recovery_busy(&self) -> bool {
        self.doc.recovery.writer.as_ref().is_some_and(Writer::busy)
    }

    /// Takes the outcomes the writer has sent so far (never waits).
    pub(in crate::tui::app) fn collect_recovery(&mut self) {
        let got = match self.doc.recovery.writer.as_mut() {
            Some(w) if w.busy() => w.outcomes(),
            _ => return,
        };
        for o in got {
            self.on_recovery_outcome(o);
        }
    }

    /// Waits until every recovery write and removal asked for is done, and
    /// takes their outcomes.
    pub fn flush_recovery(&mut self) {
        let Some(w) = self.doc.recovery.writer.as_mut() else {
            return;
        };
        let (got, alive) = w.flush();
        for o in got {
            self.on_recovery_outcome(o);
        }
        if !alive {
            // The thread is gone: from now on the writes happen here.
            self.doc.recovery.writer = None;
            self.doc.recovery.written = None;
            self.sync_recovery();
        }
    }

    /// One outcome: a failure is shown (a write failure once until a write
    /// succeeds again) and a failed write is tried again on the next sync.
    fn on_recovery_outcome(&mut self, o: Outcome) {
        let rec = &mut self.doc.recovery;
        match (o.removal, o.error) {
            (true, None) => {}
            (true, Some(e)) => self.warn(format!(
                "cannot remove the recovery file {}: {e}",
                o.file.display()
            )),
            (false, None) => {
                if rec.written.as_ref().is_some_and(|(f, _)| *f == o.file) {
                    rec.error = None;
                }
            }
            (false, Some(e)) => {
                if rec.written.as_ref().is_some_and(|(f, _)| *f == o.file) {
                    rec.written = None;
                }
                let msg = format!(
                    "cannot write the recovery file {}: {e} (unsaved edits are not protected)",
                    o.file.display()
                );
                if rec.error.as_ref() != Some(&msg) {
                    rec.error = Some(msg.clone());
                    self.warn(msg);
                }
            }
        }
    }
}
