//! Mutated calendars: the fixtures of tests/data/ics/ with lines deleted,
//! repeated, swapped and cut, digits changed and iCalendar fragments put in
//! (seeded, so every run sees the same inputs). `import_ics` must neither
//! panic nor hang on any of them; a trip it imports without errors must
//! write and load again. The cargo-fuzz target `import_ics` does the same
//! without a plan (docs/reliability.md).

use std::panic::{AssertUnwindSafe, catch_unwind};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;

/// Fragments real and hostile calendars hold.
const TOKENS: &[&str] = &[
    "BEGIN:VEVENT",
    "END:VEVENT",
    "BEGIN:VCALENDAR",
    "END:VCALENDAR",
    "BEGIN:VTIMEZONE",
    "RRULE:FREQ=SECONDLY",
    "RRULE:FREQ=MINUTELY;BYSECOND=0,30",
    "RRULE:FREQ=YEARLY;BYWEEKNO=-1;BYDAY=-1SU",
    "RRULE:FREQ=MONTHLY;BYDAY=5FR;BYSETPOS=-1",
    ";COUNT=4294967295",
    ";INTERVAL=65535",
    ";UNTIL=99991231T235959Z",
    ";BYYEARDAY=-366",
    "RDATE;VALUE=PERIOD:20261214T090000Z/PT1H,20261215T090000Z/20261214T090000Z",
    "EXDATE;VALUE=DATE:20261214,00000101",
    "RECURRENCE-ID;RANGE=THISANDFUTURE:20261214T090000",
    "DURATION:P999999999999999999W",
    "DURATION:-P1D",
    "DTSTART:99991231T235959Z",
    "DTSTART:00000101T000000",
    "DTEND;VALUE=DATE:20261231",
    "TZID=\"Europe/Berlin\"",
    "TZID=W. Europe Standard Time",
    "GEO:90;180",
    "X-APPLE-STRUCTURED-LOCATION;X-TITLE=\"a:b;c\":geo:1,2",
    "\r\n ",
    "\n\t",
    "\"",
    ";",
    ":",
    "\u{feff}",
];

/// One mutation of `text`.
fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let i = rng.random_range(0..lines.len());
    match rng.random_range(0..7) {
        0 => {
            lines.remove(i);
        }
        1 => {
            let l = lines[i].clone();
            for _ in 0..rng.random_range(1..4) {
                lines.insert(i, l.clone());
            }
        }
        2 => {
            let j = rng.random_range(0..lines.len());
            lines.swap(i, j);
        }
        3 => {
            let cut = rng.random_range(0..=lines[i].len());
            let cut = (0..=cut)
                .rev()
                .find(|&c| lines[i].is_char_boundary(c))
                .unwrap_or(0);
            lines[i].truncate(cut);
        }
        4 => {
            let digits: Vec<usize> = lines[i]
                .char_indices()
                .filter(|(_, c)| c.is_ascii_digit())
                .map(|(k, _)| k)
                .collect();
            if !digits.is_empty() {
                let k = digits[rng.random_range(0..digits.len())];
                let d = char::from(b'0' + rng.random_range(0..10u8));
                lines[i].replace_range(k..k + 1, &d.to_string());
            }
        }
        5 => {
            let t = TOKENS[rng.random_range(0..TOKENS.len())];
            lines.insert(i, t.to_string());
        }
        _ => {
            let t = TOKENS[rng.random_range(0..TOKENS.len())];
            let at = rng.random_range(0..=lines[i].len());
            let at = (0..=at)
                .rev()
                .find(|&c| lines[i].is_char_boundary(c))
                .unwrap_or(0);
            lines[i].insert_str(at, t);
        }
    }
    let sep = if rng.random_bool(0.5) { "\r\n" } else { "\n" };
    lines.join(sep)
}

/// Imports `text` into the base trip and without one; `Err` with the
/// panic's message.
fn survive(text: &str) -> Result<(), String> {
    let home = ImportOptions {
        home: Some(Coord {
            lat: 49.0,
            lon: 12.0,
        }),
        ..ImportOptions::default()
    };
    let base = base();
    catch_unwind(AssertUnwindSafe(|| {
        for (b, opts) in [
            (Some(&base), ImportOptions::default()),
            (None, home.clone()),
        ] {
            if let Ok(imp) = interop::import_ics(text, b, &opts)
                && imp.issues.iter().all(|i| !i.is_error())
            {
                let written = io::to_toml(&imp.trip);
                if let Err(e) = io::parse(&written, "imported.toml") {
                    panic!("an imported trip does not load again: {e}\n{written}");
                }
            }
        }
    }))
    .map_err(|p| {
        p.downcast_ref::<String>()
            .cloned()
            .or(p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default()
    })
}

/// `n` mutated calendars from seed `seed`; the first failure, with its input.
fn run(n: usize, seed: u64) {
    let mut fixtures: Vec<String> = std::fs::read_dir(data("ics"))
        .expect("tests/data/ics")
        .filter_map(|e| std::fs::read_to_string(e.ok()?.path()).ok())
        .collect();
    fixtures.sort();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for k in 0..n {
        let mut text = fixtures[rng.random_range(0..fixtures.len())].clone();
        for _ in 0..rng.random_range(1..8) {
            text = mutate(&text, &mut rng);
        }
        if let Err(e) = survive(&text) {
            panic!("input {k} (seed {seed}) failed: {e}\n--- input ---\n{text}");
        }
    }
}

#[test]
fn mutated_calendars_neither_panic_nor_hang() {
    run(150, 18);
}

/// The long run: `EVPLAN_MUTATIONS` inputs (default 20,000) from seed
/// `EVPLAN_MUTATION_SEED` (default 1818).
#[test]
#[ignore]
fn many_mutated_calendars_neither_panic_nor_hang() {
    let var = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let n = usize::try_from(var("EVPLAN_MUTATIONS", 20_000)).unwrap_or(20_000);
    run(n, var("EVPLAN_MUTATION_SEED", 1818));
}
