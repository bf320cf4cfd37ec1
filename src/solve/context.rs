//! What every solver gets: a stop rule, a seeded rng, a progress sink and a
//! cancel flag (STYLE habits 11–13); and the incumbent it reports ([`track`]).

mod track;

pub use track::{HEARTBEAT_S, Tracker, better, shown};

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::eval::Stop;

/// When to stop. Rules compose: the first one reached stops the solver.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StopRule {
    /// Stop after this many iterations.
    pub max_iterations: Option<u64>,
    /// Stop after this much wall time.
    pub time_limit: Option<Duration>,
    /// Stop after this many iterations without a new best.
    pub max_stale: Option<u64>,
    /// Stop early when the search has stalled (`None`: run the whole budget).
    pub early: Option<Patience>,
    /// Count `time_limit` (and every time of the run) in CPU seconds of the
    /// solving thread instead of wall seconds: benchmarks on a shared
    /// machine (`evplan bench --cpu-time`). The phases on HiGHS (the MIP,
    /// `exact`) keep wall-time deadlines inside.
    pub cpu_time: bool,
}

/// The "stalled" rule of an early stop (docs/heuristics.md, "Stopping
/// early"): stop when no new best was found for `max(min, factor × t)`,
/// where t is how far into the run (a hybrid's whole run, see
/// [`Context::within`]) the best was found. With a time limit,
/// t and the patience are wall seconds; without one, iterations (so a run
/// stopped by iterations stays deterministic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patience {
    /// The patience as a multiple of the time the best took to find.
    pub factor: f64,
    /// The least patience in seconds (time-limited runs).
    pub min_s: f64,
    /// The least patience in iterations (runs without a time limit).
    pub min_iterations: u64,
}

impl Default for Patience {
    /// Wait as long again as the best took to find, at least 0.3 s or 200 iterations.
    fn default() -> Self {
        Patience {
            factor: 1.0,
            min_s: 0.3,
            min_iterations: 200,
        }
    }
}

impl Patience {
    /// True when `waited` since the best, found at `found`, is patience enough.
    pub fn exhausted(&self, found: f64, waited: f64, min: f64) -> bool {
        waited >= min.max(self.factor * found)
    }
}

impl StopRule {
    /// Stop by iterations only (deterministic).
    pub fn iterations(n: u64) -> StopRule {
        StopRule {
            max_iterations: Some(n),
            ..StopRule::default()
        }
    }

    /// Stop by wall time only.
    pub fn time(limit: Duration) -> StopRule {
        StopRule {
            time_limit: Some(limit),
            ..StopRule::default()
        }
    }
}

/// What a solver reports while it runs.
#[derive(Debug, Clone, PartialEq)]
pub enum ProgressEvent {
    /// The solver started.
    Started {
        /// Solver name.
        solver: String,
    },
    /// A new phase (the hybrid switching method, the MIP starting).
    Phase {
        /// What is running now.
        name: String,
    },
    /// A periodic heartbeat.
    Iteration {
        /// Iterations so far.
        iteration: u64,
        /// Best objective so far (f, feasible plans only; penalised otherwise).
        best: f64,
        /// Seconds since the start.
        elapsed_s: f64,
        /// Progress estimate in [0, 1].
        estimate: f64,
    },
    /// A new best plan.
    NewBest {
        /// Iteration it was found at.
        iteration: u64,
        /// Its objective.
        objective: f64,
        /// Whether it is feasible.
        feasible: bool,
        /// Seconds since the start.
        elapsed_s: f64,
        /// The plan itself, where the solver has it as a route (the MIP's
        /// callback has only the objective); the planner draws it at once.
        route: Option<Vec<Stop>>,
    },
    /// A proven lower bound.
    Bound {
        /// The bound on f.
        bound: f64,
        /// Seconds since the start.
        elapsed_s: f64,
    },
    /// The solver finished.
    Finished,
}

/// Where progress goes. Implementations must be cheap and never block.
pub trait Progress: Send + Sync {
    /// Receives one event.
    fn report(&self, event: ProgressEvent);
}

/// A sink that drops everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn report(&self, _event: ProgressEvent) {}
}

/// The solver's context.
pub struct Context<'a> {
    /// When to stop.
    pub stop: StopRule,
    /// The seed the rng was made from.
    pub seed: u64,
    /// The only source of randomness.
    pub rng: ChaCha8Rng,
    /// Where progress goes.
    pub progress: &'a dyn Progress,
    /// Set from outside to stop the solver soon.
    pub cancel: Arc<AtomicBool>,
    started: Instant,
    /// The solving thread's CPU seconds when the context was made.
    started_cpu: f64,
    /// Seconds into the run of the last new best (for [`Patience`]).
    best_at_s: Cell<Option<f64>>,
    /// Where this context starts within a longer run (a hybrid's phase):
    /// seconds and iterations, for [`Patience`].
    origin: (f64, u64, f64),
}

impl<'a> Context<'a> {
    /// A context with this stop rule and seed.
    pub fn new(stop: StopRule, seed: u64, progress: &'a dyn Progress) -> Context<'a> {
        Context {
            stop,
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
            progress,
            cancel: Arc::new(AtomicBool::new(false)),
            started: Instant::now(),
            started_cpu: thread_cpu_s(),
            best_at_s: Cell::new(None),
            origin: (0.0, 0, 0.0),
        }
    }

    /// A context that is part of a longer run, starting `secs` seconds and
    /// `iterations` iterations into it, whose best plan so far was found
    /// `best_s` seconds into it: the patience's length counts on the run's
    /// clock (the wait itself from this context's start or last best).
    pub fn within(mut self, secs: f64, iterations: u64, best_s: f64) -> Context<'a> {
        self.origin = (secs.max(0.0), iterations, best_s.clamp(0.0, secs.max(0.0)));
        self
    }

