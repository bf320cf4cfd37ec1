//! Locations and travel between them, re-implemented for the verifier:
//! which location ids are valid for an event, and the leg from one location
//! to another (geographic model or explicit matrix looked up by id).

use std::collections::HashMap;

use super::geo;
use crate::model::{Coord, Event, Location, Place, Site, Travel, TravelMatrix, Trip};

/// A location the car can go to.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Loc<'t> {
    /// The location id: its row in an explicit matrix (a place id, an event
    /// id or `event#k`).
    pub key: String,
    /// Where it is.
    pub coord: Coord,
    /// The place, when the location is a place (for its private charger).
    pub place: Option<&'t Place>,
}

/// The location of a place id.
pub(super) fn place_loc<'t>(trip: &'t Trip, id: &str) -> Option<Loc<'t>> {
    let place = trip.place(id)?;
    Some(Loc {
        key: place.id.clone(),
        coord: place.coord,
        place: Some(place),
    })
}

/// The location a plan names for an event, when it is valid for the event:
/// for an event at a place, the place id or the event id; for an event with
/// its own coordinates, the event id; for a typed event, `event#k` with k
/// within its candidates, or the place id of a candidate at a place.
pub(super) fn resolve<'t>(trip: &'t Trip, event: &'t Event, id: &str) -> Option<Loc<'t>> {
    match event.location() {
        Location::Site(Site::Place(p)) if id == p || id == event.id => place_loc(trip, p),
        Location::Site(Site::Coord(c)) if id == event.id => Some(Loc {
            key: event.id.clone(),
            coord: *c,
            place: None,
        }),
        Location::Site(_) => None,
        Location::Candidates(cands) => {
            if let Some(k) = candidate_index(&event.id, id).filter(|k| *k < cands.len()) {
                return match &cands[k].site {
                    Site::Place(p) => place_loc(trip, p),
                    Site::Coord(c) => Some(Loc {
                        key: id.to_string(),
                        coord: *c,
                        place: None,
                    }),
                };
            }
            cands
                .iter()
                .any(|c| matches!(&c.site, Site::Place(p) if p == id))
                .then(|| place_loc(trip, id))
                .flatten()
        }
        // Not plannable: a plan can name no location of it.
        Location::Category(_) => None,
    }
}

/// k of `"<event>#k"`, when `id` has that form.
fn candidate_index(event: &str, id: &str) -> Option<usize> {
    let k = id.strip_prefix(event)?.strip_prefix('#')?;
    if k.is_empty() || !k.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    k.parse().ok()
}

/// One recomputed drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Leg {
    /// Road distance, km.
    pub km: f64,
    /// Driving time, whole seconds.
    pub secs: i64,
}

/// Travel between locations for one trip.
#[derive(Debug)]
pub(super) enum Roads<'t> {
    /// Great-circle × detour, time by speed bands.
    Geographic {
        /// Road km per great-circle km.
        detour: f64,
    },
    /// An explicit matrix, rows found by location id.
    Matrix {
        /// The matrix.
        matrix: &'t TravelMatrix,
        /// Row of each id (the first, if an id repeats).
        rows: HashMap<&'t str, usize>,
    },
    /// A routing engine whose matrix was not fetched: no leg can be checked.
    Unresolved {
        /// The engine's URL.
        url: &'t str,
    },
}

