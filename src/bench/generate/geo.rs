//! Geometry for laying out a trip; the travel model itself is the crate's
//! ([`crate::travel`], docs/model.md), so the reference schedule uses
//! exactly the distances and driving times the solvers will see.

use chrono::TimeDelta;

use crate::model::Coord;
use crate::travel::{self, DEFAULT_DETOUR, EARTH_RADIUS_KM};

/// Metres per degree of latitude on the haversine sphere.
const M_PER_DEG: f64 = EARTH_RADIUS_KM * 1000.0 * std::f64::consts::PI / 180.0;

/// Great-circle distance, km ([`travel::haversine_km`]).
pub fn haversine_km(a: Coord, b: Coord) -> f64 {
    travel::haversine_km(a, b)
}

/// Road distance of the geographic model with the default detour, km.
pub fn road_km(a: Coord, b: Coord) -> f64 {
    haversine_km(a, b) * DEFAULT_DETOUR
}

/// Driving time for a road distance, as the geographic matrix computes it
/// (speed bands, whole seconds).
pub fn drive_time(road_km: f64) -> TimeDelta {
    TimeDelta::seconds(travel::minutes_to_secs(travel::band_hours(road_km) * 60.0))
}

/// The point `metres` away from `from` in direction `bearing` (radians from
/// north, clockwise), on a local flat approximation (exact to well under 1 %
/// at the few hundred metres it is used for).
pub fn offset(from: Coord, bearing: f64, metres: f64) -> Coord {
    let dlat = metres * bearing.cos() / M_PER_DEG;
    let dlon = metres * bearing.sin() / (M_PER_DEG * from.lat.to_radians().cos());
    Coord {
        lat: from.lat + dlat,
        lon: from.lon + dlon,
    }
}

/// A coordinate rounded to 5 decimals (about 1 m), as generated files show it.
pub fn rounded(c: Coord) -> Coord {
    let r = |x: f64| (x * 1e5).round() / 1e5;
    Coord {
        lat: r(c.lat),
        lon: r(c.lon),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn haversine_matches_a_known_distance() {
        // Munich Marienplatz to Nuremberg Hauptmarkt: about 151 km.
        let muc = Coord {
            lat: 48.1374,
            lon: 11.5755,
        };
        let nue = Coord {
            lat: 49.4539,
            lon: 11.0775,
        };
        let d = haversine_km(muc, nue);
        assert!((d - 151.0).abs() < 2.0, "{d}");
        assert_eq!(haversine_km(muc, muc), 0.0);
    }

    #[test]
    fn speed_bands_are_cumulative() {
        assert_eq!(drive_time(0.0), TimeDelta::zero());
        // 3 km at 25 km/h = 7.2 min.
        assert_eq!(drive_time(3.0), TimeDelta::seconds(432));
        // + 12 km at 45 km/h = 16 min.
        assert_eq!(drive_time(15.0), TimeDelta::seconds(432 + 960));
        // + 80 km at 80 km/h = 1 h.
        assert_eq!(drive_time(95.0), TimeDelta::seconds(432 + 960 + 3600));
    }

    #[test]
    fn offset_moves_by_the_asked_distance() {
        let c = Coord {
            lat: 53.55,
            lon: 9.99,
        };
        for k in 0..8 {
            let b = f64::from(k) * std::f64::consts::FRAC_PI_4;
            let p = offset(c, b, 400.0);
            let d = haversine_km(c, p) * 1000.0;
            assert!((d - 400.0).abs() < 2.0, "bearing {b}: {d} m");
        }
    }
}
