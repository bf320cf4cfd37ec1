//! Resolution before compile: a trip whose `[travel]` names a routing
//! engine becomes the same trip with the explicit matrix fetched from it
//! (through the cache), so the compiled instance stays plain data (STYLE).

use std::collections::BTreeMap;

use super::cache::{Cache, coord_key};
use super::engine::{self, Cell, Engine, EngineError, Fetched};
use super::osrm::Osrm;
use super::valhalla::Valhalla;
use crate::model::{EngineKind, EngineSpec, Location, Site, Travel, TravelMatrix, Trip};

/// A trip with its travel matrix in hand, and what it took.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The trip; `travel` is an explicit matrix if it named an engine.
    pub trip: Trip,
    /// Things the user should know (a damaged cache file, an unreachable
    /// engine whose answers came from the cache).
    pub notes: Vec<String>,
    /// Ordered pairs of distinct points taken from the cache (not fetched).
    pub cached_pairs: usize,
    /// Ordered pairs fetched from the engine.
    pub fetched_pairs: usize,
    /// Requests sent for the table (not counting `/status`).
    pub requests: usize,
}

/// The client for an engine of a trip file.
pub fn client(spec: &EngineSpec) -> Box<dyn Engine> {
    match spec.kind {
        EngineKind::Valhalla => Box::new(Valhalla::new(&spec.url, spec.profile(), spec.timeout())),
        EngineKind::Osrm => Box::new(Osrm::new(&spec.url, spec.profile(), spec.timeout())),
    }
}

/// The trip ready to compile: unchanged unless `[travel]` names an engine,
/// which is then asked (through the cache of [`Cache::from_env`]).
pub fn resolve(trip: &Trip) -> Result<Resolved, EngineError> {
    let Some(Travel::Engine(spec)) = &trip.travel else {
        return Ok(Resolved {
            trip: trip.clone(),
            notes: Vec::new(),
            cached_pairs: 0,
            fetched_pairs: 0,
            requests: 0,
        });
    };
    let engine = client(spec);
    let cache = Cache::from_env();
    let mut r = resolve_with(trip, spec, engine.as_ref(), cache.as_ref())?;
    if cache.is_none() {
        r.notes
            .push("no cache folder (set EVPLAN_CACHE_DIR): routes are not kept".to_string());
    }
    Ok(r)
}

/// Every location id of the trip with its coordinates: places, events
/// with their own coordinates, candidates with coordinates as `"event#k"`
/// (DESIGN §1), in that order.
pub fn locations(trip: &Trip) -> Vec<(String, crate::model::Coord)> {
    let mut out: Vec<_> = trip
        .places
        .iter()
        .map(|p| (p.id.clone(), p.coord))
        .collect();
    for e in &trip.events {
        match e.location() {
            Location::Site(Site::Coord(c)) => out.push((e.id.clone(), *c)),
            // A category event has no location until `evplan enrich` gives it
            // candidates; compiling the trip refuses it with that advice.
            Location::Site(Site::Place(_)) | Location::Category(_) => {}
            Location::Candidates(cs) => {
                for (k, c) in cs.iter().enumerate() {
                    if let Site::Coord(p) = &c.site {
                        out.push((format!("{}#{k}", e.id), *p));
                    }
                }
            }
        }
    }
    out
}

/// [`resolve`] with a given engine client and cache (tests pass their own).
pub fn resolve_with(
    trip: &Trip,
    spec: &EngineSpec,
    engine: &dyn Engine,
    cache: Option<&Cache>,
) -> Result<Resolved, EngineError> {
    let locs = locations(trip);
    // Distinct points: locations at the same coordinates share one.
    let mut keys: Vec<String> = Vec::new();
    let mut points = Vec::new();
    let mut names = Vec::new();
    let mut point_of = Vec::with_capacity(locs.len());
    for (id, c) in &locs {
        let key = coord_key(*c);
        let p = match keys.iter().position(|k| *k == key) {
            Some(p) => p,
            None => {
                keys.push(key);
                points.push(*c);
                names.push(id.clone());
                keys.len() - 1
            }
        };
        point_of.push(p);
    }
    let mut notes = Vec::new();
    let version = engine.data_version();
    let shelf = cache.map(|c| {
        c.shelf(
            spec.kind.as_str(),
            engine.url(),
            spec.profile(),
            version.as_ref().ok().map(String::as_str),
        )
    });
    let mut rows: Vec<BTreeMap<String, Cell>> = keys
        .iter()
        .map(|k| {
            shelf
                .as_ref()
                .map(|s| s.row(k, &mut notes))
                .unwrap_or_default()
        })
        .collect();
    let n = keys.len();
    // Sources that lack most of their row ask for all of it (one block
    // over every point); the others only for the targets they lack (a
    // new location: the old rows ask for one column).
    let mut missing: BTreeMap<Vec<usize>, Vec<usize>> = BTreeMap::new();
    for (i, row) in rows.iter().enumerate() {
        let lacks: Vec<usize> = (0..n)
            .filter(|&j| j != i && !row.contains_key(&keys[j]))
            .collect();
        if lacks.is_empty() {
            continue;
        }
        let key = if 2 * lacks.len() >= n - 1 {
            (0..n).collect()
        } else {
            lacks
        };
        missing.entry(key).or_default().push(i);
    }
    let mut fetched = Fetched::default();
    if !missing.is_empty() {
        if let Err(e) = version {
            return Err(e);
        }
        let groups = missing.into_iter().map(|(t, s)| (s, t)).collect();
        let result = engine::fetch(engine, &points, &names, groups, &mut fetched);
        let mut changed = vec![false; n];
        for &(i, j, c) in &fetched.cells {
            rows[i].insert(keys[j].clone(), c);
            changed[i] = true;
        }
        if let Some(s) = &shelf {
            for i in (0..n).filter(|&i| changed[i]) {
                if let Err(e) = s.store(&keys[i], &rows[i]) {
                    notes.push(format!(
                        "could not write the route cache in {}: {e}",
                        s.dir().display()
                    ));
                    break;
                }
            }
        }
        result?;
    } else if let Err(e) = version {
        notes.push(format!("{e}; the routes come from the cache"));
    }
    let m = locs.len();
    let mut distance_km = vec![vec![0.0; m]; m];
    let mut duration_min = vec![vec![0.0; m]; m];
    for a in 0..m {
        for b in 0..m {
            let (pa, pb) = (point_of[a], point_of[b]);
            if pa == pb {
                continue;
            }
            let c = rows[pa]
                .get(&keys[pb])
                .ok_or_else(|| EngineError::Malformed {
                    url: engine.url().to_string(),
                    reason: format!("no answer for the pair `{}` → `{}`", names[pa], names[pb]),
                })?;
            distance_km[a][b] = c.km;
            duration_min[a][b] = c.secs / 60.0;
        }
    }
    let mut out = trip.clone();
    out.travel = Some(Travel::Matrix(TravelMatrix {
        ids: locs.into_iter().map(|(id, _)| id).collect(),
        distance_km,
        duration_min,
    }));
    Ok(Resolved {
        trip: out,
        notes,
        cached_pairs: (n * n.saturating_sub(1)).saturating_sub(fetched.cells.len()),
        fetched_pairs: fetched.cells.len(),
        requests: fetched.requests,
    })
}
