//! The event form and the OpenStreetMap index: the list of place-search
//! matches for a where-line, and category where-lines.
//!
//! A where-line `category supermarket near home [radius 3000] [max 5]` is a
//! category event (a flexible event whose candidates `enrich` finds).
//! Picking a search match fills the where-line with `Name @ lat, lon` and
//! remembers the match's `osm:…` source for that line.

use super::Form;
use super::input::Input;
use super::parse::fmt_coord;
use crate::model::{CategoryQuery, DEFAULT_MAX_CANDIDATES, DEFAULT_RADIUS_M};
use crate::osm::search::Hit;
use crate::tui::action::Action;

/// The matches of a search, shown over the form.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceList {
    /// The field (a where-line) the pick goes into.
    pub field: usize,
    /// What was searched.
    pub query: String,
    /// The matches, best first.
    pub hits: Vec<Hit>,
    /// The highlighted match.
    pub selected: usize,
}

/// What a key did to the list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ListEvent {
    /// Still open.
    Open,
    /// Closed without a pick.
    Closed,
    /// A match was put into the where-line.
    Picked,
}

/// The where-line of a match: `Name @ lat, lon`.
pub fn hit_line(h: &Hit) -> String {
    format!("{} @ {}", h.name.replace('@', " "), fmt_coord(h.coord))
}

impl Form {
    /// Handles a key while the match list is open.
    pub fn handle_places(&mut self, action: &Action) -> ListEvent {
        let Some(list) = self.places.as_mut() else {
            return ListEvent::Closed;
        };
        let n = list.hits.len();
        match action {
            Action::Up | Action::PrevField => list.selected = list.selected.saturating_sub(1),
            Action::Down | Action::NextField => {
                list.selected = (list.selected + 1).min(n.saturating_sub(1))
            }
            Action::Back => {
                self.places = None;
                return ListEvent::Closed;
            }
            Action::Submit => {
                let Some(list) = self.places.take() else {
                    return ListEvent::Closed;
                };
                let Some(hit) = list.hits.get(list.selected) else {
                    return ListEvent::Closed;
                };
                let line = hit_line(hit);
                if let Some(f) = self.fields.get_mut(list.field) {
                    f.input = Input::new(line.clone());
                }
                self.sources.retain(|(l, _)| *l != line);
                self.sources.push((line, hit.osm.source()));
                self.grow_lists();
                return ListEvent::Picked;
            }
            _ => {}
        }
        ListEvent::Open
    }

    /// The remembered `source` of a where-line's text.
    pub fn source_of(&self, line: &str) -> Option<String> {
        self.sources
            .iter()
            .find(|(l, _)| l.trim() == line.trim())
            .map(|(_, s)| s.clone())
    }
}

/// A category query as a where-line.
pub fn fmt_category(q: &CategoryQuery) -> String {
    let mut line = format!("category {} near {}", q.category, q.near);
    if q.radius_m != DEFAULT_RADIUS_M {
        line.push_str(&format!(" radius {}", q.radius_m));
    }
    if q.max_candidates != DEFAULT_MAX_CANDIDATES {
        line.push_str(&format!(" max {}", q.max_candidates));
    }
    line
}

/// A where-line `category NAME near PLACE [radius M] [max K]`; `None` if
/// the line does not start with `category `.
pub fn parse_category(text: &str) -> Option<Result<CategoryQuery, String>> {
    let rest = text.trim().strip_prefix("category ")?;
    let words: Vec<&str> = rest.split_whitespace().collect();
    let usage = "write `category supermarket near home`, optionally `radius 3000` and `max 5`";
    let mut q = CategoryQuery {
        category: String::new(),
        near: String::new(),
        radius_m: DEFAULT_RADIUS_M,
        max_candidates: DEFAULT_MAX_CANDIDATES,
    };
    let Some((name, mut rest)) = words.split_first() else {
        return Some(Err(usage.into()));
    };
    q.category = name.to_string();
    while let [key, value, tail @ ..] = rest {
        match *key {
            "near" => q.near = value.to_string(),
            "radius" => match value.trim_end_matches('m').parse() {
                Ok(r) => q.radius_m = r,
                Err(_) => return Some(Err(format!("radius `{value}` is not metres"))),
            },
            "max" => match value.parse() {
                Ok(k) => q.max_candidates = k,
                Err(_) => return Some(Err(format!("max `{value}` is not a whole number"))),
            },
            _ => return Some(Err(usage.into())),
        }
        rest = tail;
    }
    if !rest.is_empty() || q.near.is_empty() {
        return Some(Err(usage.into()));
    }
    Some(Ok(q))
}
