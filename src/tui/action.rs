//! Every user intent is one variant of [`Action`] (STYLE habit 2); keys map
//! to actions in one table ([`super::keymap`]). Non-key inputs (mouse,
//! resize, worker messages) are actions too, so that the app changes state
//! only in `App::update`.

use super::worker::Update;

/// The panes of the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pane {
    /// Events by day, the vehicle, start and end.
    Trip,
    /// The three linked weight sliders.
    Prefs,
    /// Solver choice, budget, live readout.
    Solver,
    /// Timeline, legs and map of the plan.
    Results,
}

impl Pane {
    /// All panes in focus order.
    pub const ALL: [Pane; 4] = [Pane::Trip, Pane::Prefs, Pane::Solver, Pane::Results];

    /// The pane's title.
    pub fn title(self) -> &'static str {
        match self {
            Pane::Trip => "Trip",
            Pane::Prefs => "Preferences",
            Pane::Solver => "Solver",
            Pane::Results => "Results",
        }
    }
}

/// The views of the results pane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResultsView {
    /// Each day on a time axis.
    Timeline,
    /// A table of the legs.
    Legs,
    /// The route on a map.
    Map,
}

impl ResultsView {
    /// All views in tab order.
    pub const ALL: [ResultsView; 3] = [ResultsView::Timeline, ResultsView::Legs, ResultsView::Map];

    /// The tab title.
    pub fn title(self) -> &'static str {
        match self {
            ResultsView::Timeline => "Timeline",
            ResultsView::Legs => "Legs",
            ResultsView::Map => "Map",
        }
    }
}

/// One user intent, or one input that is not a key.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Quit (asks when there are unsaved changes).
    Quit,
    /// Show or hide the help overlay.
    Help,
    /// Focus the next pane.
    FocusNext,
    /// Focus the previous pane.
    FocusPrev,
    /// Focus one pane.
    Focus(Pane),
    /// Start planning (replaces a running solve).
    Solve,
    /// Stop the running solve (keeps its best plan).
    Stop,
    /// Save the trip to its file.
    Save,
    /// Save the trip under a new name.
    SaveAs,
    /// Open a trip file (recent files and samples listed).
    Open,
    /// Open one of the sample trips.
    OpenSample,
    /// Start a new, empty trip.
    NewTrip,
    /// Undo the last change to the trip.
    Undo,
    /// Import an iCalendar file into the trip.
    ImportIcs,
    /// Export the plan as an iCalendar file.
    ExportIcs,
    /// Export the plan as a GeoJSON file.
    ExportGeojson,
    /// Fill category events and add nearby stations from the OSM index.
    Enrich,
    /// Search the OSM index for the focused where-line of the event form.
    SearchPlace,
    /// Export the plan as the plan JSON (what `evplan solve --json` prints).
    ExportPlan,
    /// Move the selection up.
    Up,
    /// Move the selection down.
    Down,
    /// Move the selection a page up.
    PageUp,
    /// Move the selection a page down.
    PageDown,
    /// Select the first item.
    First,
    /// Select the last item.
    Last,
    /// Close an overlay or cancel a form.
    Back,
    /// Add an event after the selected one.
    AddEvent,
    /// Edit the selected event.
    EditEvent,
    /// Delete the selected event.
    DeleteEvent,
    /// Duplicate the selected event.
    DuplicateEvent,
    /// Move the selected event up in the file order.
    MoveEventUp,
    /// Move the selected event down in the file order.
    MoveEventDown,
    /// Edit the vehicle.
    EditVehicle,
    /// Edit the trip's name, start and end.
    EditTrip,
    /// Edit the named places.
    EditPlaces,
    /// Edit the charging stations.
    EditStations,
    /// Lower the selected slider by 5 points.
    SliderDown,
    /// Raise the selected slider by 5 points.
    SliderUp,
    /// Lower the selected slider by 1 point.
    SliderDownFine,
    /// Raise the selected slider by 1 point.
    SliderUpFine,
    /// Reset the sliders to 40 / 40 / 20.
    SlidersReset,
    /// Choose the next solver.
    NextSolver,
    /// Choose the previous solver.
    PrevSolver,
    /// A longer solver budget.
    BudgetUp,
    /// A shorter solver budget.
    BudgetDown,
    /// Stop when converged, or run the whole budget.
    ToggleEarlyStop,
    /// Show the next results view.
    NextView,
    /// Show the timeline view.
    ShowTimeline,
    /// Show the legs view.
    ShowLegs,
    /// Show the map view.
    ShowMap,
    /// Form: the next field.
    NextField,
    /// Form: the previous field.
    PrevField,
    /// Form, picker or dialog: accept.
    Submit,
    /// Type a character into the focused text field.
    Insert(char),
    /// Delete the character before the cursor.
    DeleteBack,
    /// Delete the character under the cursor.
    DeleteForward,
    /// Move the text cursor left (or the previous choice).
    CursorLeft,
    /// Move the text cursor right (or the next choice).
    CursorRight,
    /// Move the text cursor to the start.
    CursorHome,
    /// Move the text cursor to the end.
    CursorEnd,
    /// Clear the focused text field.
    ClearField,
    /// Quit dialog: save, then quit.
    SaveAndQuit,
    /// Quit dialog: quit without saving.
    DiscardAndQuit,
    /// Recovery dialog: restore the unsaved edits.
    RecoverRestore,
    /// Recovery dialog: delete the recovery file.
    RecoverDiscard,
    /// Recovery dialog: leave the recovery file for later.
    RecoverKeep,
    /// A left click at a screen cell.
    Click {
        /// Column.
        x: u16,
        /// Row.
        y: u16,
    },
    /// Mouse wheel up at a screen cell.
    ScrollUp {
        /// Column.
        x: u16,
        /// Row.
        y: u16,
    },
    /// Mouse wheel down at a screen cell.
    ScrollDown {
        /// Column.
        x: u16,
        /// Row.
        y: u16,
    },
    /// The terminal has a new size.
    Resize(u16, u16),
    /// A message from the solver worker.
    Worker(Box<Update>),
    /// Time passed (the event loop's tick): a live plan held back by the
    /// redraw limit is shown now.
    Tick,
}

