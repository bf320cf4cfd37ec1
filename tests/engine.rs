//! The routing-engine client against a real Valhalla on the Monaco extract
//! (started by the tests, bound to 127.0.0.1, stopped by its pid).

#[path = "engine/server.rs"]
mod server;

use std::cell::Cell as Counter;

use evplan::model::{
    Coord, EngineSpec, Event, EventKind, Location, Site, Travel, TravelMatrix, Trip,
};
use evplan::travel::cache::Cache;
use evplan::travel::engine::{BlockError, Cell, Engine, EngineError};
use evplan::travel::valhalla::Valhalla;
use evplan::travel::{locations, resolve_with};
use server::Server;

/// The Monaco sample with the engine at `url`.
fn monaco(url: &str) -> (Trip, EngineSpec) {
    let path = server::root().join("sample-trips/monaco.toml");
    let mut trip = evplan::io::load(&path)
        .expect("the Monaco sample loads")
        .trip;
    let Some(Travel::Engine(spec)) = &mut trip.travel else {
        panic!("the Monaco sample names an engine");
    };
    spec.url = url.to_string();
    let spec = spec.clone();
    (trip, spec)
}

fn matrix(trip: &Trip) -> &TravelMatrix {
    match &trip.travel {
        Some(Travel::Matrix(m)) => m,
        other => panic!("not a matrix: {other:?}"),
    }
}

/// Valhalla's own answer for every pair, in one request.
fn engine_answer(url: &str, points: &[Coord]) -> Vec<Vec<(f64, f64)>> {
    let locs: Vec<_> = points
        .iter()
        .map(|c| serde_json::json!({"lat": c.lat, "lon": c.lon}))
        .collect();
    let body = serde_json::json!({"sources": locs, "targets": locs, "costing": "auto", "units": "kilometers"});
    let mut resp = ureq::post(&format!("{url}/sources_to_targets"))
        .content_type("application/json")
        .send(body.to_string())
        .expect("the engine answers");
    let v: serde_json::Value =
        serde_json::from_str(&resp.body_mut().read_to_string().expect("body")).expect("JSON");
    v["sources_to_targets"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|row| {
            row.as_array()
                .expect("row")
                .iter()
                .map(|e| {
                    (
                        e["distance"].as_f64().expect("km"),
                        e["time"].as_f64().expect("s"),
                    )
                })
                .collect()
        })
        .collect()
}

#[test]
#[allow(clippy::needless_range_loop)] // i, j index three tables alike
fn the_matrix_is_the_engines_own_answer_and_keeps_asymmetry() {
    let Some(server) = Server::start() else {
        return;
    };
    let (trip, spec) = monaco(&server.url);
    let cache_dir = tempfile::tempdir().expect("temp dir");
    let cache = Cache::at(cache_dir.path());
    let engine = Valhalla::new(&server.url, "auto", 30.0);
    let r = resolve_with(&trip, &spec, &engine, Some(&cache)).expect("resolved");
    let m = matrix(&r.trip);
    let locs = locations(&trip);
    assert_eq!(
        m.ids,
        locs.iter().map(|(id, _)| id.clone()).collect::<Vec<_>>()
    );
    let points: Vec<Coord> = locs.iter().map(|(_, c)| *c).collect();
    let own = engine_answer(&server.url, &points);
    let n = points.len();
    let mut asymmetric = 0;
    for i in 0..n {
        for j in 0..n {
            let (km, s) = if i == j { (0.0, 0.0) } else { own[i][j] };
            assert_eq!(m.distance_km[i][j], km, "{} → {}", m.ids[i], m.ids[j]);
            assert!(
                (m.duration_min[i][j] * 60.0 - s).abs() < 1e-9,
                "{} → {}",
                m.ids[i],
                m.ids[j]
            );
            if (m.distance_km[i][j] - m.distance_km[j][i]).abs() > 0.05 {
                asymmetric += 1;
            }
        }
    }
    assert!(
        asymmetric > 0,
        "one-way streets make some legs longer one way"
    );
    assert_eq!(r.fetched_pairs, n * (n - 1));
    assert_eq!(r.cached_pairs, 0);
    // The second time everything comes from the cache.
    let again = resolve_with(&trip, &spec, &engine, Some(&cache)).expect("resolved again");
    assert_eq!((again.fetched_pairs, again.cached_pairs), (0, n * (n - 1)));
    assert_eq!(again.trip, r.trip);
    // One new location: only its row and its column are fetched.
    let mut more = trip.clone();
    more.events.push(Event {
        id: "bank".to_string(),
        name: "Bank".to_string(),
        kind: EventKind::Flexible {
            duration: chrono::TimeDelta::minutes(15),
            earliest: None,
            latest: None,
            location: Location::Site(Site::Coord(Coord {
                lat: 43.733438,
                lon: 7.421488,
            })),
        },
    });
    let grown = resolve_with(&more, &spec, &engine, Some(&cache)).expect("resolved with one more");
    assert_eq!(grown.fetched_pairs, 2 * n);
    assert_eq!(grown.cached_pairs, n * (n - 1));
    assert_eq!(grown.requests, 2);
}

