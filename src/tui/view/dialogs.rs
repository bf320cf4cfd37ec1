//! Message boxes (they scroll when long) and the "restore unsaved edits?"
//! dialog of a recovery file; text is word-wrapped here so that the height
//! of a box and how far it scrolls are exact.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::Widget;

use super::fit;
use super::overlay::{centered, popup};
use crate::tui::app::{App, RecoveryOffer};
use crate::tui::keymap::Context;

/// Word-wraps `text` to `width` columns; continuation lines keep the
/// line's indent plus two spaces; a word longer than a line is cut.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(8);
    let indent: String = text.chars().take_while(|c| *c == ' ').collect();
    let cont = format!("{indent}  ");
    let mut out = Vec::new();
    let mut line = indent.clone();
    let mut fresh = true;
    for word in text.split(' ').filter(|w| !w.is_empty()) {
        let mut word: String = word.to_string();
        loop {
            let used = line.chars().count();
            let need = word.chars().count() + usize::from(!fresh);
            if used + need <= width {
                if !fresh {
                    line.push(' ');
                }
                line.push_str(&word);
                fresh = false;
                break;
            }
            if fresh {
                // A word longer than the line: cut it.
                let room = width.saturating_sub(used).max(1);
                let head: String = word.chars().take(room).collect();
                line.push_str(&head);
                word = word.chars().skip(room).collect();
                out.push(std::mem::replace(&mut line, cont.clone()));
                if word.is_empty() {
                    break;
                }
                continue;
            }
            out.push(std::mem::replace(&mut line, cont.clone()));
            fresh = true;
        }
    }
    if !fresh || out.is_empty() {
        out.push(line);
    }
    out
}

/// A message box's popup and its text wrapped to it.
fn message_layout(lines: &[String], area: Rect) -> (Rect, Vec<String>) {
    let outer_w = 100u16.min(area.width.saturating_sub(2)).max(1);
    let text_w = outer_w.saturating_sub(2) as usize;
    let rows: Vec<String> = lines.iter().flat_map(|l| wrap(l, text_w)).collect();
    let r = centered(area, 100, (rows.len() + 3).min(u16::MAX as usize) as u16);
    (r, rows)
}

/// How far a message box on a `size` screen scrolls at most.
pub fn message_max_scroll(lines: &[String], size: (u16, u16)) -> usize {
    let (r, rows) = message_layout(lines, Rect::new(0, 0, size.0, size.1));
    let body_h = r.height.saturating_sub(3) as usize;
    rows.len().saturating_sub(body_h)
}

/// A message box; long ones scroll with ↑↓ (the last line says so).
pub fn render_message(title: &str, lines: &[String], scroll: usize, area: Rect, buf: &mut Buffer) {
    let (r, rows) = message_layout(lines, area);
    let inner = popup(title, r, buf);
    let body_h = inner.height.saturating_sub(1) as usize;
    let max = rows.len().saturating_sub(body_h);
    let first = scroll.min(max);
    for (k, row) in rows.iter().skip(first).take(body_h).enumerate() {
        Line::from(fit(row, inner.width as usize)).render(
            Rect {
                y: inner.y + k as u16,
                height: 1,
                ..inner
            },
            buf,
        );
    }
    let more = if max > 0 {
        format!(
            "↑↓ scroll · lines {}–{} of {} · Enter or Esc closes",
            first + 1,
            (first + body_h).min(rows.len()),
            rows.len()
        )
    } else {
        "Enter or Esc closes".to_string()
    };
    if inner.height > 0 {
        Line::styled(
            fit(&more, inner.width as usize),
            Style::new().fg(Color::Gray),
        )
        .render(
            Rect {
                y: inner.y + inner.height - 1,
                height: 1,
                ..inner
            },
            buf,
        );
    }
}

/// A time for the recovery dialog (`–` in the headless replay, where the clock varies).
fn when(app: &App, t: Option<std::time::SystemTime>) -> String {
    match t {
        _ if app.opts.mask_timings => "–".into(),
        Some(t) => chrono::DateTime::<chrono::Local>::from(t)
            .format("%a %d %b %H:%M:%S")
            .to_string(),
        None => "?".into(),
    }
}

/// "Restore unsaved edits?": what the recovery file holds and the three choices.
pub fn render_recovery(app: &App, offer: &RecoveryOffer, area: Rect, buf: &mut Buffer) {
    let trip = offer
        .trip_path
        .as_ref()
        .map_or("a new trip (never saved)".to_string(), |p| {
            p.display().to_string()
        });
    let saved = if offer.trip_path.as_ref().is_some_and(|p| p.exists()) {
        format!("the trip file was saved {}", when(app, offer.trip_written))
    } else {
        "the trip file does not exist".into()
    };
    let plain = Style::new();
    let mut rows: Vec<(String, Style)> = vec![
        (
            "The planner did not quit cleanly. Unsaved edits of".into(),
            plain.add_modifier(Modifier::BOLD),
        ),
        (format!("  {trip}"), plain),
        (
            format!(
                "are in a recovery file written {}; {saved}:",
                when(app, offer.found.written)
            ),
            plain,
        ),
        (format!("  {}", offer.found.file.display()), plain),
        (
            format!(
                "It has {} event(s) ({}). Compared with the trip file:",
                offer.found.trip.events.len(),
                offer.found.trip.name
            ),
            plain,
        ),
    ];
    rows.extend(offer.changes.iter().map(|c| (format!("  • {c}"), plain)));
    if offer.more > 0 {
        rows.push((
            format!("{} more recovery file(s) of this trip follow.", offer.more),
            Style::new().fg(Color::Yellow),
        ));
    }
    let keys: Vec<String> = app
        .keymap
        .hints(Context::Recovery)
        .iter()
        .map(|(k, a)| format!("{k} {}", a.label()))
        .collect();
    let outer_w = 96u16.min(area.width.saturating_sub(2)).max(1);
    let text_w = outer_w.saturating_sub(2) as usize;
    let mut lines: Vec<(String, Style)> = rows
        .into_iter()
        .flat_map(|(t, st)| wrap(&t, text_w).into_iter().map(move |l| (l, st)))
        .collect();
    lines.push((String::new(), plain));
    let keys_row = (keys.join(" · "), Style::new().fg(Color::Yellow));
    let r = centered(area, 96, (lines.len() + 3).min(u16::MAX as usize) as u16);
    let inner = popup("Restore unsaved edits?", r, buf);
    // The keys always show, on the last line; the text above may be cut.
    let body_h = inner.height.saturating_sub(1) as usize;
    for (k, (text, style)) in lines.iter().take(body_h).enumerate() {
        Line::styled(fit(text, inner.width as usize), *style).render(row(inner, k), buf);
    }
    if inner.height > 0 {
        Line::styled(fit(&keys_row.0, inner.width as usize), keys_row.1)
            .render(row(inner, inner.height as usize - 1), buf);
    }
}

/// Line `k` of an area.
fn row(inner: Rect, k: usize) -> Rect {
    Rect {
        y: inner.y + k as u16,
        height: 1,
        ..inner
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn wrapping_keeps_words_and_indents() {
        assert_eq!(wrap("one two three", 8), ["one two", "  three"]);
        assert_eq!(wrap("  • a b", 20), ["  • a b"]);
        assert_eq!(wrap("", 10), [""]);
        assert_eq!(
            wrap("abcdefghijklmnopqrstuvwxyz", 10),
            ["abcdefghij", "  klmnopqr", "  stuvwxyz"]
        );
        for l in wrap(&"word ".repeat(50), 23) {
            assert!(l.chars().count() <= 23, "{l:?}");
        }
    }
}
