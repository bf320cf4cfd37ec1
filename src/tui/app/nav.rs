//! Moving around: overlays (help scrolling, message boxes, dispatch to
//! dialogs and forms) and the results pane (views, scrolling).

use super::{App, Overlay};
use crate::tui::action::{Action, ResultsView};
use crate::tui::view::dialogs;

impl App {
    /// Actions while an overlay is open; the overlay stays unless closed.
    pub(super) fn on_overlay(&mut self, overlay: Overlay, action: Action) {
        match overlay {
            Overlay::Help { scroll } => {
                let scroll = match action {
                    Action::Back | Action::Help => return,
                    Action::Up => scroll.saturating_sub(1),
                    Action::Down => scroll + 1,
                    Action::PageUp => scroll.saturating_sub(10),
                    Action::PageDown => scroll + 10,
                    _ => scroll,
                };
                self.ui.overlay = Some(Overlay::Help { scroll });
            }
            Overlay::Message { .. } if action == Action::Back => {}
            Overlay::Message {
                title,
                lines,
                scroll,
            } => {
                let scroll = match action {
                    Action::Up => scroll.saturating_sub(1),
                    Action::Down => scroll + 1,
                    Action::PageUp => scroll.saturating_sub(10),
                    Action::PageDown => scroll + 10,
                    Action::First => 0,
                    _ => scroll,
                };
                let scroll = scroll.min(dialogs::message_max_scroll(&lines, self.ui.size));
                self.ui.overlay = Some(Overlay::Message {
                    title,
                    lines,
                    scroll,
                })
            }
            Overlay::Recovery(offer) => self.on_recovery(*offer, action),
            Overlay::ConfirmQuit => self.on_confirm(action),
            Overlay::Picker(p) => self.on_picker(p, action),
            Overlay::Form(f) => self.on_form(f, action),
        }
    }

    /// Results pane: views and scrolling.
    pub(super) fn on_results(&mut self, action: &Action) {
        let r = &mut self.ui.results;
        match action {
            Action::NextView => {
                let i = ResultsView::ALL
                    .iter()
                    .position(|v| *v == r.view)
                    .unwrap_or(0);
                r.view = ResultsView::ALL[(i + 1) % ResultsView::ALL.len()];
                r.scroll = 0;
            }
            Action::ShowTimeline => r.view = ResultsView::Timeline,
            Action::ShowLegs => r.view = ResultsView::Legs,
            Action::ShowMap => r.view = ResultsView::Map,
            Action::Up => r.scroll = r.scroll.saturating_sub(1),
            Action::Down => r.scroll += 1,
            Action::PageUp => r.scroll = r.scroll.saturating_sub(10),
            Action::PageDown => r.scroll += 10,
            Action::First => r.scroll = 0,
            Action::Last => r.scroll = usize::MAX / 2,
            _ => {}
        }
    }
}
