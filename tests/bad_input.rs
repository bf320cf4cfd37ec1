//! Bad trip files: each fixture in `tests/data/bad/` gets a problem with the
//! exact line, field, code and a fragment of the message; nothing panics.

use std::path::{Path, PathBuf};

use evplan::io::{self, LoadError, Problem};
use proptest::prelude::*;

fn bad(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/bad/{name}.toml"))
}

/// The problems of a file that must not load.
fn problems(path: &Path) -> Vec<Problem> {
    match io::load(path) {
        Ok(loaded) => panic!("{} loaded: {:?}", path.display(), loaded.warnings),
        Err(e @ LoadError::Io { .. }) => panic!("{e}"),
        Err(e) => e.problems().to_vec(),
    }
}

/// (fixture, line, field, code, message fragment): the one error of each fixture.
const CASES: &[(&str, usize, &str, &str, &str)] = &[
    ("syntax", 3, "name", "E001", "TOML syntax error"),
    ("syntax-value", 10, "max_dc_kw", "E001", "TOML syntax error"),
    ("duplicate-key", 9, "reserve_km", "E001", "duplicate key"),
    (
        "unknown-field",
        8,
        "vehicle.reserve",
        "E002",
        "unknown field `reserve`",
    ),
    (
        "unknown-top-level",
        31,
        "weather",
        "E002",
        "unknown field `weather`",
    ),
    (
        "unknown-event-field",
        30,
        "event[0] (dentist).room",
        "E002",
        "unknown field `room`",
    ),
    (
        "wrong-type",
        8,
        "vehicle.reserve_km",
        "E003",
        "expected a number",
    ),
    (
        "wrong-type-plug",
        12,
        "vehicle.plugs[1]",
        "E003",
        "invalid type: integer",
    ),
    (
        "single-brackets",
        23,
        "event",
        "E003",
        "expected [[event]] tables",
    ),
    (
        "missing-field",
        23,
        "event[0] (dentist).end",
        "E004",
        "missing field `end`",
    ),
    (
        "missing-vehicle",
        1,
        "vehicle",
        "E004",
        "missing table [vehicle]",
    ),
    (
        "missing-kind",
        23,
        "event[0] (dentist).kind",
        "E004",
        "missing field `kind`",
    ),
    (
        "candidate-without-name",
        30,
        "event[0] (dentist).candidates[1].name",
        "E004",
        "missing field `name`",
    ),
    (
        "datetime-offset",
        21,
        "start.at",
        "E005",
        "time zone offset",
    ),
    (
        "datetime-garbage",
        26,
        "event[0] (dentist).start",
        "E005",
        "is not a date-time",
    ),
    (
        "duration-negative",
        34,
        "event[1] (shop).duration",
        "E006",
        "negative",
    ),
    (
        "duration-garbage",
        34,
        "event[1] (shop).duration",
        "E006",
        "is not a duration",
    ),
    (
        "location-several",
        30,
        "event[0] (dentist).place",
        "E007",
        "both coordinates and a place",
    ),
    (
        "location-none",
        23,
        "event[0] (dentist)",
        "E007",
        "no location",
    ),
    (
        "travel-both",
        32,
        "travel.detour",
        "E008",
        "both a detour and an explicit matrix",
    ),
    (
        "unknown-kind",
        24,
        "event[0] (dentist).kind",
        "E009",
        "unknown kind \"meeting\"",
    ),
    (
        "format-2",
        2,
        "format",
        "E010",
        "format version 2 is not supported",
    ),
    (
        "negative-walk",
        15,
        "preferences.max_walk_m",
        "E011",
        "not a distance ≥ 0",
    ),
    (
        "negative-cost",
        15,
        "preferences.cost",
        "E011",
        "cost = -0.5 is not a number ≥ 0",
    ),
    ("nan-range", 6, "vehicle.range_km", "E011", "range_km = NaN"),
    (
        "end-before-start",
        27,
        "event[0] (dentist).end",
        "E012",
        "ends before it starts (09:00 > 08:00)",
    ),
    (
        "latitude",
        28,
        "event[0] (dentist).lat",
        "E013",
        "latitude 94.02 is not between -90 and 90",
    ),
    (
        "reserve-above-capacity",
        8,
        "vehicle.reserve_km",
        "E014",
        "the reserve (320 km) is not below the full range (300 km)",
    ),
    (
        "range-above-max",
        6,
        "vehicle.range_km",
        "E015",
        "above the full range",
    ),
    (
        "consumption-zero",
        9,
        "vehicle.consumption_kwh_per_100km",
        "E016",
        "is not a positive number",
    ),
    (
        "station-power-zero",
        35,
        "station[0] (st).power_kw",
        "E017",
        "power 0 kW is not above 0",
    ),
    ("empty-plugs", 12, "vehicle.plugs", "E018", "no plug types"),
    (
        "negative-weight",
        16,
        "preferences.time",
        "E019",
        "weight time = -0.2 is negative",
    ),
    ("zero-weights", 14, "preferences", "E020", "all 0"),
    (
        "walk-speed",
        15,
        "preferences.walk_speed_kmh",
        "E021",
        "walking speed 0 km/h",
    ),
    (
        "duplicate-id",
        25,
        "event[0] (home).id",
        "E022",
        "id \"home\" is already used by a place",
    ),
    (
        "duplicate-station",
        39,
        "station[1] (st).id",
        "E022",
        "id \"st\" is already used by a station",
    ),
    (
        "unknown-place",
        28,
        "event[0] (dentist).place",
        "E023",
        "unknown place \"office\"",
    ),
    (
        "unknown-start-place",
        20,
        "start.place",
        "E023",
        "unknown place \"hom\"",
    ),
    (
        "unknown-candidate-place",
        28,
        "event[0] (dentist).candidates[1].place",
        "E023",
        "unknown place \"gym\"",
    ),
    (
        "empty-candidates",
        28,
        "event[0] (dentist).candidates",
        "E024",
        "no candidates",
    ),
    (
        "overlap",
        34,
        "event[1] (call).start",
        "E025",
        "overlaps the fixed event dentist (09:00 – 10:00)",
    ),
    (
        "overlap-night",
        42,
        "event[2] (party).start",
        "E025",
        "overlaps the separator night-1",
    ),
    (
        "window-too-short",
        36,
        "event[1] (shop).latest",
        "E027",
        "shorter than the duration 2h",
    ),
    (
        "separators-out-of-order",
        44,
        "event[2] (night-0).earliest_departure",
        "E028",
        "separators out of order",
    ),
    (
        "separator-before-start",
        37,
        "event[1] (night-1).min_duration",
        "E029",
        "would begin before the trip starts",
    ),
    (
        "event-before-start",
        26,
        "event[0] (dentist).start",
        "E030",
        "starts before the trip starts (06:00 < 07:00)",
    ),
    (
        "after-deadline",
        30,
        "event[0] (dentist).end",
        "E031",
        "ends after the end deadline (10:00 > 09:30)",
    ),
    (
        "deadline-before-start",
        24,
        "end.latest",
        "E032",
        "the end deadline is before the start",
    ),
    (
        "matrix-duplicate-id",
        32,
        "travel.ids[2]",
        "E033",
        "id \"home\" appears twice",
    ),
    (
        "matrix-shape",
        39,
        "travel.duration_min[1]",
        "E034",
        "row 1 has 1 entries for 2 ids",
    ),
    (
        "matrix-negative",
        35,
        "travel.distance_km[1][0]",
        "E035",
        "-3.4 is not a number of km ≥ 0",
    ),
    (
        "matrix-missing",
        34,
        "travel.ids",
        "E036",
        "no row for \"dentist#1\"",
    ),
    (
        "hash-id",
        25,
        "event[0] (dentist#2).id",
        "E037",
        "contains '#'",
    ),
    (
        "station-no-points",
        37,
        "station[0] (st).points",
        "E038",
        "0 charging points",
    ),
];

