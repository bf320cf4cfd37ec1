//! The trip pane: a summary of start, end and car, the events in file order
//! grouped by day (each separator is the divider that closes a day), a `!`
//! on events the validator flags, and the selected event's problems.

use chrono::NaiveDateTime;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::{fit, pane_block};
use crate::model::validate::{Issue, Severity};
use crate::model::{Event, EventKind, Location, Site, Trip};
use crate::tui::action::Pane;
use crate::tui::app::App;
use crate::tui::forms::parse::fmt_duration;

/// One line of the event list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Row {
    /// "Day n" heading.
    Day(usize),
    /// Event i (file order).
    Event(usize),
}

/// The list's rows: `Day 1`, events, and `Day n+1` after each separator.
pub fn rows(trip: &Trip) -> Vec<Row> {
    let mut out = vec![Row::Day(1)];
    let mut day = 1;
    for (i, e) in trip.events.iter().enumerate() {
        out.push(Row::Event(i));
        if matches!(e.kind, EventKind::Separator { .. }) {
            day += 1;
            out.push(Row::Day(day));
        }
    }
    out
}

/// Rows above the list (summary) inside the border.
pub const SUMMARY_ROWS: u16 = 2;

/// First list row shown so that `selected_row` is visible in `visible` rows.
pub fn scroll(selected_row: usize, visible: usize) -> usize {
    if visible == 0 {
        selected_row
    } else {
        (selected_row + 1).saturating_sub(visible)
    }
}

/// The list area inside a trip pane of `area`, and how many rows the problems take.
pub fn list_area(area: Rect, problem_rows: u16) -> Rect {
    let inner = area.inner(ratatui::layout::Margin::new(1, 1));
    let h = inner.height.saturating_sub(SUMMARY_ROWS + problem_rows);
    Rect {
        y: inner.y + SUMMARY_ROWS.min(inner.height),
        height: h,
        ..inner
    }
}

/// The event under a screen row of a trip pane, for clicks.
pub fn event_at(app: &App, area: Rect, y: u16) -> Option<usize> {
    let list = list_area(area, problem_rows(app, area));
    if y < list.y || y >= list.y + list.height {
        return None;
    }
    let all = rows(&app.doc.trip);
    let sel_row = all
        .iter()
        .position(|r| *r == Row::Event(app.ui.trip_pane.selected))
        .unwrap_or(0);
    let first = scroll(sel_row, list.height as usize);
    match all.get(first + (y - list.y) as usize) {
        Some(Row::Event(i)) => Some(*i),
        _ => None,
    }
}

/// The problems shown under the list: the selected event's, else the trip's.
fn shown_problems(app: &App) -> Vec<&Issue> {
    let sel = format!("event[{}]", app.ui.trip_pane.selected);
    let mine: Vec<&Issue> = app
        .doc
        .issues
        .iter()
        .filter(|i| {
            i.field.starts_with(&sel)
                && i.field[sel.len()..].chars().next().is_none_or(|c| c == '.')
        })
        .collect();
    if !mine.is_empty() {
        return mine;
    }
    app.doc
        .issues
        .iter()
        .filter(|i| !i.field.starts_with("event["))
        .collect()
}

fn problem_rows(app: &App, area: Rect) -> u16 {
    let n = shown_problems(app).len() as u16;
    n.min(3).min(area.height.saturating_sub(6))
}

/// The trip pane over the app.
pub struct TripView<'a> {
    app: &'a App,
}

impl<'a> TripView<'a> {
    /// The trip pane of the app.
    pub fn new(app: &'a App) -> TripView<'a> {
        TripView { app }
    }

    fn render_summary(&self, area: Rect, buf: &mut Buffer) {
        let t = &self.app.doc.trip;
        let v = &t.vehicle;
        let end = match t.end_latest() {
            Some(l) => format!("{} by {}", t.end_place(), when(l)),
            None => t.end_place().to_string(),
        };
        let dim = Style::new().fg(Color::Gray);
        let l1 = format!("{} {} → {end}", t.start.place, when(t.start.at));
        let errors = self.app.error_count();
        let warnings = self.app.doc.issues.len() - errors;
        let l2 = format!(
            "car {:.0}/{:.0} km, reserve {:.0} · {} stations",
            v.range_km,
            v.max_range_km,
            v.reserve_km,
            t.stations.len()
        );
        let w = area.width as usize;
        Line::styled(fit(&l1, w), dim).render(Rect { height: 1, ..area }, buf);
        let mut spans = vec![Span::styled(l2, dim)];
        if errors > 0 {
            spans.push(Span::styled(
                format!(" · {errors} error(s)"),
                Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
            ));
        }
        if warnings > 0 {
            spans.push(Span::styled(
                format!(" · {warnings} warning(s)"),
                Style::new().fg(Color::Yellow),
            ));
        }
        if area.height > 1 {
            Line::from(spans).render(
                Rect {
                    y: area.y + 1,
                    height: 1,
                    ..area
                },
                buf,
            );
        }
    }

    fn render_list(&self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let all = rows(&app.doc.trip);
        if app.doc.trip.events.is_empty() && area.height > 1 {
            let hint = "no events yet: a adds one, t sets start and end, p the places";
            let r = Rect {
                y: area.y + 1,
                height: 1,
                ..area
            };
            Line::styled(
                fit(hint, area.width as usize),
                Style::new().fg(Color::Yellow),
            )
            .render(r, buf);
        }
        let sel_row = all
            .iter()
            .position(|r| *r == Row::Event(app.ui.trip_pane.selected))
            .unwrap_or(0);
        let first = scroll(sel_row, area.height as usize);
        let focused = app.ui.focus == Pane::Trip;
        for (k, row) in all
            .iter()
            .skip(first)
            .take(area.height as usize)
            .enumerate()
        {
            let r = Rect {
                y: area.y + k as u16,
                height: 1,
                ..area
            };
            match *row {
                Row::Day(n) => {
                    let date = day_start(&app.doc.trip, n)
                        .map(|d| d.format(" · %a %d %b").to_string())
                        .unwrap_or_default();
                    let text = format!("Day {n}{date}");
                    Line::styled(
                        fit(&text, r.width as usize),
                        Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD),
                    )
                    .render(r, buf);
                }
                Row::Event(i) => {
                    let selected = i == app.ui.trip_pane.selected && app.ui.overlay.is_none();
                    let line = self.event_line(i, r.width as usize, selected && focused);
                    line.render(r, buf);
                }
            }
        }
    }

