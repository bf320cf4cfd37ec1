//! One table maps keys to actions per context (STYLE habit 2). The default
//! table is [`DEFAULTS`]; `<config>/keymap.toml` overrides it per action:
//!
//! ```toml
//! [trip]
//! add_event = ["a", "insert"]   # replaces the default keys of this action here
//! delete_event = []             # unbinds it
//! [global]
//! quit = "ctrl-q"
//! ```
//!
//! The footer and the help overlay are generated from the same table.

mod keys;

pub use keys::Chord;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::Action;

/// Where a binding applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Context {
    /// Everywhere outside overlays (after the focused pane's context).
    Global,
    /// The trip pane.
    Trip,
    /// The preferences pane.
    Prefs,
    /// The solver pane.
    Solver,
    /// The results pane.
    Results,
    /// An open form (other printable keys type text).
    Form,
    /// The file picker (other printable keys type the path).
    Picker,
    /// The "unsaved changes" dialog.
    Confirm,
    /// The help overlay.
    Help,
    /// A message box.
    Message,
    /// The "restore unsaved edits?" dialog.
    Recovery,
}

impl Context {
    /// All contexts, in help order.
    pub const ALL: [Context; 11] = [
        Context::Global,
        Context::Trip,
        Context::Prefs,
        Context::Solver,
        Context::Results,
        Context::Form,
        Context::Picker,
        Context::Confirm,
        Context::Help,
        Context::Message,
        Context::Recovery,
    ];

    /// The section name in `keymap.toml`.
    pub fn name(self) -> &'static str {
        match self {
            Context::Global => "global",
            Context::Trip => "trip",
            Context::Prefs => "prefs",
            Context::Solver => "solver",
            Context::Results => "results",
            Context::Form => "form",
            Context::Picker => "picker",
            Context::Confirm => "confirm",
            Context::Help => "help",
            Context::Message => "message",
            Context::Recovery => "recovery",
        }
    }

    /// The heading in the help overlay.
    pub fn title(self) -> &'static str {
        match self {
            Context::Global => "Everywhere",
            Context::Trip => "Trip pane",
            Context::Prefs => "Preferences",
            Context::Solver => "Solver",
            Context::Results => "Results",
            Context::Form => "Forms",
            Context::Picker => "Open / save as",
            Context::Confirm => "Unsaved changes",
            Context::Help => "Help",
            Context::Message => "Messages",
            Context::Recovery => "Recovery file",
        }
    }

    /// True for the modal contexts where unbound printable keys type text.
    pub fn takes_text(self) -> bool {
        matches!(self, Context::Form | Context::Picker)
    }
}

