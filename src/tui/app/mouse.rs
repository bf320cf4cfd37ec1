//! Mouse: a click focuses the pane under it and selects what it hits (an
//! event, a slider value, a results tab, a form field, a file); the wheel
//! scrolls (lists, the help and message boxes). Hit-testing uses the same
//! layout functions the views draw with.

use ratatui::layout::Rect;

use super::{App, Overlay};
use crate::tui::action::{Action, Pane};
use crate::tui::view::{self, bars, overlay, prefs, results, trip};

impl App {
    /// Mouse actions.
    pub(super) fn on_mouse(&mut self, action: &Action) {
        let screen = Rect::new(0, 0, self.ui.size.0, self.ui.size.1);
        let (x, y, wheel) = match *action {
            Action::Click { x, y } => (x, y, 0i8),
            Action::ScrollUp { x, y } => (x, y, -1),
            Action::ScrollDown { x, y } => (x, y, 1),
            _ => return,
        };
        if let Some(o) = self.ui.overlay.take() {
            self.ui.overlay = Some(self.mouse_on_overlay(o, screen, y, wheel));
            return;
        }
        let a = view::areas(screen, self.ui.focus);
        if let (Some(tabs), 0) = (a.tabs, wheel)
            && y == tabs.y
        {
            if let Some((p, ..)) = bars::tab_spans(tabs)
                .into_iter()
                .find(|(_, x0, w)| x >= *x0 && x < x0 + w)
            {
                self.ui.focus = p;
            }
            return;
        }
        let Some(pane) = a.pane_at(x, y) else { return };
        let area = a.pane(pane).unwrap_or(screen);
        if wheel != 0 {
            let step = if wheel < 0 { Action::Up } else { Action::Down };
            match pane {
                Pane::Trip => self.on_trip(&step),
                Pane::Results => self.on_results(&step),
                _ => {}
            }
            return;
        }
        self.ui.focus = pane;
        match pane {
            Pane::Trip => {
                if let Some(i) = trip::event_at(self, area, y) {
                    self.ui.trip_pane.selected = i;
                }
            }
            Pane::Prefs => {
                if let Some((i, value)) = prefs::hit(area, x, y) {
                    self.ui.prefs.selected = i;
                    if let Some(v) = value {
                        let pct = crate::tui::sliders::set(self.percentages(), i, v);
                        self.set_percentages(pct);
                    }
                }
            }
            Pane::Results => {
                let inner = area.inner(ratatui::layout::Margin::new(1, 1));
                if y == inner.y
                    && let Some((v, ..)) = results::tab_spans(inner)
                        .into_iter()
                        .find(|(_, x0, w)| x >= *x0 && x < x0 + w)
                {
                    self.ui.results.view = v;
                    self.ui.results.scroll = 0;
                }
            }
            Pane::Solver => {}
        }
    }

    /// A click or wheel over an overlay.
    fn mouse_on_overlay(&mut self, o: Overlay, screen: Rect, y: u16, wheel: i8) -> Overlay {
        match o {
            Overlay::Help { scroll } => {
                let scroll = match wheel {
                    -1 => scroll.saturating_sub(3),
                    1 => scroll + 3,
                    _ => scroll,
                };
                Overlay::Help { scroll }
            }
            Overlay::Form(mut f) => {
                if wheel == 0
                    && let Some(i) = overlay::form_field_at(&f, screen, y)
                {
                    f.focus = i;
                }
                Overlay::Form(f)
            }
            Overlay::Picker(mut p) => {
                if wheel == 0
                    && let Some(i) = overlay::picker_entry_at(&p, screen, y)
                {
                    p.selected = i;
                    p.input = Default::default();
                }
                Overlay::Picker(p)
            }
            Overlay::Message {
                title,
                lines,
                scroll,
            } => {
                let max = crate::tui::view::dialogs::message_max_scroll(&lines, self.ui.size);
                let scroll = match wheel {
                    -1 => scroll.saturating_sub(3),
                    1 => (scroll + 3).min(max),
                    _ => scroll,
                };
                Overlay::Message {
                    title,
                    lines,
                    scroll,
                }
            }
            other => other,
        }
    }
}
