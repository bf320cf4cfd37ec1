//! Overlays: the help (generated from the keymap), forms with their inline
//! messages, the file dialog and the quit dialog; message boxes and the
//! "restore unsaved edits?" dialog are in [`super::dialogs`].

use ratatui::buffer::Buffer;
use ratatui::layout::{Margin, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, BorderType, Clear, Paragraph, Widget, Wrap};

use super::dialogs::{render_message, render_recovery};
use super::fit;
use crate::tui::app::{App, Overlay, Picker, PickerPurpose};
use crate::tui::forms::Form;
use crate::tui::keymap::Context;

/// Columns of form labels.
const LABEL_W: u16 = 18;

/// A centred rectangle of at most `w` × `h` inside `area`.
pub fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width.saturating_sub(2)).max(1);
    let h = h.min(area.height.saturating_sub(2)).max(1);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// A bordered popup with a title over a cleared area; its inside.
pub fn popup(title: &str, area: Rect, buf: &mut Buffer) -> Rect {
    Clear.render(area, buf);
    let block = Block::bordered()
        .border_type(BorderType::Double)
        .border_style(Style::new().fg(Color::Cyan))
        .title(format!(" {title} "));
    let inner = block.inner(area);
    block.render(area, buf);
    inner
}

/// One line of a form: a field, or the message under field i.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FormRow {
    Field(usize),
    Error(usize),
}

fn form_rows(form: &Form) -> Vec<FormRow> {
    let mut rows = Vec::new();
    for (i, f) in form.fields.iter().enumerate() {
        rows.push(FormRow::Field(i));
        if f.error.is_some() {
            rows.push(FormRow::Error(i));
        }
    }
    rows
}

/// The popup of a form, and the first row shown so the focused field is visible.
fn form_layout(form: &Form, area: Rect) -> (Rect, usize, usize) {
    let rows = form_rows(form);
    let extra = 3 + form.notes.len() as u16;
    let r = centered(area, 96, rows.len() as u16 + extra + 2);
    let list_h = r.height.saturating_sub(2 + extra).max(1) as usize;
    let at = rows
        .iter()
        .position(|x| *x == FormRow::Field(form.focus))
        .unwrap_or(0);
    let next = (at + 2).min(rows.len());
    let first = next.saturating_sub(list_h);
    (r, first, list_h)
}

/// The field under a screen row of an open form, for clicks.
pub fn form_field_at(form: &Form, area: Rect, y: u16) -> Option<usize> {
    let (r, first, list_h) = form_layout(form, area);
    let inner = r.inner(Margin::new(1, 1));
    let k = y.checked_sub(inner.y)? as usize;
    if k >= list_h {
        return None;
    }
    match form_rows(form).get(first + k) {
        Some(FormRow::Field(i) | FormRow::Error(i)) => Some(*i),
        None => None,
    }
}

/// The visible part of a value and the cursor column within it.
fn window(value: &str, cursor: usize, width: usize) -> (String, usize) {
    let start = (cursor + 1).saturating_sub(width.max(1));
    (
        value.chars().skip(start).take(width).collect(),
        cursor - start,
    )
}

