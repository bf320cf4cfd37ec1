//! Fuzz target: any bytes as a calendar → `import_ics`, into a base trip
//! and without one. Nothing may panic or hang; an imported trip whose
//! validation found no error must write and load again.
#![no_main]

use std::sync::OnceLock;

use evplan::interop::{self, ImportOptions};
use evplan::model::{Coord, Trip};
use libfuzzer_sys::fuzz_target;

/// The base trip: tests/data/good/week.toml without its events.
fn base() -> &'static Trip {
    static BASE: OnceLock<Trip> = OnceLock::new();
    BASE.get_or_init(|| {
        let text = include_str!("../../tests/data/good/week.toml");
        let mut trip = evplan::io::parse(text, "week.toml")
            .expect("week.toml loads")
            .trip;
        trip.events.clear();
        trip
    })
}

fuzz_target!(|data: &[u8]| {
    // The CLI reads the file as UTF-8 text; other bytes never reach the importer.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let runs = [
        (Some(base()), ImportOptions::default()),
        (
            None,
            ImportOptions {
                home: Some(Coord {
                    lat: 49.0,
                    lon: 12.0,
                }),
                ..ImportOptions::default()
            },
        ),
    ];
    for (base, opts) in runs {
        match interop::import_ics(text, base, &opts) {
            Ok(imp) => {
                if imp.issues.iter().all(|i| !i.is_error()) {
                    let written = evplan::io::to_toml(&imp.trip);
                    if let Err(e) = evplan::io::parse(&written, "imported.toml") {
                        panic!("an imported trip does not load again: {e}\n{written}");
                    }
                }
            }
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
});
