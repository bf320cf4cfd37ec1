//! The routing-engine client against bad answers from a tiny server of the
//! test's own (garbage, truncated, 500, slow, wrong shape), and the OSRM
//! client against OSRM `/table` answers in the documented format (no OSRM
//! server can run here; see docs/data.md).

#[path = "engine/fake.rs"]
mod fake;

use std::path::PathBuf;
use std::sync::Arc;

use evplan::model::{EngineSpec, Travel, Trip};
use evplan::travel::engine::EngineError;
use evplan::travel::osrm::Osrm;
use evplan::travel::valhalla::Valhalla;
use evplan::travel::{locations, resolve_with};
use fake::{Fake, Request, http};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/engine")
        .join(name)
}

/// The three-location trip with its engine spec.
fn three() -> (Trip, EngineSpec) {
    let trip = evplan::io::load(&data("three.toml")).expect("loads").trip;
    let Some(Travel::Engine(spec)) = &trip.travel else {
        panic!("three.toml names an engine")
    };
    let spec = spec.clone();
    (trip, spec)
}

/// A Valhalla-like server: `/status` answers, the table request gets `table`.
fn valhalla_with(table: impl Fn(usize, &Request) -> Vec<u8> + Send + Sync + 'static) -> Fake {
    Fake::serve(Arc::new(move |n, r: &Request| {
        if r.line.starts_with("GET /status") {
            http(200, r#"{"version":"3.9.1","tileset_last_modified":1}"#)
        } else {
            table(n, r)
        }
    }))
}

fn valhalla_error(
    table: impl Fn(usize, &Request) -> Vec<u8> + Send + Sync + 'static,
) -> (EngineError, usize) {
    let server = valhalla_with(table);
    let (trip, spec) = three();
    let engine = Valhalla::new(&server.url, "auto", 0.5);
    let err = resolve_with(&trip, &spec, &engine, None).expect_err("a bad answer");
    assert!(
        err.to_string().contains(&server.url),
        "the error names the URL: {err}"
    );
    (err, server.requests())
}

#[test]
fn garbage_is_a_malformed_answer() {
    let (err, _) = valhalla_error(|_, _| http(200, "<html>it works</html>"));
    assert!(matches!(err, EngineError::Malformed { .. }), "{err}");
}

#[test]
fn truncated_json_is_a_malformed_answer() {
    let (err, _) = valhalla_error(|_, _| http(200, r#"{"sources_to_targets":[[{"from_index":0,"#));
    assert!(matches!(err, EngineError::Malformed { .. }), "{err}");
}

#[test]
fn a_body_cut_before_its_length_is_a_malformed_answer() {
    let (err, _) = valhalla_error(|_, _| {
        b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 500\r\nConnection: close\r\n\r\n{\"sources_to".to_vec()
    });
    assert!(matches!(err, EngineError::Malformed { .. }), "{err}");
}

#[test]
fn a_table_of_the_wrong_shape_is_a_malformed_answer() {
    let (err, _) = valhalla_error(|_, _| {
        http(
            200,
            r#"{"sources_to_targets":[[{"from_index":0,"to_index":0,"time":1,"distance":1.0}]]}"#,
        )
    });
    assert!(matches!(err, EngineError::Malformed { .. }), "{err}");
}

#[test]
fn a_500_is_retried_then_reported_with_the_engines_message() {
    let (err, requests) = valhalla_error(|_, _| http(500, r#"{"error":"worker crashed"}"#));
    match &err {
        EngineError::Status {
            status, message, ..
        } => {
            assert_eq!(*status, 500);
            assert!(message.contains("worker crashed"), "{err}");
        }
        other => panic!("expected a status error, got {other}"),
    }
    assert_eq!(requests, 1 + 3, "/status once, the table three times");
}

#[test]
fn a_500_once_is_survived() {
    let server = valhalla_with(|n, r| {
        if n == 1 {
            return http(503, "busy");
        }
        // Answer the 3 × 3 table (the client asks one block).
        let v: serde_json::Value = serde_json::from_str(&r.body).expect("request JSON");
        let (s, t) = (
            v["sources"].as_array().map_or(0, Vec::len),
            v["targets"].as_array().map_or(0, Vec::len),
        );
        let rows: Vec<Vec<serde_json::Value>> = (0..s)
            .map(|i| (0..t).map(|j| serde_json::json!({"from_index": i, "to_index": j, "time": 60 * (i + j), "distance": (i + 2 * j) as f64})).collect())
            .collect();
        http(
            200,
            &serde_json::json!({"sources_to_targets": rows}).to_string(),
        )
    });
    let (trip, spec) = three();
    let r = resolve_with(&trip, &spec, &Valhalla::new(&server.url, "auto", 5.0), None)
        .expect("resolved");
    let Some(Travel::Matrix(m)) = &r.trip.travel else {
        panic!("a matrix")
    };
    assert_eq!(m.distance_km[1][2], 1.0 + 4.0);
    assert_eq!(m.duration_min[2][0], 2.0);
    assert_eq!(server.requests(), 3);
}

#[test]
fn a_slow_engine_times_out() {
    let (err, requests) = valhalla_error(|_, _| {
        std::thread::sleep(std::time::Duration::from_millis(1500));
        http(200, "{}")
    });
    assert!(matches!(err, EngineError::Timeout { .. }), "{err}");
    assert_eq!(requests, 1 + 3);
}

#[test]
fn a_refused_connection_names_the_url() {
    let port = {
        let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
        l.local_addr().expect("addr").port()
    };
    let url = format!("http://127.0.0.1:{port}");
    let (trip, spec) = three();
    let err =
        resolve_with(&trip, &spec, &Valhalla::new(&url, "auto", 1.0), None).expect_err("refused");
    assert!(matches!(err, EngineError::Connect { .. }), "{err}");
    assert!(err.to_string().contains(&url), "{err}");
}

/// The recorded full table, served for the sources and destinations asked
/// (and `TooBig` above `max_pairs` pairs, like `--max-table-size`).
fn osrm(max_pairs: usize, null_at: Option<(usize, usize)>) -> Fake {
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("osrm-table.json")).expect("fixture"))
            .expect("JSON");
    let (trip, _) = three();
    let order: Vec<String> = locations(&trip)
        .iter()
        .map(|(_, c)| format!("{},{}", c.lon, c.lat))
        .collect();
    Fake::serve(Arc::new(move |_, r: &Request| {
        let path = r.line.split_whitespace().nth(1).unwrap_or("");
        let (coords, query) = path
            .strip_prefix("/table/v1/driving/")
            .and_then(|p| p.split_once('?'))
            .unwrap_or(("", ""));
        let coords: Vec<usize> = coords
            .split(';')
            .map(|c| order.iter().position(|o| o == c).unwrap_or(99))
            .collect();
        let list = |key: &str| -> Vec<usize> {
            query
                .split('&')
                .find_map(|kv| kv.strip_prefix(key))
                .map(|v| {
                    v.split(';')
                        .filter_map(|i| i.parse::<usize>().ok())
                        .map(|i| coords[i])
                        .collect()
                })
                .unwrap_or_default()
        };
        let (src, dst) = (list("sources="), list("destinations="));
        if !query.contains("annotations=distance,duration") {
            return http(400, r#"{"code":"InvalidOptions","message":"annotations"}"#);
        }
        if src.len() * dst.len() > max_pairs {
            return http(
                400,
                r#"{"code":"TooBig","message":"Too many table coordinates"}"#,
            );
        }
        let pick = |name: &str| -> Vec<Vec<serde_json::Value>> {
            src.iter()
                .map(|&i| {
                    dst.iter()
                        .map(|&j| {
                            if null_at == Some((i, j)) {
                                serde_json::Value::Null
                            } else {
                                table[name][i][j].clone()
                            }
                        })
                        .collect()
                })
                .collect()
        };
        let body = serde_json::json!({"code": "Ok", "durations": pick("durations"), "distances": pick("distances")});
        http(200, &body.to_string())
    }))
}

#[test]
fn osrm_tables_are_read_in_metres_and_seconds() {
    let server = osrm(10_000, None);
    let (trip, mut spec) = three();
    spec.url = server.url.clone();
    let r = resolve_with(&trip, &spec, &Osrm::new(&server.url, "driving", 5.0), None)
        .expect("resolved");
    let Some(Travel::Matrix(m)) = &r.trip.travel else {
        panic!("a matrix")
    };
    assert_eq!(m.ids, ["hotel", "museum", "lunch"]);
    assert_eq!(m.distance_km[0][1], 3120.4 / 1000.0);
    assert_eq!(m.distance_km[1][0], 3388.7 / 1000.0);
    assert!((m.duration_min[1][2] * 60.0 - 268.9).abs() < 1e-9);
    assert_eq!(r.requests, 1);
}

#[test]
fn osrm_too_big_is_rechunked() {
    let server = osrm(2, None);
    let (trip, spec) = three();
    let whole = resolve_with(
        &trip,
        &spec,
        &Osrm::new(&osrm(10_000, None).url, "driving", 5.0),
        None,
    )
    .expect("whole");
    let r =
        resolve_with(&trip, &spec, &Osrm::new(&server.url, "driving", 5.0), None).expect("chunked");
    assert_eq!(r.trip, whole.trip);
    assert!(r.requests > 3, "{} requests", r.requests);
}

#[test]
fn osrm_no_route_names_both_locations() {
    let server = osrm(10_000, Some((2, 1)));
    let (trip, spec) = three();
    let err = resolve_with(&trip, &spec, &Osrm::new(&server.url, "driving", 5.0), None)
        .expect_err("no route");
    match &err {
        EngineError::NoRoute { from, to, .. } => {
            assert_eq!((from.as_str(), to.as_str()), ("lunch", "museum"))
        }
        other => panic!("expected no route, got {other}"),
    }
}
