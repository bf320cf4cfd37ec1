//! One solver thread, "latest request wins" (STYLE habit 3, gitui's
//! `AsyncSingleJob`): [`Worker::submit`] replaces the pending request and
//! cancels the running one through its `Context` cancel flag. Progress and
//! results come back over an mpsc channel, tagged with the job id, so the UI
//! can drop messages of jobs it no longer wants. A panic in a solver is
//! caught (`catch_unwind`) and comes back as [`Outcome::Failed`]; the thread
//! lives on. The UI never waits on the worker: it drains [`Worker::try_recv`].
//!
//! A job plans through the library's pipeline ([`solve::pipeline`]): it
//! sends [`Update::Compiled`] with the instance first, so the planner can
//! turn each new best route of the progress into a plan on screen.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread;
use std::time::{Duration, Instant};

use crate::eval::{Report, Stop};
use crate::instance::Instance;
use crate::io::plan::PlanJson;
use crate::model::Trip;
use crate::solve::{self, Progress, ProgressEvent, Solution, Solver, StopRule, pipeline, registry};

/// Finds a solver by name (`registry::by_name` in the app; tests inject others).
pub type Lookup = fn(&str) -> Option<Box<dyn Solver + Send + Sync>>;

/// The name of the solver thread (the panic hook leaves the terminal alone there).
pub const THREAD_NAME: &str = "evplan-solver";

/// Heartbeats closer than this are dropped (new bests always go through).
const HEARTBEAT: Duration = Duration::from_millis(50);

/// What to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The trip as it is now.
    pub trip: Trip,
    /// A name of the solver registry.
    pub solver: String,
    /// When to stop.
    pub stop: StopRule,
    /// The seed.
    pub seed: u64,
    /// A re-plan of the same trip with other weights: what to reuse.
    pub reuse: Option<Reuse>,
}

/// What a re-plan after a weights change reuses (docs/tui.md, "Re-planning").
#[derive(Debug, Clone, PartialEq)]
pub struct Reuse {
    /// The instance of the trip as it was (its normalisers are kept).
    pub inst: Arc<Instance>,
    /// The plan to start from.
    pub warm: Vec<Stop>,
}

/// A finished solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Solved {
    /// The trip that was solved.
    pub trip: Trip,
    /// Its compiled instance.
    pub inst: Arc<Instance>,
    /// What the solver returned.
    pub solution: Solution,
    /// The plan evaluated in full.
    pub report: Report,
    /// The plan JSON, with the diagnostics of an infeasible trip.
    pub plan: Option<PlanJson>,
    /// Wall-clock seconds of the solve.
    pub wall_s: f64,
    /// True when it was stopped early.
    pub cancelled: bool,
    /// True for a plan of a solve still running (a new best shown live).
    pub live: bool,
}

/// How a job ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A plan (possibly stopped early).
    Solved(Box<Solved>),
    /// The trip could not be compiled, the solver is unknown, or it panicked.
    Failed(String),
    /// Dropped before it started.
    Cancelled,
}

/// A message from the worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Update {
    /// A job's trip is compiled; its progress follows.
    Compiled {
        /// The job.
        job: u64,
        /// The instance its routes index.
        inst: Arc<Instance>,
    },
    /// Progress of a running job.
    Progress {
        /// The job.
        job: u64,
        /// What the solver reported.
        event: ProgressEvent,
    },
    /// A job ended.
    Done {
        /// The job.
        job: u64,
        /// How.
        outcome: Outcome,
    },
}

#[derive(Default)]
struct Slot {
    pending: Option<(u64, Request)>,
    running: Option<(u64, Arc<AtomicBool>)>,
    shutdown: bool,
}