fn render_form(form: &Form, area: Rect, buf: &mut Buffer) -> Option<(u16, u16)> {
    let (r, first, list_h) = form_layout(form, area);
    let inner = popup(&form.title, r, buf);
    let value_x = inner.x + LABEL_W + 2;
    let value_w = inner.width.saturating_sub(LABEL_W + 2) as usize;
    let mut cursor = None;
    for (k, row) in form_rows(form).iter().skip(first).take(list_h).enumerate() {
        let y = inner.y + k as u16;
        let line = Rect {
            y,
            height: 1,
            ..inner
        };
        match *row {
            FormRow::Field(i) => {
                let f = &form.fields[i];
                let focused = i == form.focus;
                let label_style = if focused {
                    Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD)
                } else {
                    Style::new()
                };
                let label = format!(
                    "{:>w$}: ",
                    fit(&f.label, LABEL_W as usize),
                    w = LABEL_W as usize
                );
                Span::styled(label, label_style).render(line, buf);
                let value_area = Rect {
                    x: value_x,
                    width: value_w as u16,
                    ..line
                };
                if f.choices.is_some() {
                    Span::styled(
                        format!("◀ {} ▶", f.input.value()),
                        Style::new().add_modifier(Modifier::BOLD),
                    )
                    .render(value_area, buf);
                } else {
                    let (shown, cur) = window(f.input.value(), f.input.cursor(), value_w);
                    let style = if focused {
                        Style::new().bg(Color::DarkGray)
                    } else {
                        Style::new()
                    };
                    Span::styled(format!("{shown:<value_w$}"), style).render(value_area, buf);
                    if focused {
                        cursor = Some((value_x + cur as u16, y));
                    }
                }
            }
            FormRow::Error(i) => {
                let msg = form.fields[i].error.as_deref().unwrap_or("");
                Span::styled(
                    fit(&format!("✗ {msg}"), value_w),
                    Style::new().fg(Color::Red),
                )
                .render(
                    Rect {
                        x: value_x,
                        width: value_w as u16,
                        ..line
                    },
                    buf,
                );
            }
        }
    }
    let mut y = inner.y + list_h as u16 + 1;
    let bottom = inner.y + inner.height;
    let w = inner.width as usize;
    if let Some(f) = form.focused()
        && y < bottom
    {
        Line::styled(fit(f.hint, w), Style::new().fg(Color::Gray)).render(
            Rect {
                y,
                height: 1,
                ..inner
            },
            buf,
        );
        y += 1;
    }
    for note in &form.notes {
        if y >= bottom {
            break;
        }
        Line::styled(fit(note, w), Style::new().fg(Color::Yellow)).render(
            Rect {
                y,
                height: 1,
                ..inner
            },
            buf,
        );
        y += 1;
    }
    if y < bottom {
        let keys = "Enter keep · Esc cancel · Tab/↑↓ fields · ←/→ choices";
        Line::styled(fit(keys, w), Style::new().fg(Color::DarkGray)).render(
            Rect {
                y: bottom - 1,
                height: 1,
                ..inner
            },
            buf,
        );
    }
    cursor
}

/// The popup of the file dialog.
fn picker_rect(p: &Picker, area: Rect) -> Rect {
    centered(area, 90, p.entries.len() as u16 + 7)
}

/// The entry under a screen row of the file dialog, for clicks.
pub fn picker_entry_at(p: &Picker, area: Rect, y: u16) -> Option<usize> {
    let inner = picker_rect(p, area).inner(Margin::new(1, 1));
    let k = y.checked_sub(inner.y + 3)? as usize;
    (k < p.entries.len() && k < inner.height.saturating_sub(3) as usize).then_some(k)
}

fn render_picker(app: &App, p: &Picker, area: Rect, buf: &mut Buffer) -> Option<(u16, u16)> {
    let title = match p.purpose {
        PickerPurpose::Open => "Open a trip",
        PickerPurpose::Sample => "Open a sample trip",
        PickerPurpose::SaveAs { .. } => "Save as",
        PickerPurpose::ImportIcs => "Import a calendar (.ics) into this trip",
        PickerPurpose::ExportIcs => "Export the plan as a calendar (.ics)",
        PickerPurpose::ExportGeojson => "Export the plan as GeoJSON",
        PickerPurpose::ExportPlan => "Export the plan as JSON",
    };
    let inner = popup(title, picker_rect(p, area), buf);
    let w = inner.width as usize;
    let row = |k: u16| Rect {
        y: inner.y + k,
        height: 1,
        ..inner
    };
    let label = "path: ";
    let (shown, cur) = window(
        p.input.value(),
        p.input.cursor(),
        w.saturating_sub(label.len()),
    );
    Line::from(vec![
        Span::raw(label),
        Span::styled(shown, Style::new().bg(Color::DarkGray)),
    ])
    .render(row(0), buf);
    let gray = Style::new().fg(Color::Gray);
    let note = match (&p.error, p.purpose) {
        (Some(e), _) => Span::styled(fit(e, w), Style::new().fg(Color::Red)),
        (None, PickerPurpose::SaveAs { .. }) => {
            Span::styled("Enter saves (folders are created)", gray)
        }
        (
            None,
            PickerPurpose::ExportIcs | PickerPurpose::ExportGeojson | PickerPurpose::ExportPlan,
        ) => Span::styled(
            fit("Enter writes the file (a file there is kept as .bak)", w),
            gray,
        ),
        (None, PickerPurpose::ImportIcs) => Span::styled(
            fit(
                "type a path, or choose below; Enter adds its events (u undoes)",
                w,
            ),
            gray,
        ),
        (None, _) if app.dirty() && app.recovery_file().is_some() => Span::styled(
            fit("unsaved changes of this trip stay in its recovery file", w),
            Style::new().fg(Color::Yellow),
        ),
        (None, _) if app.dirty() => Span::styled(
            fit("unsaved changes of this trip will be lost", w),
            Style::new().fg(Color::Yellow),
        ),
        (None, _) => Span::styled(
            fit("type a path, or choose below; Enter opens", w),
            Style::new().fg(Color::Gray),
        ),
    };
    note.render(row(1), buf);
    if !p.purpose.writes() {
        let head = match (p.entries.is_empty(), p.purpose) {
            (true, PickerPurpose::Sample) => "no sample trips found (see EVPLAN_SAMPLES_DIR)",
            (true, PickerPurpose::ImportIcs) => "no .ics files next to the trip or here",
            (true, _) => "no recent files or samples found",
            (false, PickerPurpose::Sample) => "sample trips:",
            (false, PickerPurpose::ImportIcs) => "calendar files next to the trip and here:",
            (false, _) => "recent files and samples:",
        };
        Line::styled(head, Style::new().fg(Color::Cyan)).render(row(2), buf);
    }
    for (k, e) in p
        .entries
        .iter()
        .enumerate()
        .take(inner.height.saturating_sub(3) as usize)
    {
        let sample = app.samples.contains(e);
        let text = format!(
            "{} {}{}",
            if k == p.selected { "▶" } else { " " },
            if sample { "sample: " } else { "" },
            e.display()
        );
        let style = if k == p.selected && p.input.value().is_empty() {
            Style::new().add_modifier(Modifier::REVERSED)
        } else {
            Style::new()
        };
        Line::styled(fit(&text, w), style).render(row(3 + k as u16), buf);
    }
    Some((inner.x + label.len() as u16 + cur as u16, inner.y))
}

