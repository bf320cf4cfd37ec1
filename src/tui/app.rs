//! The planner's state and its one entry point for change, [`App::update`]
//! (STYLE habit 1: views draw from `&App`, only `update` changes it).
//!
//! The handlers live in submodules: [`edit`] (the trip and its forms),
//! [`files`] (open, save, the quit dialog), [`plan`] (sliders, solver,
//! worker messages), [`nav`] (overlays, results), [`mouse`], [`recover`]
//! (the recovery file of unsaved edits) and [`interop`] (calendar import,
//! calendar and GeoJSON export).

mod edit;
mod files;
mod interop;
mod live;
mod mouse;
mod nav;
mod osm;
mod parts;
mod plan;
mod recover;

use std::path::PathBuf;

pub use files::{Picker, PickerPurpose, new_trip};
pub use live::{LIVE_EVERY, Live};
pub use parts::{Options, Overlay, PrefsPane, ResultsPane, SolverPane, Status, TripPane};
pub use plan::{BUDGETS_S, Readout, RunState};
pub use recover::RecoveryOffer;

use super::action::{Action, Pane, ResultsView};
use super::dirs::Dirs;
use super::keymap::{Context, Keymap};
use super::worker::{Lookup, Solved, Worker};
use crate::model::Trip;
use crate::model::validate::{Issue, Severity, validate};

/// How many trip versions undo keeps.
const UNDO_DEPTH: usize = 100;

/// The whole planner.
pub struct App {
    /// The trip being edited.
    pub trip: Trip,
    /// Its file, once opened or saved.
    pub path: Option<PathBuf>,
    /// The trip as last opened or saved (unsaved changes: `trip != saved`).
    saved: Trip,
    undo: Vec<Trip>,
    /// The validator's findings for `trip`.
    pub issues: Vec<Issue>,
    /// The focused pane.
    pub focus: Pane,
    /// Trip pane state.
    pub trip_pane: TripPane,
    /// Preferences pane state.
    pub prefs: PrefsPane,
    /// Solver pane state.
    pub solver: SolverPane,
    /// Results pane state.
    pub results: ResultsPane,
    /// The latest plan.
    pub plan: Option<Box<Solved>>,
    /// Best objective seen per trip (by the text of the trip), for the quality readout.
    best_known: Vec<(u64, f64)>,
    /// The open overlay.
    pub overlay: Option<Overlay>,
    /// Overlays waiting for the open one to close (e.g. a recovery offer and warnings at start).
    queued: Vec<Overlay>,
    /// The top-bar message.
    pub status: Option<Status>,
    /// The key table.
    pub keymap: Keymap,
    /// The config and data folders (`None` when the platform has none).
    pub dirs: Option<Dirs>,
    /// Recent files, most recent first.
    pub recent: Vec<PathBuf>,
    /// The sample trips.
    pub samples: Vec<PathBuf>,
    worker: Option<Worker>,
    /// The terminal size.
    pub size: (u16, u16),
    /// Set when the app should exit.
    pub quit: bool,
    /// Fixed settings.
    pub opts: Options,
    /// The recovery file of the unsaved edits.
    recovery: recover::Recovery,
}

impl App {
    /// A planner on a new trip. A worker that cannot start is reported in the status line.
    pub fn new(opts: Options, keymap: Keymap, dirs: Option<Dirs>) -> App {
        App::with_solvers(opts, keymap, dirs, crate::solve::registry::by_name)
    }

    /// A planner whose worker finds its solvers with `lookup` (tests inject some).
    pub fn with_solvers(opts: Options, keymap: Keymap, dirs: Option<Dirs>, lookup: Lookup) -> App {
        let trip = new_trip(opts.today);
        let recent = dirs.as_ref().map(Dirs::load_recent).unwrap_or_default();
        let recovery = recover::Recovery::new(dirs.as_ref());
        let (worker, status) = match Worker::spawn_with(lookup) {
            Ok(w) => (Some(w), None),
            Err(e) => (
                None,
                Some(Status {
                    text: format!("cannot start the solver thread: {e}"),
                    error: true,
                }),
            ),
        };
        let mut app = App {
            saved: trip.clone(),
            issues: Vec::new(),
            trip,
            path: None,
            undo: Vec::new(),
            focus: Pane::Trip,
            trip_pane: TripPane::default(),
            prefs: PrefsPane::default(),
            solver: SolverPane {
                choice: plan::default_solver(),
                budget: plan::DEFAULT_BUDGET,
                early_stop: true,
                run: RunState::Idle,
                readout: Readout::default(),
                live: Live::default(),
            },
            results: ResultsPane {
                view: ResultsView::Timeline,
                scroll: 0,
            },
            plan: None,
            best_known: Vec::new(),
            overlay: None,
            queued: Vec::new(),
            status,
            keymap,
            dirs,
            recent,
            samples: super::dirs::sample_trips(),
            worker,
            size: (80, 24),
            quit: false,
            opts,
            recovery,
        };
        app.revalidate();
        app
    }

    /// True when the trip differs from its file.
    pub fn dirty(&self) -> bool {
        self.trip != self.saved
    }

    /// True while a solve of ours is queued or running.
    pub fn busy(&self) -> bool {
        matches!(self.solver.run, RunState::Running { .. })
    }

    /// The worker, for the event loop to drain.
    pub fn worker(&self) -> Option<&Worker> {
        self.worker.as_ref()
    }

