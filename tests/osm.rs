//! The OpenStreetMap index: every tag form of the tests' own extract
//! (tests/data/osm/tags.osm, converted to PBF with osmium), the shared real
//! extracts, and hostile files.

use std::path::{Path, PathBuf};

use evplan::model::Coord;
use evplan::osm::frame::FrameError;
use evplan::osm::tags::Skip;
use evplan::osm::{self, Categories, Index, OsmError};

#[path = "osm/cli.rs"]
mod cli;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/osm")
        .join(name)
}

/// Builds the index of `extract` in `dir`.
fn build(extract: &Path, dir: &Path) -> (osm::read::Extract, Index) {
    let out = dir.join("index.sqlite");
    let x = osm::build_index(extract, &Categories::builtin(), &out).expect("index builds");
    (x, Index::open(&out).expect("index opens"))
}

const OFFICE: Coord = Coord {
    lat: 48.0100,
    lon: 11.0100,
};
const HOME: Coord = Coord {
    lat: 48.0,
    lon: 11.0,
};

/// (osm, class, power, plugs, points, access) of a station row.
type Row = (String, Option<u32>, f64, String, u32, Option<String>);

/// Every station in reach of the office.
fn stations(index: &Index) -> Vec<Row> {
    let mut out: Vec<_> = index
        .stations_near(OFFICE, 10_000.0)
        .expect("query")
        .into_iter()
        .map(|(s, _)| {
            let row = (s.osm.to_string(), s.class, s.power_kw, s.plugs.join(","));
            (row.0, row.1, row.2, row.3, s.points, s.access)
        })
        .collect();
    out.sort_by(|a, b| (&a.0, a.1).cmp(&(&b.0, b.1)));
    out
}

fn expected_stations() -> Vec<Row> {
    let row = |osm: &str, class, kw, plugs: &str, points, access: Option<&str>| {
        let access = access.map(str::to_string);
        (
            osm.to_string(),
            class,
            kw,
            plugs.to_string(),
            points,
            access,
        )
    };
    let mut v = vec![
        row("node/1", None, 22.0, "Type2", 2, None),
        row("node/13", Some(0), 7.4, "Type2", 2, None),
        row("node/13", Some(1), 2.3, "Schuko", 1, None),
        row("node/2", Some(0), 150.0, "CCS", 2, None),
        row("node/2", Some(1), 50.0, "CHAdeMO", 1, None),
        row("node/2", Some(2), 22.0, "Type2", 1, None),
        row("node/20", None, 22.0, "Type2", 1, None),
        row("node/3", None, 11.0, "Type2", 2, None),
        row("node/4", None, 22.0, "Type1", 1, None),
        row("node/5", None, 11.0, "Type2", 1, None),
        row("node/6", None, 250.0, "Tesla", 4, Some("customers")),
        row("node/7", None, 11.0, "Type2", 1, Some("private")),
        row("node/8", None, 11.0, "Type2", 1, Some("no")),
        row("node/9", None, 50.0, "CCS1", 1, None),
        row("way/100", Some(0), 50.0, "CCS", 1, None),
        row("way/100", Some(1), 22.0, "Type2", 2, None),
    ];
    v.sort_by(|a, b| (&a.0, a.1).cmp(&(&b.0, b.1)));
    v
}

#[test]
fn every_charging_tag_form_is_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (x, index) = build(&data("tags.osm.pbf"), dir.path());
    assert_eq!(stations(&index), expected_stations());
    let skipped: Vec<(Skip, u64)> = x.skipped.into_iter().collect();
    let want = vec![
        (Skip::NoSockets, 1),
        (Skip::NoPower, 1),
        (Skip::NotForCars, 1),
    ];
    assert_eq!(skipped, want);
    // The bakery way names a node the extract lacks.
    assert_eq!(x.ways_without_nodes, 1);
}

#[test]
fn plain_nodes_and_uncompressed_blobs_read_the_same() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, dense) = build(&data("tags.osm.pbf"), dir.path());
    let other = tempfile::tempdir().expect("tempdir");
    let (_, plain) = build(&data("tags-plain.osm.pbf"), other.path());
    assert_eq!(stations(&plain), stations(&dense));
}

#[test]
fn a_way_is_placed_at_the_mean_of_its_nodes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, index) = build(&data("tags.osm.pbf"), dir.path());
    let found = index.stations_near(HOME, 2000.0).expect("query");
    let way = found
        .iter()
        .find(|(s, _)| s.osm.to_string() == "way/100")
        .expect("the station way");
    assert!(
        (way.0.coord.lat - 48.0080).abs() < 1e-9,
        "{:?}",
        way.0.coord
    );
    assert!(
        (way.0.coord.lon - 11.0044).abs() < 1e-9,
        "{:?}",
        way.0.coord
    );
    assert_eq!(way.0.name.as_deref(), Some("Parkplatz West"));
}