/// The help text, generated from the keymap.
fn help_lines(app: &App) -> Vec<Line<'static>> {
    let mut out = vec![
        Line::styled(
            "evplan plans an EV trip: enter events, set the weights, press s.",
            Style::new().add_modifier(Modifier::BOLD),
        ),
        Line::from("Timeline: ═ drive · wait ▒ charging ~ walk [ ] event; km = range on arrival."),
        Line::from(format!(
            "Your keys: {} overrides these.",
            app.dirs
                .as_ref()
                .map_or("keymap.toml in the config folder".into(), |d| d
                    .keymap_file()
                    .display()
                    .to_string())
        )),
    ];
    for (title, rows) in app.keymap.help() {
        out.push(Line::from(""));
        out.push(Line::styled(
            title,
            Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD),
        ));
        for (keys, what) in rows {
            out.push(Line::from(vec![
                Span::styled(format!("  {keys:<18}"), Style::new().fg(Color::Yellow)),
                Span::raw(what),
            ]));
        }
    }
    out
}

/// Draws the open overlay, if any; where the text cursor goes, if it has a text field.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) -> Option<(u16, u16)> {
    match &app.ui.overlay {
        None => None,
        Some(Overlay::Help { scroll }) => {
            let lines = help_lines(app);
            let r = centered(area, 86, lines.len() as u16 + 2);
            let inner = popup("Help: ? or Esc closes, ↑↓ scroll", r, buf);
            let max = lines.len().saturating_sub(inner.height as usize);
            Paragraph::new(lines)
                .scroll(((*scroll).min(max) as u16, 0))
                .render(inner, buf);
            None
        }
        Some(Overlay::Form(f)) => match &f.places {
            Some(list) => {
                render_form(f, area, buf);
                super::places::render_places(list, area, buf);
                None
            }
            None => render_form(f, area, buf),
        },
        Some(Overlay::Picker(p)) => render_picker(app, p, area, buf),
        Some(Overlay::ConfirmQuit) => {
            let r = centered(area, 64, 6);
            let inner = popup("Unsaved changes", r, buf);
            let keys: Vec<String> = app
                .keymap
                .hints(Context::Confirm)
                .iter()
                .map(|(k, a)| format!("{k} {}", a.label()))
                .collect();
            let text = vec![
                Line::from(format!("{} has unsaved changes.", app.doc.trip.name)),
                Line::from(""),
                Line::styled(keys.join(" · "), Style::new().fg(Color::Yellow)),
            ];
            Paragraph::new(text)
                .wrap(Wrap { trim: true })
                .render(inner, buf);
            None
        }
        Some(Overlay::Message {
            title,
            lines,
            scroll,
        }) => {
            render_message(title, lines, *scroll, area, buf);
            None
        }
        Some(Overlay::Recovery(offer)) => {
            render_recovery(app, offer, area, buf);
            None
        }
    }
}
