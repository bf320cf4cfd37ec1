//! `evplan osm index`, `evplan enrich`, `evplan places search` and
//! `evplan check` on trips with category events, end to end through the binary.

use std::path::Path;
use std::process::{Command, Output};

use evplan::model::{Location, Site};

use super::data;

fn evplan(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evplan"))
        .args(args)
        .output()
        .expect("run evplan")
}

fn text(o: &Output) -> (String, String) {
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (out, err)
}

/// The test extract's index, built by the binary, in `dir`.
fn index(dir: &Path) -> String {
    let out = dir.join("index.sqlite");
    let extract = data("tags.osm.pbf");
    let o = evplan(&[
        "osm",
        "index",
        extract.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("16 station rows"), "{stdout}");
    assert!(
        stdout.contains("skipped 1 charging site(s): motorcar=no"),
        "{stdout}"
    );
    out.to_string_lossy().into_owned()
}

fn copy_trip(dir: &Path, text: &str) -> String {
    let path = dir.join("trip.toml");
    std::fs::write(&path, text).expect("write trip");
    path.to_string_lossy().into_owned()
}

fn errands() -> String {
    std::fs::read_to_string(data("errands.toml")).expect("errands.toml")
}

#[test]
fn check_and_solve_say_to_run_enrich() {
    let trip = data("errands.toml");
    for cmd in ["check", "solve"] {
        let o = evplan(&[cmd, trip.to_str().expect("utf-8")]);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("E045"), "{cmd}: {err}");
        assert!(err.contains("evplan enrich"), "{cmd}: {err}");
        assert!(err.contains("errands.toml:"), "{cmd}: {err}");
    }
}

