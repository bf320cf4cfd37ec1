//! The results pane: view tabs, the plan's totals and violations, and the
//! view itself ([`super::timeline`], [`super::legs`], [`super::map`]).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::{fit, legs, map, pane_block, timeline};
use crate::eval::Report;
use crate::tui::action::{Pane, ResultsView as View};
use crate::tui::app::App;

/// The columns of each view tab inside the pane: (view, first column, width).
pub fn tab_spans(area: Rect) -> Vec<(View, u16, u16)> {
    let mut x = area.x + 1;
    View::ALL
        .iter()
        .map(|v| {
            let w = v.title().chars().count() as u16 + 2;
            let out = (*v, x, w);
            x += w + 1;
            out
        })
        .collect()
}

/// The results pane over the app.
pub struct ResultsView<'a> {
    app: &'a App,
}

impl<'a> ResultsView<'a> {
    /// The results pane of the app.
    pub fn new(app: &'a App) -> ResultsView<'a> {
        ResultsView { app }
    }

    fn render_tabs(&self, area: Rect, buf: &mut Buffer) {
        for (v, x, w) in tab_spans(area) {
            if x + w > area.x + area.width {
                break;
            }
            let style = if v == self.app.ui.results.view {
                Style::new()
                    .bg(Color::Cyan)
                    .fg(Color::Black)
                    .add_modifier(Modifier::BOLD)
            } else {
                Style::new().fg(Color::Gray)
            };
            Span::styled(format!(" {} ", v.title()), style).render(
                Rect {
                    x,
                    width: w,
                    height: 1,
                    ..area
                },
                buf,
            );
        }
    }
}

impl Widget for &ResultsView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let stale = if app.plan_is_stale() {
            "stale: the trip changed"
        } else if app.planner.plan.as_ref().is_some_and(|p| p.live) {
            "improving…"
        } else {
            ""
        };
        let block = pane_block(Pane::Results, app.ui.focus == Pane::Results, stale);
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height < 2 {
            return;
        }
        self.render_tabs(Rect { height: 1, ..inner }, buf);
        let Some(plan) = app.planner.plan.as_ref() else {
            let msg = if app.busy() {
                "planning…"
            } else {
                "no plan yet: press s to plan the trip"
            };
            Line::styled(msg, Style::new().fg(Color::Gray)).render(
                Rect {
                    y: inner.y + 1,
                    height: 1,
                    ..inner
                },
                buf,
            );
            return;
        };
        let r = &plan.report;
        let w = inner.width as usize;
        let summary = summary(r, plan.inst.kmax);
        Line::from(fit(&summary, w)).render(
            Rect {
                y: inner.y + 1,
                height: 1,
                ..inner
            },
            buf,
        );
        let mut y = inner.y + 2;
        for v in r.violations.iter().take(3) {
            if y >= inner.y + inner.height {
                break;
            }
            let text = format!("✗ {}", Report::describe(&plan.inst, v));
            Line::styled(fit(&text, w), Style::new().fg(Color::Red)).render(
                Rect {
                    y,
                    height: 1,
                    ..inner
                },
                buf,
            );
            y += 1;
        }
        let body = Rect {
            y,
            height: (inner.y + inner.height).saturating_sub(y),
            ..inner
        };
        if body.height == 0 {
            return;
        }
        match app.ui.results.view {
            View::Timeline => {
                (&timeline::Timeline::new(plan, app.ui.results.scroll)).render(body, buf)
            }
            View::Legs => (&legs::Legs::new(plan, app.ui.results.scroll)).render(body, buf),
            View::Map => (&map::RouteMap::new(plan)).render(body, buf),
        }
    }
}

/// The totals of a plan in one line.
fn summary(r: &Report, kmax: f64) -> String {
    let c = &r.cost;
    let state = if r.violations.is_empty() {
        "feasible"
    } else {
        "INFEASIBLE"
    };
    format!(
        "f {:.4} · {state} · {:.1} km · days {:.0} min · end range {:.0}/{:.0} km · {} charge(s)",
        c.objective,
        c.distance_km,
        c.day_minutes(),
        c.end_range_km,
        kmax,
        c.charges
    )
}
