//! Trip files: every good fixture loads, and `load(save(t)) == t`.

use std::path::{Path, PathBuf};

use evplan::io;

fn good_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/good");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/data/good exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_good_file_round_trips() {
    let files = good_files();
    assert!(files.len() >= 3, "fixtures: {files:?}");
    for file in files {
        let loaded = match io::load(&file) {
            Ok(l) => l,
            Err(e) => panic!("{} does not load:\n{e}", file.display()),
        };
        let text = io::to_toml(&loaded.trip);
        println!("{text}");
        let again = io::parse(&text, "saved.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(again.trip, loaded.trip, "{}", file.display());
    }
}

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};
use evplan::model::{
    Candidate, Charger, Coord, CurvePoint, Curves, End, Event, EventKind, Location, Place,
    Preferences, Site, Start, Station, Tariff, Travel, TravelMatrix, Trip, Vehicle,
};
use proptest::prelude::*;

fn at(day: u32, h: u32, m: u32, s: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(2026, 12, day)
        .and_then(|d| d.and_hms_opt(h, m, s))
        .expect("valid date")
}

/// A trip that uses every field of the format, with awkward values.
fn every_field() -> Trip {
    let home = Place {
        id: "home".into(),
        name: "Home \"sweet\" home \\ ünïcödé\n2nd line\ttab".into(),
        coord: Coord {
            lat: 49.013_4,
            lon: 12.101_6,
        },
        charger: Some(Charger {
            tariff: Tariff {
                price_per_kwh: Some(0.31),
                session_fee: None,
            },
            power_kw: 11.0,
            plug: "Type2".into(),
        }),
    };
    let hotel = Place {
        id: "hotel".into(),
        name: "hotel".into(),
        coord: Coord {
            lat: -33.868_820_000_000_01,
            lon: 151.209_296,
        },
        charger: None,
    };
    let fixed = Event {
        id: "dentist".into(),
        name: "Dentist 'Dr. X'".into(),
        kind: EventKind::Fixed {
            start: at(14, 9, 0, 0),
            end: at(14, 10, 0, 30),
            location: Location::Site(Site::Coord(Coord {
                lat: 0.1 + 0.2,
                lon: 1e-7,
            })),
        },
    };
    let typed = Event {
        id: "groceries".into(),
        name: "groceries".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::seconds(2705) + TimeDelta::milliseconds(250),
            earliest: Some(at(14, 8, 0, 0)),
            latest: Some(at(16, 20, 0, 0)),
            location: Location::Candidates(vec![
                Candidate {
                    name: "Market Nord".into(),
                    site: Site::Coord(Coord {
                        lat: 49.031,
                        lon: 12.11,
                    }),
                    source: None,
                },
                Candidate {
                    name: "At the hotel".into(),
                    site: Site::Place("hotel".into()),
                    source: Some("osm:way/7".into()),
                },
            ]),
        },
    };
    let open = Event {
        id: "post".into(),
        name: "Post".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::zero(),
            earliest: None,
            latest: None,
            location: Location::Site(Site::Place("home".into())),
        },
    };
    let night = Event {
        id: "night-1".into(),
        name: "Night".into(),
        kind: EventKind::Separator {
            latest_arrival: at(14, 19, 0, 0),
            earliest_departure: at(15, 7, 0, 0),
            min_duration: TimeDelta::hours(10) + TimeDelta::minutes(1) + TimeDelta::seconds(1),
            location: Location::Site(Site::Place("home".into())),
        },
    };
    let long = Event {
        id: "conference".into(),
        name: "conference".into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::days(40),
            earliest: None,
            latest: None,
            location: Location::Site(Site::Place("hotel".into())),
        },
    };
    Trip {
        format: 1,
        name: "Every field".into(),
        vehicle: Vehicle {
            range_km: 180.5,
            max_range_km: 400.0,
            reserve_km: 25.125,
            consumption_kwh_per_100km: 16.9,
            max_dc_kw: 100.0,
            max_ac_kw: 7.4,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: 1.15,
            curves: Curves {
                dc: Some(vec![
                    CurvePoint {
                        soc_pct: 0.0,
                        kw: 80.5,
                    },
                    CurvePoint {
                        soc_pct: 55.25,
                        kw: 100.0,
                    },
                    CurvePoint {
                        soc_pct: 100.0,
                        kw: 12.0,
                    },
                ]),
                ac: Some(vec![
                    CurvePoint {
                        soc_pct: 0.0,
                        kw: 7.4,
                    },
                    CurvePoint {
                        soc_pct: 100.0,
                        kw: 3.0,
                    },
                ]),
            },
            preset: None,
        },
        preferences: Preferences {
            distance: 0.1,
            time: 0.7,
            charge: 0.2,
            epsilon: 1e-4,
            cost: 0.35,
            walk_speed_kmh: 4.2,
            max_walk_m: 750.0,
            backup_buffer_m: 0.0,
        },
        places: vec![home, hotel],
        start: Start {
            place: "home".into(),
            at: at(14, 7, 0, 0),
        },
        end: Some(End {
            place: Some("hotel".into()),
            latest: Some(at(18, 22, 0, 0) + TimeDelta::days(60)),
        }),
        events: vec![fixed, typed, night, open, long],
        stations: vec![
            Station {
                tariff: Tariff {
                    price_per_kwh: Some(0.59),
                    session_fee: Some(1.5),
                },
                id: "st-dom".into(),
                name: "Dom car park".into(),
                coord: Coord {
                    lat: 49.0195,
                    lon: 12.0972,
                },
                power_kw: 50.0,
                plugs: vec!["CCS".into(), "Type2".into()],
                points: 4,
                source: Some("osm:node/123".into()),
            },
            Station {
                tariff: Default::default(),
                id: "st-1".into(),
                name: "st-1".into(),
                coord: Coord {
                    lat: 49.0,
                    lon: 12.0,
                },
                power_kw: 22.0,
                plugs: vec!["Type2".into()],
                points: 1,
                source: None,
            },
        ],
        travel: Some(Travel::Geographic { detour: 1.35 }),
    }
}

