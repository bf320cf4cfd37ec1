//! Forms: a small field editor ([`Input`]), fields and the [`Form`] that
//! holds them. What a form edits and how its text becomes trip data lives in
//! [`event`] (fixed, flexible, separator events) and [`settings`] (vehicle,
//! start and end, places, stations); [`parse`] reads and writes the values.
//!
//! A form never changes the trip itself: [`Form::build`] returns the trip as
//! it would be after the edit, or the fields that do not parse; the app runs
//! the validator on that trip and puts its messages under the fields
//! ([`Form::show_issues`]) while the user types.

pub mod event;
mod input;
pub mod parse;
pub mod places;
pub mod settings;

pub use input::Input;

use chrono::NaiveDate;

use super::action::Action;
use crate::model::Trip;
use crate::model::validate::{Issue, Severity};

/// One field of a form.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// What it edits: `start`, `vehicle.range_km`, `where.1`, `place.0`, ...
    pub key: String,
    /// The label shown.
    pub label: String,
    /// The text.
    pub input: Input,
    /// For a choice field: the values, cycled with ←/→.
    pub choices: Option<&'static [&'static str]>,
    /// What to type, shown while the field has the focus.
    pub hint: &'static str,
    /// A parse error or the validator's message for this field.
    pub error: Option<String>,
}

impl Field {
    /// A text field.
    pub fn text(
        key: impl Into<String>,
        label: impl Into<String>,
        value: impl Into<String>,
        hint: &'static str,
    ) -> Field {
        Field {
            key: key.into(),
            label: label.into(),
            input: Input::new(value),
            choices: None,
            hint,
            error: None,
        }
    }

    /// A choice field.
    pub fn choice(
        key: &str,
        label: &str,
        choices: &'static [&'static str],
        value: &str,
        hint: &'static str,
    ) -> Field {
        Field {
            choices: Some(choices),
            ..Field::text(key, label, value, hint)
        }
    }

    /// The field's list name and position, for `where.1` → `("where", 1)`.
    pub fn list_slot(&self) -> Option<(&str, usize)> {
        let (name, i) = self.key.split_once('.')?;
        Some((name, i.parse().ok()?))
    }
}

/// What a form edits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormKind {
    /// An event: `Some(i)` edits event i, `None` adds one at `insert_at`.
    Event {
        /// The event edited.
        index: Option<usize>,
        /// Where a new event goes in the file order.
        insert_at: usize,
    },
    /// The vehicle.
    Vehicle,
    /// Name, start, end and walking preferences.
    Trip,
    /// The named places.
    Places,
    /// The charging stations.
    Stations,
}

/// What an action did to a form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormEvent {
    /// Nothing that needs the app.
    None,
    /// A value changed: re-check.
    Changed,
    /// The kind of event changed: the fields were rebuilt.
    Rebuilt,
    /// The user wants to keep the edit.
    Submit,
    /// The user cancelled.
    Cancel,
}

/// An open form.
#[derive(Debug, Clone, PartialEq)]
pub struct Form {
    /// What it edits.
    pub kind: FormKind,
    /// The title.
    pub title: String,
    /// The fields, in order.
    pub fields: Vec<Field>,
    /// The focused field.
    pub focus: usize,
    /// Messages that belong to no field (other problems, the submit notice).
    pub notes: Vec<String>,
    /// Set when Enter was pressed with errors shown: a second Enter keeps the edit.
    pub armed: bool,
    /// The open list of place-search matches, if any.
    pub places: Option<places::PlaceList>,
    /// Where-line texts and the `source` of the candidate they came from.
    pub sources: Vec<(String, String)>,
}

impl Form {
    /// A form with these fields, the first one focused.
    pub fn new(kind: FormKind, title: impl Into<String>, fields: Vec<Field>) -> Form {
        let mut f = Form {
            kind,
            title: title.into(),
            fields,
            focus: 0,
            notes: Vec::new(),
            armed: false,
            places: None,
            sources: Vec::new(),
        };
        f.grow_lists();
        f
    }

    /// The focused field.
    pub fn focused(&self) -> Option<&Field> {
        self.fields.get(self.focus)
    }

    /// The value of the field with this key ("" when absent).
    pub fn value(&self, key: &str) -> &str {
        self.fields
            .iter()
            .find(|f| f.key == key)
            .map_or("", |f| f.input.value())
    }

    /// The non-empty values of a list (`where`, `place`, `station`) with their field indices.
    pub fn list(&self, name: &str) -> Vec<(usize, &str)> {
        self.fields
            .iter()
            .enumerate()
            .filter(|(_, f)| f.list_slot().is_some_and(|(n, _)| n == name))
            .map(|(i, f)| (i, f.input.value().trim()))
            .filter(|(_, v)| !v.is_empty())
            .collect()
    }

    /// Keeps one empty line at the end of every list, so there is always room for one more.
    fn grow_lists(&mut self) {
        let mut names: Vec<String> = Vec::new();
        for f in &self.fields {
            if let Some((n, _)) = f.list_slot()
                && !names.iter().any(|x| x == n)
            {
                names.push(n.to_string());
            }
        }
        for name in names {
            let slots: Vec<usize> = (0..self.fields.len())
                .filter(|&i| self.fields[i].list_slot().is_some_and(|(n, _)| n == name))
                .collect();
            let Some(&last) = slots.last() else { continue };
            if !self.fields[last].input.value().trim().is_empty() {
                let proto = &self.fields[last];
                let k = slots.len();
                let label = list_label(&proto.label, k);
                let f = Field::text(format!("{name}.{k}"), label, "", proto.hint);
                self.fields.insert(last + 1, f);
            }
        }
    }