#[test]
fn enrich_finds_candidates_and_stations_and_the_result_plans() {
    let dir = tempfile::tempdir().expect("tempdir");
    let idx = index(dir.path());
    let trip = copy_trip(dir.path(), &errands());
    let out = dir.path().join("enriched.toml");
    let out_s = out.to_str().expect("utf-8");
    let o = evplan(&["enrich", &trip, "--osm", &idx, "-o", out_s]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("groceries: 3 candidate(s)"), "{stdout}");
    assert!(
        stdout.contains("11 station(s) added, 1 already in the trip"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(&trip).expect("trip"),
        errands(),
        "input kept"
    );

    let enriched = evplan::io::load(&out)
        .expect("the enriched trip loads")
        .trip;
    let groceries = enriched.event("groceries").expect("groceries");
    let Location::Candidates(cs) = groceries.location() else {
        panic!("not resolved: {:?}", groceries.location());
    };
    let got: Vec<(&str, Option<&str>)> = cs
        .iter()
        .map(|c| (c.name.as_str(), c.source.as_deref()))
        .collect();
    let want = [
        ("supermarket (node/202)", Some("osm:node/202")),
        ("Markt Nord", Some("osm:node/200")),
        ("Supermarkt West", Some("osm:way/201")),
    ];
    assert_eq!(got, want);
    assert!(matches!(cs[1].site, Site::Coord(c) if c.lat == 48.005 && c.lon == 11.0));

    let mut ids: Vec<&str> = enriched.stations.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids.remove(0),
        "my-rathaus",
        "the trip's own station stays first"
    );
    ids.sort();
    let want = [
        "osm-node-13-2.3kw",
        "osm-node-13-7.4kw",
        "osm-node-2-150kw",
        "osm-node-2-22kw",
        "osm-node-2-50kw",
        "osm-node-3",
        "osm-node-4",
        "osm-node-5",
        "osm-node-9",
        "osm-way-100-22kw",
        "osm-way-100-50kw",
    ];
    assert_eq!(
        ids, want,
        "private, no and customers left out; node/1 is my-rathaus"
    );
    let hub = enriched
        .stations
        .iter()
        .find(|s| s.id == "osm-node-2-150kw");
    let hub = hub.expect("hub");
    assert_eq!(hub.source.as_deref(), Some("osm:node/2"));
    assert_eq!(hub.name, "Hub Mitte (150 kW)");
    assert_eq!(
        (hub.points, hub.plugs.clone()),
        (2, vec!["CCS".to_string()])
    );

    // The saved file reads back to the same trip, and plans.
    let again = evplan::io::parse(&evplan::io::to_toml(&enriched), "again").expect("parse");
    assert_eq!(again.trip, enriched);
    let o = evplan(&["check", out_s]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stdout}{stderr}");
    let o = evplan(&["solve", out_s, "--solver", "bfd", "--quiet", "--json"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    let plan: serde_json::Value = serde_json::from_str(&stdout).expect("plan JSON");
    let stops = plan["stops"].as_array().expect("stops");
    let groceries = stops
        .iter()
        .find(|s| s["event"] == "groceries")
        .expect("groceries");
    assert!(
        groceries["location"]
            .as_str()
            .is_some_and(|l| l.starts_with("groceries#"))
    );

    // Enriching again adds nothing and changes nothing.
    let twice = dir.path().join("twice.toml");
    let o = evplan(&[
        "enrich",
        out_s,
        "--osm",
        &idx,
        "-o",
        twice.to_str().expect("utf-8"),
    ]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    assert!(
        stdout.contains("0 station(s) added, 12 already in the trip"),
        "{stdout}"
    );
    let twice = evplan::io::load(&twice).expect("loads").trip;
    assert_eq!(twice, enriched);
}

#[test]
fn include_restricted_adds_private_stations() {
    let dir = tempfile::tempdir().expect("tempdir");
    let idx = index(dir.path());
    let trip = copy_trip(dir.path(), &errands());
    let o = evplan(&["enrich", &trip, "--osm", &idx, "--include-restricted"]);
    let (stdout, stderr) = text(&o);
    assert!(o.status.success(), "{stderr}");
    assert!(stdout.contains("14 station(s) added"), "{stdout}");
    // Without -o the trip itself is written, its previous version kept.
    let enriched = evplan::io::load(Path::new(&trip)).expect("loads").trip;
    assert!(enriched.stations.iter().any(|s| s.id == "osm-node-7"));
    let backup = evplan::io::backup_path(Path::new(&trip));
    assert_eq!(std::fs::read_to_string(backup).expect("backup"), errands());
}

#[test]
fn no_candidate_in_the_radius_names_the_event_and_writes_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let idx = index(dir.path());
    let small = errands().replace("max_candidates = 3", "max_candidates = 3\nradius_m = 100");
    let trip = copy_trip(dir.path(), &small);
    let out = dir.path().join("out.toml");
    let o = evplan(&[
        "enrich",
        &trip,
        "--osm",
        &idx,
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("event \"groceries\": no supermarket within 100 m of \"home\""),
        "{err}"
    );
    assert!(!out.exists());
    assert_eq!(std::fs::read_to_string(&trip).expect("trip"), small);
}

#[test]
fn an_unknown_category_lists_the_known_ones() {
    let dir = tempfile::tempdir().expect("tempdir");
    let idx = index(dir.path());
    let trip = copy_trip(
        dir.path(),
        &errands().replace("\"supermarket\"", "\"spaceport\""),
    );
    let o = evplan(&["enrich", &trip, "--osm", &idx]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("unknown category \"spaceport\""), "{err}");
    assert!(err.contains("bakery, bank"), "{err}");
}

#[test]
fn category_fields_are_checked_with_file_and_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = errands().replace(
        "near = \"home\"",
        "near = \"nowhere\"\nlat = 48.0\nlon = 11.0",
    );
    let trip = copy_trip(dir.path(), &bad);
    let o = evplan(&["check", &trip]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("both a category and coordinates are given"),
        "{err}"
    );
    let bad = errands().replace("near = \"home\"", "near = \"nowhere\"\nradius_m = -1");
    let trip = copy_trip(dir.path(), &bad);
    let o = evplan(&["check", &trip]);
    let (_, err) = text(&o);
    assert!(err.contains("unknown place \"nowhere\""), "{err}");
    assert!(
        err.contains("radius_m = -1 is not a positive number"),
        "{err}"
    );
    let line = bad
        .lines()
        .position(|l| l.starts_with("radius_m"))
        .expect("line")
        + 1;
    assert!(err.contains(&format!("trip.toml:{line}")), "{err}");
    let bad = errands().replace("category = \"supermarket\"\n", "lat = 48.0\nlon = 11.0\n");
    let trip = copy_trip(dir.path(), &bad);
    let o = evplan(&["check", &trip]);
    let (_, err) = text(&o);
    assert!(err.contains("`near` is given without `category`"), "{err}");
}

#[test]
fn a_category_trip_reads_back_to_itself() {
    let loaded = evplan::io::load_allowing(&data("errands.toml"), &["E045"]).expect("loads");
    let text = evplan::io::to_toml(&loaded.trip);
    assert!(
        text.contains(
            "category = \"supermarket\"\nnear = \"home\"\nradius_m = 3000\nmax_candidates = 3\n"
        ),
        "{text}"
    );
    let again = evplan::io::parse_allowing(&text, "again", &["E045"]).expect("parse");
    assert_eq!(again.trip, loaded.trip);
}

#[test]
fn place_search_ranks_by_match_then_distance() {
    let dir = tempfile::tempdir().expect("tempdir");
    let idx = index(dir.path());
    let names = |args: &[&str]| -> Vec<String> {
        let mut all = vec!["places", "search"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--osm", &idx]);
        let o = evplan(&all);
        let (stdout, stderr) = text(&o);
        assert!(o.status.success(), "{stderr}");
        stdout
            .lines()
            .map(|l| l.split("  ").next().unwrap_or("").to_string())
            .collect()
    };
    let got = names(&["markt", "--near", "48.0,11.0"]);
    let want = [
        "Markt Nord",
        "Markt Fern",
        "Apotheke am Markt",
        "Drogerie Markt",
        "Supermarkt West",
        "Baumarkt Nord",
    ];
    assert_eq!(got, want);
    assert_eq!(
        names(&["markt", "--near", "48.0,11.0", "--limit", "2"]),
        want[..2]
    );
    assert_eq!(names(&["CAFÉ"]), ["Café Zentral"]);
    assert_eq!(names(&["hauptstraße testdorf"]), ["Café Zentral"]);
    assert_eq!(names(&["markt nord"]), ["Markt Nord", "Baumarkt Nord"]);
    let o = evplan(&["places", "search", "apotheke", "--osm", &idx]);
    let (stdout, _) = text(&o);
    assert!(
        stdout.contains(
            "[pharmacy]  Marktplatz 3, 85000 Testdorf  48.001000,11.001000  osm:node/300"
        ),
        "{stdout}"
    );
    let o = evplan(&["places", "search", "x", "--osm", &idx, "--near", "north"]);
    assert_eq!(o.status.code(), Some(2));
}