/// Name, footer label and help text of every bindable action, in help order.
#[rustfmt::skip]
pub const BINDABLE: &[(&str, Action, &str, &str)] = &[
    ("quit", Action::Quit, "quit", "quit (asks when there are unsaved changes)"),
    ("help", Action::Help, "help", "show or hide this help"),
    ("focus_next", Action::FocusNext, "next pane", "focus the next pane"),
    ("focus_prev", Action::FocusPrev, "prev pane", "focus the previous pane"),
    ("focus_trip", Action::Focus(Pane::Trip), "trip", "focus the trip pane"),
    ("focus_prefs", Action::Focus(Pane::Prefs), "prefs", "focus the preferences"),
    ("focus_solver", Action::Focus(Pane::Solver), "solver", "focus the solver pane"),
    ("focus_results", Action::Focus(Pane::Results), "results", "focus the results"),
    ("solve", Action::Solve, "solve", "plan the trip (a new request replaces a running one)"),
    ("stop", Action::Stop, "stop", "stop the solver and keep its best plan"),
    ("save", Action::Save, "save", "save the trip"),
    ("save_as", Action::SaveAs, "save as", "save the trip under a new name"),
    ("open", Action::Open, "open", "open a trip (recent files and samples)"),
    ("open_sample", Action::OpenSample, "samples", "open one of the sample trips"),
    ("new_trip", Action::NewTrip, "new", "start a new trip"),
    ("undo", Action::Undo, "undo", "undo the last change to the trip"),
    ("import_ics", Action::ImportIcs, "import .ics", "import a calendar (.ics) into the trip"),
    ("export_ics", Action::ExportIcs, "export .ics", "export the plan as a calendar (.ics)"),
    ("export_geojson", Action::ExportGeojson, "export map", "export the plan as GeoJSON (stops, stations, legs)"),
    ("enrich", Action::Enrich, "enrich", "find category candidates and nearby stations in the OSM index"),
    ("search_place", Action::SearchPlace, "search", "search the OSM index for the where-line's text"),
    ("export_plan", Action::ExportPlan, "export plan", "export the plan as JSON (what evplan verify checks)"),
    ("up", Action::Up, "up", "move up"),
    ("down", Action::Down, "down", "move down"),
    ("page_up", Action::PageUp, "page up", "move a page up"),
    ("page_down", Action::PageDown, "page down", "move a page down"),
    ("first", Action::First, "first", "go to the first item"),
    ("last", Action::Last, "last", "go to the last item"),
    ("back", Action::Back, "back", "close or cancel"),
    ("add_event", Action::AddEvent, "add", "add an event after the selected one"),
    ("edit_event", Action::EditEvent, "edit", "edit the selected event"),
    ("delete_event", Action::DeleteEvent, "delete", "delete the selected event"),
    ("duplicate_event", Action::DuplicateEvent, "copy", "duplicate the selected event"),
    ("move_event_up", Action::MoveEventUp, "move up", "move the selected event up"),
    ("move_event_down", Action::MoveEventDown, "move down", "move the selected event down"),
    ("edit_vehicle", Action::EditVehicle, "vehicle", "edit the vehicle"),
    ("edit_trip", Action::EditTrip, "start/end", "edit the trip's name, start and end"),
    ("edit_places", Action::EditPlaces, "places", "edit the named places"),
    ("edit_stations", Action::EditStations, "stations", "edit the charging stations"),
    ("slider_down", Action::SliderDown, "-5%", "lower the selected weight by 5 points"),
    ("slider_up", Action::SliderUp, "+5%", "raise the selected weight by 5 points"),
    ("slider_down_fine", Action::SliderDownFine, "-1%", "lower the selected weight by 1 point"),
    ("slider_up_fine", Action::SliderUpFine, "+1%", "raise the selected weight by 1 point"),
    ("sliders_reset", Action::SlidersReset, "reset", "reset the weights to 40 / 40 / 20"),
    ("next_solver", Action::NextSolver, "solver", "choose the next solver"),
    ("prev_solver", Action::PrevSolver, "solver", "choose the previous solver"),
    ("budget_up", Action::BudgetUp, "budget+", "a longer budget"),
    ("budget_down", Action::BudgetDown, "budget-", "a shorter budget"),
    ("toggle_early_stop", Action::ToggleEarlyStop, "early stop", "stop when the plan has converged, or run the whole budget"),
    ("next_view", Action::NextView, "view", "show the next results view"),
    ("show_timeline", Action::ShowTimeline, "timeline", "show the day timelines"),
    ("show_legs", Action::ShowLegs, "legs", "show the list of legs"),
    ("show_map", Action::ShowMap, "map", "show the map"),
    ("next_field", Action::NextField, "next", "the next field"),
    ("prev_field", Action::PrevField, "prev", "the previous field"),
    ("submit", Action::Submit, "ok", "accept"),
    ("delete_back", Action::DeleteBack, "del", "delete the character before the cursor"),
    ("delete_forward", Action::DeleteForward, "del", "delete the character under the cursor"),
    ("cursor_left", Action::CursorLeft, "left", "cursor left (previous choice)"),
    ("cursor_right", Action::CursorRight, "right", "cursor right (next choice)"),
    ("cursor_home", Action::CursorHome, "home", "cursor to the start"),
    ("cursor_end", Action::CursorEnd, "end", "cursor to the end"),
    ("clear_field", Action::ClearField, "clear", "clear the field"),
    ("save_and_quit", Action::SaveAndQuit, "save+quit", "save, then quit"),
    ("discard_and_quit", Action::DiscardAndQuit, "discard", "quit without saving"),
    ("recover_restore", Action::RecoverRestore, "restore", "restore the unsaved edits (the trip is then unsaved)"),
    ("recover_discard", Action::RecoverDiscard, "discard", "delete the recovery file"),
    ("recover_keep", Action::RecoverKeep, "keep for later", "keep the recovery file, offered again next time"),
];

