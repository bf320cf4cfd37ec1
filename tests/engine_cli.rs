//! `evplan matrix`, `solve`, `check` and `verify` on a trip that names a real
//! Valhalla (started by the test on 127.0.0.1, stopped by its pid).

#[path = "engine/server.rs"]
mod server;

use std::path::Path;
use std::process::{Command, Output};

use server::Server;

fn evplan(cache: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evplan"))
        .args(args)
        .env("EVPLAN_CACHE_DIR", cache)
        .output()
        .expect("run evplan")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The plan JSON without its wall-clock time.
fn plan(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("plan JSON");
    if let Some(m) = v.as_object_mut() {
        m.remove("wall_s");
    }
    v
}

#[test]
fn a_plan_through_the_engine_equals_the_plan_on_the_written_matrix() {
    let Some(mut server) = Server::start() else {
        return;
    };
    let dir = tempfile::tempdir().expect("temp dir");
    let cache = dir.path().join("cache");
    let sample =
        std::fs::read_to_string(server::root().join("sample-trips/monaco.toml")).expect("sample");
    let trip_text = sample.replace("http://127.0.0.1:8002", &server.url);
    assert_ne!(trip_text, sample);
    let trip = dir.path().join("monaco.toml");
    std::fs::write(&trip, trip_text).expect("write trip");
    let (t, m) = (
        trip.to_str().expect("utf-8"),
        dir.path().join("matrix.toml"),
    );
    let m = m.to_str().expect("utf-8");

    let out = evplan(&cache, &["matrix", t, "-o", m]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(m).expect("matrix file");
    assert!(
        written.contains("distance_km") && !written.contains("engine ="),
        "{written}"
    );
    assert!(written.contains("ODbL"));

    let solve = [
        "solve",
        "--solver",
        "bfd",
        "--seed",
        "1",
        "--iterations",
        "200",
        "--json",
    ];
    let through_engine = plan(&evplan(&cache, &[&solve[..], &[t]].concat()));
    let from_file = plan(&evplan(&cache, &[&solve[..], &[m]].concat()));
    assert_eq!(through_engine, from_file);
    assert_ne!(through_engine["status"], "infeasible");

    // The engine stopped: the cached trip still plans, checks and verifies.
    server.stop();
    let cached_out = evplan(&cache, &[&solve[..], &[t]].concat());
    assert_eq!(plan(&cached_out), through_engine);
    assert!(
        text(&cached_out.stderr).contains("from the cache"),
        "{}",
        text(&cached_out.stderr)
    );
    let plan_file = dir.path().join("plan.json");
    std::fs::write(&plan_file, &cached_out.stdout).expect("write plan");
    let out = evplan(&cache, &["verify", t, plan_file.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let out = evplan(&cache, &["check", t]);
    assert!(out.status.success(), "{}", text(&out.stderr));

    // Without the cache: solve fails with exit 2 naming the URL; check warns.
    let empty = dir.path().join("empty-cache");
    let out = evplan(&empty, &[&solve[..], &[t]].concat());
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains(&server.url),
        "{}",
        text(&out.stderr)
    );
    let out = evplan(&empty, &["check", t]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("warning"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn bad_engine_fields_name_file_line_and_field() {
    let dir = tempfile::tempdir().expect("temp dir");
    let sample =
        std::fs::read_to_string(server::root().join("sample-trips/monaco.toml")).expect("sample");
    let cases = [
        ("engine = \"valhalla\"", "engine = \"graphhopper\"", "E041"),
        (
            "url = \"http://127.0.0.1:8002\"",
            "url = \"https://example.org\"",
            "E043",
        ),
        (
            "url = \"http://127.0.0.1:8002\"",
            "url = \"http://127.0.0.1:8002\"\ndetour = 1.3",
            "E042",
        ),
        (
            "url = \"http://127.0.0.1:8002\"",
            "url = \"http://127.0.0.1:8002\"\ntimeout_s = -1",
            "E011",
        ),
        (
            "url = \"http://127.0.0.1:8002\"",
            "url = \"http://127.0.0.1:8002\"\nprofile = \"a b\"",
            "E044",
        ),
        ("engine = \"valhalla\"\n", "", "E004"),
        ("url = \"http://127.0.0.1:8002\"\n", "", "E004"),
    ];
    for (from, to, code) in cases {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, sample.replace(from, to)).expect("write");
        let out = evplan(dir.path(), &["check", path.to_str().expect("utf-8")]);
        assert_eq!(out.status.code(), Some(2), "{code}: {}", text(&out.stderr));
        let err = text(&out.stderr);
        assert!(
            err.contains(code) && err.contains("bad.toml:") && err.contains("travel"),
            "{code}: {err}"
        );
    }
}
