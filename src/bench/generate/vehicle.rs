//! The car: a few realistic profiles, and the start range raised where the
//! reference schedule would fall below the reserve.

use chrono::TimeDelta;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::geo;
use super::stations::compatible;
use crate::model::{Coord, Station, Vehicle};

/// A kind of car: (full range km, kWh/100 km, max DC kW, max AC kW, plugs, weight).
type Profile = (f64, f64, f64, f64, &'static [&'static str], f64);

/// Small city car, compact, long-range saloon, SUV, older CHAdeMO car.
const PROFILES: &[Profile] = &[
    (240.0, 15.5, 50.0, 22.0, &["CCS", "Type2"], 0.2),
    (380.0, 16.5, 120.0, 11.0, &["CCS", "Type2"], 0.3),
    (480.0, 17.0, 170.0, 11.0, &["CCS", "Type2"], 0.2),
    (420.0, 20.5, 135.0, 11.0, &["CCS", "Type2"], 0.15),
    (260.0, 17.0, 50.0, 7.4, &["CHAdeMO", "Type2"], 0.15),
];

/// Draws a car; its start range is 15–90 % of the full range.
pub(super) fn draw(rng: &mut ChaCha8Rng) -> Vehicle {
    let mut x = rng.random::<f64>();
    let mut profile = PROFILES[1];
    for p in PROFILES {
        if x < p.5 {
            profile = *p;
            break;
        }
        x -= p.5;
    }
    let (max_range, consumption, dc, ac, plugs, _) = profile;
    let share = rng.random_range(0.15..0.9);
    Vehicle {
        range_km: (max_range * share).round(),
        max_range_km: max_range,
        reserve_km: f64::from(5 * rng.random_range(3..=6)),
        consumption_kwh_per_100km: consumption,
        max_dc_kw: dc,
        max_ac_kw: ac,
        plugs: plugs.iter().map(|s| s.to_string()).collect(),
        consumption_factor: 1.0,
        curves: Default::default(),
        preset: None,
    }
}

/// One stop of the reference as the energy check sees it.
#[derive(Debug, Clone)]
pub(super) struct EnergyStop {
    /// Where the car goes.
    pub coord: Coord,
    /// Charging: the power of a private charger here, if any, and the
    /// shortest time the car is surely plugged in.
    pub charge: Option<(Option<f64>, TimeDelta)>,
}

/// Effective charging power of a station or charger for this car, kW.
fn effective_kw(v: &Vehicle, power: f64) -> f64 {
    if power <= 22.0 {
        power.min(v.max_ac_kw)
    } else {
        power.min(v.max_dc_kw)
    }
}

/// The lowest effective power the car can get at `at`: the private charger
/// if there is one, else the weakest eligible station (so whichever one is
/// selected, the gain is at least this).
fn surest_kw(
    v: &Vehicle,
    at: Coord,
    private: Option<f64>,
    stations: &[Station],
    max_walk_m: f64,
) -> Option<f64> {
    if let Some(p) = private {
        return Some(effective_kw(v, p));
    }
    stations
        .iter()
        .filter(|s| geo::haversine_km(at, s.coord) * 1000.0 <= max_walk_m)
        .filter(|s| compatible(&s.plugs, &v.plugs))
        .map(|s| effective_kw(v, s.power_kw))
        .min_by(f64::total_cmp)
}

/// The first arrival below the reserve: (shortfall km, whether a charge
/// before it was capped by a full battery).
fn first_shortfall(
    v: &Vehicle,
    from: Coord,
    stops: &[EnergyStop],
    stations: &[Station],
    max_walk_m: f64,
) -> Option<(f64, bool)> {
    let mut k = v.range_km;
    let mut here = from;
    let mut capped = false;
    for stop in stops {
        k -= geo::road_km(here, stop.coord) * v.consumption_factor;
        if k < v.reserve_km - 1e-9 {
            return Some((v.reserve_km - k, capped));
        }
        if let Some((private, plugged)) = stop.charge
            && let Some(kw) = surest_kw(v, stop.coord, private, stations, max_walk_m)
        {
            let rate_km_per_s = kw / v.consumption_kwh_per_100km * 100.0 / 3600.0;
            let gained = k + rate_km_per_s * plugged.num_seconds() as f64;
            if gained >= v.max_range_km {
                capped = true;
            }
            k = gained.min(v.max_range_km);
        }
        here = stop.coord;
    }
    None
}

/// Raises the start range (and if that cannot help, the full range) until
/// the reference never arrives below the reserve. The last stop must be the
/// end of the trip.
pub(super) fn ensure_range(
    v: &mut Vehicle,
    from: Coord,
    stops: &[EnergyStop],
    stations: &[Station],
    max_walk_m: f64,
) {
    for _ in 0..200 {
        let Some((short, capped)) = first_shortfall(v, from, stops, stations, max_walk_m) else {
            return;
        };
        let step = short.ceil() + 1.0;
        if capped || v.range_km + step > v.max_range_km {
            v.max_range_km = (v.max_range_km + step).ceil();
        }
        v.range_km = (v.range_km + step).min(v.max_range_km);
    }
}