/// The default keymap: context, action name, keys.
pub const DEFAULTS: &[(Context, &str, &[&str])] = &[
    (Context::Global, "quit", &["q", "ctrl-c"]),
    (Context::Global, "help", &["?", "f1"]),
    (Context::Global, "solve", &["s"]),
    (Context::Global, "stop", &["x"]),
    (Context::Global, "focus_next", &["tab"]),
    (Context::Global, "focus_prev", &["backtab"]),
    (Context::Global, "focus_trip", &["1"]),
    (Context::Global, "focus_prefs", &["2"]),
    (Context::Global, "focus_solver", &["3"]),
    (Context::Global, "focus_results", &["4"]),
    (Context::Global, "save", &["ctrl-s"]),
    (Context::Global, "save_as", &["S"]),
    (Context::Global, "open", &["o"]),
    (Context::Global, "open_sample", &["O"]),
    (Context::Global, "new_trip", &["N"]),
    (Context::Global, "undo", &["u"]),
    (Context::Global, "import_ics", &["i"]),
    (Context::Global, "export_ics", &["E"]),
    (Context::Global, "export_geojson", &["M"]),
    (Context::Global, "enrich", &["F"]),
    (Context::Global, "export_plan", &["P"]),
    (Context::Trip, "add_event", &["a"]),
    (Context::Trip, "edit_event", &["enter", "e"]),
    (Context::Trip, "delete_event", &["d", "delete"]),
    (Context::Trip, "duplicate_event", &["c"]),
    (Context::Trip, "move_event_up", &["K", "shift-up"]),
    (Context::Trip, "move_event_down", &["J", "shift-down"]),
    (Context::Trip, "edit_vehicle", &["v"]),
    (Context::Trip, "edit_trip", &["t"]),
    (Context::Trip, "edit_places", &["p"]),
    (Context::Trip, "edit_stations", &["C"]),
    (Context::Trip, "up", &["up", "k"]),
    (Context::Trip, "down", &["down", "j"]),
    (Context::Trip, "page_up", &["pageup"]),
    (Context::Trip, "page_down", &["pagedown"]),
    (Context::Trip, "first", &["home", "g"]),
    (Context::Trip, "last", &["end", "G"]),
    (Context::Prefs, "up", &["up", "k"]),
    (Context::Prefs, "down", &["down", "j"]),
    (Context::Prefs, "slider_down", &["left", "h"]),
    (Context::Prefs, "slider_up", &["right", "l"]),
    (Context::Prefs, "slider_down_fine", &["H", "shift-left"]),
    (Context::Prefs, "slider_up_fine", &["L", "shift-right"]),
    (Context::Prefs, "sliders_reset", &["="]),
    (Context::Solver, "prev_solver", &["left", "h"]),
    (Context::Solver, "next_solver", &["right", "l"]),
    (Context::Solver, "budget_down", &["-", "down", "j"]),
    (Context::Solver, "budget_up", &["+", "up", "k"]),
    (Context::Solver, "toggle_early_stop", &["e"]),
    (Context::Solver, "solve", &["enter"]),
    (Context::Results, "next_view", &["v"]),
    (Context::Results, "show_timeline", &["t"]),
    (Context::Results, "show_legs", &["l"]),
    (Context::Results, "show_map", &["m"]),
    (Context::Results, "up", &["up", "k"]),
    (Context::Results, "down", &["down", "j"]),
    (Context::Results, "page_up", &["pageup"]),
    (Context::Results, "page_down", &["pagedown"]),
    (Context::Results, "first", &["home", "g"]),
    (Context::Results, "last", &["end", "G"]),
    (Context::Form, "submit", &["enter"]),
    (Context::Form, "back", &["esc"]),
    (Context::Form, "next_field", &["tab", "down"]),
    (Context::Form, "prev_field", &["backtab", "up"]),
    (Context::Form, "cursor_left", &["left"]),
    (Context::Form, "cursor_right", &["right"]),
    (Context::Form, "cursor_home", &["home", "ctrl-a"]),
    (Context::Form, "cursor_end", &["end", "ctrl-e"]),
    (Context::Form, "delete_back", &["backspace"]),
    (Context::Form, "delete_forward", &["delete"]),
    (Context::Form, "clear_field", &["ctrl-u"]),
    (Context::Form, "search_place", &["ctrl-f"]),
    (Context::Form, "enrich", &["ctrl-r"]),
    (Context::Picker, "submit", &["enter"]),
    (Context::Picker, "back", &["esc"]),
    (Context::Picker, "up", &["up"]),
    (Context::Picker, "down", &["down"]),
    (Context::Picker, "delete_back", &["backspace"]),
    (Context::Picker, "clear_field", &["ctrl-u"]),
    (Context::Confirm, "save_and_quit", &["y", "s"]),
    (Context::Confirm, "discard_and_quit", &["n", "d", "ctrl-c"]),
    (Context::Confirm, "back", &["esc", "c"]),
    (Context::Help, "back", &["esc", "?", "q", "f1"]),
    (Context::Help, "up", &["up", "k"]),
    (Context::Help, "down", &["down", "j"]),
    (Context::Help, "page_up", &["pageup"]),
    (Context::Help, "page_down", &["pagedown", "space"]),
    (Context::Message, "back", &["esc", "enter", "q", "space"]),
    (Context::Message, "up", &["up", "k"]),
    (Context::Message, "down", &["down", "j"]),
    (Context::Message, "page_up", &["pageup"]),
    (Context::Message, "page_down", &["pagedown"]),
    (Context::Recovery, "recover_restore", &["r"]),
    (Context::Recovery, "recover_discard", &["d"]),
    (Context::Recovery, "recover_keep", &["k", "esc"]),
];

/// One binding of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// Where it applies.
    pub context: Context,
    /// The key.
    pub chord: Chord,
    /// What it does.
    pub action: Action,
}

/// The key table in use.
#[derive(Debug, Clone, PartialEq)]
pub struct Keymap {
    bindings: Vec<Binding>,
}

impl Default for Keymap {
    fn default() -> Keymap {
        let mut bindings = Vec::new();
        for (context, name, keys) in DEFAULTS {
            let Some(action) = Action::from_name(name) else {
                continue;
            };
            for key in *keys {
                if let Ok(chord) = Chord::parse(key) {
                    bindings.push(Binding {
                        context: *context,
                        chord,
                        action: action.clone(),
                    });
                }
            }
        }
        Keymap { bindings }
    }
}

