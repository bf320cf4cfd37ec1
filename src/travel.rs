//! Distance and driving time between locations (DESIGN §2, docs/model.md).
//!
//! The default is geographic and needs no network: great-circle distance ×
//! detour, time from cumulative speed bands. An explicit matrix in the trip
//! file replaces it, and a routing engine (Valhalla, OSRM) fills such a
//! matrix before planning ([`resolve`], through an on-disk [`cache`]).
//! Distances are km, times whole seconds.

pub mod cache;
pub mod engine;
mod http;
pub mod osrm;
mod resolve;
pub mod valhalla;

pub use resolve::{Resolved, client, locations, resolve, resolve_with};

use crate::model::Coord;

/// Mean earth radius, km (IUGG).
pub const EARTH_RADIUS_KM: f64 = 6371.0088;

/// The default ratio of road distance to great-circle distance.
pub const DEFAULT_DETOUR: f64 = 1.3;

/// Speed bands: (upper end of the band in km of the leg, km/h within it).
const SPEED_BANDS: [(f64, f64); 3] = [(3.0, 25.0), (15.0, 45.0), (f64::INFINITY, 80.0)];

/// Great-circle distance by the haversine formula, km.
pub fn haversine_km(a: Coord, b: Coord) -> f64 {
    if a == b {
        return 0.0;
    }
    let (la1, la2) = (a.lat.to_radians(), b.lat.to_radians());
    let dlat = la2 - la1;
    let dlon = (b.lon - a.lon).to_radians();
    let h = (dlat / 2.0).sin().powi(2) + la1.cos() * la2.cos() * (dlon / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS_KM * h.sqrt().min(1.0).asin()
}

/// Driving time in hours for a road distance in km, by the speed bands.
pub fn band_hours(road_km: f64) -> f64 {
    let mut hours = 0.0;
    let mut lower = 0.0;
    for (upper, speed) in SPEED_BANDS {
        if road_km <= lower {
            break;
        }
        hours += (road_km.min(upper) - lower) / speed;
        lower = upper;
    }
    hours
}

/// Minutes to whole seconds, rounded half away from zero.
pub fn minutes_to_secs(minutes: f64) -> i64 {
    (minutes * 60.0).round() as i64
}

/// A dense travel matrix over the compiled locations.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    n: usize,
    /// Road km, row-major `from * n + to`.
    pub dist_km: Vec<f64>,
    /// Driving seconds, row-major `from * n + to`.
    pub time_s: Vec<i64>,
}

impl Matrix {
    /// The geographic matrix for these points.
    pub fn geographic(points: &[Coord], detour: f64) -> Matrix {
        let n = points.len();
        let mut dist_km = vec![0.0; n * n];
        let mut time_s = vec![0; n * n];
        for (i, &a) in points.iter().enumerate() {
            for (j, &b) in points.iter().enumerate() {
                let road = haversine_km(a, b) * detour;
                dist_km[i * n + j] = road;
                time_s[i * n + j] = minutes_to_secs(band_hours(road) * 60.0);
            }
        }
        Matrix { n, dist_km, time_s }
    }

    /// A matrix picked from explicit rows: `rows[i]` is the row/column of
    /// location i in the given tables.
    pub fn explicit(rows: &[usize], distance_km: &[Vec<f64>], duration_min: &[Vec<f64>]) -> Matrix {
        let n = rows.len();
        let mut dist_km = vec![0.0; n * n];
        let mut time_s = vec![0; n * n];
        for (i, &ri) in rows.iter().enumerate() {
            for (j, &rj) in rows.iter().enumerate() {
                dist_km[i * n + j] = distance_km[ri][rj];
                time_s[i * n + j] = minutes_to_secs(duration_min[ri][rj]);
            }
        }
        Matrix { n, dist_km, time_s }
    }

    /// Number of locations.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when there are no locations.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Road km from `a` to `b`.
    #[inline]
    pub fn km(&self, a: usize, b: usize) -> f64 {
        self.dist_km[a * self.n + b]
    }

    /// Driving seconds from `a` to `b`.
    #[inline]
    pub fn secs(&self, a: usize, b: usize) -> i64 {
        self.time_s[a * self.n + b]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn haversine_matches_a_known_distance() {
        // Regensburg Dom to Munich Marienplatz: about 104.5 km great-circle.
        let d = haversine_km(
            Coord {
                lat: 49.0195,
                lon: 12.0975,
            },
            Coord {
                lat: 48.1374,
                lon: 11.5755,
            },
        );
        assert!((d - 104.6).abs() < 1.0, "{d}");
        let p = Coord { lat: 1.0, lon: 2.0 };
        assert_eq!(haversine_km(p, p), 0.0);
    }

    #[test]
    fn speed_bands_are_cumulative() {
        assert_eq!(band_hours(0.0), 0.0);
        assert!((band_hours(3.0) - 3.0 / 25.0).abs() < 1e-12);
        assert!((band_hours(15.0) - (3.0 / 25.0 + 12.0 / 45.0)).abs() < 1e-12);
        assert!((band_hours(95.0) - (3.0 / 25.0 + 12.0 / 45.0 + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn geographic_matrix_rounds_to_seconds() {
        let pts = [
            Coord {
                lat: 49.0,
                lon: 12.0,
            },
            Coord {
                lat: 49.01,
                lon: 12.0,
            },
        ];
        let m = Matrix::geographic(&pts, 1.3);
        let road = haversine_km(pts[0], pts[1]) * 1.3;
        assert_eq!(m.km(0, 1), road);
        assert_eq!(m.secs(0, 1), minutes_to_secs(band_hours(road) * 60.0));
        assert_eq!(m.secs(1, 1), 0);
    }

    #[test]
    fn explicit_matrix_picks_rows() {
        let d = vec![
            vec![0.0, 1.0, 2.0],
            vec![1.0, 0.0, 3.0],
            vec![2.0, 3.0, 0.0],
        ];
        let t = vec![
            vec![0.0, 1.5, 2.0],
            vec![1.5, 0.0, 3.0],
            vec![2.0, 3.0, 0.0],
        ];
        let m = Matrix::explicit(&[2, 0], &d, &t);
        assert_eq!(m.km(0, 1), 2.0);
        assert_eq!(m.secs(1, 0), 120);
    }
}