struct Shared {
    slot: Mutex<Slot>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Slot> {
        self.slot.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The handle of the solver thread.
pub struct Worker {
    shared: Arc<Shared>,
    tx: Sender<Update>,
    rx: Receiver<Update>,
    next_job: u64,
}

impl Worker {
    /// Starts the solver thread with the crate's solvers.
    pub fn spawn() -> std::io::Result<Worker> {
        Worker::spawn_with(registry::by_name)
    }

    /// Starts the solver thread with another solver lookup.
    pub fn spawn_with(lookup: Lookup) -> std::io::Result<Worker> {
        let shared = Arc::new(Shared {
            slot: Mutex::new(Slot::default()),
            wake: Condvar::new(),
        });
        let (tx, rx) = mpsc::channel();
        let (s, t) = (Arc::clone(&shared), tx.clone());
        thread::Builder::new()
            .name(THREAD_NAME.into())
            .spawn(move || run(&s, &t, lookup))?;
        Ok(Worker {
            shared,
            tx,
            rx,
            next_job: 1,
        })
    }

    /// Queues a request; it replaces the pending one (which ends as
    /// `Cancelled`) and cancels the running one. Returns the new job id.
    pub fn submit(&mut self, request: Request) -> u64 {
        let job = self.next_job;
        self.next_job += 1;
        let mut slot = self.shared.lock();
        if let Some((old, _)) = slot.pending.replace((job, request)) {
            let _ = self.tx.send(Update::Done {
                job: old,
                outcome: Outcome::Cancelled,
            });
        }
        if let Some((_, flag)) = &slot.running {
            flag.store(true, Ordering::Relaxed);
        }
        drop(slot);
        self.shared.wake.notify_all();
        job
    }

    /// Cancels the running job (it still reports its best plan) and drops
    /// the pending one.
    pub fn cancel(&self) {
        let mut slot = self.shared.lock();
        if let Some((old, _)) = slot.pending.take() {
            let _ = self.tx.send(Update::Done {
                job: old,
                outcome: Outcome::Cancelled,
            });
        }
        if let Some((_, flag)) = &slot.running {
            flag.store(true, Ordering::Relaxed);
        }
    }

    /// The next message, if one is waiting.
    pub fn try_recv(&self) -> Option<Update> {
        self.rx.try_recv().ok()
    }

    /// The next message, waiting at most `timeout` (for the headless replay).
    pub fn recv_timeout(&self, timeout: Duration) -> Option<Update> {
        self.rx.recv_timeout(timeout).ok()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let mut slot = self.shared.lock();
        slot.shutdown = true;
        slot.pending = None;
        if let Some((_, flag)) = &slot.running {
            flag.store(true, Ordering::Relaxed);
        }
        drop(slot);
        self.shared.wake.notify_all();
        // Not joined: a solver may take a moment to see the flag, and the UI never waits.
    }
}

/// The thread's loop: take the latest request, solve it, report, repeat.
fn run(shared: &Shared, tx: &Sender<Update>, lookup: Lookup) {
    loop {
        let (job, request, flag) = {
            let mut slot = shared.lock();
            loop {
                if slot.shutdown {
                    return;
                }
                if let Some((job, req)) = slot.pending.take() {
                    let flag = Arc::new(AtomicBool::new(false));
                    slot.running = Some((job, Arc::clone(&flag)));
                    break (job, req, flag);
                }
                slot = shared.wake.wait(slot).unwrap_or_else(|e| e.into_inner());
            }
        };
        let outcome = match catch_unwind(AssertUnwindSafe(|| {
            solve_one(job, request, &flag, tx, lookup)
        })) {
            Ok(outcome) => outcome,
            Err(payload) => Outcome::Failed(format!(
                "the solver panicked: {}",
                panic_text(payload.as_ref())
            )),
        };
        shared.lock().running = None;
        if tx.send(Update::Done { job, outcome }).is_err() {
            return;
        }
    }
}

/// The text of a panic payload.
pub fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Compiles (or, for a weights change, reuses) the trip, tells the UI, and
/// plans it through the pipeline.
fn solve_one(
    job: u64,
    request: Request,
    flag: &Arc<AtomicBool>,
    tx: &Sender<Update>,
    lookup: Lookup,
) -> Outcome {
    let Some(solver) = lookup(&request.solver) else {
        return Outcome::Failed(format!("unknown solver `{}`", request.solver));
    };
    let (inst, warm) = match request.reuse {
        Some(r) => (
            Arc::new(pipeline::reweighted(&r.inst, &request.trip)),
            Some(r.warm),
        ),
        None => {
            // Network lookups happen here, on the solver thread, before compile.
            let resolved = match crate::travel::resolve(&request.trip) {
                Ok(r) => r.trip,
                Err(e) => return Outcome::Failed(format!("cannot get the travel matrix: {e}")),
            };
            match solve::prepare(&resolved) {
                Ok(inst) => (Arc::new(inst), None),
                Err(e) => return Outcome::Failed(format!("cannot plan this trip: {e}")),
            }
        }
    };
    let _ = tx.send(Update::Compiled {
        job,
        inst: Arc::clone(&inst),
    });
    let sink = Sink {
        job,
        tx: tx.clone(),
        last: Mutex::new(None),
    };
    let req = solve::Request {
        warm,
        ..solve::Request::new(request.solver.clone(), request.stop, request.seed)
    };
    let p = pipeline::plan_instance(inst, solver.as_ref(), &req, &sink, Arc::clone(flag));
    Outcome::Solved(Box::new(Solved {
        trip: request.trip,
        inst: p.instance,
        solution: p.solution,
        report: p.report,
        plan: Some(p.plan),
        wall_s: p.wall_s,
        cancelled: p.cancelled,
        live: false,
    }))
}

/// The progress sink of one job: forwards events over the channel.
struct Sink {
    job: u64,
    tx: Sender<Update>,
    last: Mutex<Option<Instant>>,
}

impl Progress for Sink {
    fn report(&self, event: ProgressEvent) {
        if matches!(event, ProgressEvent::Iteration { .. }) {
            let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
            let now = Instant::now();
            if last.is_some_and(|t| now.duration_since(t) < HEARTBEAT) {
                return;
            }
            *last = Some(now);
        }
        let _ = self.tx.send(Update::Progress {
            job: self.job,
            event,
        });
    }
}

#[cfg(test)]
mod tests;