fn round_trip(trip: &Trip) -> Trip {
    let text = io::to_toml(trip);
    match io::parse(&text, "saved.toml") {
        Ok(loaded) => loaded.trip,
        Err(e) => panic!("{e}\n--- text ---\n{text}"),
    }
}

#[test]
fn a_trip_with_every_field_round_trips_exactly() {
    let trip = every_field();
    assert_eq!(round_trip(&trip), trip);
}

#[test]
fn optional_parts_round_trip_absent_and_present() {
    let mut trip = every_field();
    trip.end = None;
    trip.travel = None;
    trip.stations.clear();
    assert_eq!(round_trip(&trip), trip);
    trip.end = Some(End {
        place: None,
        latest: None,
    });
    assert_eq!(round_trip(&trip), trip);
    trip.end = Some(End {
        place: Some("home".into()),
        latest: None,
    });
    assert_eq!(round_trip(&trip), trip);
}

#[test]
fn an_explicit_matrix_round_trips_exactly() {
    let mut trip = every_field();
    let ids: Vec<String> = ["home", "hotel", "dentist", "groceries#0"]
        .map(String::from)
        .to_vec();
    let odd = [
        0.0,
        0.1 + 0.2,
        1e-300,
        123_456_789.123_456_78,
        2f64.powi(60),
        5e-324,
    ];
    let cell = |i: usize, j: usize| {
        if i == j {
            0.0
        } else {
            odd[(i * 3 + j) % odd.len()]
        }
    };
    trip.travel = Some(Travel::Matrix(TravelMatrix {
        distance_km: (0..4)
            .map(|i| (0..4).map(|j| cell(i, j)).collect())
            .collect(),
        duration_min: (0..4)
            .map(|i| (0..4).map(|j| cell(j, i) * 2.0).collect())
            .collect(),
        ids,
    }));
    let back = round_trip(&trip);
    assert_eq!(back, trip);
    let (Some(Travel::Matrix(a)), Some(Travel::Matrix(b))) = (&back.travel, &trip.travel) else {
        panic!("matrix expected");
    };
    for (ra, rb) in a.distance_km.iter().zip(&b.distance_km) {
        for (x, y) in ra.iter().zip(rb) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
}

#[test]
fn the_text_is_in_the_layout_of_the_design() {
    let text = io::to_toml(&every_field());
    for line in [
        "format = 1\n",
        "[vehicle]\n",
        "consumption_factor = 1.15\n",
        "[preferences]\n",
        "charger = { power_kw = 11, plug = \"Type2\", price_per_kwh = 0.31 }\n",
        "dc_curve = [[0, 80.5], [55.25, 100], [100, 12]]\n",
        "ac_curve = [[0, 7.4], [100, 3]]\n",
        "price_per_kwh = 0.59\n",
        "session_fee = 1.5\n",
        "at = 2026-12-14T07:00:00\n",
        "end = 2026-12-14T10:00:30\n",
        "duration = \"45m 5s 250ms\"\n",
        "min_duration = \"10h 1m 1s\"\n",
        "  { name = \"At the hotel\", place = \"hotel\", source = \"osm:way/7\" },\n",
        "points = 4\nsource = \"osm:node/123\"\n",
        "detour = 1.35\n",
    ] {
        assert!(text.contains(line), "{line:?} not in\n{text}");
    }
    // Events in the user's order; default names and points are left out.
    let order: Vec<usize> = [
        "\"dentist\"",
        "\"groceries\"",
        "\"night-1\"",
        "\"post\"",
        "\"conference\"",
    ]
    .iter()
    .map(|id| text.find(&format!("id = {id}")).expect("event written"))
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{text}");
    assert!(
        !text.contains("name = \"st-1\"") && !text.contains("points = 1\n"),
        "{text}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

    #[test]
    fn random_values_round_trip(
        name in "\\PC*",
        lat in -90.0f64..=90.0,
        lon in -180.0f64..=180.0,
        consumption in 0.001f64..1e6,
        secs in 0i64..10_000_000,
        nanos in 0i64..1_000_000_000,
        minute in 0i64..(60 * 24 * 365 * 50),
    ) {
        let mut trip = every_field();
        trip.name = name.clone();
        trip.places[1].name = name;
        trip.places[1].coord = Coord { lat, lon };
        trip.vehicle.consumption_kwh_per_100km = consumption;
        if let EventKind::Flexible { duration, .. } = &mut trip.events[3].kind {
            *duration = TimeDelta::seconds(secs) + TimeDelta::nanoseconds(nanos);
        }
        trip.start.at = NaiveDate::from_ymd_opt(2000, 1, 1)
            .and_then(|d| d.and_hms_opt(0, 0, 0))
            .expect("valid")
            + TimeDelta::minutes(minute)
            + TimeDelta::nanoseconds(nanos);
        trip.events.retain(|e| matches!(e.kind, EventKind::Flexible { earliest: None, latest: None, .. }));
        trip.end = None;
        prop_assert_eq!(round_trip(&trip), trip);
    }
}

fn folder_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn save_is_atomic_and_keeps_the_previous_version() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("week.toml");
    let first = every_field();
    io::save(&first, &path).expect("first save");
    assert_eq!(
        folder_files(dir.path()),
        ["week.toml"],
        "no backup without a previous file"
    );
    assert_eq!(io::load(&path).expect("loads").trip, first);

    let mut second = first.clone();
    second.name = "Second version".into();
    io::save(&second, &path).expect("second save");
    assert_eq!(
        folder_files(dir.path()),
        ["week.toml", "week.toml.bak"],
        "no temporary files left"
    );
    assert_eq!(io::load(&path).expect("loads").trip, second);
    assert_eq!(io::backup_path(&path), dir.path().join("week.toml.bak"));
    assert_eq!(
        io::load(&io::backup_path(&path))
            .expect("backup loads")
            .trip,
        first
    );

    let mut third = second.clone();
    third.name = "Third".into();
    io::save(&third, &path).expect("third save");
    assert_eq!(
        io::load(&io::backup_path(&path))
            .expect("backup loads")
            .trip,
        second
    );
}

#[test]
fn a_failed_save_leaves_the_original_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("trip.toml");
    std::fs::write(&path, "# the user's own file\n").expect("write original");
    // A directory where the backup should go makes keeping the backup fail
    // (this works even as root, where permissions do not).
    std::fs::create_dir(dir.path().join("trip.toml.bak")).expect("block the backup");
    std::fs::write(dir.path().join("trip.toml.bak/x"), "x").expect("non-empty");
    let err = io::save(&every_field(), &path).expect_err("save must fail");
    assert!(
        err.to_string().contains(&path.display().to_string()),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&path).expect("readable"),
        "# the user's own file\n"
    );
    assert_eq!(
        folder_files(dir.path()),
        ["trip.toml", "trip.toml.bak"],
        "temporary file removed"
    );
}

