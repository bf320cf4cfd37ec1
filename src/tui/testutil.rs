//! Fixtures shared by the TUI's unit tests.

use chrono::NaiveDate;

use super::app::{App, Options};
use super::keymap::Keymap;
use crate::model::Trip;

/// The two-day trip of `tests/replay/trips/two-days.toml`.
pub fn two_days() -> Trip {
    let text = include_str!("../../tests/replay/trips/two-days.toml");
    match crate::io::parse(text, "two-days.toml") {
        Ok(l) => l.trip,
        Err(e) => panic!("fixture does not load: {e}"),
    }
}

/// Deterministic options: masked timings, seed 1, 50 iterations, 2026-12-14.
pub fn options() -> Options {
    Options {
        mask_timings: true,
        seed: 1,
        iterations: Some(50),
        today: NaiveDate::from_ymd_opt(2026, 12, 14).unwrap_or_default(),
        base_dir: None,
        tz: crate::interop::tz::DEFAULT_TZ,
    }
}

/// An app on a new trip, default keys, no folders.
pub fn app() -> App {
    App::new(options(), Keymap::default(), None)
}
