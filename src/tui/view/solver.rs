//! The solver pane: choice and budget, state, the live readout (phase,
//! iteration, elapsed, best objective, proven gap or quality) and a small
//! chart of the best objective over time (over iterations in the replay).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, Gauge, GraphType, Widget};

use super::{fit, pane_block};
use crate::io::plan::{OPTIMAL_GAP, relative_gap};
use crate::solve::registry::label as solver_label;
use crate::tui::action::Pane;
use crate::tui::app::{App, BUDGETS_S, RunState};

/// The solver pane over the app.
pub struct SolverView<'a> {
    app: &'a App,
}

impl<'a> SolverView<'a> {
    /// The solver pane of the app.
    pub fn new(app: &'a App) -> SolverView<'a> {
        SolverView { app }
    }

    fn choice_line(&self) -> Line<'static> {
        let app = self.app;
        let budget = match app.opts.iterations {
            Some(n) => format!("{n} iterations"),
            None => format!(
                "{} s",
                BUDGETS_S[app.ui.solver.budget.min(BUDGETS_S.len() - 1)]
            ),
        };
        Line::from(vec![
            Span::raw("solver ◀ "),
            Span::styled(
                solver_label(app.solver_name()),
                Style::new().add_modifier(Modifier::BOLD),
            ),
            Span::raw(" ▶  budget "),
            Span::styled(budget, Style::new().add_modifier(Modifier::BOLD)),
            Span::raw(if app.ui.solver.early_stop {
                ""
            } else {
                ", all of it"
            }),
        ])
    }

    fn state_line(&self) -> (String, Style) {
        let app = self.app;
        let r = &app.planner.readout;
        match &app.planner.run {
            RunState::Idle => (
                "idle: s plans the trip".into(),
                Style::new().fg(Color::Gray),
            ),
            RunState::Running { .. } => (
                format!("running {}", solver_label(&r.solver)),
                Style::new().fg(Color::Yellow),
            ),
            RunState::Done if app.plan_is_stale() => (
                "done (the trip changed since: s re-plans)".into(),
                Style::new().fg(Color::Yellow),
            ),
            RunState::Done => ("done".into(), Style::new().fg(Color::Green)),
            RunState::Stopped => (
                "stopped: best plan so far".into(),
                Style::new().fg(Color::Yellow),
            ),
            RunState::Failed(m) => (format!("failed: {m}"), Style::new().fg(Color::Red)),
        }
    }

    fn readout_lines(&self) -> Vec<String> {
        let app = self.app;
        let r = &app.planner.readout;
        let elapsed = if app.opts.mask_timings {
            "–".to_string()
        } else {
            format!("{:.1} s", r.elapsed_s)
        };
        let phase = if r.phase.is_empty() {
            solver_label(&r.solver)
        } else {
            r.phase.clone()
        };
        let mut out = vec![format!("phase {phase} · it {} · {elapsed}", r.iteration)];
        let best = r.best.map_or("–".to_string(), |b| format!("{b:.4}"));
        let mut second = format!("best f {best}");
        if !r.feasible && r.best.is_some() {
            second.push_str(" (infeasible)");
        }
        let gap = match (r.bound, r.best) {
            (Some(b), Some(f)) => Some(relative_gap(f, b)),
            _ => None,
        };
        if r.optimal {
            second.push_str(" · optimal");
        } else if let Some(g) = gap.filter(|g| r.feasible && *g <= OPTIMAL_GAP) {
            second.push_str(&format!(
                " · optimal (gap ≤ {} %, {:.3} %)",
                OPTIMAL_GAP * 100.0,
                g * 100.0
            ));
        } else if let Some(g) = gap {
            second.push_str(&format!(" · gap {:.1}%", g * 100.0));
        }
        if let Some(q) = r.quality {
            second.push_str(&format!(" · quality {q:.3}"));
        }
        out.push(second);
        out
    }

    fn render_chart(&self, area: Rect, buf: &mut Buffer) {
        let r = &self.app.planner.readout;
        let h = &r.history;
        let mask = self.app.opts.mask_timings;
        // The line runs on to "now": the elapsed time (iterations in the replay).
        let now = if mask {
            r.iteration as f64
        } else {
            r.elapsed_s
        };
        let (Some(first), Some(last)) = (h.first(), h.last()) else {
            return;
        };
        let x0 = first.0;
        let x1 = now.max(last.0);
        if x1 <= x0 || area.height < 3 || area.width < 12 {
            return;
        }
        let (lo, hi) = h.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
        let pad = ((hi - lo) * 0.1).max(1e-6);
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(h.len() * 2 + 1);
        for (k, p) in h.iter().enumerate() {
            if k > 0 {
                pts.push((p.0, h[k - 1].1));
            }
            pts.push(*p);
        }
        pts.push((x1, last.1));
        let unit = if mask { "it" } else { "s" };
        let fmt = |x: f64| {
            if !mask && x1 < 10.0 {
                format!("{x:.1}")
            } else {
                format!("{x:.0}")
            }
        };
        let data = Dataset::default()
            .graph_type(GraphType::Line)
            .marker(Marker::Braille)
            .style(Style::new().fg(Color::Cyan))
            .data(&pts);
        Chart::new(vec![data])
            .x_axis(
                Axis::default()
                    .bounds([x0, x1])
                    .labels([fmt(x0), format!("{} {unit}", fmt(x1))])
                    .style(Style::new().fg(Color::Gray)),
            )
            .y_axis(
                Axis::default()
                    .bounds([lo - pad, hi + pad])
                    .labels([format!("{lo:.3}"), format!("{hi:.3}")])
                    .style(Style::new().fg(Color::Gray)),
            )
            .render(area, buf);
    }
}

impl Widget for &SolverView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let block = pane_block(Pane::Solver, app.ui.focus == Pane::Solver, "");
        let inner = block.inner(area);
        block.render(area, buf);
        let w = inner.width as usize;
        let mut y = inner.y;
        let bottom = inner.y + inner.height;
        let mut line = |l: Line<'static>, buf: &mut Buffer| {
            if y < bottom {
                l.render(
                    Rect {
                        y,
                        height: 1,
                        ..inner
                    },
                    buf,
                );
                y += 1;
            }
        };
        line(self.choice_line(), buf);
        let (state, style) = self.state_line();
        if app.busy() && inner.height > 2 {
            let pct = (app.planner.readout.estimate * 100.0)
                .round()
                .clamp(0.0, 100.0) as u16;
            let r = Rect {
                y,
                height: 1,
                ..inner
            };
            Gauge::default()
                .percent(pct)
                .label(fit(&format!("{state} {pct}%"), w))
                .gauge_style(Style::new().fg(Color::Yellow).bg(Color::DarkGray))
                .render(r, buf);
            y += 1;
        } else {
            line(Line::styled(fit(&state, w), style), buf);
        }
        for text in self.readout_lines() {
            if y < bottom {
                Line::from(fit(&text, w)).render(
                    Rect {
                        y,
                        height: 1,
                        ..inner
                    },
                    buf,
                );
                y += 1;
            }
        }
        if y < bottom {
            self.render_chart(
                Rect {
                    y,
                    height: bottom - y,
                    ..inner
                },
                buf,
            );
        }
    }
}
