//! The recovery file's writer thread: this session's writes and removals
//! of recovery files run there, in the order asked, so that a key press
//! never waits on the disk. A write that a later write or removal of the
//! same file replaces before it started is skipped (latest wins). Every
//! operation's outcome comes back (a failure is shown in the status line);
//! [`Writer::flush`] waits until everything asked so far is on disk, and
//! dropping the writer finishes the queue first.

use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;

use super::Store;
use crate::model::Trip;

/// One file operation.
enum Job {
    /// Writes `trip` (of the trip file `trip_path`) to `file`.
    Write {
        file: PathBuf,
        trip_path: Option<PathBuf>,
        trip: Box<Trip>,
    },
    /// Removes `file` (gone already is fine).
    Remove { file: PathBuf },
    /// Answers once everything before it is done.
    Flush(Sender<()>),
}

/// What came of one write or removal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    /// The file.
    pub file: PathBuf,
    /// True for a removal, false for a write.
    pub removal: bool,
    /// The error, if it failed.
    pub error: Option<String>,
}

/// The handle of the writer thread.
#[derive(Debug)]
pub struct Writer {
    jobs: Option<Sender<Job>>,
    outcomes: Receiver<Outcome>,
    thread: Option<JoinHandle<()>>,
    /// Operations asked whose outcome has not been taken yet.
    pending: usize,
}

impl Writer {
    /// Starts the thread writing into `store`.
    pub fn spawn(store: Store) -> std::io::Result<Writer> {
        let (jobs, inbox) = mpsc::channel();
        let (report, outcomes) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("evplan-recovery".into())
            .spawn(move || run(&store, &inbox, &report))?;
        Ok(Writer {
            jobs: Some(jobs),
            outcomes,
            thread: Some(thread),
            pending: 0,
        })
    }

    /// Asks for `trip` to be written to `file`; false when the thread is gone.
    pub fn write(&mut self, file: PathBuf, trip_path: Option<PathBuf>, trip: &Trip) -> bool {
        self.send(Job::Write {
            file,
            trip_path,
            trip: Box::new(trip.clone()),
        })
    }

    /// Asks for `file` to be removed; false when the thread is gone.
    pub fn remove(&mut self, file: PathBuf) -> bool {
        self.send(Job::Remove { file })
    }

    fn send(&mut self, job: Job) -> bool {
        let sent = self.jobs.as_ref().is_some_and(|j| j.send(job).is_ok());
        if sent {
            self.pending += 1;
        }
        sent
    }

    /// True while some operation's outcome has not been taken.
    pub fn busy(&self) -> bool {
        self.pending > 0
    }

    /// The outcomes that have arrived, oldest first (never waits).
    pub fn outcomes(&mut self) -> Vec<Outcome> {
        let got: Vec<Outcome> = self.outcomes.try_iter().collect();
        self.pending = self.pending.saturating_sub(got.len());
        got
    }

    /// Waits until everything asked so far is done; its outcomes. False in
    /// the flag when the thread is gone (its outcomes then never come).
    pub fn flush(&mut self) -> (Vec<Outcome>, bool) {
        let (tx, rx) = mpsc::channel();
        let alive = self
            .jobs
            .as_ref()
            .is_some_and(|j| j.send(Job::Flush(tx)).is_ok())
            && rx.recv().is_ok();
        (self.outcomes(), alive)
    }
}

impl Drop for Writer {
    /// Finishes the queue: the thread ends when the channel closes.
    fn drop(&mut self) {
        self.jobs = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The thread: takes what is queued, skips writes replaced by a later
/// operation on the same file, does the rest in order.
fn run(store: &Store, inbox: &Receiver<Job>, report: &Sender<Outcome>) {
    while let Ok(first) = inbox.recv() {
        let mut batch = vec![first];
        batch.extend(inbox.try_iter());
        for k in 0..batch.len() {
            let outcome = match &batch[k] {
                Job::Write { file, .. } if replaced(file, &batch[k + 1..]) => Outcome {
                    file: file.clone(),
                    removal: false,
                    error: None,
                },
                Job::Write {
                    file,
                    trip_path,
                    trip,
                } => Outcome {
                    file: file.clone(),
                    removal: false,
                    error: store
                        .write_to(file, trip_path.as_deref(), trip)
                        .err()
                        .map(|e| e.to_string()),
                },
                Job::Remove { file } => Outcome {
                    file: file.clone(),
                    removal: true,
                    error: match std::fs::remove_file(file) {
                        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Some(e.to_string()),
                        _ => None,
                    },
                },
                Job::Flush(done) => {
                    let _ = done.send(());
                    continue;
                }
            };
            if report.send(outcome).is_err() {
                return;
            }
        }
    }
}

/// True when a later job (before the next flush) writes or removes `file`.
fn replaced(file: &PathBuf, later: &[Job]) -> bool {
    later
        .iter()
        .take_while(|j| !matches!(j, Job::Flush(_)))
        .any(|j| match j {
            Job::Write { file: f, .. } | Job::Remove { file: f } => f == file,
            Job::Flush(_) => false,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::testutil::two_days;

    #[test]
    fn writes_and_removals_happen_in_order_and_the_last_write_wins() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let store = Store::in_data_dir(tmp.path());
        let mut w = Writer::spawn(store.clone()).expect("a thread");
        let file = store.file(None);
        let mut trip = two_days();
        for k in 0..20 {
            trip.name = format!("version {k}");
            assert!(w.write(file.clone(), None, &trip));
        }
        let (outcomes, alive) = w.flush();
        assert!(alive && !w.busy());
        assert_eq!(outcomes.len(), 20, "one outcome per operation");
        assert!(outcomes.iter().all(|o| o.error.is_none()));
        let text = std::fs::read_to_string(&file).expect("written");
        let back = super::super::parse(&text, &file, None).expect("parses");
        assert_eq!(back.name, "version 19");
        // A removal after a write: the file is gone, whatever was queued.
        assert!(w.write(file.clone(), None, &trip));
        assert!(w.remove(file.clone()));
        let (outcomes, _) = w.flush();
        assert_eq!(outcomes.len(), 2);
        assert!(!file.exists());
    }

    #[test]
    fn a_failed_write_comes_back_with_its_error_and_drop_finishes_the_queue() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let store = Store::in_data_dir(tmp.path());
        let mut w = Writer::spawn(store.clone()).expect("a thread");
        // A folder where the file should be: the write fails.
        let blocked = tmp.path().join("blocked.toml");
        std::fs::create_dir_all(blocked.join("inside")).expect("a folder");
        assert!(w.write(blocked.clone(), None, &two_days()));
        let (outcomes, _) = w.flush();
        assert_eq!(outcomes.len(), 1);
        assert!(outcomes[0].error.is_some(), "{outcomes:?}");
        // Dropping the writer waits for what is queued.
        let file = store.file(None);
        assert!(w.write(file.clone(), None, &two_days()));
        drop(w);
        assert!(file.exists());
    }
}