#[test]
fn a_small_pairs_limit_is_read_from_the_400_and_the_blocks_assemble() {
    let Some(small) = Server::start_with(|c| {
        c["service_limits"]["auto"]["max_matrix_location_pairs"] = 7.into();
    }) else {
        return;
    };
    let Some(big) = Server::start() else { return };
    let (trip, spec) = monaco(&small.url);
    let chunked = resolve_with(&trip, &spec, &Valhalla::new(&small.url, "auto", 30.0), None)
        .expect("chunked");
    let whole =
        resolve_with(&trip, &spec, &Valhalla::new(&big.url, "auto", 30.0), None).expect("whole");
    assert_eq!(matrix(&chunked.trip), matrix(&whole.trip));
    let n = locations(&trip).len();
    // One refused request, then blocks of at most 7 pairs.
    assert!(
        chunked.requests > n * (n - 1) / 7,
        "{} requests",
        chunked.requests
    );
    assert_eq!(whole.requests, 1);
}

/// A real engine that is killed after some requests.
struct KilledAfter<'a> {
    inner: Valhalla,
    server: std::cell::RefCell<&'a mut Server>,
    left: Counter<usize>,
}

impl Engine for KilledAfter<'_> {
    fn url(&self) -> &str {
        self.inner.url()
    }
    fn data_version(&self) -> Result<String, EngineError> {
        self.inner.data_version()
    }
    fn max_pairs(&self) -> usize {
        self.inner.max_pairs()
    }
    fn table(
        &self,
        points: &[Coord],
        sources: &[usize],
        targets: &[usize],
    ) -> Result<Vec<Vec<Option<Cell>>>, BlockError> {
        if self.left.get() == 0 {
            self.server.borrow_mut().stop();
        }
        self.left.set(self.left.get().saturating_sub(1));
        self.inner.table(points, sources, targets)
    }
}

#[test]
fn an_engine_killed_mid_run_fails_cleanly_and_keeps_what_it_answered() {
    let Some(mut server) = Server::start() else {
        return;
    };
    let (trip, spec) = monaco(&server.url);
    let url = server.url.clone();
    let cache_dir = tempfile::tempdir().expect("temp dir");
    let cache = Cache::at(cache_dir.path());
    let killed = KilledAfter {
        inner: Valhalla::new(&url, "auto", 30.0).with_max_pairs(20),
        server: std::cell::RefCell::new(&mut server),
        left: Counter::new(3),
    };
    let err = resolve_with(&trip, &spec, &killed, Some(&cache)).expect_err("the engine died");
    assert!(matches!(err, EngineError::Connect { .. }), "{err}");
    assert!(err.to_string().contains(&url), "{err}");
    drop(killed);
    // The answered blocks are cached: the engine restarted at the same URL
    // is asked only for the rest.
    let Some(_again) = Server::start_on(server.port(), |_| {}) else {
        return;
    };
    let r = resolve_with(
        &trip,
        &spec,
        &Valhalla::new(&url, "auto", 30.0),
        Some(&cache),
    )
    .expect("resolved");
    let n = locations(&trip).len();
    assert_eq!(r.fetched_pairs + r.cached_pairs, n * (n - 1));
    assert!(r.cached_pairs > 0, "{} cached", r.cached_pairs);
    assert!(r.fetched_pairs > 0);
}

