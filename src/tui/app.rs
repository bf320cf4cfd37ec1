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
pub use parts::{
    Document, Options, Overlay, Planner, PrefsPane, ResultsPane, SolverPane, Status, TripPane, Ui,
};
pub use plan::{BUDGETS_S, Readout, RunState};
pub use recover::RecoveryOffer;

use super::action::{Action, Pane, ResultsView};
use super::dirs::Dirs;
use super::keymap::{Context, Keymap};
use super::worker::{Lookup, Worker};
use crate::model::Trip;
use crate::model::validate::{Severity, validate};

/// How many trip versions undo keeps.
const UNDO_DEPTH: usize = 100;

/// The whole planner: three owned parts — the [`Document`] (the trip and
/// what belongs to it), the [`Planner`] (solving and its results) and the
/// [`Ui`] (what is on screen) — and the services every part reads.
pub struct App {
    /// The trip being edited, its undo, issues and recovery file.
    pub doc: Document,
    /// The solver worker, the run, the plan.
    pub planner: Planner,
    /// Focus, panes, overlays, status.
    pub ui: Ui,
    /// The key table.
    pub keymap: Keymap,
    /// The config and data folders (`None` when the platform has none).
    pub dirs: Option<Dirs>,
    /// Recent files, most recent first.
    pub recent: Vec<PathBuf>,
    /// The sample trips.
    pub samples: Vec<PathBuf>,
    /// Fixed settings.
    pub opts: Options,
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
            doc: Document {
                saved: trip.clone(),
                issues: Vec::new(),
                trip,
                path: None,
                undo: Vec::new(),
                recovery,
            },
            planner: Planner {
                worker,
                run: RunState::Idle,
                readout: Readout::default(),
                live: Live::default(),
                plan: None,
                best_known: Vec::new(),
            },
            ui: Ui {
                focus: Pane::Trip,
                trip_pane: TripPane::default(),
                prefs: PrefsPane::default(),
                solver: SolverPane {
                    choice: plan::default_solver(),
                    budget: plan::DEFAULT_BUDGET,
                    early_stop: true,
                },
                results: ResultsPane {
                    view: ResultsView::Timeline,
                    scroll: 0,
                },
                overlay: None,
                queued: Vec::new(),
                status,
                size: (80, 24),
                quit: false,
            },
            keymap,
            dirs,
            recent,
            samples: super::dirs::sample_trips(),
            opts,
        };
        app.revalidate();
        app
    }

    /// True when the trip differs from its file.
    pub fn dirty(&self) -> bool {
        self.doc.trip != self.doc.saved
    }

    /// True while a solve of ours is queued or running.
    pub fn busy(&self) -> bool {
        matches!(self.planner.run, RunState::Running { .. })
    }

    /// The worker, for the event loop to drain.
    pub fn worker(&self) -> Option<&Worker> {
        self.planner.worker.as_ref()
    }

    /// The keymap contexts that apply now, most specific first.
    pub fn contexts(&self) -> Vec<Context> {
        match &self.ui.overlay {
            Some(Overlay::Help { .. }) => vec![Context::Help],
            Some(Overlay::Form(_)) => vec![Context::Form],
            Some(Overlay::Picker(_)) => vec![Context::Picker],
            Some(Overlay::ConfirmQuit) => vec![Context::Confirm],
            Some(Overlay::Message { .. }) => vec![Context::Message],
            Some(Overlay::Recovery(_)) => vec![Context::Recovery],
            None => vec![pane_context(self.ui.focus), Context::Global],
        }
    }

    /// The number of errors (not warnings) the validator found.
    pub fn error_count(&self) -> usize {
        self.doc
            .issues
            .iter()
            .filter(|i| i.severity == Severity::Error)
            .count()
    }

    /// Applies one action: the only place where state changes. After an
    /// action that may have changed the trip, the recovery file follows it
    /// (written by a thread of its own: `recover::write`).
    pub fn update(&mut self, action: Action) {
        let may_edit = !matches!(
            action,
            Action::Worker(_) | Action::Resize(..) | Action::Tick
        );
        self.apply(action);
        if may_edit {
            self.sync_recovery();
        }
        self.collect_recovery();
        if self.ui.quit {
            // Nothing the recovery writer was asked to do is left undone.
            self.flush_recovery();
        }
    }

    fn apply(&mut self, action: Action) {
        match action {
            Action::Worker(u) => return self.on_worker(*u),
            Action::Tick => return self.flush_live(false),
            Action::Resize(w, h) => {
                self.ui.size = (w, h);
                return;
            }
            Action::Click { .. } | Action::ScrollUp { .. } | Action::ScrollDown { .. } => {
                return self.on_mouse(&action);
            }
            _ => {}
        }
        match self.ui.overlay.take() {
            Some(overlay) => {
                self.on_overlay(overlay, action);
                if self.ui.overlay.is_none() && !self.ui.queued.is_empty() {
                    self.ui.overlay = Some(self.ui.queued.remove(0));
                }
            }
            None => {
                self.ui.status = None;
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
            Action::Help => self.ui.overlay = Some(Overlay::Help { scroll: 0 }),
            Action::FocusNext | Action::FocusPrev => {
                let i = Pane::ALL
                    .iter()
                    .position(|p| *p == self.ui.focus)
                    .unwrap_or(0);
                let step = if *action == Action::FocusNext {
                    1
                } else {
                    Pane::ALL.len() - 1
                };
                self.ui.focus = Pane::ALL[(i + step) % Pane::ALL.len()];
            }
            Action::Focus(p) => self.ui.focus = *p,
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
        match self.ui.focus {
            Pane::Trip => self.on_trip(action),
            Pane::Prefs => self.on_prefs(action),
            Pane::Solver => self.on_solver(action),
            Pane::Results => self.on_results(action),
        }
    }

    /// Replaces the trip, keeping the old one for undo.
    fn set_trip(&mut self, trip: Trip) {
        if trip == self.doc.trip {
            return;
        }
        let old = std::mem::replace(&mut self.doc.trip, trip);
        self.doc.undo.push(old);
        if self.doc.undo.len() > UNDO_DEPTH {
            self.doc.undo.remove(0);
        }
        self.revalidate();
    }

    /// Brings back the trip before the last change.
    fn undo(&mut self) {
        match self.doc.undo.pop() {
            Some(t) => {
                self.doc.trip = t;
                self.revalidate();
                self.say("undone");
            }
            None => self.say("nothing to undo"),
        }
    }

    /// Runs the validator and keeps the selection in range.
    fn revalidate(&mut self) {
        self.doc.issues = validate(&self.doc.trip);
        let n = self.doc.trip.events.len();
        self.ui.trip_pane.selected = self.ui.trip_pane.selected.min(n.saturating_sub(1));
    }

    /// Shows an overlay now, or after the open one closes.
    pub(crate) fn show(&mut self, overlay: Overlay) {
        if self.ui.overlay.is_some() {
            self.ui.queued.push(overlay);
        } else {
            self.ui.overlay = Some(overlay);
        }
    }

    /// A status message.
    fn say(&mut self, text: impl Into<String>) {
        self.ui.status = Some(Status {
            text: text.into(),
            error: false,
        });
    }

    /// An error in the status line.
    fn warn(&mut self, text: impl Into<String>) {
        self.ui.status = Some(Status {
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