    /// Applies a form action.
    pub fn handle(&mut self, action: &Action) -> FormEvent {
        let n = self.fields.len();
        match action {
            Action::Back => FormEvent::Cancel,
            Action::Submit => FormEvent::Submit,
            Action::NextField if n > 0 => {
                self.focus = (self.focus + 1) % n;
                FormEvent::None
            }
            Action::PrevField if n > 0 => {
                self.focus = (self.focus + n - 1) % n;
                FormEvent::None
            }
            _ => {
                let Some(field) = self.fields.get_mut(self.focus) else {
                    return FormEvent::None;
                };
                if let Some(choices) = field.choices {
                    let step = match action {
                        Action::CursorLeft => choices.len() - 1,
                        Action::CursorRight | Action::Insert(' ') => 1,
                        _ => return FormEvent::None,
                    };
                    let at = choices
                        .iter()
                        .position(|c| *c == field.input.value())
                        .unwrap_or(0);
                    field.input = Input::new(choices[(at + step) % choices.len()]);
                    return FormEvent::Rebuilt;
                }
                if field.input.edit(action) {
                    self.armed = false;
                    self.grow_lists();
                    FormEvent::Changed
                } else {
                    FormEvent::None
                }
            }
        }
    }

    /// The trip after this form's edit, or the errors of fields that do not parse.
    pub fn build(&self, trip: &Trip) -> Result<Trip, Vec<(usize, String)>> {
        match self.kind {
            FormKind::Event { index, insert_at } => event::build(self, trip, index, insert_at),
            FormKind::Vehicle => settings::build_vehicle(self, trip),
            FormKind::Trip => settings::build_trip(self, trip),
            FormKind::Places => settings::build_places(self, trip),
            FormKind::Stations => settings::build_stations(self, trip),
        }
    }

    /// Re-checks the form: parse errors, else the validator's `issues` of the
    /// edited trip under the fields they name. Returns the number of errors shown.
    pub fn show_issues(
        &mut self,
        parsed: &Result<Trip, Vec<(usize, String)>>,
        issues: &[Issue],
    ) -> usize {
        for f in &mut self.fields {
            f.error = None;
        }
        self.notes.clear();
        match parsed {
            Err(errors) => {
                for (i, msg) in errors {
                    if let Some(f) = self.fields.get_mut(*i) {
                        f.error = Some(msg.clone());
                    } else {
                        self.notes.push(msg.clone());
                    }
                }
                errors.len()
            }
            Ok(_) => {
                let mut errors = 0;
                let mut elsewhere = 0;
                for issue in issues {
                    let text = format!("{} [{}]", issue.message, issue.code);
                    let error = issue.severity == Severity::Error;
                    match self.field_of(&issue.field) {
                        Some(Some(i)) => {
                            let f = &mut self.fields[i];
                            if f.error.is_none() || error {
                                f.error = Some(text);
                            }
                            errors += usize::from(error);
                        }
                        Some(None) => {
                            self.notes.push(text);
                            errors += usize::from(error);
                        }
                        None => elsewhere += usize::from(error),
                    }
                }
                if elsewhere > 0 {
                    self.notes
                        .push(format!("{elsewhere} other problem(s) in the trip"));
                }
                errors
            }
        }
    }

    /// Which field an issue's path names: `Some(Some(i))` a field,
    /// `Some(None)` this form's item but no field, `None` another item.
    fn field_of(&self, path: &str) -> Option<Option<usize>> {
        let key = match self.kind {
            FormKind::Event { index, insert_at } => {
                event::issue_key(path, index.unwrap_or(insert_at))?
            }
            FormKind::Vehicle | FormKind::Trip => settings::issue_key(self.kind, path)?,
            FormKind::Places => format!("place[{}]", list_index(path, "place")?),
            FormKind::Stations => format!("station[{}]", list_index(path, "station")?),
        };
        Some(self.resolve(&key))
    }

    /// The field of a key: `start`, or `where[1]` for the 2nd non-empty `where` line.
    fn resolve(&self, key: &str) -> Option<usize> {
        if let Some((name, rest)) = key.split_once('[')
            && let Some(n) = rest.strip_suffix(']').and_then(|n| n.parse::<usize>().ok())
        {
            return self.list(name).get(n).map(|&(i, _)| i);
        }
        self.fields.iter().position(|f| f.key == key)
    }
}

/// A list line's label: `where 1`, `where 2`, ...
pub fn list_label(proto: &str, k: usize) -> String {
    let base = proto
        .trim_end_matches(|c: char| c.is_ascii_digit())
        .trim_end();
    format!("{base} {}", k + 1)
}

/// The item index of a path `place[2].lat` → 2 (for `name = "place"`).
pub fn list_index(path: &str, name: &str) -> Option<usize> {
    let rest = path.strip_prefix(name)?.strip_prefix('[')?;
    rest.split_once(']')?.0.parse().ok()
}

/// The default date for times typed as `HH:MM`: the trip's first day.
pub fn default_date(trip: &Trip) -> NaiveDate {
    trip.start.at.date()
}

#[cfg(test)]
mod tests;
