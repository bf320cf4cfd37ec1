//! Public charging stations: powers, plugs, points, and where they stand.

use rand::Rng;
use rand::seq::{IndexedRandom, SliceRandom};
use rand_chacha::ChaCha8Rng;

use super::city::CityData;
use super::spec::random_point;
use super::{Anchor, StationOrigin, geo};
use crate::model::{Coord, Station};

/// Station powers, kW, and how often each is drawn.
const POWERS: &[(f64, f64)] = &[(11.0, 0.25), (22.0, 0.35), (50.0, 0.25), (150.0, 0.15)];

/// Share of the extra stations that stand near a location (the rest are
/// anywhere in the city).
const ANCHORED_SHARE: f64 = 0.85;

/// A location that stations can be put near.
#[derive(Debug, Clone)]
pub(super) struct Loc {
    /// Location id (event id, `event#k` or place id).
    pub id: String,
    /// Where.
    pub coord: Coord,
    /// Area name, for the station's name.
    pub area: String,
}

/// A station that must exist for the reference schedule.
#[derive(Debug, Clone)]
pub(super) struct Required {
    /// Near which location.
    pub loc: Loc,
    /// Distance range from it, m.
    pub walk_m: (f64, f64),
    /// Powers to choose from, kW.
    pub powers: &'static [f64],
    /// Name prefix (the area is appended).
    pub label: &'static str,
}

/// Whether a station offers one of the car's plugs (case-insensitive).
pub(super) fn compatible(plugs: &[String], car: &[String]) -> bool {
    plugs
        .iter()
        .any(|p| car.iter().any(|c| c.eq_ignore_ascii_case(p)))
}

/// Plugs and number of points for a station of this power.
fn plugs_and_points(rng: &mut ChaCha8Rng, power: f64) -> (Vec<String>, u32) {
    let names: &[&str] = if power <= 22.0 {
        &["Type2"]
    } else if power < 100.0 {
        match rng.random_range(0..10) {
            0..=5 => &["CCS", "CHAdeMO", "Type2"],
            6..=7 => &["CCS", "CHAdeMO"],
            _ => &["CCS"],
        }
    } else if rng.random_bool(0.8) {
        &["CCS"]
    } else {
        &["CCS", "CHAdeMO"]
    };
    let points = if power <= 22.0 {
        rng.random_range(1..=8)
    } else if power < 100.0 {
        rng.random_range(1..=4)
    } else {
        rng.random_range(2..=8)
    };
    (names.iter().map(|s| s.to_string()).collect(), points)
}

/// A power from [`POWERS`].
fn random_power(rng: &mut ChaCha8Rng) -> f64 {
    let mut x = rng.random::<f64>();
    for &(p, w) in POWERS {
        if x < w {
            return p;
        }
        x -= w;
    }
    22.0
}

/// A name for a station of this power in an area.
fn station_name(rng: &mut ChaCha8Rng, power: f64, area: &str) -> String {
    let kinds: &[&str] = if power <= 22.0 {
        &[
            "Car park",
            "Street charger",
            "Supermarket car park",
            "Garage",
        ]
    } else if power < 100.0 {
        &["Fast charger", "Car park fast charger", "Retail park"]
    } else {
        &["Charging park", "HPC hub"]
    };
    let kind = kinds.choose(rng).copied().unwrap_or("Charger");
    format!("{kind} {area}")
}

/// A station at a random bearing `walk` metres from `near`.
fn station_near(rng: &mut ChaCha8Rng, near: Coord, walk: f64) -> Coord {
    let bearing = rng.random_range(0.0..std::f64::consts::TAU);
    geo::rounded(geo::offset(near, bearing, walk))
}

/// Places the required stations, then extra ones up to `target` in all;
/// returns them shuffled with ids `st-1`, `st-2`, ... and their origins.
pub(super) fn place(
    rng: &mut ChaCha8Rng,
    city: &CityData,
    locs: &[Loc],
    required: &[Required],
    target: usize,
    car_plugs: &[String],
) -> (Vec<Station>, Vec<StationOrigin>) {
    let mut out: Vec<(Station, StationOrigin)> = Vec::with_capacity(target.max(required.len()));
    for req in required {
        let mut power = req.powers.choose(rng).copied().unwrap_or(22.0);
        let (mut plugs, mut points) = plugs_and_points(rng, power);
        for _ in 0..10 {
            if compatible(&plugs, car_plugs) {
                break;
            }
            power = req.powers.choose(rng).copied().unwrap_or(22.0);
            (plugs, points) = plugs_and_points(rng, power);
        }
        if !compatible(&plugs, car_plugs) {
            power = 22.0;
            plugs = vec!["Type2".to_string()];
        }
        let walk = rng.random_range(req.walk_m.0..=req.walk_m.1);
        let coord = station_near(rng, req.loc.coord, walk);
        let name = format!("{} {}", req.label, req.loc.area);
        out.push(anchored(name, coord, power, plugs, points, &req.loc, walk));
    }
    while out.len() < target {
        let power = random_power(rng);
        let (plugs, points) = plugs_and_points(rng, power);
        if !locs.is_empty() && rng.random_bool(ANCHORED_SHARE) {
            let loc = &locs[rng.random_range(0..locs.len())];
            let walk = rng.random_range(100.0..=500.0);
            let coord = station_near(rng, loc.coord, walk);
            let name = station_name(rng, power, &loc.area);
            out.push(anchored(name, coord, power, plugs, points, loc, walk));
        } else {
            let (area, coord) = random_point(rng, city);
            let name = station_name(rng, power, &area);
            let station = Station {
                tariff: Default::default(),
                id: String::new(),
                name,
                coord,
                power_kw: power,
                plugs,
                points,
                source: None,
            };
            let origin = StationOrigin {
                station: String::new(),
                near: None,
            };
            out.push((station, origin));
        }
    }
    out.shuffle(rng);
    out.into_iter()
        .enumerate()
        .map(|(k, (mut s, mut o))| {
            s.id = format!("st-{}", k + 1);
            o.station = s.id.clone();
            (s, o)
        })
        .unzip()
}

/// A station put near a location (its id is set after shuffling).
fn anchored(
    name: String,
    coord: Coord,
    power_kw: f64,
    plugs: Vec<String>,
    points: u32,
    loc: &Loc,
    walk_m: f64,
) -> (Station, StationOrigin) {
    let station = Station {
        tariff: Default::default(),
        id: String::new(),
        name,
        coord,
        power_kw,
        plugs,
        points,
        source: None,
    };
    let origin = StationOrigin {
        station: String::new(),
        near: Some(Anchor {
            location: loc.id.clone(),
            coord: loc.coord,
            walk_m,
        }),
    };
    (station, origin)
}