#[test]
fn save_into_a_read_only_folder_fails_with_the_original_intact() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("trip.toml");
    std::fs::write(&path, "# original\n").expect("write original");
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o555)).expect("chmod");
    let probe = dir.path().join("probe");
    let enforced = std::fs::write(&probe, "").is_err();
    let result = io::save(&every_field(), &path);
    let _ = std::fs::remove_file(&probe);
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o755))
        .expect("chmod back");
    if enforced {
        let err = result.expect_err("a read-only folder cannot be written");
        assert!(
            err.to_string().contains(&path.display().to_string()),
            "{err}"
        );
        assert!(err.to_string().contains("temporary file"), "{err}");
        assert_eq!(
            std::fs::read_to_string(&path).expect("readable"),
            "# original\n"
        );
        assert_eq!(folder_files(dir.path()), ["trip.toml"]);
    } else {
        // Running as root: permissions are not enforced, so the save succeeds;
        // `a_failed_save_leaves_the_original_untouched` covers the failure path.
        result.expect("save succeeds where the folder is writable after all");
        assert_eq!(io::load(&path).expect("loads").trip, every_field());
    }
}

#[test]
fn save_into_a_missing_folder_names_the_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("no/such/folder/trip.toml");
    let err = io::save(&every_field(), &path).expect_err("no folder");
    assert!(
        err.to_string().contains("no/such/folder/trip.toml"),
        "{err}"
    );
}
