//! The OpenStreetMap index in the planner: enrich the trip (a key, also from
//! the event form) and search places for the event form's where-lines.
//!
//! The index is `osm_index` of `<config>/planner.toml` if that file sets it,
//! else `osm-index.sqlite` in the data folder (where `evplan osm index`
//! writes by default).

use std::path::PathBuf;

use super::{App, Overlay};
use crate::model::Coord;
use crate::osm::{Index, enrich, search};
use crate::tui::action::Action;
use crate::tui::forms::places::{ListEvent, PlaceList};
use crate::tui::forms::{Form, FormKind};

/// The planner settings file in the config folder.
pub const SETTINGS_FILE: &str = "planner.toml";
/// How many matches the search list shows.
const SEARCH_LIMIT: usize = 20;

#[derive(serde::Deserialize)]
struct Settings {
    osm_index: Option<PathBuf>,
}

impl App {
    /// The index file the planner uses.
    pub fn osm_index_path(&self) -> Result<PathBuf, String> {
        let Some(dirs) = &self.dirs else {
            return Err(
                "no config or data folder: build the index with -o and set EVPLAN_CONFIG_DIR"
                    .into(),
            );
        };
        let settings = dirs.config.join(SETTINGS_FILE);
        if let Ok(text) = std::fs::read_to_string(&settings) {
            let parsed: Settings =
                toml::from_str(&text).map_err(|e| format!("{}: {e}", settings.display()))?;
            if let Some(p) = parsed.osm_index {
                return Ok(p);
            }
        }
        Ok(dirs.data.join(crate::osm::index::FILE_NAME))
    }

    fn open_osm_index(&self) -> Result<Index, String> {
        let path = self.osm_index_path()?;
        Index::open(&path).map_err(|e| e.to_string())
    }

    /// Resolves category events and adds nearby stations (undo brings the trip back).
    pub(super) fn enrich(&mut self) {
        let title = "Enrich from OpenStreetMap";
        let index = match self.open_osm_index() {
            Ok(i) => i,
            Err(e) => return self.show(Overlay::message(title, vec![e])),
        };
        match enrich::enrich(&self.doc.trip, &index, enrich::Options::default()) {
            Ok((trip, summary)) => {
                let mut lines: Vec<String> = summary
                    .resolved
                    .iter()
                    .map(|(e, n)| format!("{e}: {n} candidate(s)"))
                    .collect();
                lines.push(format!(
                    "{} station(s) added, {} already in the trip",
                    summary.stations_added.len(),
                    summary.stations_known
                ));
                lines.push(format!("index: {}", index.path().display()));
                self.set_trip(trip);
                self.say("enriched (u undoes)");
                self.show(Overlay::message(title, lines));
            }
            Err(e) => {
                let lines = vec![e.to_string(), "the trip was not changed".to_string()];
                self.show(Overlay::message(title, lines));
            }
        }
    }

    /// The index's part of the form keys; `None` when the form handles the action.
    /// `Some(true)` keeps the form open, `Some(false)` closes it.
    pub(super) fn form_osm(&mut self, form: &mut Form, action: &Action) -> Option<bool> {
        if form.places.is_some() {
            if form.handle_places(action) == ListEvent::Picked {
                self.check_form(form);
            }
            return Some(true);
        }
        match action {
            Action::SearchPlace => {
                self.search_place(form);
                Some(true)
            }
            Action::Enrich => match form.build(&self.doc.trip) {
                Ok(trip) => {
                    self.set_trip(trip);
                    self.enrich();
                    Some(false)
                }
                Err(_) => {
                    form.notes
                        .push("fix the fields above before enriching".into());
                    Some(true)
                }
            },
            _ => None,
        }
    }

    /// Searches the index for the focused where-line's text.
    fn search_place(&mut self, form: &mut Form) {
        let field = form.focus;
        let text = match form.fields.get(field) {
            Some(f)
                if matches!(form.kind, FormKind::Event { .. }) && f.key.starts_with("where.") =>
            {
                f.input.value().to_string()
            }
            _ => {
                form.notes
                    .push("Ctrl-F searches from a where-line of an event".into());
                return;
            }
        };
        let query = text.split('@').next().unwrap_or("").trim().to_string();
        if query.is_empty() {
            form.notes
                .push("type a name to search for, then Ctrl-F".into());
            return;
        }
        let index = match self.open_osm_index() {
            Ok(i) => i,
            Err(e) => return form.notes.push(e),
        };
        match search::search(&index, &query, self.search_center(), SEARCH_LIMIT) {
            Ok(hits) if hits.is_empty() => form
                .notes
                .push(format!("no named place in the index matches \"{query}\"")),
            Ok(hits) => {
                form.places = Some(PlaceList {
                    field,
                    query,
                    hits,
                    selected: 0,
                })
            }
            Err(e) => form.notes.push(e.to_string()),
        }
    }

    /// Matches rank by distance to the trip's start place.
    fn search_center(&self) -> Option<Coord> {
        self.doc
            .trip
            .place(&self.doc.trip.start.place)
            .map(|p| p.coord)
    }
}

#[cfg(test)]
mod tests;
