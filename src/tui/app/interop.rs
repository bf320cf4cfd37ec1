//! Calendar and map interop in the planner (issue 8's in-app parts): import
//! an iCalendar file into the current trip, export the current plan as
//! iCalendar or GeoJSON. The rules are `crate::interop`'s (docs/interop.md);
//! this module only asks for the file and tells what happened.

use std::path::{Path, PathBuf};

use super::{App, Overlay, PickerPurpose};
use crate::eval::{PlanMeta, to_plan};
use crate::interop::{self, ImportOptions, Imported};
use crate::io::plan::PlanJson;
use crate::tui::recovery::write_atomic;

/// Calendar files listed at most in the import dialog.
const MAX_LISTED: usize = 20;

impl App {
    /// The `.ics` files next to the trip and in the working (or base) folder, by name.
    pub(super) fn calendar_files(&self) -> Vec<PathBuf> {
        let mut dirs: Vec<PathBuf> = Vec::new();
        if let Some(dir) = self.doc.path.as_ref().and_then(|p| p.parent()) {
            dirs.push(if dir.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                dir.to_path_buf()
            });
        }
        dirs.push(self.opts.base_dir.clone().unwrap_or_else(|| ".".into()));
        let mut found: Vec<PathBuf> = Vec::new();
        for dir in dirs {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut here: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ics")))
                .filter(|p| !found.contains(p))
                .collect();
            here.sort();
            found.extend(here);
        }
        found.truncate(MAX_LISTED);
        found
    }

    /// Reads `path` and merges its events into the trip (undo takes them
    /// out again); the outcome, or why not, in a message box.
    pub(super) fn import_calendar(&mut self, path: &Path) {
        let fail = |app: &mut App, lines: Vec<String>| {
            app.show(Overlay::message(
                format!("Cannot import {}", path.display()),
                lines,
            ));
        };
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => return fail(self, vec![format!("cannot read {}: {e}", path.display())]),
        };
        let opts = ImportOptions {
            tz: self.opts.tz,
            ..ImportOptions::default()
        };
        match interop::import_ics(&text, Some(&self.doc.trip), &opts) {
            Ok(imp) => {
                let lines = import_report(&imp, path, &self.doc.trip.start.place);
                let n = imp.added.len();
                let unplaced = imp.unplaced.len();
                self.set_trip(imp.trip);
                let name = path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                );
                self.show(Overlay::message(format!("Imported {name}"), lines));
                if unplaced > 0 {
                    self.warn(format!(
                        "imported {n} event(s) from {}; {unplaced} have no place yet",
                        path.display()
                    ));
                } else {
                    self.say(format!("imported {n} event(s) from {}", path.display()));
                }
            }
            Err(e) => fail(self, e.to_string().lines().map(str::to_string).collect()),
        }
    }

    /// Opens the export dialog, when there is a plan to export.
    pub(super) fn start_export(&mut self, purpose: PickerPurpose) {
        if self.planner.plan.is_none() {
            self.warn("no plan to export yet: press s to plan the trip first");
            return;
        }
        self.open_picker(purpose);
    }

    /// Where an export goes by default: next to the trip file, named like it.
    pub(super) fn export_default(&self, ext: &str) -> PathBuf {
        match &self.doc.path {
            Some(p) => p.with_extension(ext),
            None => self.default_path(ext),
        }
    }

    /// The current plan as the plan JSON (DESIGN §7), with the trip it was
    /// made for: the pipeline's, diagnostics included; a live plan's is made here.
    pub(super) fn plan_json(&self) -> Option<(&crate::model::Trip, PlanJson)> {
        let s = self.planner.plan.as_ref()?;
        if let Some(plan) = &s.plan {
            return Some((&s.trip, plan.clone()));
        }
        let meta = PlanMeta {
            solver: s.solution.solver.clone(),
            optimal: s.solution.optimal,
            bound: s.solution.bound,
            seed: self.opts.seed,
            iterations: s.solution.iterations,
            wall_s: s.wall_s,
        };
        Some((&s.trip, to_plan(&s.inst, &s.solution.route, &meta)))
    }

    /// Writes the plan to `path` as iCalendar or GeoJSON; the status line
    /// names the file. An error is for the dialog to show.
    pub(super) fn export_plan(
        &mut self,
        purpose: PickerPurpose,
        path: &Path,
    ) -> Result<(), String> {
        let (trip, plan) = self
            .plan_json()
            .ok_or("no plan to export yet: press s to plan the trip first")?;
        interop::check_plan(trip, &plan)
            .map_err(|e| format!("the plan does not fit its trip: {e}"))?;
        let (text, what) = match purpose {
            PickerPurpose::ExportIcs => {
                let text = interop::export_ics_with(trip, &plan, None);
                let n = text.matches("BEGIN:VEVENT").count();
                (text, format!("calendar, {n} entries"))
            }
            PickerPurpose::ExportGeojson => {
                let value = interop::export_geojson(trip, &plan);
                let n = value["features"].as_array().map_or(0, Vec::len);
                let text = serde_json::to_string_pretty(&value)
                    .map_err(|e| format!("cannot write the GeoJSON: {e}"))?;
                (format!("{text}\n"), format!("GeoJSON, {n} features"))
            }
            PickerPurpose::ExportPlan => {
                let text = serde_json::to_string_pretty(&plan)
                    .map_err(|e| format!("cannot write the plan JSON: {e}"))?;
                let n = plan.stops.len();
                (format!("{text}\n"), format!("plan JSON, {n} stops"))
            }
            _ => return Err("not an export".into()),
        };
        let stale = self.plan_is_stale();
        let feasible = plan.status != "infeasible";
        let existed = path.exists();
        write_atomic(path, &text, true)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let mut msg = format!("wrote {} ({what}", path.display());
        msg.push_str(if existed {
            "; the old one is kept as .bak)"
        } else {
            ")"
        });
        if stale {
            msg.push_str("; note: the plan is for an earlier version of the trip (s re-plans)");
        }
        if !feasible {
            msg.push_str("; note: the plan breaks constraints");
        }
        if stale || !feasible {
            self.warn(msg);
        } else {
            self.say(msg);
        }
        Ok(())
    }
}

