//! The top bar (trip, file, unsaved marker, status), the pane tabs of narrow
//! screens, and the footer of key hints generated from the keymap.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::fit;
use crate::tui::action::{Action, Pane};
use crate::tui::app::{App, RunState};
use crate::tui::keymap::Context;

/// The title and status line.
pub struct TopBar<'a> {
    app: &'a App,
}

impl<'a> TopBar<'a> {
    /// The top bar of the app.
    pub fn new(app: &'a App) -> TopBar<'a> {
        TopBar { app }
    }
}

impl Widget for TopBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let bar = Style::new().bg(Color::Blue).fg(Color::White);
        buf.set_style(area, bar);
        let width = area.width as usize;
        let full = app
            .doc
            .path
            .as_ref()
            .map_or("(not saved)".to_string(), |p| p.display().to_string());
        let short = app.doc.path.as_ref().map_or(full.clone(), |p| {
            p.file_name()
                .map_or(full.clone(), |n| n.to_string_lossy().into_owned())
        });
        let modified = if app.dirty() { " ● modified" } else { "" };
        // The message wins: when it does not fit, the file shows by its name
        // only, then trip and file give way to it altogether.
        let status_w = app
            .ui
            .status
            .as_ref()
            .map_or(0, |s| s.text.chars().count() + 3);
        let variants = [
            (format!("│ {} ", app.doc.trip.name), format!("│ {full}")),
            (format!("│ {} ", app.doc.trip.name), format!("│ {short}")),
            (String::new(), String::new()),
        ];
        let fits = |(n, f): &(String, String)| {
            8 + n.chars().count() + f.chars().count() + modified.chars().count() + status_w <= width
        };
        let last = variants.len() - 1;
        let (name, file) = variants
            .iter()
            .position(fits)
            .map_or_else(|| variants[last].clone(), |i| variants[i].clone());
        let mut spans = vec![
            Span::styled(" evplan ", bar.add_modifier(Modifier::BOLD)),
            Span::styled(name, bar),
            Span::styled(file, bar),
        ];
        if app.dirty() {
            spans.push(Span::styled(modified, bar.fg(Color::Yellow)));
        }
        let used: usize = spans.iter().map(|s| s.content.chars().count()).sum();
        if let Some(st) = &app.ui.status {
            let room = width.saturating_sub(used + 4);
            let style = if st.error {
                bar.bg(Color::Red).add_modifier(Modifier::BOLD)
            } else {
                bar
            };
            spans.push(Span::styled(" │ ", bar));
            spans.push(Span::styled(fit(&st.text, room), style));
        }
        Line::from(spans).render(area, buf);
    }
}

/// The pane tabs of a narrow screen.
pub struct Tabs<'a> {
    app: &'a App,
}

impl<'a> Tabs<'a> {
    /// The tabs of the app.
    pub fn new(app: &'a App) -> Tabs<'a> {
        Tabs { app }
    }
}

/// The columns of each pane tab: (pane, first column, width), for clicks.
pub fn tab_spans(area: Rect) -> Vec<(Pane, u16, u16)> {
    let mut x = area.x;
    Pane::ALL
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let w = (format!(" {} {} ", i + 1, p.title()).chars().count()) as u16;
            let out = (*p, x, w);
            x += w + 1;
            out
        })
        .collect()
}

impl Widget for Tabs<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let focus = self.app.ui.focus;
        let mut spans = Vec::new();
        for (i, p) in Pane::ALL.iter().enumerate() {
            let on = *p == focus
                || (matches!(focus, Pane::Prefs | Pane::Solver)
                    && matches!(p, Pane::Prefs | Pane::Solver));
            let style = if *p == focus {
                Style::new()
                    .bg(Color::Cyan)
                    .fg(Color::Black)
                    .add_modifier(Modifier::BOLD)
            } else if on {
                Style::new().fg(Color::Cyan)
            } else {
                Style::new().fg(Color::Gray)
            };
            spans.push(Span::styled(format!(" {} {} ", i + 1, p.title()), style));
            spans.push(Span::raw(" "));
        }
        let run = match &self.app.planner.run {
            RunState::Running { .. } => {
                format!("solving {:.0}%", self.app.planner.readout.estimate * 100.0)
            }
            RunState::Failed(_) => "solver failed".into(),
            _ => self.app.planner.plan.as_ref().map_or(String::new(), |p| {
                format!("f {:.4}", p.report.cost.objective)
            }),
        };
        spans.push(Span::styled(run, Style::new().fg(Color::Yellow)));
        Line::from(spans).render(area, buf);
    }
}

/// Obvious keys left out of the footer (they are in the help).
const OBVIOUS: &[Action] = &[
    Action::Up,
    Action::Down,
    Action::PageUp,
    Action::PageDown,
    Action::First,
    Action::Last,
    Action::CursorLeft,
    Action::CursorRight,
    Action::CursorHome,
    Action::CursorEnd,
    Action::DeleteBack,
    Action::DeleteForward,
];

/// The global keys always shown, at the right end.
const ESSENTIAL: &[Action] = &[Action::Help, Action::Solve, Action::FocusNext, Action::Quit];

/// The key hints of the current context, then the essential global ones.
pub struct Footer<'a> {
    app: &'a App,
}

impl<'a> Footer<'a> {
    /// The footer of the app.
    pub fn new(app: &'a App) -> Footer<'a> {
        Footer { app }
    }
}

fn hint_spans(hints: &[(String, Action)], max: usize) -> (Vec<Span<'static>>, usize) {
    let key = Style::new().fg(Color::Black).bg(Color::Gray);
    let mut spans = Vec::new();
    let mut width = 0;
    for (keys, action) in hints {
        let label = action.label();
        let w = keys.chars().count() + label.chars().count() + 2;
        if width + w > max {
            break;
        }
        spans.push(Span::styled(keys.clone(), key));
        spans.push(Span::raw(format!(" {label} ")));
        width += w;
    }
    (spans, width)
}

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let km = &self.app.keymap;
        let contexts = self.app.contexts();
        let max = area.width as usize;
        let essential: Vec<(String, Action)> = if contexts.contains(&Context::Global) {
            km.hints(Context::Global)
                .into_iter()
                .filter(|(_, a)| ESSENTIAL.contains(a))
                .collect()
        } else {
            Vec::new()
        };
        let (right, right_w) = hint_spans(&essential, max);
        let local: Vec<(String, Action)> = km
            .hints(contexts[0])
            .into_iter()
            .filter(|(_, a)| !OBVIOUS.contains(a))
            .collect();
        let local = if local.is_empty() {
            km.hints(contexts[0])
        } else {
            local
        };
        let (left, _) = hint_spans(&local, max.saturating_sub(right_w + 2));
        Line::from(left).render(area, buf);
        if right_w > 0 && right_w <= max {
            let r = Rect {
                x: area.x + (max - right_w) as u16,
                width: right_w as u16,
                ..area
            };
            Line::from(right).render(r, buf);
        }
    }
}
