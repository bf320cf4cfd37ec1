//! Trips for `tests/verify_broken.rs`, built in code (the plans that go with
//! them are the JSON files next to this one).

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};
use evplan::model::{
    Candidate, Charger, Coord, End, Event, EventKind, Location, Place, Preferences, Site, Start,
    Station, Travel, TravelMatrix, Trip, Vehicle,
};

/// 2026-12-14 (a Monday) + `day` days, at h:m.
pub fn at(day: u32, h: u32, m: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(2026, 12, 14 + day)
        .and_then(|d| d.and_hms_opt(h, m, 0))
        .expect("valid test date")
}

fn coord(lat: f64, lon: f64) -> Coord {
    Coord { lat, lon }
}

fn place(id: &str, c: Coord, charger: Option<Charger>) -> Place {
    Place {
        id: id.into(),
        name: id.into(),
        coord: c,
        charger,
    }
}

fn station(id: &str, c: Coord, kw: f64, plugs: &[&str], points: u32) -> Station {
    let plugs = plugs.iter().map(|p| p.to_string()).collect();
    Station {
        tariff: Default::default(),
        id: id.into(),
        name: id.into(),
        coord: c,
        power_kw: kw,
        plugs,
        points,
        source: None,
    }
}

fn event(id: &str, name: &str, kind: EventKind) -> Event {
    Event {
        id: id.into(),
        name: name.into(),
        kind,
    }
}

fn fixed(start: NaiveDateTime, end: NaiveDateTime, location: Location) -> EventKind {
    EventKind::Fixed {
        start,
        end,
        location,
    }
}

fn at_place(id: &str) -> Location {
    Location::Site(Site::Place(id.into()))
}

fn at_coord(lat: f64, lon: f64) -> Location {
    Location::Site(Site::Coord(coord(lat, lon)))
}

/// A symmetric matrix from the upper triangle, `(km, min)` per pair.
fn matrix(ids: &[&str], pairs: &[(&str, &str, f64, f64)]) -> TravelMatrix {
    let n = ids.len();
    let (mut d, mut t) = (vec![vec![0.0; n]; n], vec![vec![0.0; n]; n]);
    let ix = |id: &str| ids.iter().position(|x| *x == id).expect("id in matrix");
    for &(a, b, km, min) in pairs {
        let (i, j) = (ix(a), ix(b));
        (d[i][j], d[j][i], t[i][j], t[j][i]) = (km, km, min, min);
    }
    let ids = ids.iter().map(|s| s.to_string()).collect();
    TravelMatrix {
        ids,
        distance_km: d,
        duration_min: t,
    }
}

/// Dentist (fixed, Mon 9–10), shop (flexible 45 min, two candidates), night
/// at home (separator), gym (fixed, Tue 8–9), with an explicit matrix.
pub fn matrix_trip() -> Trip {
    let dentist = coord(49.0201, 12.0950);
    let shop = EventKind::Flexible {
        duration: TimeDelta::minutes(45),
        earliest: Some(at(0, 8, 0)),
        latest: Some(at(1, 20, 0)),
        location: Location::Candidates(vec![
            Candidate {
                name: "Market Nord".into(),
                site: Site::Coord(coord(49.031, 12.110)),
                source: None,
            },
            Candidate {
                name: "Mall".into(),
                site: Site::Place("mall".into()),
                source: None,
            },
        ]),
    };
    let night = EventKind::Separator {
        latest_arrival: at(0, 19, 0),
        earliest_departure: at(1, 7, 0),
        min_duration: TimeDelta::hours(10),
        location: at_place("home"),
    };
    let ids = ["gym", "home", "dentist", "shop#0", "mall", "unused"];
    let pairs = [
        ("home", "dentist", 10.0, 16.0),
        ("home", "shop#0", 5.0, 10.0),
        ("home", "mall", 8.0, 12.0),
        ("home", "gym", 6.0, 9.0),
        ("dentist", "shop#0", 4.0, 6.0),
        ("dentist", "mall", 12.0, 18.0),
        ("dentist", "gym", 7.0, 11.0),
        ("shop#0", "mall", 9.0, 14.0),
        ("shop#0", "gym", 3.0, 5.0),
        ("mall", "gym", 5.0, 8.0),
    ];
    let wallbox = Charger {
        tariff: Default::default(),
        power_kw: 11.0,
        plug: "Type2".into(),
    };
    Trip {
        format: 1,
        name: "Verify week".into(),
        vehicle: Vehicle {
            range_km: 100.0,
            max_range_km: 400.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 20.0,
            max_dc_kw: 20.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: 1.0,
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences::default(),
        places: vec![
            place("home", coord(49.0134, 12.1016), Some(wallbox)),
            place("gym", coord(49.03, 12.12), None),
            place("mall", coord(49.0, 12.05), None),
        ],
        start: Start {
            place: "home".into(),
            at: at(0, 8, 28),
        },
        end: None,
        events: vec![
            event(
                "dentist",
                "Dentist",
                fixed(at(0, 9, 0), at(0, 10, 0), at_coord(49.0201, 12.0950)),
            ),
            event("shop", "Groceries", shop),
            event("night", "Night at home", night),
            event(
                "sport",
                "Gym",
                fixed(at(1, 8, 0), at(1, 9, 0), at_place("gym")),
            ),
        ],
        stations: vec![
            station("st-a", dentist, 50.0, &["CCS", "Type2"], 4),
            station("st-b", dentist, 22.0, &["Type2"], 2),
            station("st-c", dentist, 150.0, &["CHAdeMO"], 4),
            station("st-d", coord(49.0301, 12.0950), 150.0, &["CCS"], 4),
            station("st-e", dentist, 11.0, &["type2"], 10),
        ],
        travel: Some(Travel::Matrix(matrix(&ids, &pairs))),
    }
}

/// Bakery (flexible, own coordinates), office (fixed, charges at a DC
/// station 111 m away), client (fixed), geographic travel with detour 1.3,
/// consumption factor 1.2 and weights 5:3:2.
pub fn geo_trip() -> Trip {
    let bakery = EventKind::Flexible {
        duration: TimeDelta::minutes(20),
        earliest: None,
        latest: None,
        location: at_coord(49.0250, 12.1016),
    };
    Trip {
        format: 1,
        name: "Geo day".into(),
        vehicle: Vehicle {
            range_km: 200.0,
            max_range_km: 300.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 18.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into()],
            consumption_factor: 1.2,
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences {
            distance: 5.0,
            time: 3.0,
            charge: 2.0,
            ..Preferences::default()
        },
        places: vec![place("home", coord(49.0134, 12.1016), None)],
        start: Start {
            place: "home".into(),
            at: at(0, 8, 0),
        },
        end: Some(End {
            place: None,
            latest: Some(at(0, 18, 0)),
        }),
        events: vec![
            event("bakery", "Bakery", bakery),
            event(
                "office",
                "Office",
                fixed(at(0, 10, 0), at(0, 12, 0), at_coord(49.08, 12.18)),
            ),
            event(
                "client",
                "Client",
                fixed(at(0, 14, 0), at(0, 15, 0), at_coord(49.25, 12.40)),
            ),
        ],
        stations: vec![
            station("st-office", coord(49.0810, 12.1800), 150.0, &["CCS"], 6),
            station("st-client", coord(49.2501, 12.4000), 50.0, &["CHAdeMO"], 2),
        ],
        travel: Some(Travel::Geographic { detour: 1.3 }),
    }
}