    fn event_line(&self, i: usize, width: usize, highlight: bool) -> Line<'static> {
        let app = self.app;
        let e = &app.doc.trip.events[i];
        let flagged = app.doc.issues.iter().any(|is| {
            is.severity == Severity::Error
                && is
                    .field
                    .strip_prefix(&format!("event[{i}]"))
                    .is_some_and(|r| r.is_empty() || r.starts_with('.'))
        });
        let mark = if flagged {
            "!"
        } else if i == app.ui.trip_pane.selected {
            ">"
        } else {
            " "
        };
        let body = describe(e, self.planned_begin(i));
        let text = fit(&format!("{mark}{body}"), width);
        let mut style = match e.kind {
            EventKind::Separator { .. } => Style::new().fg(Color::Magenta),
            _ => Style::new(),
        };
        if flagged {
            style = style.fg(Color::Red);
        }
        if highlight {
            style = style.add_modifier(Modifier::REVERSED);
        }
        Line::styled(format!("{text:<width$}"), style)
    }

    /// When the current (not stale) plan begins event `i`.
    fn planned_begin(&self, i: usize) -> Option<NaiveDateTime> {
        let plan = self
            .app
            .planner
            .plan
            .as_ref()
            .filter(|_| !self.app.plan_is_stale())?;
        let stop = plan.report.stops.iter().find(|s| s.stop.ev as usize == i)?;
        Some(plan.inst.at(stop.visit.begin))
    }

    fn render_problems(&self, area: Rect, buf: &mut Buffer) {
        for (k, issue) in shown_problems(self.app)
            .iter()
            .take(area.height as usize)
            .enumerate()
        {
            let color = if issue.severity == Severity::Error {
                Color::Red
            } else {
                Color::Yellow
            };
            let text = format!("{} {}: {}", issue.code, issue.field, issue.message);
            let r = Rect {
                y: area.y + k as u16,
                height: 1,
                ..area
            };
            Line::styled(fit(&text, r.width as usize), Style::new().fg(color)).render(r, buf);
        }
    }
}

impl Widget for &TripView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let n = app.doc.trip.events.len();
        let block = pane_block(
            Pane::Trip,
            app.ui.focus == Pane::Trip,
            &format!("{n} events"),
        );
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height == 0 {
            return;
        }
        self.render_summary(
            Rect {
                height: SUMMARY_ROWS.min(inner.height),
                ..inner
            },
            buf,
        );
        let prob = problem_rows(app, area);
        let list = list_area(area, prob);
        self.render_list(list, buf);
        if prob > 0 {
            let r = Rect {
                y: list.y + list.height,
                height: prob,
                ..inner
            };
            self.render_problems(r, buf);
        }
    }
}

/// `Mon 09:00`.
pub fn when(t: NaiveDateTime) -> String {
    t.format("%a %H:%M").to_string()
}

/// The date a day starts: day 1 the trip's start, day n the (n−1)th separator's departure.
pub fn day_start(trip: &Trip, day: usize) -> Option<NaiveDateTime> {
    if day <= 1 {
        return Some(trip.start.at);
    }
    trip.events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Separator {
                earliest_departure, ..
            } => Some(earliest_departure),
            _ => None,
        })
        .nth(day - 2)
}

/// Where an event is, shortly.
fn place_text(e: &Event) -> String {
    match e.location() {
        Location::Site(Site::Place(p)) => format!("@ {p}"),
        Location::Site(Site::Coord(c)) => format!("@ {:.3},{:.3}", c.lat, c.lon),
        Location::Candidates(cs) => format!("@ {} candidates", cs.len()),
        Location::Category(q) => format!("@ {} near {} (F: enrich)", q.category, q.near),
    }
}

/// One event as a list line (without the marker column).
pub fn describe(e: &Event, planned: Option<NaiveDateTime>) -> String {
    let plan = planned
        .map(|t| format!(" → {}", when(t)))
        .unwrap_or_default();
    match &e.kind {
        EventKind::Fixed { start, end, .. } => {
            format!(
                "fix  {}–{} {} {}",
                when(*start),
                end.format("%H:%M"),
                e.name,
                place_text(e)
            )
        }
        EventKind::Flexible {
            duration,
            earliest,
            latest,
            ..
        } => {
            let window = match (earliest, latest) {
                (None, None) => String::new(),
                (a, b) => format!(
                    " [{}–{}]",
                    a.map_or("…".to_string(), when),
                    b.map_or("…".to_string(), when)
                ),
            };
            format!(
                "flex {:<6} {}{plan}{window} {}",
                fmt_duration(*duration),
                e.name,
                place_text(e)
            )
        }
        EventKind::Separator {
            latest_arrival,
            earliest_departure,
            ..
        } => format!(
            "── {} · by {} · leave {} {} ──",
            e.name,
            when(*latest_arrival),
            when(*earliest_departure),
            place_text(e)
        ),
    }
}