impl<'t> Roads<'t> {
    /// The travel model of a trip.
    pub(super) fn of(trip: &'t Trip) -> Roads<'t> {
        match &trip.travel {
            None => Roads::Geographic {
                detour: geo::DEFAULT_DETOUR,
            },
            Some(Travel::Geographic { detour }) => Roads::Geographic { detour: *detour },
            Some(Travel::Matrix(matrix)) => {
                let mut rows = HashMap::new();
                for (i, id) in matrix.ids.iter().enumerate() {
                    rows.entry(id.as_str()).or_insert(i);
                }
                Roads::Matrix { matrix, rows }
            }
            Some(Travel::Engine(e)) => Roads::Unresolved { url: &e.url },
        }
    }

    /// The drive from one location to another, or why it cannot be found.
    pub(super) fn leg(&self, from: &Loc, to: &Loc) -> Result<Leg, String> {
        match self {
            Roads::Geographic { detour } => {
                let km = geo::haversine_km(from.coord, to.coord) * detour;
                let secs = geo::hours_to_secs(geo::band_hours(km))
                    .ok_or_else(|| format!("no driving time from {} to {}", from.key, to.key))?;
                Ok(Leg { km, secs })
            }
            Roads::Matrix { matrix, rows } => {
                let row = |id: &str| {
                    rows.get(id)
                        .copied()
                        .ok_or_else(|| format!("the travel matrix has no row {id:?}"))
                };
                let (i, j) = (row(&from.key)?, row(&to.key)?);
                let gap = || {
                    format!(
                        "the travel matrix has no usable entry from {:?} to {:?}",
                        from.key, to.key
                    )
                };
                let km = cell(&matrix.distance_km, i, j).ok_or_else(gap)?;
                let minutes = cell(&matrix.duration_min, i, j).ok_or_else(gap)?;
                let secs = geo::minutes_to_secs(minutes).ok_or_else(gap)?;
                Ok(Leg { km, secs })
            }
            Roads::Unresolved { url } => Err(format!(
                "no travel matrix: the routing engine at {url} was not asked (resolve the trip first)"
            )),
        }
    }
}

/// A finite matrix entry.
fn cell(m: &[Vec<f64>], i: usize, j: usize) -> Option<f64> {
    m.get(i)?.get(j).copied().filter(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidate_ids() {
        assert_eq!(candidate_index("shop", "shop#0"), Some(0));
        assert_eq!(candidate_index("shop", "shop#12"), Some(12));
        assert_eq!(candidate_index("shop", "shop#"), None);
        assert_eq!(candidate_index("shop", "shop#-1"), None);
        assert_eq!(candidate_index("shop", "shop#+1"), None);
        assert_eq!(candidate_index("shop", "shopping#1"), None);
        assert_eq!(candidate_index("shop", "shop"), None);
    }

    #[test]
    fn matrix_lookup_by_id_not_position() {
        let matrix = TravelMatrix {
            ids: vec!["b".into(), "a".into()],
            distance_km: vec![vec![0.0, 2.0], vec![3.0, 0.0]],
            duration_min: vec![vec![0.0, 4.0], vec![5.5, 0.0]],
        };
        let mut rows = HashMap::new();
        rows.insert("b", 0);
        rows.insert("a", 1);
        let roads = Roads::Matrix {
            matrix: &matrix,
            rows,
        };
        let loc = |k: &str| Loc {
            key: k.into(),
            coord: Coord { lat: 0.0, lon: 0.0 },
            place: None,
        };
        assert_eq!(
            roads.leg(&loc("a"), &loc("b")),
            Ok(Leg { km: 3.0, secs: 330 })
        );
        assert!(roads.leg(&loc("a"), &loc("c")).is_err());
    }

    #[test]
    fn geographic_leg() {
        let roads = Roads::Geographic { detour: 1.3 };
        let a = Loc {
            key: "a".into(),
            coord: Coord {
                lat: 49.0,
                lon: 12.0,
            },
            place: None,
        };
        let b = Loc {
            key: "b".into(),
            coord: Coord {
                lat: 49.01,
                lon: 12.0,
            },
            place: None,
        };
        let leg = roads.leg(&a, &b).expect("geographic legs always exist");
        let km = geo::haversine_km(a.coord, b.coord) * 1.3;
        assert!((leg.km - km).abs() < 1e-12);
        // 1.4455 km at 25 km/h ≈ 208 s.
        assert_eq!(leg.secs, (km / 25.0 * 3600.0).round() as i64);
        assert_eq!(roads.leg(&a, &a), Ok(Leg { km: 0.0, secs: 0 }));
    }
}