    /// Replaces the cancel flag with a shared one.
    pub fn with_cancel(mut self, cancel: Arc<AtomicBool>) -> Context<'a> {
        self.cancel = cancel;
        self
    }

    /// Time since the context was made: wall time, or the thread's CPU
    /// time with [`StopRule::cpu_time`].
    pub fn elapsed(&self) -> Duration {
        if self.stop.cpu_time {
            Duration::from_secs_f64((thread_cpu_s() - self.started_cpu).max(0.0))
        } else {
            self.started.elapsed()
        }
    }

    /// Seconds since the context was made (see [`Context::elapsed`]).
    pub fn elapsed_s(&self) -> f64 {
        self.elapsed().as_secs_f64()
    }

    /// Time left, if there is a time limit (on the clock of [`Context::elapsed`]).
    pub fn time_left(&self) -> Option<Duration> {
        self.stop
            .time_limit
            .map(|l| l.saturating_sub(self.elapsed()))
    }

    /// True when cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Notes that a new best was found now (the [`Tracker`] calls this).
    pub fn mark_best(&self) {
        self.best_at_s.set(Some(self.elapsed_s()));
    }

    /// True when the solver should stop after `iteration` iterations, the
    /// last `stale` of them without a new best.
    pub fn should_stop(&self, iteration: u64, stale: u64) -> bool {
        self.cancelled()
            || self.stop.max_iterations.is_some_and(|m| iteration >= m)
            || self.stop.max_stale.is_some_and(|m| stale >= m)
            || self.stop.time_limit.is_some_and(|l| self.elapsed() >= l)
            || self.stalled(iteration, stale)
    }

    /// True when the early-stop patience has run out (see [`Patience`]).
    pub fn stalled(&self, iteration: u64, stale: u64) -> bool {
        let Some(p) = self.stop.early else {
            return false;
        };
        let (t0, it0, run_best_s) = self.origin;
        if self.stop.time_limit.is_some() {
            // The wait counts from this context's last best (or its start);
            // its length grows with when the run found its best.
            let (found, since) = match self.best_at_s.get() {
                Some(t) => (t0 + t, t),
                None => (run_best_s, 0.0),
            };
            p.exhausted(found, self.elapsed_s() - since, p.min_s)
        } else {
            let found = it0 + iteration.saturating_sub(stale);
            p.exhausted(found as f64, stale as f64, p.min_iterations as f64)
        }
    }

    /// Progress in [0, 1]: the furthest along of the rules that apply.
    pub fn estimate(&self, iteration: u64, stale: u64) -> f64 {
        let mut e: f64 = 0.0;
        if let Some(m) = self.stop.max_iterations {
            e = e.max(iteration as f64 / m.max(1) as f64);
        }
        if let Some(m) = self.stop.max_stale {
            e = e.max(stale as f64 / m.max(1) as f64);
        }
        if let Some(l) = self.stop.time_limit {
            e = e.max(self.elapsed_s() / l.as_secs_f64().max(1e-9));
        }
        e.clamp(0.0, 1.0)
    }
}

/// CPU seconds the calling thread has used (0 where the clock is missing).
pub fn thread_cpu_s() -> f64 {
    cpu_time::ThreadTime::try_now().map_or(0.0, |t| t.as_duration().as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cpu_time_limit_ignores_time_spent_waiting() {
        let p = NoProgress;
        let limit = Duration::from_millis(30);
        let cpu = Context::new(
            StopRule {
                time_limit: Some(limit),
                cpu_time: true,
                ..Default::default()
            },
            1,
            &p,
        );
        let wall = Context::new(StopRule::time(limit), 1, &p);
        // Sleeping uses no CPU: the wall clock runs out, the CPU clock not.
        std::thread::sleep(Duration::from_millis(120));
        assert!(wall.should_stop(0, 0));
        assert!(!cpu.should_stop(0, 0), "{:?}", cpu.elapsed());
        // Working does: the CPU clock runs out too.
        let mut x = 0u64;
        while !cpu.should_stop(0, 0) {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        assert!(cpu.elapsed() >= limit && x != 1);
    }

    #[test]
    fn rules_compose() {
        let p = NoProgress;
        let ctx = Context::new(
            StopRule {
                max_iterations: Some(10),
                max_stale: Some(3),
                ..Default::default()
            },
            1,
            &p,
        );
        assert!(!ctx.should_stop(5, 2));
        assert!(ctx.should_stop(5, 3));
        assert!(ctx.should_stop(10, 0));
        assert!((ctx.estimate(5, 0) - 0.5).abs() < 1e-12);
        assert!((ctx.estimate(5, 3) - 1.0).abs() < 1e-12);
        ctx.cancel.store(true, Ordering::Relaxed);
        assert!(ctx.should_stop(0, 0));
    }

    #[test]
    fn patience_by_iterations_grows_with_the_iteration_of_the_best() {
        let p = NoProgress;
        let stop = StopRule {
            max_iterations: Some(100_000),
            early: Some(Patience {
                factor: 1.0,
                min_s: 0.0,
                min_iterations: 50,
            }),
            ..Default::default()
        };
        let ctx = Context::new(stop, 1, &p);
        // Best at iteration 10: the least patience, 50, applies.
        assert!(!ctx.should_stop(59, 49));
        assert!(ctx.should_stop(60, 50));
        // Best at iteration 1,000: wait 1,000 more.
        assert!(!ctx.should_stop(1_999, 999));
        assert!(ctx.should_stop(2_000, 1_000));
        // Without the rule, nothing stalls.
        let ctx = Context::new(StopRule::iterations(100_000), 1, &p);
        assert!(!ctx.should_stop(2_000, 1_000));
    }
}