impl Action {
    /// The bindable action with this name (as in `keymap.toml`).
    pub fn from_name(name: &str) -> Option<Action> {
        BINDABLE
            .iter()
            .find(|(n, ..)| *n == name)
            .map(|(_, a, ..)| a.clone())
    }

    /// The name of a bindable action.
    pub fn name(&self) -> Option<&'static str> {
        BINDABLE
            .iter()
            .find(|(_, a, ..)| a == self)
            .map(|(n, ..)| *n)
    }

    /// The short label shown in the footer.
    pub fn label(&self) -> &'static str {
        BINDABLE
            .iter()
            .find(|(_, a, ..)| a == self)
            .map_or("", |(_, _, l, _)| l)
    }

    /// The sentence shown in the help overlay.
    pub fn describe(&self) -> &'static str {
        BINDABLE
            .iter()
            .find(|(_, a, ..)| a == self)
            .map_or("", |(.., d)| d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for (i, (name, action, ..)) in BINDABLE.iter().enumerate() {
            assert_eq!(Action::from_name(name).as_ref(), Some(action));
            assert_eq!(action.name(), Some(*name));
            assert!(
                BINDABLE[..i]
                    .iter()
                    .all(|(n, a, ..)| n != name && a != action),
                "{name}"
            );
        }
        assert_eq!(Action::from_name("nope"), None);
    }
}
