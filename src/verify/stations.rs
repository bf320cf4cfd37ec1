//! Charger selection, re-implemented for the verifier (`docs/model.md`,
//! "Stations and charging"): eligibility, AC/DC caps, walking time with the
//! buffer, the score, the selected station and its two backups, private
//! chargers and the charging rate.

use std::cmp::Ordering;

use super::geo;
use super::sites::Loc;
use crate::model::{Trip, Vehicle};

/// AC up to this power (inclusive), DC above it, kW.
const AC_LIMIT_KW: f64 = 22.0;

/// The charger selected at a location, as the plan must show it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Choice {
    /// Station id, or `place:<id>` for a private charger.
    pub id: String,
    /// Walk one way (station ↔ event, buffer included), whole seconds.
    pub walk_secs: i64,
    /// Effective power after the car's AC/DC cap, kW.
    pub power_kw: f64,
    /// The charger's own power, kW (AC or DC, hence which curve).
    pub station_kw: f64,
    /// What charging there costs.
    pub tariff: crate::model::Tariff,
    /// The next two eligible public stations, best first.
    pub backups: Vec<String>,
}

/// One eligible public station, scored.
#[derive(Debug, Clone)]
struct Ranked {
    id: String,
    walk_secs: i64,
    power_kw: f64,
    station_kw: f64,
    tariff: crate::model::Tariff,
    score: f64,
}

/// The charger selected at a location, if there is one.
pub(super) fn choose(trip: &Trip, loc: &Loc) -> Option<Choice> {
    let ranked = rank(trip, loc);
    let private = loc
        .place
        .and_then(|p| p.charger.as_ref().map(|c| (p, c)))
        .filter(|(_, c)| car_has_plug(&trip.vehicle, &c.plug));
    if let Some((place, charger)) = private {
        return Some(Choice {
            id: format!("place:{}", place.id),
            walk_secs: 0,
            power_kw: effective_kw(&trip.vehicle, charger.power_kw),
            station_kw: charger.power_kw,
            tariff: charger.tariff,
            backups: ranked.iter().take(2).map(|r| r.id.clone()).collect(),
        });
    }
    let mut it = ranked.into_iter();
    let best = it.next()?;
    Some(Choice {
        id: best.id,
        walk_secs: best.walk_secs,
        power_kw: best.power_kw,
        station_kw: best.station_kw,
        tariff: best.tariff,
        backups: it.take(2).map(|r| r.id).collect(),
    })
}

