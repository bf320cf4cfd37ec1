//! Charging near an event (DESIGN §3, docs/model.md): which stations are in
//! walking distance, which one is selected and which two are backups, the
//! walking time and the rate at which range is gained.

mod curve;

pub use curve::Profile;

use crate::model::{Coord, Place, Preferences, Station, Tariff, Vehicle};
use crate::travel::haversine_km;

/// Above this power a station is DC (capped by `max_dc_kw`), else AC.
pub const AC_LIMIT_KW: f64 = 22.0;

/// How many backups a location shows.
pub const BACKUPS: usize = 2;

/// The charger chosen for one location, with its backups.
#[derive(Debug, Clone, PartialEq)]
pub struct ChargeSite {
    /// Station id, or `place:<id>` for a private charger.
    pub station: String,
    /// Walk from the station to the event, seconds one way (0 for a private charger).
    pub walk_s: i64,
    /// Power the car draws there, kW (after the AC/DC cap).
    pub power_kw: f64,
    /// Range gained per plugged second, km.
    pub rate_km_per_s: f64,
    /// Backup station ids, best first.
    pub backups: Vec<String>,
    /// The charging curve's profile there; `None`: flat at `rate_km_per_s`.
    pub profile: Option<Profile>,
    /// What charging there costs.
    pub tariff: Tariff,
}

/// The profile of a charger of `power_kw` for this car: `None` when its
/// curve (DC above 22 kW, AC otherwise) is absent or never below the
/// charger's effective power, so that charging is flat at that power.
pub fn profile(vehicle: &Vehicle, power_kw: f64) -> Option<Profile> {
    let curve = if power_kw <= AC_LIMIT_KW {
        vehicle.curves.ac.as_deref()
    } else {
        vehicle.curves.dc.as_deref()
    }?;
    let cap = effective_kw(vehicle, power_kw);
    if curve.iter().all(|p| p.kw >= cap) {
        return None;
    }
    Some(Profile::new(
        curve,
        cap,
        vehicle.max_range_km,
        vehicle.consumption_kwh_per_100km,
    ))
}

/// True when the car has this plug (case-insensitive).
pub fn car_has_plug(vehicle: &Vehicle, plug: &str) -> bool {
    vehicle.plugs.iter().any(|p| p.eq_ignore_ascii_case(plug))
}

/// The power the car draws from a charger of `power_kw`: AC up to 22 kW, DC above.
pub fn effective_kw(vehicle: &Vehicle, power_kw: f64) -> f64 {
    if power_kw <= AC_LIMIT_KW {
        power_kw.min(vehicle.max_ac_kw)
    } else {
        power_kw.min(vehicle.max_dc_kw)
    }
}

/// Range gained per second at this power, km.
pub fn rate_km_per_s(vehicle: &Vehicle, power_kw: f64) -> f64 {
    power_kw / vehicle.consumption_kwh_per_100km * 100.0 / 3600.0
}

/// One-way walking time for a walk of `distance_m` plus the backup buffer, seconds.
pub fn walk_secs(prefs: &Preferences, distance_m: f64) -> i64 {
    let hours = (distance_m + prefs.backup_buffer_m) / 1000.0 / prefs.walk_speed_kmh;
    (hours * 3600.0).round() as i64
}

/// A station scored for one location.
#[derive(Debug, Clone)]
struct Scored<'a> {
    station: &'a Station,
    walk_s: i64,
    power_kw: f64,
    score: f64,
}

/// Score of a station: power that survives the walk, plus a little for more points.
fn score(power_kw: f64, walk_s: i64, points: u32) -> f64 {
    let walk_min = walk_s as f64 / 60.0;
    power_kw * (1.0 - 2.0 * walk_min / 60.0).max(0.0) + 0.5 * f64::from(points.min(10))
}

