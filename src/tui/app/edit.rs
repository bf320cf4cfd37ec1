//! Editing the trip: selection, add / edit / delete / duplicate / reorder,
//! and the forms (which re-check with the validator as the user types).

use super::{App, Overlay};
use crate::model::validate::validate;
use crate::tui::action::Action;
use crate::tui::forms::parse::{slug, unique_id};
use crate::tui::forms::{Form, FormEvent, FormKind, event, settings};

/// Rows moved by page up / page down.
const PAGE: usize = 10;

impl App {
    /// Trip pane actions.
    pub(super) fn on_trip(&mut self, action: &Action) {
        let n = self.doc.trip.events.len();
        let sel = self.ui.trip_pane.selected;
        match action {
            Action::Up => self.ui.trip_pane.selected = sel.saturating_sub(1),
            Action::Down => self.ui.trip_pane.selected = (sel + 1).min(n.saturating_sub(1)),
            Action::PageUp => self.ui.trip_pane.selected = sel.saturating_sub(PAGE),
            Action::PageDown => self.ui.trip_pane.selected = (sel + PAGE).min(n.saturating_sub(1)),
            Action::First => self.ui.trip_pane.selected = 0,
            Action::Last => self.ui.trip_pane.selected = n.saturating_sub(1),
            Action::AddEvent => {
                let at = if n == 0 { 0 } else { sel + 1 };
                self.open_form(event::form(&self.doc.trip, None, at, "fixed"));
            }
            Action::EditEvent if n > 0 => {
                self.open_form(event::form(&self.doc.trip, Some(sel), sel, "fixed"))
            }
            Action::EditEvent => self.say("no events yet: press a to add one"),
            Action::DeleteEvent if n > 0 => {
                let mut t = self.doc.trip.clone();
                let gone = t.events.remove(sel);
                self.set_trip(t);
                self.say(format!("deleted {} (u undoes)", gone.name));
            }
            Action::DuplicateEvent if n > 0 => {
                let mut t = self.doc.trip.clone();
                let mut copy = t.events[sel].clone();
                let base = format!("{}-copy", slug(&copy.id));
                copy.id = unique_id(&base, |id| t.events.iter().any(|e| e.id == id));
                copy.name = format!("{} (copy)", copy.name);
                t.events.insert(sel + 1, copy);
                self.set_trip(t);
                self.ui.trip_pane.selected = sel + 1;
            }
            Action::MoveEventUp if sel > 0 && sel < n => {
                let mut t = self.doc.trip.clone();
                t.events.swap(sel - 1, sel);
                self.set_trip(t);
                self.ui.trip_pane.selected = sel - 1;
            }
            Action::MoveEventDown if sel + 1 < n => {
                let mut t = self.doc.trip.clone();
                t.events.swap(sel, sel + 1);
                self.set_trip(t);
                self.ui.trip_pane.selected = sel + 1;
            }
            Action::EditVehicle => self.open_form(settings::vehicle_form(&self.doc.trip)),
            Action::EditTrip => self.open_form(settings::trip_form(&self.doc.trip)),
            Action::EditPlaces => self.open_form(settings::places_form(&self.doc.trip)),
            Action::EditStations => self.open_form(settings::stations_form(&self.doc.trip)),
            _ => {}
        }
    }

    /// Opens a form, checked at once.
    fn open_form(&mut self, mut form: Form) {
        self.check_form(&mut form);
        self.ui.overlay = Some(Overlay::Form(form));
    }

    /// Parses the form and puts the validator's messages under its fields; the number of errors.
    pub(super) fn check_form(&self, form: &mut Form) -> usize {
        let built = form.build(&self.doc.trip);
        let issues = built.as_ref().map(validate).unwrap_or_default();
        form.show_issues(&built, &issues)
    }

    /// Form actions: edit, check, keep or cancel.
    pub(super) fn on_form(&mut self, mut form: Form, action: Action) {
        if let Some(keep) = self.form_osm(&mut form, &action) {
            if keep {
                self.ui.overlay = Some(Overlay::Form(form));
            }
            return;
        }
        match form.handle(&action) {
            FormEvent::Cancel => return,
            FormEvent::None => {}
            FormEvent::Changed => {
                self.check_form(&mut form);
            }
            FormEvent::Rebuilt => {
                if form.focused().is_some_and(|f| f.key == "kind") {
                    event::rekind(&mut form, &self.doc.trip);
                }
                form.armed = false;
                self.check_form(&mut form);
            }
            FormEvent::Submit => {
                let errors = self.check_form(&mut form);
                match form.build(&self.doc.trip) {
                    Ok(trip) if errors == 0 || form.armed => {
                        let kind = form.kind;
                        self.set_trip(trip);
                        if let FormKind::Event { index, insert_at } = kind {
                            self.ui.trip_pane.selected = index.unwrap_or(insert_at);
                        }
                        self.say(format!("{} kept", form.title.to_lowercase()));
                        return;
                    }
                    Ok(_) => {
                        form.armed = true;
                        form.notes.push(format!(
                            "{errors} problem(s) above: fix them, or press Enter again to keep the edit anyway"
                        ));
                    }
                    Err(_) => form
                        .notes
                        .push("some fields do not read: see the messages above".into()),
                }
            }
        }
        self.ui.overlay = Some(Overlay::Form(form));
    }
}
