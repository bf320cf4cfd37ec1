//! The list of place-search matches over the event form.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::Widget;

use super::fit;
use super::overlay::{centered, popup};
use crate::tui::forms::places::PlaceList;

/// Draws the matches: name, categories, address, coordinates; the selected one highlighted.
pub fn render_places(list: &PlaceList, area: Rect, buf: &mut Buffer) {
    let rows = list.hits.len() as u16 * 2 + 2;
    let r = centered(area, 90, rows + 2);
    let title = format!(
        "OSM places matching \"{}\": Enter picks, Esc closes",
        list.query
    );
    let inner = popup(&title, r, buf);
    let w = inner.width as usize;
    let per_page = (inner.height.saturating_sub(1) / 2).max(1) as usize;
    let first = list.selected.saturating_sub(per_page - 1);
    for (k, hit) in list.hits.iter().enumerate().skip(first).take(per_page) {
        let y = inner.y + ((k - first) * 2) as u16;
        let style = if k == list.selected {
            Style::new()
                .bg(Color::DarkGray)
                .add_modifier(Modifier::BOLD)
        } else {
            Style::new()
        };
        let dist = hit
            .distance_m
            .map(|m| format!("  {:.1} km", m / 1000.0))
            .unwrap_or_default();
        let head = format!("{}  [{}]{dist}", hit.name, hit.categories.join(", "));
        let address = if hit.address.is_empty() {
            "-"
        } else {
            &hit.address
        };
        let tail = format!(
            "    {address}  {:.5}, {:.5}  osm:{}",
            hit.coord.lat, hit.coord.lon, hit.osm
        );
        Line::styled(fit(&head, w), style).render(
            Rect {
                y,
                height: 1,
                ..inner
            },
            buf,
        );
        if y + 1 < inner.y + inner.height {
            Line::styled(fit(&tail, w), Style::new().fg(Color::Gray)).render(
                Rect {
                    y: y + 1,
                    height: 1,
                    ..inner
                },
                buf,
            );
        }
    }
}