    /// The keymap contexts that apply now, most specific first.
    pub fn contexts(&self) -> Vec<Context> {
        match &self.overlay {
            Some(Overlay::Help { .. }) => vec![Context::Help],
            Some(Overlay::Form(_)) => vec![Context::Form],
            Some(Overlay::Picker(_)) => vec![Context::Picker],
            Some(Overlay::ConfirmQuit) => vec![Context::Confirm],
            Some(Overlay::Message { .. }) => vec![Context::Message],
            Some(Overlay::Recovery(_)) => vec![Context::Recovery],
            None => vec![pane_context(self.focus), Context::Global],
        }
    }

    /// The number of errors (not warnings) the validator found.
    pub fn error_count(&self) -> usize {
        self.issues
            .iter()
            .filter(|i| i.severity == Severity::Error)
            .count()
    }

    /// Applies one action: the only place where state changes. After an
    /// action that may have changed the trip, the recovery file follows it.
    pub fn update(&mut self, action: Action) {
        let may_edit = !matches!(
            action,
            Action::Worker(_) | Action::Resize(..) | Action::Tick
        );
        self.apply(action);
        if may_edit {
            self.sync_recovery();
        }
    }

    fn apply(&mut self, action: Action) {
        match action {
            Action::Worker(u) => return self.on_worker(*u),
            Action::Tick => return self.flush_live(false),
            Action::Resize(w, h) => {
                self.size = (w, h);
                return;
            }
            Action::Click { .. } | Action::ScrollUp { .. } | Action::ScrollDown { .. } => {
                return self.on_mouse(&action);
            }
            _ => {}
        }
        match self.overlay.take() {
            Some(overlay) => {
                self.on_overlay(overlay, action);
                if self.overlay.is_none() && !self.queued.is_empty() {
                    self.overlay = Some(self.queued.remove(0));
                }
            }
            None => {
                self.status = None;
                if !self.on_global(&action) {
                    self.on_pane(&action);
                }
            }
        }
    }

    /// Global actions; false when the action is not one.
    fn on_global(&mut self, action: &Action) -> bool {
        match action {
            Action::Quit => self.request_quit(),
            Action::Help => self.overlay = Some(Overlay::Help { scroll: 0 }),
            Action::FocusNext | Action::FocusPrev => {
                let i = Pane::ALL.iter().position(|p| *p == self.focus).unwrap_or(0);
                let step = if *action == Action::FocusNext {
                    1
                } else {
                    Pane::ALL.len() - 1
                };
                self.focus = Pane::ALL[(i + step) % Pane::ALL.len()];
            }
            Action::Focus(p) => self.focus = *p,
            Action::Solve => self.solve(),
            Action::Stop => self.stop(),
            Action::Save => self.save(false),
            Action::SaveAs => self.open_picker(PickerPurpose::SaveAs { then_quit: false }),
            Action::Open => self.open_picker(PickerPurpose::Open),
            Action::OpenSample => self.open_picker(PickerPurpose::Sample),
            Action::NewTrip => self.new_trip(),
            Action::Undo => self.undo(),
            Action::ImportIcs => self.open_picker(PickerPurpose::ImportIcs),
            Action::ExportIcs => self.start_export(PickerPurpose::ExportIcs),
            Action::ExportGeojson => self.start_export(PickerPurpose::ExportGeojson),
            Action::Enrich => self.enrich(),
            Action::ExportPlan => self.start_export(PickerPurpose::ExportPlan),
            _ => return false,
        }
        true
    }

    /// Actions of the focused pane.
    fn on_pane(&mut self, action: &Action) {
        match self.focus {
            Pane::Trip => self.on_trip(action),
            Pane::Prefs => self.on_prefs(action),
            Pane::Solver => self.on_solver(action),
            Pane::Results => self.on_results(action),
        }
    }

    /// Replaces the trip, keeping the old one for undo.
    fn set_trip(&mut self, trip: Trip) {
        if trip == self.trip {
            return;
        }
        let old = std::mem::replace(&mut self.trip, trip);
        self.undo.push(old);
        if self.undo.len() > UNDO_DEPTH {
            self.undo.remove(0);
        }
        self.revalidate();
    }

    /// Brings back the trip before the last change.
    fn undo(&mut self) {
        match self.undo.pop() {
            Some(t) => {
                self.trip = t;
                self.revalidate();
                self.say("undone");
            }
            None => self.say("nothing to undo"),
        }
    }

    /// Runs the validator and keeps the selection in range.
    fn revalidate(&mut self) {
        self.issues = validate(&self.trip);
        let n = self.trip.events.len();
        self.trip_pane.selected = self.trip_pane.selected.min(n.saturating_sub(1));
    }

    /// Shows an overlay now, or after the open one closes.
    pub(crate) fn show(&mut self, overlay: Overlay) {
        if self.overlay.is_some() {
            self.queued.push(overlay);
        } else {
            self.overlay = Some(overlay);
        }
    }

    /// A status message.
    fn say(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: false,
        });
    }

    /// An error in the status line.
    fn warn(&mut self, text: impl Into<String>) {
        self.status = Some(Status {
            text: text.into(),
            error: true,
        });
    }
}

/// The keymap context of a pane.
pub fn pane_context(p: Pane) -> Context {
    match p {
        Pane::Trip => Context::Trip,
        Pane::Prefs => Context::Prefs,
        Pane::Solver => Context::Solver,
        Pane::Results => Context::Results,
    }
}

#[cfg(test)]
mod tests;
