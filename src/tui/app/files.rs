//! Files: a new trip, open (recent files and samples), save, save as, the
//! file dialog (also for calendar import and plan export, see [`super::interop`])
//! and the "unsaved changes" dialog on quit.

use std::path::{Path, PathBuf};

use chrono::NaiveDate;

use super::{App, Overlay, RunState};
use crate::io;
use crate::model::{Coord, FORMAT, Place, Preferences, Start, Trip, Vehicle};
use crate::tui::action::{Action, Pane};
use crate::tui::dirs::file_name_for;
use crate::tui::forms::Input;

/// What the file dialog is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PickerPurpose {
    /// Open a trip: recent files and samples.
    Open,
    /// Open a sample trip.
    Sample,
    /// Save under a new name; then quit when asked from the quit dialog.
    SaveAs {
        /// Quit after saving.
        then_quit: bool,
    },
    /// Import an iCalendar file into the trip.
    ImportIcs,
    /// Export the plan as iCalendar.
    ExportIcs,
    /// Export the plan as GeoJSON.
    ExportGeojson,
    /// Export the plan as the plan JSON.
    ExportPlan,
}

impl PickerPurpose {
    /// True when the dialog writes the file typed (it then has a default path, no list).
    pub fn writes(self) -> bool {
        matches!(
            self,
            PickerPurpose::SaveAs { .. }
                | PickerPurpose::ExportIcs
                | PickerPurpose::ExportGeojson
                | PickerPurpose::ExportPlan
        )
    }
}

/// The open / save-as dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct Picker {
    /// What it is for.
    pub purpose: PickerPurpose,
    /// The path typed.
    pub input: Input,
    /// Files to choose from (opening and importing).
    pub entries: Vec<PathBuf>,
    /// The chosen entry.
    pub selected: usize,
    /// Why the last attempt failed.
    pub error: Option<String>,
}