impl Keymap {
    /// The default keymap with the overrides of a `keymap.toml` text applied;
    /// also every problem found (the valid entries still apply).
    pub fn with_overrides(text: &str) -> (Keymap, Vec<String>) {
        let mut map = Keymap::default();
        let mut problems = Vec::new();
        let table: toml::Table = match text.parse() {
            Ok(t) => t,
            Err(e) => return (map, vec![format!("keymap.toml: {}", e.message())]),
        };
        for (section, value) in &table {
            let Some(context) = Context::ALL.iter().copied().find(|c| c.name() == section) else {
                problems.push(format!("keymap.toml: unknown section [{section}]"));
                continue;
            };
            let Some(entries) = value.as_table() else {
                problems.push(format!("keymap.toml: [{section}] must be a table"));
                continue;
            };
            for (name, keys) in entries {
                let Some(action) = Action::from_name(name) else {
                    problems.push(format!("keymap.toml: [{section}] unknown action `{name}`"));
                    continue;
                };
                let keys: Vec<&str> = match keys {
                    toml::Value::String(s) => vec![s.as_str()],
                    toml::Value::Array(a) => a.iter().filter_map(|v| v.as_str()).collect(),
                    _ => {
                        problems.push(format!(
                            "keymap.toml: [{section}] {name}: expected a key or a list of keys"
                        ));
                        continue;
                    }
                };
                let mut chords = Vec::new();
                for key in keys {
                    match Chord::parse(key) {
                        Ok(c) => chords.push(c),
                        Err(e) => problems.push(format!("keymap.toml: [{section}] {name}: {e}")),
                    }
                }
                map.rebind(context, &action, &chords);
            }
        }
        (map, problems)
    }

    /// Replaces the keys of `action` in `context`, where its first key was.
    fn rebind(&mut self, context: Context, action: &Action, chords: &[Chord]) {
        let here = |b: &Binding| b.context == context;
        let pos = self
            .bindings
            .iter()
            .position(|b| here(b) && &b.action == action)
            .or_else(|| self.bindings.iter().rposition(here).map(|p| p + 1))
            .unwrap_or(self.bindings.len());
        let mut out = Vec::with_capacity(self.bindings.len() + chords.len());
        for (i, b) in self.bindings.iter().enumerate() {
            if i == pos {
                out.extend(chords.iter().map(|&chord| Binding {
                    context,
                    chord,
                    action: action.clone(),
                }));
            }
            // A key bound anew in this context leaves its old action.
            if here(b) && (&b.action == action || chords.contains(&b.chord)) {
                continue;
            }
            out.push(b.clone());
        }
        if pos >= self.bindings.len() {
            out.extend(chords.iter().map(|&chord| Binding {
                context,
                chord,
                action: action.clone(),
            }));
        }
        self.bindings = out;
    }

    /// The action for a key in the first context (of `contexts`) that binds it.
    /// In a text context an unbound printable key types itself.
    pub fn action(&self, contexts: &[Context], key: &KeyEvent) -> Option<Action> {
        let chord = Chord::of(key);
        for ctx in contexts {
            if let Some(b) = self
                .bindings
                .iter()
                .find(|b| b.context == *ctx && b.chord == chord)
            {
                return Some(b.action.clone());
            }
        }
        let typing = contexts.first().is_some_and(|c| c.takes_text());
        match key.code {
            KeyCode::Char(c)
                if typing
                    && !key
                        .modifiers
                        .intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) =>
            {
                Some(Action::Insert(c))
            }
            _ => None,
        }
    }

    /// The keys of an action in a context, in table order.
    pub fn keys(&self, context: Context, action: &Action) -> Vec<Chord> {
        self.bindings
            .iter()
            .filter(|b| b.context == context && &b.action == action)
            .map(|b| b.chord)
            .collect()
    }

    /// The footer hints of a context: `("e/Enter", EditEvent)`, one per
    /// action, at most two keys each, in table order.
    pub fn hints(&self, context: Context) -> Vec<(String, Action)> {
        let mut out: Vec<(String, Action)> = Vec::new();
        let mut seen: Vec<&Action> = Vec::new();
        for b in self.bindings.iter().filter(|b| b.context == context) {
            if seen.contains(&&b.action) {
                continue;
            }
            seen.push(&b.action);
            let keys: Vec<String> = self
                .keys(context, &b.action)
                .iter()
                .take(2)
                .map(Chord::label)
                .collect();
            out.push((keys.join("/"), b.action.clone()));
        }
        out
    }

    /// The help text of every context: heading, then `(keys, description)`.
    pub fn help(&self) -> Vec<(&'static str, Vec<(String, &'static str)>)> {
        Context::ALL
            .iter()
            .map(|&ctx| {
                let mut seen: Vec<&Action> = Vec::new();
                let mut rows = Vec::new();
                for b in self.bindings.iter().filter(|b| b.context == ctx) {
                    if seen.contains(&&b.action) {
                        continue;
                    }
                    seen.push(&b.action);
                    let keys: Vec<String> =
                        self.keys(ctx, &b.action).iter().map(Chord::label).collect();
                    rows.push((keys.join(" "), b.action.describe()));
                }
                (ctx.title(), rows)
            })
            .filter(|(_, rows)| !rows.is_empty())
            .collect()
    }
}

#[cfg(test)]
mod tests;