/// What an import did and what the user must do, as message lines: nothing
/// the calendar had is left unmentioned.
fn import_report(imp: &Imported, path: &Path, home: &str) -> Vec<String> {
    let mut lines = vec![format!("From {}:", path.display())];
    lines.push(format!(
        "{} event(s) added ({} replacing events of the same id), {} night(s); window {} – {}.",
        imp.added.len(),
        imp.replaced.len(),
        imp.nights.len(),
        imp.window.0.format("%a %d %b %H:%M"),
        imp.window.1.format("%a %d %b %H:%M"),
    ));
    if !imp.unplaced.is_empty() {
        lines.push(format!(
            "{} event(s) have no GEO and no LOCATION naming a place: they are at \"{home}\" for now. Place each one (select it, e, and set where):",
            imp.unplaced.len()
        ));
        for u in &imp.unplaced {
            let loc = u
                .location
                .as_deref()
                .map_or(String::new(), |l| format!(" — LOCATION \"{l}\""));
            lines.push(format!("  • {} \"{}\"{loc}", u.id, u.name));
        }
    }
    if !imp.skipped.is_empty() {
        lines.push(format!("Not imported ({}):", imp.skipped.len()));
        for s in &imp.skipped {
            lines.push(format!("  • {}: {}", s.what, s.reason));
        }
    }
    for n in &imp.notes {
        lines.push(format!("Note: {n}"));
    }
    for i in &imp.issues {
        let level = if i.is_error() { "Error" } else { "Warning" };
        lines.push(format!("{level}: {} {}: {}", i.code, i.field, i.message));
    }
    lines.push("u undoes the import; Ctrl-S saves the trip.".into());
    lines
}
