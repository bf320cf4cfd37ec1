//! Planning: the linked sliders (a change re-plans, reusing the compiled
//! trip and starting from the current plan), the solver choice, budget and
//! early stop, start / stop, and the worker's messages (latest request wins:
//! messages of jobs we no longer wait for are dropped). Each new best route
//! of the running job is shown as a plan at once ([`super::live`]).

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::Arc;
use std::time::Duration;

use super::App;
use super::live::Live;
use crate::model::Trip;
use crate::solve::{Patience, ProgressEvent, StopRule, registry};
use crate::tui::action::Action;
use crate::tui::sliders;
use crate::tui::worker::{Outcome, Request, Reuse, Update};

/// The budgets offered, seconds.
pub const BUDGETS_S: &[u64] = &[1, 2, 5, 10, 15, 30, 60, 120];
/// The default budget: 15 s, the paper's limit for an in-car answer (DESIGN §6).
pub const DEFAULT_BUDGET: usize = 4;
/// Points of the best-objective chart kept.
const HISTORY: usize = 2000;
/// What the worker is doing for the app.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum RunState {
    /// Nothing asked yet.
    #[default]
    Idle,
    /// A job is queued or running.
    Running {
        /// Its id.
        job: u64,
    },
    /// The last job finished.
    Done,
    /// The last job was stopped early (its best plan is shown).
    Stopped,
    /// The last job failed.
    Failed(String),
}

/// The live readout of the solver.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Readout {
    /// Solver name as reported.
    pub solver: String,
    /// The phase (which method the hybrid runs).
    pub phase: String,
    /// Iterations so far.
    pub iteration: u64,
    /// Seconds since the start.
    pub elapsed_s: f64,
    /// Best objective so far.
    pub best: Option<f64>,
    /// Whether the best is feasible.
    pub feasible: bool,
    /// A proven lower bound.
    pub bound: Option<f64>,
    /// Proven optimal.
    pub optimal: bool,
    /// Progress estimate in [0, 1].
    pub estimate: f64,
    /// (time or iteration, best objective) at each new best.
    pub history: Vec<(f64, f64)>,
    /// Quality against the best known plan of this trip, f(best known) / f.
    pub quality: Option<f64>,
}

/// The solver shown first: `auto` when there is one.
pub fn default_solver() -> usize {
    registry::position("auto").unwrap_or(0)
}

/// True when two trips differ in their weights at most.
fn same_but_weights(a: &Trip, b: &Trip) -> bool {
    let mut a = a.clone();
    let p = &b.preferences;
    a.preferences.distance = p.distance;
    a.preferences.time = p.time;
    a.preferences.charge = p.charge;
    a.preferences.epsilon = p.epsilon;
    a.preferences.cost = p.cost;
    a == *b
}

/// A key for "the same trip" (weights included).
fn trip_key(trip: &crate::model::Trip) -> u64 {
    let mut h = DefaultHasher::new();
    crate::io::to_toml(trip).hash(&mut h);
    h.finish()
}

impl App {
    /// The slider percentages of the trip's weights.
    pub fn percentages(&self) -> [u8; 3] {
        let p = &self.doc.trip.preferences;
        sliders::from_weights([p.distance, p.time, p.charge])
    }