/// The eligible public stations for a point, best first.
fn ranked<'a>(
    point: Coord,
    stations: &'a [Station],
    vehicle: &Vehicle,
    prefs: &Preferences,
) -> Vec<Scored<'a>> {
    let mut out: Vec<Scored<'a>> = stations
        .iter()
        .filter(|s| s.plugs.iter().any(|p| car_has_plug(vehicle, p)))
        .filter_map(|s| {
            let metres = haversine_km(point, s.coord) * 1000.0;
            (metres <= prefs.max_walk_m).then(|| {
                let walk_s = walk_secs(prefs, metres);
                let power_kw = effective_kw(vehicle, s.power_kw);
                Scored {
                    station: s,
                    walk_s,
                    power_kw,
                    score: score(power_kw, walk_s, s.points),
                }
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then_with(|| a.station.id.cmp(&b.station.id))
    });
    out
}

/// The charger for a location at `point`, which is `place` when the location
/// is a named place (its private charger wins if the car has the plug).
pub fn select(
    point: Coord,
    place: Option<&Place>,
    stations: &[Station],
    vehicle: &Vehicle,
    prefs: &Preferences,
) -> Option<ChargeSite> {
    let public = ranked(point, stations, vehicle, prefs);
    let private = place.and_then(|p| {
        p.charger
            .as_ref()
            .filter(|c| car_has_plug(vehicle, &c.plug))
            .map(|c| (p, c))
    });
    if let Some((p, c)) = private {
        let power_kw = effective_kw(vehicle, c.power_kw);
        return Some(ChargeSite {
            station: format!("place:{}", p.id),
            walk_s: 0,
            power_kw,
            rate_km_per_s: rate_km_per_s(vehicle, power_kw),
            backups: public
                .iter()
                .take(BACKUPS)
                .map(|s| s.station.id.clone())
                .collect(),
            profile: profile(vehicle, c.power_kw),
            tariff: c.tariff,
        });
    }
    let best = public.first()?;
    Some(ChargeSite {
        station: best.station.id.clone(),
        walk_s: best.walk_s,
        power_kw: best.power_kw,
        rate_km_per_s: rate_km_per_s(vehicle, best.power_kw),
        backups: public
            .iter()
            .skip(1)
            .take(BACKUPS)
            .map(|s| s.station.id.clone())
            .collect(),
        profile: profile(vehicle, best.station.power_kw),
        tariff: best.station.tariff,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Charger;

    fn vehicle() -> Vehicle {
        Vehicle {
            range_km: 100.0,
            max_range_km: 400.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 20.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: 1.0,
            curves: Default::default(),
            preset: None,
        }
    }

    fn station(id: &str, lat: f64, power_kw: f64, plug: &str, points: u32) -> Station {
        Station {
            id: id.into(),
            name: id.into(),
            coord: Coord { lat, lon: 12.0 },
            power_kw,
            plugs: vec![plug.into()],
            points,
            source: None,
            tariff: Tariff::default(),
        }
    }

    #[test]
    fn ac_and_dc_caps() {
        let v = vehicle();
        assert_eq!(effective_kw(&v, 22.0), 11.0);
        assert_eq!(effective_kw(&v, 7.0), 7.0);
        assert_eq!(effective_kw(&v, 50.0), 50.0);
        assert_eq!(effective_kw(&v, 150.0), 100.0);
        // 20 kWh/100 km at 50 kW: 250 km per hour.
        assert!((rate_km_per_s(&v, 50.0) * 3600.0 - 250.0).abs() < 1e-9);
    }

    #[test]
    fn walking_time_includes_the_buffer() {
        let p = Preferences::default();
        // (300 + 150) m at 4.5 km/h = 6 min.
        assert_eq!(walk_secs(&p, 300.0), 360);
        assert_eq!(walk_secs(&p, 0.0), 120);
    }

    #[test]
    fn selects_best_with_two_backups_and_skips_far_or_wrong_plug() {
        let v = vehicle();
        let p = Preferences::default();
        let here = Coord {
            lat: 49.0,
            lon: 12.0,
        };
        let m = 1.0 / 111_195.0; // one metre of latitude, in degrees
        let stations = vec![
            station("ac", 49.0 + 100.0 * m, 22.0, "Type2", 2),
            station("dc", 49.0 + 400.0 * m, 150.0, "CCS", 4),
            station("far", 49.0 + 900.0 * m, 150.0, "CCS", 4),
            station("chademo", 49.0 + 50.0 * m, 50.0, "CHAdeMO", 4),
            station("dc2", 49.0 + 200.0 * m, 50.0, "ccs", 1),
        ];
        let site = select(here, None, &stations, &v, &p).expect("a station");
        assert_eq!(site.station, "dc");
        assert_eq!(site.backups, vec!["dc2".to_string(), "ac".to_string()]);
        assert_eq!(site.power_kw, 100.0);
        let metres = haversine_km(here, stations[1].coord) * 1000.0;
        assert_eq!(site.walk_s, walk_secs(&p, metres));
    }

    #[test]
    fn private_charger_wins_without_walk() {
        let v = vehicle();
        let p = Preferences::default();
        let here = Coord {
            lat: 49.0,
            lon: 12.0,
        };
        let home = Place {
            id: "home".into(),
            name: "Home".into(),
            coord: here,
            charger: Some(Charger {
                power_kw: 11.0,
                plug: "type2".into(),
                tariff: Tariff::default(),
            }),
        };
        let stations = vec![station("dc", 49.001, 150.0, "CCS", 4)];
        let site = select(here, Some(&home), &stations, &v, &p).expect("charger");
        assert_eq!(site.station, "place:home");
        assert_eq!(site.walk_s, 0);
        assert_eq!(site.backups, vec!["dc".to_string()]);
        assert_eq!(
            select(
                Coord {
                    lat: 50.0,
                    lon: 12.0
                },
                None,
                &stations,
                &v,
                &p
            ),
            None
        );
    }
}
