//! Drawing, from `&App` only (STYLE habit 1). [`areas`] is the layout, a
//! pure function of the screen size and focus, so that mouse clicks are
//! hit-tested against exactly what was drawn. Each pane is a small view
//! struct over the app with `impl Widget for &View`.
//!
//! Wide screens (≥ 100 columns and ≥ 20 rows) show the trip, preferences
//! and solver on the left and the results on the right; narrow ones show
//! one pane at a time under a row of tabs.

pub mod bars;
pub mod dialogs;
pub mod legs;
pub mod map;
pub mod overlay;
pub mod places;
pub mod prefs;
pub mod results;
pub mod solver;
pub mod timeline;
pub mod trip;

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::widgets::{Block, BorderType, Widget};

use super::action::Pane;
use super::app::App;

/// Where everything goes on the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Areas {
    /// The title and status line.
    pub top: Rect,
    /// Pane tabs (narrow screens only).
    pub tabs: Option<Rect>,
    /// The trip pane, when shown.
    pub trip: Option<Rect>,
    /// The preferences pane, when shown.
    pub prefs: Option<Rect>,
    /// The solver pane, when shown.
    pub solver: Option<Rect>,
    /// The results pane, when shown.
    pub results: Option<Rect>,
    /// The key hints.
    pub footer: Rect,
}

impl Areas {
    /// The area of a pane, when shown.
    pub fn pane(&self, p: Pane) -> Option<Rect> {
        match p {
            Pane::Trip => self.trip,
            Pane::Prefs => self.prefs,
            Pane::Solver => self.solver,
            Pane::Results => self.results,
        }
    }

    /// The pane under a screen cell.
    pub fn pane_at(&self, x: u16, y: u16) -> Option<Pane> {
        Pane::ALL
            .into_iter()
            .find(|p| self.pane(*p).is_some_and(|r| r.contains((x, y).into())))
    }
}

/// True when the screen is wide enough for all panes at once.
pub fn is_wide(area: Rect) -> bool {
    area.width >= 100 && area.height >= 20
}

/// Rows of the preferences pane (three sliders and the border).
pub const PREFS_ROWS: u16 = 5;

/// The layout of a screen.
pub fn areas(area: Rect, focus: Pane) -> Areas {
    let [top, body, footer] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(1),
    ])
    .areas(area);
    if is_wide(area) {
        let left_w = (area.width * 2 / 5).clamp(40, 64);
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(0)]).areas(body);
        let solver_h = if body.height >= 30 { 12 } else { 9 };
        let [trip, prefs, solver] = Layout::vertical([
            Constraint::Min(4),
            Constraint::Length(PREFS_ROWS),
            Constraint::Length(solver_h),
        ])
        .areas(left);
        return Areas {
            top,
            tabs: None,
            trip: Some(trip),
            prefs: Some(prefs),
            solver: Some(solver),
            results: Some(right),
            footer,
        };
    }
    let [tabs, body] = Layout::vertical([Constraint::Length(1), Constraint::Min(0)]).areas(body);
    let mut a = Areas {
        top,
        tabs: Some(tabs),
        trip: None,
        prefs: None,
        solver: None,
        results: None,
        footer,
    };
    match focus {
        Pane::Trip => a.trip = Some(body),
        Pane::Results => a.results = Some(body),
        Pane::Prefs | Pane::Solver => {
            let [p, s] =
                Layout::vertical([Constraint::Length(PREFS_ROWS), Constraint::Min(0)]).areas(body);
            a.prefs = Some(p);
            a.solver = Some(s);
        }
    }
    a
}

/// The bordered block of a pane, highlighted when focused; `n` is its focus key.
pub fn pane_block(pane: Pane, focused: bool, extra: &str) -> Block<'static> {
    let n = Pane::ALL
        .iter()
        .position(|p| *p == pane)
        .map_or(0, |i| i + 1);
    let title = if extra.is_empty() {
        format!(" {n} {} ", pane.title())
    } else {
        format!(" {n} {} · {extra} ", pane.title())
    };
    let style = if focused {
        Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD)
    } else {
        Style::new().fg(Color::DarkGray)
    };
    Block::bordered()
        .border_type(if focused {
            BorderType::Thick
        } else {
            BorderType::Plain
        })
        .border_style(style)
        .title(title)
}

/// Draws the whole screen.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    let a = areas(area, app.ui.focus);
    let buf = frame.buffer_mut();
    bars::TopBar::new(app).render(a.top, buf);
    if let Some(t) = a.tabs {
        bars::Tabs::new(app).render(t, buf);
    }
    if let Some(r) = a.trip {
        (&trip::TripView::new(app)).render(r, buf);
    }
    if let Some(r) = a.prefs {
        (&prefs::PrefsView::new(app)).render(r, buf);
    }
    if let Some(r) = a.solver {
        (&solver::SolverView::new(app)).render(r, buf);
    }
    if let Some(r) = a.results {
        (&results::ResultsView::new(app)).render(r, buf);
    }
    bars::Footer::new(app).render(a.footer, buf);
    if let Some(pos) = overlay::render(app, area, buf) {
        frame.set_cursor_position(pos);
    }
}

/// Shortens `s` to `width` characters, with `…` when cut.
pub fn fit(s: &str, width: usize) -> String {
    let n = s.chars().count();
    if n <= width {
        return s.to_string();
    }
    if width == 0 {
        return String::new();
    }
    let mut out: String = s.chars().take(width - 1).collect();
    out.push('…');
    out
}
