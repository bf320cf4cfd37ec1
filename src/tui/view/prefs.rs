//! The preferences pane: three linked sliders that always sum to 100 %.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::pane_block;
use crate::tui::action::Pane;
use crate::tui::app::App;
use crate::tui::sliders::NAMES;

/// Columns before the bar: marker and name.
const LABEL: u16 = 10;
/// Columns after the bar: ` 100%`.
const VALUE: u16 = 5;

/// The bar of slider `i` inside the pane's inner area.
pub fn bar_area(inner: Rect, i: usize) -> Rect {
    Rect {
        x: inner.x + LABEL,
        y: inner.y + i as u16,
        width: inner.width.saturating_sub(LABEL + VALUE),
        height: 1,
    }
}

/// The slider and value under a screen cell of a pane at `area`:
/// `(slider, Some(percent))` on the bar, `(slider, None)` on its label.
pub fn hit(area: Rect, x: u16, y: u16) -> Option<(usize, Option<i32>)> {
    let inner = area.inner(ratatui::layout::Margin::new(1, 1));
    let i = y.checked_sub(inner.y)? as usize;
    if i > 2 || x < inner.x || x >= inner.x + inner.width {
        return None;
    }
    let bar = bar_area(inner, i);
    if bar.width > 1 && x >= bar.x && x < bar.x + bar.width {
        let pct =
            (i32::from(x - bar.x) * 100 + i32::from(bar.width - 1) / 2) / i32::from(bar.width - 1);
        return Some((i, Some(pct.clamp(0, 100))));
    }
    Some((i, None))
}

/// The preferences pane over the app.
pub struct PrefsView<'a> {
    app: &'a App,
}

impl<'a> PrefsView<'a> {
    /// The preferences pane of the app.
    pub fn new(app: &'a App) -> PrefsView<'a> {
        PrefsView { app }
    }
}

impl Widget for &PrefsView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.app;
        let focused = app.ui.focus == Pane::Prefs;
        let block = pane_block(Pane::Prefs, focused, "weights");
        let inner = block.inner(area);
        block.render(area, buf);
        let pct = app.percentages();
        let colors = [Color::Green, Color::Blue, Color::Yellow];
        for (i, name) in NAMES.iter().enumerate().take(inner.height as usize) {
            let sel = i == app.ui.prefs.selected;
            let mark = if sel && focused { "▶" } else { " " };
            let label_style = if sel {
                Style::new().add_modifier(Modifier::BOLD)
            } else {
                Style::new()
            };
            let row = Rect {
                y: inner.y + i as u16,
                height: 1,
                ..inner
            };
            Line::from(Span::styled(format!("{mark}{name:<9}"), label_style)).render(row, buf);
            let bar = bar_area(inner, i);
            let filled = (u32::from(pct[i]) * u32::from(bar.width) + 50) / 100;
            let text: String = (0..bar.width)
                .map(|k| if u32::from(k) < filled { '█' } else { '░' })
                .collect();
            Line::styled(text, Style::new().fg(colors[i])).render(bar, buf);
            let value = Rect {
                x: bar.x + bar.width,
                width: VALUE.min(inner.width),
                ..row
            };
            Line::from(format!("{:>4}%", pct[i])).render(value, buf);
        }
    }
}