#[test]
fn places_by_category_nearest_first_within_the_radius() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, index) = build(&data("tags.osm.pbf"), dir.path());
    let found = index
        .places_near("supermarket", HOME, 3000.0)
        .expect("query");
    let ids: Vec<String> = found.iter().map(|(p, _)| p.osm.to_string()).collect();
    assert_eq!(ids, ["node/202", "node/200", "way/201"]);
    assert!(found.windows(2).all(|w| w[0].1 <= w[1].1));
    let west = &found[2].0;
    assert_eq!(west.name.as_deref(), Some("Supermarkt West"));
    assert_eq!(west.address, "Weststraße 12, Testdorf");
    let nord = &found[1].0;
    assert_eq!(nord.address, "Nordring 5, 85000 Testdorf");
    // shop=chemist is a pharmacy too; a bench is in no category.
    let pharmacies = index.places_near("pharmacy", HOME, 3000.0).expect("query");
    let ids: Vec<String> = pharmacies.iter().map(|(p, _)| p.osm.to_string()).collect();
    assert_eq!(ids, ["node/300", "node/304"]);
    let gyms = index.places_near("gym", HOME, 5000.0).expect("query");
    assert_eq!(gyms.len(), 1);
    let hardware = index.places_near("hardware", HOME, 5000.0).expect("query");
    assert_eq!(hardware[0].0.name.as_deref(), Some("Baumarkt Nord"));
}

#[test]
fn user_categories_extend_the_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("cats.toml");
    std::fs::write(
        &file,
        "bench = [\"amenity=bench\"]\nsupermarket = [\"shop=convenience\"]\n",
    )
    .expect("write");
    let table = Categories::builtin().with_file(&file).expect("table");
    let out = dir.path().join("index.sqlite");
    osm::build_index(&data("tags.osm.pbf"), &table, &out).expect("builds");
    let index = Index::open(&out).expect("opens");
    assert_eq!(
        index.places_near("bench", HOME, 3000.0).expect("q").len(),
        1
    );
    // The user's entry replaced the built-in supermarket tags.
    assert!(
        index
            .places_near("supermarket", HOME, 3000.0)
            .expect("q")
            .is_empty()
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "bench = [\"amenity\"]\n").expect("write");
    let err = Categories::builtin().with_file(&bad).expect_err("bad tag");
    assert!(err.to_string().contains("key=value"), "{err}");
}

#[test]
fn the_builtin_table_has_the_documented_categories() {
    let table = Categories::builtin();
    for name in [
        "supermarket",
        "bakery",
        "pharmacy",
        "post_office",
        "restaurant",
        "cafe",
        "parking",
        "fuel",
        "hardware",
        "gym",
        "bank",
        "doctor",
    ] {
        assert!(table.contains(name), "{name}");
    }
}

#[test]
fn hostile_files_are_errors_and_leave_no_index() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut names: Vec<PathBuf> = std::fs::read_dir(data("hostile"))
        .expect("corpus")
        .map(|e| e.expect("entry").path())
        .collect();
    names.sort();
    assert!(names.len() >= 15, "{names:?}");
    for file in names {
        let out = dir.path().join("index.sqlite");
        let got = osm::build_index(&file, &Categories::builtin(), &out);
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned());
        let name = name.unwrap_or_default();
        // Blocks that are well framed but inconsistent inside: the PBF reader
        // reads what it can (dense arrays to the shortest, unknown strings
        // dropped); nothing of interest comes out, and nothing panics.
        if ["dense-mismatch.osm.pbf", "way-bad-string-index.osm.pbf"].contains(&name.as_str()) {
            let x = got.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(x.stations.is_empty() && x.places.is_empty(), "{name}");
            std::fs::remove_file(&out).expect("remove");
            continue;
        }
        let err = got.expect_err(&name);
        assert!(!out.exists(), "{name}: an index was written");
        let text = err.to_string();
        let kind_ok = match name.as_str() {
            n if n.starts_with("truncated") => {
                matches!(err, OsmError::Frame(FrameError::Truncated { .. }))
            }
            "empty.osm.pbf" => matches!(err, OsmError::Frame(FrameError::Empty)),
            "huge-raw-size.osm.pbf" => text.contains("raw_size of 2147483647"),
            "huge-datasize.osm.pbf" => text.contains("a blob of 2147483647"),
            "negative-datasize.osm.pbf" => text.contains("a blob of -5"),
            "huge-header-length.osm.pbf" => text.contains("a header of 4294967295"),
            _ => true,
        };
        assert!(kind_ok, "{name}: {text}");
        assert!(
            text.starts_with("not a readable .osm.pbf file"),
            "{name}: {text}"
        );
    }
}

#[test]
fn a_missing_or_foreign_index_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("none.sqlite");
    let err = Index::open(&missing).err().expect("missing");
    assert!(err.to_string().contains("evplan osm index"), "{err}");
    let foreign = dir.path().join("foreign.sqlite");
    std::fs::write(&foreign, "not a database at all, just text").expect("write");
    let err = Index::open(&foreign).err().expect("foreign");
    assert!(err.to_string().contains("not an evplan OSM index"), "{err}");
}

#[test]
fn the_shared_real_extracts_index() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/osm");
    for file in ["monaco-2016-03-05.osm.pbf", "harrisburg.osm.pbf"] {
        let path = shared.join(file);
        assert!(
            path.is_file(),
            "{}: the shared extracts are missing",
            path.display()
        );
        let dir = tempfile::tempdir().expect("tempdir");
        let (x, index) = build(&path, dir.path());
        assert!(x.framing.blobs > 1, "{file}");
        // Old snapshots: named shops and amenities, but no charging stations.
        assert!(x.places.len() > 50, "{file}: {} places", x.places.len());
        assert!(x.stations.is_empty(), "{file}");
        // Every place is found again at its own position (a sample of them).
        for p in x.places.iter().step_by(x.places.len() / 20 + 1) {
            let near = index.places_near(&p.category, p.coord, 1.0).expect("query");
            assert!(near.iter().any(|(q, _)| q.osm == p.osm), "{file}: {p:?}");
        }
    }
}