/// A new trip: a car, a home in Regensburg (edit it with `p`), leaving at
/// 08:00 on `today`, no events yet.
pub fn new_trip(today: NaiveDate) -> Trip {
    Trip {
        format: FORMAT,
        name: "New trip".into(),
        vehicle: Vehicle {
            range_km: 180.0,
            max_range_km: 400.0,
            reserve_km: 25.0,
            consumption_kwh_per_100km: 17.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: 1.0,
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences::default(),
        places: vec![Place {
            id: "home".into(),
            name: "Home".into(),
            coord: Coord {
                lat: 49.0134,
                lon: 12.1016,
            },
            charger: None,
        }],
        start: Start {
            place: "home".into(),
            at: today.and_hms_opt(8, 0, 0).unwrap_or_default(),
        },
        end: None,
        events: Vec::new(),
        stations: Vec::new(),
        travel: None,
    }
}

impl App {
    /// Opens a trip file; problems go to a message box and the current trip
    /// stays. A recovery file of the trip newer than it is offered.
    pub fn open(&mut self, path: &Path) -> bool {
        match io::load(path) {
            Ok(loaded) => {
                self.replace_trip(loaded.trip, Some(path.to_path_buf()));
                let n = loaded.warnings.len();
                self.remember(path);
                self.say(format!("opened {}", path.display()));
                self.check_recovery();
                if n > 0 {
                    let lines = loaded.warnings.iter().map(ToString::to_string).collect();
                    self.show(Overlay::message(format!("{n} warning(s)"), lines));
                }
                true
            }
            Err(e) => {
                let lines: Vec<String> = e.problems().iter().map(ToString::to_string).collect();
                if let Some(trip) = Self::readable_despite(&e, path) {
                    // Only the trip's rules are broken: open it to be fixed,
                    // with its problems in front (solving waits for them).
                    self.replace_trip(trip, Some(path.to_path_buf()));
                    self.remember(path);
                    self.say(format!(
                        "opened {} with {} problem(s) to fix",
                        path.display(),
                        lines.len()
                    ));
                    self.check_recovery();
                    self.show(Overlay::message(
                        format!("{} problem(s) in {}", lines.len(), path.display()),
                        lines,
                    ));
                    return true;
                }
                let mut lines = lines;
                if lines.is_empty() {
                    lines.push(e.to_string());
                }
                self.show(Overlay::message(
                    format!("Cannot open {}", path.display()),
                    lines,
                ));
                false
            }
        }
    }

    /// The trip of a file that failed only the semantic checks (a trip saved
    /// while it still had problems, say after a calendar import), read
    /// without them; `None` when the file cannot be read as a trip at all.
    fn readable_despite(e: &io::LoadError, path: &Path) -> Option<Trip> {
        if !matches!(e, io::LoadError::Invalid(_)) {
            return None;
        }
        let text = std::fs::read_to_string(path).ok()?;
        io::parse_unchecked(&text, &path.display().to_string()).ok()
    }

    /// Starts a new trip to be saved at `path` (a file that does not exist yet).
    pub fn new_trip_at(&mut self, path: &Path) {
        self.replace_trip(new_trip(self.opts.today), Some(path.to_path_buf()));
        self.say(format!("new trip: Ctrl-S saves it to {}", path.display()));
        self.check_recovery();
    }

    /// Starts over with a new trip.
    pub(super) fn new_trip(&mut self) {
        self.replace_trip(new_trip(self.opts.today), None);
        self.say("new trip: t for name and start, p for places, a to add events");
        self.check_recovery();
    }

    /// Makes `trip` the current one, as it is on disk. Unsaved edits of the
    /// trip before stay in its recovery file.
    fn replace_trip(&mut self, trip: Trip, path: Option<PathBuf>) {
        self.leave_recovery();
        if let Some(w) = self.worker() {
            w.cancel();
        }
        self.doc.saved = trip.clone();
        self.doc.trip = trip;
        self.doc.path = path;
        self.doc.undo.clear();
        self.planner.plan = None;
        self.planner.run = RunState::Idle;
        self.planner.readout = Default::default();
        self.ui.trip_pane.selected = 0;
        self.ui.results.scroll = 0;
        self.ui.focus = Pane::Trip;
        self.revalidate();
    }

    /// Adds a file to the recent list (a failure only shows in the status line).
    fn remember(&mut self, path: &Path) {
        if let Some(dirs) = self.dirs.clone()
            && let Err(e) = dirs.push_recent(&mut self.recent, path)
        {
            self.warn(format!("cannot update the recent files: {e}"));
        }
    }

    /// Saves to the trip's file, or asks for one.
    pub(super) fn save(&mut self, then_quit: bool) {
        match self.doc.path.clone() {
            Some(p) => {
                if self.save_to(&p) && then_quit {
                    self.ui.quit = true;
                }
            }
            None => self.open_picker(PickerPurpose::SaveAs { then_quit }),
        }
    }

    /// Saves to `path`; true on success.
    pub(super) fn save_to(&mut self, path: &Path) -> bool {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty())
            && let Err(e) = std::fs::create_dir_all(dir)
        {
            self.warn(format!("cannot create {}: {e}", dir.display()));
            return false;
        }
        match io::save(&self.doc.trip, path) {
            Ok(()) => {
                self.doc.saved = self.doc.trip.clone();
                self.doc.path = Some(path.to_path_buf());
                self.remember(path);
                self.say(format!("saved {}", path.display()));
                true
            }
            Err(e) => {
                self.warn(e.to_string());
                false
            }
        }
    }

    /// Opens the file dialog.
    pub(super) fn open_picker(&mut self, purpose: PickerPurpose) {
        let (input, entries) = match purpose {
            PickerPurpose::Open => {
                let mut entries: Vec<PathBuf> =
                    self.recent.iter().filter(|p| p.exists()).cloned().collect();
                let samples: Vec<PathBuf> = self
                    .samples
                    .iter()
                    .filter(|s| !entries.contains(s))
                    .cloned()
                    .collect();
                entries.extend(samples);
                (Input::default(), entries)
            }
            PickerPurpose::Sample => (Input::default(), self.samples.clone()),
            PickerPurpose::SaveAs { .. } => {
                let default = self
                    .doc
                    .path
                    .clone()
                    .unwrap_or_else(|| self.default_path("toml"));
                (Input::new(default.display().to_string()), Vec::new())
            }
            PickerPurpose::ImportIcs => (Input::default(), self.calendar_files()),
            PickerPurpose::ExportIcs => {
                let p = self.export_default("ics");
                (Input::new(p.display().to_string()), Vec::new())
            }
            PickerPurpose::ExportGeojson => {
                let p = self.export_default("geojson");
                (Input::new(p.display().to_string()), Vec::new())
            }
            PickerPurpose::ExportPlan => {
                let p = self.export_default("plan.json");
                (Input::new(p.display().to_string()), Vec::new())
            }
        };
        self.ui.overlay = Some(Overlay::Picker(Picker {
            purpose,
            input,
            entries,
            selected: 0,
            error: None,
        }));
    }

    /// Where a new trip's file goes: `<data>/trips/<trip-name>.<ext>`.
    pub(super) fn default_path(&self, ext: &str) -> PathBuf {
        let name = file_name_for(&self.doc.trip.name);
        let name = Path::new(&name).with_extension(ext);
        self.dirs
            .as_ref()
            .map_or_else(|| name.clone(), |d| d.trips_dir().join(&name))
    }

    /// A typed path, relative to the base folder when one is set.
    pub(super) fn resolve(&self, typed: &str) -> PathBuf {
        let p = PathBuf::from(typed.trim());
        match &self.opts.base_dir {
            Some(base) if p.is_relative() => base.join(p),
            _ => p,
        }
    }

    /// File dialog actions.
    pub(super) fn on_picker(&mut self, mut p: Picker, action: Action) {
        match action {
            Action::Back => return,
            Action::Up => p.selected = p.selected.saturating_sub(1),
            Action::Down => p.selected = (p.selected + 1).min(p.entries.len().saturating_sub(1)),
            Action::Submit => {
                let typed = p.input.value().trim().to_string();
                let target = if typed.is_empty() {
                    p.entries.get(p.selected).cloned()
                } else {
                    Some(self.resolve(&typed))
                };
                let Some(target) = target else {
                    p.error = Some("type a path".into());
                    self.ui.overlay = Some(Overlay::Picker(p));
                    return;
                };
                match p.purpose {
                    PickerPurpose::Open | PickerPurpose::Sample => {
                        // On failure the message box about the problems replaces the dialog.
                        self.open(&target);
                        return;
                    }
                    PickerPurpose::SaveAs { then_quit } => {
                        if self.save_to(&target) {
                            self.ui.quit = then_quit;
                            return;
                        }
                        p.error = self.ui.status.as_ref().map(|s| s.text.clone());
                    }
                    PickerPurpose::ImportIcs => {
                        // Success and failure both end in a message box.
                        self.import_calendar(&target);
                        return;
                    }
                    PickerPurpose::ExportIcs
                    | PickerPurpose::ExportGeojson
                    | PickerPurpose::ExportPlan => match self.export_plan(p.purpose, &target) {
                        Ok(()) => return,
                        Err(e) => p.error = Some(e),
                    },
                }
            }
            other => {
                if p.input.edit(&other) {
                    p.error = None;
                }
            }
        }
        self.ui.overlay = Some(Overlay::Picker(p));
    }

    /// Quit, or ask first when there are unsaved changes.
    pub(super) fn request_quit(&mut self) {
        if self.dirty() {
            self.ui.overlay = Some(Overlay::ConfirmQuit);
        } else {
            self.finish();
        }
    }

    /// Stops the worker and quits; edits not saved by now are discarded, so
    /// their recovery file goes too.
    fn finish(&mut self) {
        if let Some(w) = self.worker() {
            w.cancel();
        }
        self.discard_recovery();
        self.ui.quit = true;
    }

    /// The quit dialog: save and quit, discard, or go back.
    pub(super) fn on_confirm(&mut self, action: Action) {
        match action {
            Action::SaveAndQuit => self.save(true),
            Action::DiscardAndQuit => self.finish(),
            Action::Back => {}
            _ => self.ui.overlay = Some(Overlay::ConfirmQuit),
        }
    }
}