/// Eligible public stations at a location, best first (score descending,
/// then id ascending).
fn rank(trip: &Trip, loc: &Loc) -> Vec<Ranked> {
    let prefs = &trip.preferences;
    let mut out: Vec<Ranked> = trip
        .stations
        .iter()
        .filter_map(|s| {
            let metres = geo::haversine_km(s.coord, loc.coord) * 1000.0;
            let plug = s.plugs.iter().any(|p| car_has_plug(&trip.vehicle, p));
            if !(metres <= prefs.max_walk_m && plug) {
                return None;
            }
            let walk_h = (metres + prefs.backup_buffer_m) / 1000.0 / prefs.walk_speed_kmh;
            let walk_secs = geo::hours_to_secs(walk_h)?;
            let power_kw = effective_kw(&trip.vehicle, s.power_kw);
            let walk_min = walk_secs as f64 / 60.0;
            let score = power_kw * (1.0 - 2.0 * walk_min / 60.0).max(0.0)
                + 0.5 * f64::from(s.points.min(10));
            Some(Ranked {
                id: s.id.clone(),
                walk_secs,
                power_kw,
                station_kw: s.power_kw,
                tariff: s.tariff,
                score,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.score
            .partial_cmp(&a.score)
            .unwrap_or(Ordering::Equal)
            .then_with(|| a.id.cmp(&b.id))
    });
    out
}

/// Whether the car has this plug type (case-insensitive).
fn car_has_plug(v: &Vehicle, plug: &str) -> bool {
    let plug = plug.to_lowercase();
    v.plugs.iter().any(|p| p.to_lowercase() == plug)
}

/// A charger's power as the car takes it: AC (≤ 22 kW) capped by
/// `max_ac_kw`, DC capped by `max_dc_kw`.
pub(super) fn effective_kw(v: &Vehicle, power_kw: f64) -> f64 {
    if power_kw <= AC_LIMIT_KW {
        power_kw.min(v.max_ac_kw)
    } else {
        power_kw.min(v.max_dc_kw)
    }
}

/// Range gained per second plugged in at this effective power, km/s.
#[cfg(test)]
pub(super) fn rate_km_per_sec(v: &Vehicle, power_kw: f64) -> f64 {
    power_kw / v.consumption_kwh_per_100km * 100.0 / 3600.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Charger, Coord, Place, Preferences, Start, Station};
    use chrono::NaiveDate;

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

    fn station(id: &str, lat: f64, kw: f64, plugs: &[&str], points: u32) -> Station {
        Station {
            tariff: Default::default(),
            id: id.into(),
            name: id.into(),
            coord: Coord { lat, lon: 12.0 },
            power_kw: kw,
            plugs: plugs.iter().map(|p| p.to_string()).collect(),
            points,
            source: None,
        }
    }

    fn trip(stations: Vec<Station>, charger: Option<Charger>) -> Trip {
        let at = NaiveDate::from_ymd_opt(2026, 12, 14)
            .and_then(|d| d.and_hms_opt(7, 0, 0))
            .expect("valid date");
        Trip {
            format: 1,
            name: "t".into(),
            vehicle: vehicle(),
            preferences: Preferences::default(),
            places: vec![Place {
                id: "home".into(),
                name: "Home".into(),
                coord: Coord {
                    lat: 49.0,
                    lon: 12.0,
                },
                charger,
            }],
            start: Start {
                place: "home".into(),
                at,
            },
            end: None,
            events: vec![],
            stations,
            travel: None,
        }
    }

    fn at_home(t: &Trip) -> Loc<'_> {
        Loc {
            key: "home".into(),
            coord: Coord {
                lat: 49.0,
                lon: 12.0,
            },
            place: t.places.first(),
        }
    }

    #[test]
    fn caps_and_rates() {
        let v = vehicle();
        assert_eq!(effective_kw(&v, 22.0), 11.0);
        assert_eq!(effective_kw(&v, 7.4), 7.4);
        assert_eq!(effective_kw(&v, 50.0), 50.0);
        assert_eq!(effective_kw(&v, 150.0), 100.0);
        // 20 kW at 20 kWh/100 km: 100 km per hour.
        assert!((rate_km_per_sec(&v, 20.0) * 3600.0 - 100.0).abs() < 1e-12);
    }

    #[test]
    fn selects_by_score_then_id_with_two_backups() {
        // 1 m of latitude ≈ 1/111195 degree; all within 600 m unless noted.
        let t = trip(
            vec![
                station("z-fast", 49.0, 50.0, &["CCS"], 2),
                station("a-slow", 49.0, 11.0, &["type2"], 10),
                station("b-slow", 49.0, 11.0, &["TYPE2"], 10),
                station("c-ac22", 49.0, 22.0, &["Type2"], 1),
                station("chademo", 49.0, 150.0, &["CHAdeMO"], 4),
                station("far", 49.01, 150.0, &["CCS"], 4),
            ],
            None,
        );
        let c = choose(&t, &at_home(&t)).expect("stations nearby");
        assert_eq!(c.id, "z-fast");
        // Walk = 150 m buffer at 4.5 km/h = 120 s.
        assert_eq!(c.walk_secs, 120);
        assert_eq!(c.power_kw, 50.0);
        // a-slow and b-slow tie (11 × (1 − 4/60) + 5); the id decides.
        assert_eq!(c.backups, vec!["a-slow".to_string(), "b-slow".to_string()]);
    }

    #[test]
    fn walk_includes_the_distance() {
        // 0.0027 degrees of latitude ≈ 300.2 m.
        let t = trip(vec![station("s", 49.0027, 50.0, &["CCS"], 1)], None);
        let c = choose(&t, &at_home(&t)).expect("one station");
        let m = geo::haversine_km(
            Coord {
                lat: 49.0027,
                lon: 12.0,
            },
            Coord {
                lat: 49.0,
                lon: 12.0,
            },
        ) * 1000.0;
        let expected = ((m + 150.0) / 1000.0 / 4.5 * 3600.0).round() as i64;
        assert_eq!(c.walk_secs, expected);
        assert!((359..=361).contains(&c.walk_secs));
    }

    #[test]
    fn private_charger_is_selected_with_public_backups() {
        let charger = Charger {
            tariff: Default::default(),
            power_kw: 22.0,
            plug: "type2".into(),
        };
        let t = trip(vec![station("s", 49.0, 50.0, &["CCS"], 1)], Some(charger));
        let c = choose(&t, &at_home(&t)).expect("private charger");
        assert_eq!(c.id, "place:home");
        assert_eq!(c.walk_secs, 0);
        assert_eq!(c.power_kw, 11.0);
        assert_eq!(c.backups, vec!["s".to_string()]);
    }

    #[test]
    fn private_charger_with_a_foreign_plug_is_ignored() {
        let charger = Charger {
            tariff: Default::default(),
            power_kw: 22.0,
            plug: "Schuko".into(),
        };
        let t = trip(vec![], Some(charger));
        assert_eq!(choose(&t, &at_home(&t)), None);
    }
}
