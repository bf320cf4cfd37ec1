//! The parts of the planner's state: the [`Document`], the [`Planner`] and
//! the [`Ui`] the app owns, fixed options, the top-bar status, each pane's
//! state and the overlays.

use std::path::PathBuf;

use chrono::NaiveDate;

use super::files::Picker;
use super::live::Live;
use super::plan::{Readout, RunState};
use super::recover::{Recovery, RecoveryOffer};
use crate::model::Trip;
use crate::model::validate::Issue;
use crate::tui::action::{Pane, ResultsView};
use crate::tui::forms::Form;
use crate::tui::worker::{Solved, Worker};

/// The document: the trip being edited and what belongs to it.
pub struct Document {
    /// The trip being edited.
    pub trip: Trip,
    /// Its file, once opened or saved.
    pub path: Option<PathBuf>,
    /// The trip as last opened or saved (unsaved changes: `trip != saved`).
    pub(super) saved: Trip,
    /// Earlier versions of the trip, oldest first.
    pub(super) undo: Vec<Trip>,
    /// The validator's findings for `trip`.
    pub issues: Vec<Issue>,
    /// The recovery file of the unsaved edits.
    pub(super) recovery: Recovery,
}

/// Solving: the worker, what it is doing for us, and the results.
pub struct Planner {
    /// The solver thread (`None` when it could not start).
    pub(super) worker: Option<Worker>,
    /// What the worker is doing for us.
    pub run: RunState,
    /// The live readout.
    pub readout: Readout,
    /// The running job's instance and its newest best route, for live plans.
    pub live: Live,
    /// The latest plan.
    pub plan: Option<Box<Solved>>,
    /// Best objective seen per trip (by the text of the trip), for the quality readout.
    pub(super) best_known: Vec<(u64, f64)>,
}

/// What is on screen: focus, panes, overlays, the status line.
pub struct Ui {
    /// The focused pane.
    pub focus: Pane,
    /// Trip pane state.
    pub trip_pane: TripPane,
    /// Preferences pane state.
    pub prefs: PrefsPane,
    /// Solver pane state (the settings of the next solve).
    pub solver: SolverPane,
    /// Results pane state.
    pub results: ResultsPane,
    /// The open overlay.
    pub overlay: Option<Overlay>,
    /// Overlays waiting for the open one to close (e.g. a recovery offer and warnings at start).
    pub(super) queued: Vec<Overlay>,
    /// The top-bar message.
    pub status: Option<Status>,
    /// The terminal size.
    pub size: (u16, u16),
    /// Set when the app should exit.
    pub quit: bool,
}

/// Settings fixed for the app's lifetime.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Hide wall-clock timings (the headless replay, so screens compare as text).
    pub mask_timings: bool,
    /// The solver seed.
    pub seed: u64,
    /// Stop solvers by iterations instead of the time budget (deterministic).
    pub iterations: Option<u64>,
    /// "Today": the first day of a new trip.
    pub today: NaiveDate,
    /// Relative paths typed in the file dialogs resolve here (`None`: the working folder).
    pub base_dir: Option<PathBuf>,
    /// The local zone calendar times are converted to on import.
    pub tz: chrono_tz::Tz,
}

/// A line in the top bar.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Status {
    /// The text.
    pub text: String,
    /// Shown as an error.
    pub error: bool,
}

/// The trip pane's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TripPane {
    /// The selected event (file order).
    pub selected: usize,
}

/// The preferences pane's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PrefsPane {
    /// The selected slider (0 distance, 1 time, 2 charge).
    pub selected: usize,
}

/// The solver pane's state.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverPane {
    /// Index into `solve::registry::SOLVERS`.
    pub choice: usize,
    /// Index into [`BUDGETS_S`](super::BUDGETS_S).
    pub budget: usize,
    /// Stop when converged (else run the whole budget).
    pub early_stop: bool,
}

/// The results pane's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResultsPane {
    /// The view shown.
    pub view: ResultsView,
    /// First line shown (timeline and legs).
    pub scroll: usize,
}

/// A modal layer over the panes.
#[derive(Debug, Clone, PartialEq)]
pub enum Overlay {
    /// The key help.
    Help {
        /// First line shown.
        scroll: usize,
    },
    /// An open form.
    Form(Form),
    /// The open / save-as dialog.
    Picker(Picker),
    /// "Unsaved changes" on quit.
    ConfirmQuit,
    /// A message box.
    Message {
        /// Its title.
        title: String,
        /// Its lines.
        lines: Vec<String>,
        /// First line shown.
        scroll: usize,
    },
    /// "Restore unsaved edits?" at start, for a recovery file.
    Recovery(Box<RecoveryOffer>),
}

impl Overlay {
    /// A message box, scrolled to the top.
    pub fn message(title: impl Into<String>, lines: Vec<String>) -> Overlay {
        Overlay::Message {
            title: title.into(),
            lines,
            scroll: 0,
        }
    }
}