    /// The solver chosen.
    pub fn solver_name(&self) -> &'static str {
        registry::SOLVERS
            .get(self.ui.solver.choice)
            .map_or("bfd", |e| e.name)
    }

    /// Preferences pane actions.
    pub(super) fn on_prefs(&mut self, action: &Action) {
        let i = self.ui.prefs.selected;
        let pct = self.percentages();
        let new = match action {
            Action::Up => {
                self.ui.prefs.selected = i.saturating_sub(1);
                return;
            }
            Action::Down => {
                self.ui.prefs.selected = (i + 1).min(2);
                return;
            }
            Action::SliderDown => sliders::nudge(pct, i, -5),
            Action::SliderUp => sliders::nudge(pct, i, 5),
            Action::SliderDownFine => sliders::nudge(pct, i, -1),
            Action::SliderUpFine => sliders::nudge(pct, i, 1),
            Action::SlidersReset => [40, 40, 20],
            _ => return,
        };
        self.set_percentages(new);
    }

    /// Sets the weights; a change re-plans when the trip can be planned.
    pub(super) fn set_percentages(&mut self, pct: [u8; 3]) {
        let [d, t, c] = sliders::weights(pct);
        let mut trip = self.doc.trip.clone();
        trip.preferences.distance = d;
        trip.preferences.time = t;
        trip.preferences.charge = c;
        if trip == self.doc.trip {
            return;
        }
        self.set_trip(trip);
        if self.error_count() == 0 && !self.doc.trip.events.is_empty() {
            self.solve();
        }
    }

    /// Solver pane actions.
    pub(super) fn on_solver(&mut self, action: &Action) {
        let n = registry::SOLVERS.len().max(1);
        let s = &mut self.ui.solver;
        match action {
            Action::NextSolver => s.choice = (s.choice + 1) % n,
            Action::PrevSolver => s.choice = (s.choice + n - 1) % n,
            Action::BudgetUp => s.budget = (s.budget + 1).min(BUDGETS_S.len() - 1),
            Action::BudgetDown => s.budget = s.budget.saturating_sub(1),
            Action::ToggleEarlyStop => s.early_stop = !s.early_stop,
            _ => {}
        }
    }

    /// The stop rule of a new solve: the iteration limit when set (replay),
    /// else the budget; with the early stop unless it is switched off.
    fn stop_rule(&self) -> StopRule {
        let mut stop = match self.opts.iterations {
            Some(n) => StopRule::iterations(n),
            None => StopRule::time(Duration::from_secs(
                BUDGETS_S[self.ui.solver.budget.min(BUDGETS_S.len() - 1)],
            )),
        };
        stop.early = self.ui.solver.early_stop.then(Patience::default);
        stop
    }

    /// What a solve can reuse: the current plan's instance and route when
    /// only the weights changed since (an edit recompiles).
    fn reuse(&self) -> Option<Reuse> {
        let p = self.planner.plan.as_ref()?;
        (p.trip != self.doc.trip && same_but_weights(&p.trip, &self.doc.trip)).then(|| Reuse {
            inst: Arc::clone(&p.inst),
            warm: p.solution.route.clone(),
        })
    }

    /// Asks the worker for a plan of the trip as it is now.
    pub(super) fn solve(&mut self) {
        let errors = self.error_count();
        if errors > 0 {
            self.warn(format!(
                "{errors} problem(s) in the trip (marked ! in the trip pane): fix them first"
            ));
            return;
        }
        if self.doc.trip.events.is_empty() {
            self.warn("nothing to plan yet: add events with a");
            return;
        }
        let request = Request {
            trip: self.doc.trip.clone(),
            solver: self.solver_name().to_string(),
            stop: self.stop_rule(),
            seed: self.opts.seed,
            reuse: self.reuse(),
        };
        let Some(worker) = self.planner.worker.as_mut() else {
            self.warn("the solver thread is not running");
            return;
        };
        let trip = request.trip.clone();
        let job = worker.submit(request);
        if let Some(p) = self.planner.plan.as_mut() {
            p.live = false;
        }
        self.planner.run = RunState::Running { job };
        self.planner.live = Live {
            trip: Some(trip),
            ..Live::default()
        };
        self.planner.readout = Readout {
            solver: self.solver_name().to_string(),
            ..Readout::default()
        };
    }

    /// Stops the running solve; its best plan still arrives.
    pub(super) fn stop(&mut self) {
        match (self.busy(), self.worker()) {
            (true, Some(w)) => {
                w.cancel();
                self.say("stopping…");
            }
            _ => self.say("the solver is not running"),
        }
    }

    /// A worker message: progress and results of the job we wait for.
    pub(super) fn on_worker(&mut self, update: Update) {
        let RunState::Running { job: current } = self.planner.run else {
            return;
        };
        match update {
            Update::Compiled { job, inst } if job == current => self.planner.live.inst = Some(inst),
            Update::Progress { job, event } if job == current => self.on_progress(event),
            Update::Done { job, outcome } if job == current => {
                self.planner.live = Live::default();
                self.on_done(outcome)
            }
            _ => {}
        }
    }

    fn on_progress(&mut self, event: ProgressEvent) {
        let mask = self.opts.mask_timings;
        let r = &mut self.planner.readout;
        match event {
            ProgressEvent::Started { solver } => r.solver = solver,
            ProgressEvent::Phase { name } => r.phase = name,
            ProgressEvent::Iteration {
                iteration,
                best,
                elapsed_s,
                estimate,
            } => {
                r.iteration = iteration;
                r.elapsed_s = elapsed_s;
                r.estimate = estimate;
                if r.best.is_none() {
                    r.best = Some(best);
                }
            }
            ProgressEvent::NewBest {
                iteration,
                objective,
                feasible,
                elapsed_s,
                route,
            } => {
                r.iteration = r.iteration.max(iteration);
                r.elapsed_s = elapsed_s;
                r.best = Some(objective);
                r.feasible = feasible;
                if r.history.len() < HISTORY {
                    r.history
                        .push((if mask { iteration as f64 } else { elapsed_s }, objective));
                }
                if let Some(route) = route {
                    self.planner.live.pending = Some(route);
                    self.flush_live(false);
                }
            }
            ProgressEvent::Bound { bound, .. } => r.bound = Some(bound),
            ProgressEvent::Finished => r.estimate = 1.0,
        }
    }

    fn on_done(&mut self, outcome: Outcome) {
        match outcome {
            Outcome::Solved(s) => {
                let f = s.report.cost.objective;
                let feasible = s.report.violations.is_empty();
                let key = trip_key(&s.trip);
                let best = match self.planner.best_known.iter_mut().find(|(k, _)| *k == key) {
                    Some((_, b)) => {
                        if feasible && f < *b {
                            *b = f;
                        }
                        *b
                    }
                    None => {
                        if feasible {
                            self.planner.best_known.push((key, f));
                        }
                        f
                    }
                };
                let r = &mut self.planner.readout;
                r.solver = s.solution.solver.clone();
                r.iteration = s.solution.iterations;
                r.elapsed_s = s.wall_s;
                r.best = Some(f);
                r.feasible = feasible;
                r.bound = s.solution.bound.or(r.bound);
                r.optimal = s.solution.optimal;
                r.estimate = 1.0;
                r.quality = (feasible && f > 0.0)
                    .then(|| (best / f).min(1.0))
                    .or(feasible.then_some(1.0));
                if r.history.len() < HISTORY {
                    r.history.push((
                        if self.opts.mask_timings {
                            r.iteration as f64
                        } else {
                            s.wall_s
                        },
                        f,
                    ));
                }
                self.planner.run = if s.cancelled {
                    RunState::Stopped
                } else {
                    RunState::Done
                };
                let note = if feasible {
                    format!("planned: f = {f:.4}")
                } else {
                    format!(
                        "the best plan breaks {} constraint(s): see Results",
                        s.report.violations.len()
                    )
                };
                self.planner.plan = Some(s);
                if feasible {
                    self.say(note)
                } else {
                    self.warn(note)
                }
            }
            Outcome::Failed(msg) => {
                self.warn(msg.clone());
                self.planner.run = RunState::Failed(msg);
            }
            Outcome::Cancelled => self.planner.run = RunState::Idle,
        }
    }

    /// True when the plan shown was made for another version of the trip.
    pub fn plan_is_stale(&self) -> bool {
        self.planner
            .plan
            .as_ref()
            .is_some_and(|p| p.trip != self.doc.trip)
    }
}