#[test]
fn every_fixture_reports_its_problem_exactly() {
    let mut failures = Vec::new();
    for &(name, line, field, code, fragment) in CASES {
        let path = bad(name);
        let found = problems(&path);
        for p in &found {
            println!("{p}");
        }
        let errors: Vec<&Problem> = found.iter().filter(|p| !p.is_warning()).collect();
        let ok = errors.len() == 1 && {
            let p = errors[0];
            p.line == Some(line)
                && p.field == field
                && p.code == code
                && p.message.contains(fragment)
        };
        if !ok {
            let got: Vec<String> = found.iter().map(|p| format!("{p}")).collect();
            failures.push(format!(
                "{name}: want {line} {field} {code} {fragment:?}\n  got {got:#?}"
            ));
        }
        for p in &found {
            assert_eq!(p.file, path.display().to_string());
            assert!(!p.hint.is_empty(), "{name}: no hint in {p}");
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn there_are_enough_fixtures_and_each_is_tested() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let files: Vec<String> = std::fs::read_dir(dir)
        .expect("tests/data/bad exists")
        .filter_map(|e| {
            e.ok()?
                .path()
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
        })
        .collect();
    assert!(files.len() >= 25);
    for f in files.iter().filter(|f| *f != "many-problems") {
        assert!(CASES.iter().any(|c| c.0 == f), "fixture {f} has no case");
    }
}

#[test]
fn many_problems_are_reported_together_in_line_order() {
    let found = problems(&bad("many-problems"));
    let got: Vec<(Option<usize>, &str, &str)> = found
        .iter()
        .map(|p| (p.line, p.field.as_str(), p.code))
        .collect();
    assert_eq!(
        got,
        vec![
            (Some(8), "vehicle.reserve_km", "E014"),
            (Some(21), "place[1] (broken).lat", "E003"),
            (Some(32), "event[0] (dentist).end", "E012"),
            (Some(39), "event[1] (shop).duration", "E006"),
            (Some(46), "event[2] (gym).duraton", "E002"),
            (Some(54), "event[3] (post).place", "E023"),
        ],
        "{found:#?}"
    );
}

#[test]
fn a_problem_reads_file_line_field_cause_hint_and_code() {
    let path = bad("end-before-start");
    let err = io::load(&path).expect_err("does not load");
    let text = err.to_string();
    let want = format!(
        "{}:27: event[0] (dentist).end: ends before it starts (09:00 > 08:00) — make end later than start [E012]",
        path.display()
    );
    assert!(text.starts_with("1 problem in the trip file:"), "{text}");
    assert!(text.contains(&want), "{text}");
}

#[test]
fn warnings_do_not_stop_loading() {
    let text = std::fs::read_to_string(bad("zero-weights")).expect("readable");
    let text = text.replace("distance = 0\n", "distance = 2\n");
    let loaded = io::parse(&text, "weights.toml").expect("loads with a warning");
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    let w = &loaded.warnings[0];
    assert_eq!(
        (w.line, w.field.as_str(), w.code),
        (Some(14), "preferences", "W001")
    );
    assert!(w.is_warning() && w.message.contains("sum to 2"), "{w}");
    // The weights stay as written; users of the trip normalise them.
    assert_eq!(loaded.trip.preferences.distance, 2.0);
}

#[test]
fn a_missing_file_is_an_io_error_naming_the_path() {
    let err = io::load(Path::new("/nonexistent/dir/trip.toml")).expect_err("no file");
    assert!(matches!(err, LoadError::Io { .. }));
    assert!(
        err.to_string().contains("/nonexistent/dir/trip.toml"),
        "{err}"
    );
}

fn good_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/good/week.toml");
    std::fs::read_to_string(path).expect("readable")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn any_text_gives_a_result_not_a_panic(text in "\\PC*") {
        let _ = io::parse(&text, "fuzz.toml");
    }

    #[test]
    fn a_damaged_good_file_gives_problems_with_lines(cut in 0usize..4000, drop in 0usize..200, byte in 0u8..128) {
        let text = good_text();
        let mut lines: Vec<&str> = text.lines().collect();
        if drop < lines.len() {
            lines.remove(drop);
        }
        let mut damaged = lines.join("\n");
        let at = cut.min(damaged.len());
        if damaged.is_char_boundary(at) {
            damaged.insert(at, char::from(byte));
        }
        let n_lines = damaged.lines().count().max(1) + 1;
        if let Err(e) = io::parse(&damaged, "damaged.toml") {
            for p in e.problems() {
                let line = p.line.expect("every problem has a line");
                prop_assert!(line >= 1 && line <= n_lines, "{} of {}", p, n_lines);
                prop_assert!(!p.message.is_empty() && !p.hint.is_empty());
            }
        }
    }
}