#[test]
fn a_point_in_the_sea_is_named() {
    let Some(server) = Server::start() else {
        return;
    };
    let (mut trip, spec) = monaco(&server.url);
    trip.events.push(Event {
        id: "boat-trip".to_string(),
        name: "Boat trip".to_string(),
        kind: EventKind::Flexible {
            duration: chrono::TimeDelta::minutes(30),
            earliest: None,
            latest: None,
            location: Location::Site(Site::Coord(Coord {
                lat: 43.3,
                lon: 7.45,
            })),
        },
    });
    let err = resolve_with(
        &trip,
        &spec,
        &Valhalla::new(&server.url, "auto", 30.0),
        None,
    )
    .expect_err("no road to the sea");
    match &err {
        EngineError::NoRoute { from, to, .. } => {
            assert!(from == "boat-trip" || to == "boat-trip", "{err}");
        }
        other => panic!("expected no route, got {other}"),
    }
}

#[test]
fn a_cached_trip_solves_with_the_engine_stopped_and_damage_is_refetched() {
    let Some(mut server) = Server::start() else {
        return;
    };
    let (trip, spec) = monaco(&server.url);
    let cache_dir = tempfile::tempdir().expect("temp dir");
    let cache = Cache::at(cache_dir.path());
    let engine = Valhalla::new(&server.url, "auto", 30.0);
    let first = resolve_with(&trip, &spec, &engine, Some(&cache)).expect("resolved");
    server.stop();
    let cached = resolve_with(&trip, &spec, &engine, Some(&cache)).expect("from the cache");
    assert_eq!(cached.trip, first.trip);
    assert_eq!(cached.fetched_pairs, 0);
    assert!(
        cached.notes.iter().any(|n| n.contains("cannot reach")),
        "{:?}",
        cached.notes
    );
    // Damage one row: it is discarded with a note, and with the engine down
    // the trip cannot be resolved (never a half-filled matrix).
    let rows: Vec<_> = walk(cache_dir.path());
    assert!(!rows.is_empty());
    let text = std::fs::read_to_string(&rows[0]).expect("row");
    std::fs::write(&rows[0], &text[..text.len() / 2]).expect("damage");
    let err = resolve_with(&trip, &spec, &engine, Some(&cache)).expect_err("engine down");
    assert!(matches!(err, EngineError::Connect { .. }), "{err}");
    // Damage another with a changed digit; with the engine back at the same
    // URL the two damaged rows are fetched again, and only they.
    let Some(_again) = Server::start_on(server.port(), |_| {}) else {
        return;
    };
    let text = std::fs::read_to_string(&rows[1]).expect("row");
    std::fs::write(&rows[1], text.replacen('1', "2", 1)).expect("damage");
    let r = resolve_with(&trip, &spec, &engine, Some(&cache)).expect("resolved");
    assert_eq!(matrix(&r.trip), matrix(&first.trip));
    assert!(
        r.notes.iter().any(|n| n.contains("damaged")),
        "{:?}",
        r.notes
    );
    assert_eq!(r.fetched_pairs, 2 * (rows.len() - 1));
}

/// Every row file under a folder.
fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).expect("read dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else if p.extension().is_some_and(|x| x == "row") {
            out.push(p);
        }
    }
    out.sort();
    out
}
